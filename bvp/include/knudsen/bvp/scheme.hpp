#pragma once
// Lobatto IIIA collocation: on each mesh interval [x_i, x_i + h] the solution is the polynomial u
// of degree s that takes the value y_i at the left end and satisfies u' = f(x, u) at the s Lobatto
// points x_i + c_j h (c_1 = 0, c_s = 1). With s = 3 this is the scheme of MATLAB's bvp4c and
// scipy's solve_bvp (Simpson/Hermite–cubic, order 4); s = 4 and s = 5 give order 6 and 8 at the
// mesh nodes (superconvergence 2s − 2); between nodes the polynomial is accurate to O(h^(s+1)).
//
//   stage values  Y_k = y_i + h Σ_j a_kj f(x_i + c_j h, Y_j),  a_kj = ∫_0^c_k ℓ_j(t) dt
//   node update   y_{i+1} = y_i + h Σ_j b_j f_j,                b_j = ∫_0^1 ℓ_j(t) dt
//
// ℓ_j are the Lagrange polynomials on the Lobatto points. The coefficients are computed once, in
// long double, from the collocation conditions (no hand-typed tables).

#include <span>
#include <vector>

namespace knudsen::bvp {

class Scheme {
 public:
  // The Lobatto IIIA scheme of the given order: 4 (3 stages), 6 (4 stages) or 8 (5 stages).
  // InputError for any other order.
  static const Scheme& of_order(int order);

  int stages() const { return stages_; }
  int order() const { return 2 * stages_ - 2; }  // at the mesh nodes
  int interior_stages() const { return stages_ - 2; }
  // The order of the collocation residual u' − f(x, u) between the collocation points: O(h^s).
  int residual_order() const { return stages_; }

  double c(int j) const { return c_[j]; }
  double b(int j) const { return b_[j]; }
  double a(int k, int j) const { return a_[k * stages_ + j]; }
  // The stage equations as used by the solver: Y_k = (1 − c_k) y_i + c_k y_{i+1} + h Σ_j ã_kj f_j
  // with ã_kj = a_kj − c_k b_j (the node update subtracted c_k times). Same solutions; for s = 3
  // the interior column of ã vanishes, so bvp4c's explicit midpoint formula falls out.
  double a_tilde(int k, int j) const { return a_tilde_[k * stages_ + j]; }
  // True when no interior stage depends on another interior stage's slope (s = 3): the stages are
  // explicit in the nodal values and need no inner Newton iteration.
  bool explicit_stages() const { return explicit_stages_; }

  // Weights of the collocation polynomial on [0, 1]: u(x_i + t h) = y_i + h Σ_j w_j f_j with
  // w_j = ∫_0^t ℓ_j (integrated_basis), and u'(x_i + t h) = Σ_j ℓ_j(t) f_j (basis).
  void integrated_basis(double t, std::span<double> w) const;
  void basis(double t, std::span<double> l) const;

  // Gauss–Legendre points and weights on [0, 1] (s + 1 of them) where the residual is sampled:
  // exact for the square of the leading residual term, and never a collocation point.
  const std::vector<double>& sample_points() const { return sample_t_; }
  const std::vector<double>& sample_weights() const { return sample_w_; }
  // integrated_basis and basis at sample point q: s values each, from index q·s.
  const double* sample_integrated_basis(int q) const {
    return sample_integrated_.data() + q * stages_;
  }
  const double* sample_basis(int q) const { return sample_basis_.data() + q * stages_; }

 private:
  explicit Scheme(int stages);
  int stages_;
  bool explicit_stages_ = false;
  std::vector<double> c_, b_, a_, a_tilde_;
  std::vector<double> lagrange_;  // monomial coefficients: ℓ_j(t) = Σ_m lagrange_[j*s + m] t^m
  std::vector<double> integrated_lagrange_;  // lagrange_[j*s + m] / (m + 1)
  std::vector<double> sample_t_, sample_w_, sample_integrated_, sample_basis_;
};

}  // namespace knudsen::bvp
