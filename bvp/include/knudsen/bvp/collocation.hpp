#pragma once
// The Lobatto IIIA collocation equations of a Problem on one mesh, condensed to the nodal values.
//
// Unknowns u = (y_0, …, y_N), node-major. Rows: the k left boundary conditions, then n rows per
// interval, then the n − k right boundary conditions. Interval i contributes the averaged defect
//
//   F_i = (y_{i+1} − y_i)/h − Σ_j b_j f(x_i + c_j h, Y_ij),
//
// whose interior stage values Y_ij are eliminated interval by interval: for given nodal values
// they solve the stage equations  Y_k = (1 − c_k) y_i + c_k y_{i+1} + h Σ_j ã_kj f_j  (an inner
// Newton iteration for s ≥ 4; explicit for s = 3, which is bvp4c's scheme). The condensed Jacobian
// ∂F_i/∂(y_i, y_{i+1}) follows from the implicit-function theorem, so the global matrix is banded
// with lower bandwidth k + n − 1 and upper bandwidth 2n − 1 − k.

#include <functional>
#include <span>
#include <vector>

#include "knudsen/bvp/nonlinear_system.hpp"
#include "knudsen/bvp/problem.hpp"
#include "knudsen/bvp/scheme.hpp"
#include "knudsen/bvp/solution.hpp"

namespace knudsen::bvp {

class Collocation final : public NonlinearSystem {
 public:
  Collocation(const Problem& problem, const Scheme& scheme, std::vector<double> mesh);

  int components() const { return n_; }
  int intervals() const { return N_; }
  const std::vector<double>& mesh() const { return mesh_; }
  const Problem& problem() const { return *problem_; }
  const Scheme& scheme() const { return *scheme_; }

  int size() const override { return n_ * (N_ + 1); }
  int lower_bandwidth() const override { return k_ + n_ - 1; }
  int upper_bandwidth() const override { return 2 * n_ - 1 - k_; }
  bool residual(std::span<const double> u, std::span<double> F) override;
  bool jacobian(std::span<const double> u, const BandView& J) override;
  // 1/(1 + |f|) on the rows of interval i (f at its two ends), 1 on boundary rows.
  void residual_weights(std::span<const double> u, std::span<double> weights) override;

  // Nodal values of a guess y(x), and its values at the interior stage points as the first
  // iterate of the stage equations.
  std::vector<double> sample(const std::function<void(double, std::span<double>)>& guess);
  // Use another discretisation's stage values (same mesh) as first iterates.
  void copy_stages(const Collocation& other);

  // The collocation polynomial at nodal values u (calls residual(u) if u is not the last point).
  // Throws SolverError if the collocation equations cannot be evaluated at u.
  Solution solution(std::span<const double> u);

 private:
  bool evaluate_nodes(std::span<const double> u);
  bool solve_stages(int interval, std::span<const double> u);
  enum class Predictor { sensitivity, previous, hermite, linear };
  void predict_stages(int interval, std::span<const double> u, Predictor predictor);
  bool same_as_last(std::span<const double> u) const;

  const Problem* problem_;
  const Scheme* scheme_;
  std::vector<double> mesh_;
  int n_, k_, s_, m_, N_;  // components, left conditions, stages, interior stages, intervals

  // At the nodal values of the last successful residual() call:
  std::vector<double> last_u_, last_F_;
  bool last_valid_ = false;
  std::vector<double> node_f_, node_J_;              // (N + 1) × n and (N + 1) × n × n
  std::vector<double> stage_y_, stage_f_, stage_J_;  // N × m × n (× n)
  bool stages_initialised_ = false;
  // Stage sensitivities dY/d(y_i, y_{i+1}) (N × mn × 2n) and the point where they were taken: the
  // first-order predictor of the stage values at the next Newton iterate.
  std::vector<double> sensitivity_, sensitivity_u_, sensitivity_stages_;
  bool sensitivity_valid_ = false;

  std::vector<double> work_matrix_, work_vector_, work_rhs_;
  std::vector<int> work_pivots_;
  std::vector<double> work_stage_;
};

// Per-interval RMS of the scaled collocation residual |u' − f(x, u)| / (1 + |f|), sampled at the
// scheme's Gauss points, max over components: the indicator the mesh is refined on.
std::vector<double> residual_indicator(const Problem& problem, const Solution& solution);

}  // namespace knudsen::bvp
