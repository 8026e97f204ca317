#pragma once
// The Lobatto IIIA collocation equations of a Problem on one mesh, and their linear solver.
//
// Unknowns u = (y_0, …, y_N, Z_0, …, Z_{N−1}): the nodal values, node-major, then the s − 2
// interior stage values of every interval (interval-major, stage-major). Rows, in the same order:
// the k left boundary conditions, n rows per interval, the n − k right boundary conditions, then
// the stage equations. Interval i contributes the averaged defect
//
//   F_i = (y_{i+1} − y_i)/h − Σ_j b_j f(x_i + c_j h, Y_ij)
//
// and its stage equations G_ik = Z_ik − (1 − c_k) y_i − c_k y_{i+1} − h Σ_j ã_kj f_j (ã = A − c bᵀ;
// for s = 3 the interior column of ã vanishes and bvp4c's explicit midpoint falls out).
//
// Newton iterates on all of them at once, each step one evaluation of f and ∂f/∂y per node and
// stage. The stages are eliminated from each *linear* system, interval by interval (static
// condensation): δZ_i = M_i⁻¹(b_G) + S_i (δy_i, δy_{i+1}) with M_i = ∂G_i/∂Z_i, leaving a system
// for the nodal corrections alone that is banded, with lower bandwidth k + n − 1 and upper
// bandwidth 2n − 1 − k (band LU with partial pivoting). At a solution this is the same Newton
// method as eliminating the stages from the nonlinear equations, without an inner iteration.

#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "knudsen/bvp/nonlinear_system.hpp"
#include "knudsen/bvp/problem.hpp"
#include "knudsen/bvp/scheme.hpp"
#include "knudsen/bvp/solution.hpp"

namespace knudsen::bvp {

namespace detail {
// A view of part of an arena that is not value-initialised: the collocation arrays are written
// before they are read, and zero-filling them (and allocating each on its own) on every new mesh
// cost 5–10% of a solve.
template <class T>
class Buffer {
 public:
  // Takes `size` elements from the arena at `next` and advances it.
  void carve(T*& next, std::size_t size) {
    data_ = next;
    size_ = size;
    next += size;
  }
  T* data() { return data_; }
  const T* data() const { return data_; }
  std::size_t size() const { return size_; }
  T* begin() { return data_; }
  T* end() { return data_ + size_; }
  const T* begin() const { return data_; }
  const T* end() const { return data_ + size_; }
  T& operator[](std::size_t i) { return data_[i]; }
  const T& operator[](std::size_t i) const { return data_[i]; }
  operator std::span<T>() { return {data_, size_}; }  // NOLINT: used where a span is wanted

 private:
  T* data_ = nullptr;
  std::size_t size_ = 0;
};
}  // namespace detail

class Collocation final : public NonlinearSystem {
 public:
  Collocation(const Problem& problem, const Scheme& scheme, std::vector<double> mesh);

  int components() const { return n_; }
  int intervals() const { return N_; }
  const std::vector<double>& mesh() const { return mesh_; }
  const Problem& problem() const { return *problem_; }
  const Scheme& scheme() const { return *scheme_; }
  // The nodal values are the first nodal_size() entries of u.
  int nodal_size() const { return n_ * (N_ + 1); }

  int size() const override { return n_ * (N_ + 1) + N_ * m_ * n_; }
  bool residual(std::span<const double> u, std::span<double> F) override;
  bool factor(std::span<const double> u) override;
  void solve(std::span<const double> b, std::span<double> x) override;
  // 1/(1 + |f|) on the rows of interval i (f at its two ends), 1/(h (1 + |f|)) on its stage rows
  // (a stage equation is h times a slope), 1 on boundary rows.
  void residual_weights(std::span<const double> u, std::span<double> weights) override;

  // Nodal and interior stage values of a guess y(x).
  std::vector<double> sample(const std::function<void(double, std::span<double>)>& guess) const;

  // The collocation polynomial at u (calls residual(u) if u is not the last point evaluated).
  // Throws SolverError if the collocation equations cannot be evaluated at u.
  Solution solution(std::span<const double> u);

 private:
  bool evaluate(std::span<const double> u);
  bool same_as_last(std::span<const double> u) const;

  const Problem* problem_;
  const Scheme* scheme_;
  std::vector<double> mesh_;
  int n_, k_, s_, m_, N_;  // components, left conditions, stages, interior stages, intervals

  // f and ∂f/∂y at the nodes ((N + 1) × n and × n × n) and the interior stages (N × m × n × …) of
  // the last evaluated u, with its residual.
  std::vector<double> last_u_, last_F_;
  bool last_valid_ = false;
  detail::Buffer<double> node_f_, node_J_, stage_f_, stage_J_;

  // The factorisation: per interval the LU of M = ∂G/∂Z ((mn)², pivots), S = M⁻¹ ∂(−G)/∂(y_i,
  // y_{i+1}) (mn × 2n: how the stages follow the nodal values) and b_k J_k (m × n × n: how the
  // stage rows enter the rows of F_i once eliminated); then the condensed band matrix.
  detail::Buffer<double> stage_lu_, sensitivity_, stage_bJ_;
  detail::Buffer<int> stage_pivots_;
  detail::Buffer<double> band_;
  detail::Buffer<long> band_pivots_;
  detail::Buffer<double> boundary_jacobian_, work_, interval_work_;
  std::unique_ptr<double[]> doubles_;  // the arenas the buffers above are carved from
  std::unique_ptr<int[]> ints_;
  std::unique_ptr<long[]> longs_;
};

// Per-interval RMS of the scaled collocation residual |u' − f(x, u)| / (1 + |f|), sampled at the
// scheme's Gauss points, max over components: the indicator the mesh is refined on.
std::vector<double> residual_indicator(const Problem& problem, const Solution& solution);
// The same on interval i alone.
double interval_residual(const Problem& problem, const Solution& solution, int i);

}  // namespace knudsen::bvp
