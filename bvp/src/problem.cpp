#include "knudsen/bvp/problem.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "knudsen/common/error.hpp"

namespace knudsen::bvp {

namespace {

// Forward-difference step for component value v: √ε (1 + |v|).
double difference_step(double v) {
  static const double root_eps = std::sqrt(std::numeric_limits<double>::epsilon());
  return root_eps * (1.0 + std::abs(v));
}

// Columns of ∂F/∂y by forward differences of F: ℝⁿ → ℝ^rows, row-major into jacobian.
template <class Function>
void forward_differences(Function&& function, std::span<const double> y, std::span<const double> f0,
                         int rows, std::span<double> jacobian) {
  const int n = static_cast<int>(y.size());
  std::vector<double> shifted(y.begin(), y.end()), f1(rows);
  for (int j = 0; j < n; ++j) {
    const double step = difference_step(y[j]);
    shifted[j] = y[j] + step;
    const double actual = shifted[j] - y[j];  // the step as represented
    function(std::span<const double>(shifted), std::span<double>(f1));
    for (int i = 0; i < rows; ++i) jacobian[i * n + j] = (f1[i] - f0[i]) / actual;
    shifted[j] = y[j];
  }
}

}  // namespace

void Problem::rhs_jacobian(double x, std::span<const double> y, std::span<double> f,
                           std::span<double> dfdy) const {
  rhs(x, y, f);
  const int n = components();
  forward_differences([&](std::span<const double> z, std::span<double> out) { rhs(x, z, out); }, y,
                      f, n, dfdy);
}

void Problem::left_boundary_jacobian(std::span<const double> ya, std::span<double> dg) const {
  const int k = left_conditions();
  std::vector<double> g0(k);
  left_boundary(ya, g0);
  forward_differences(
      [&](std::span<const double> z, std::span<double> out) { left_boundary(z, out); }, ya, g0, k,
      dg);
}

void Problem::right_boundary_jacobian(std::span<const double> yb, std::span<double> dg) const {
  const int rows = components() - left_conditions();
  std::vector<double> g0(rows);
  right_boundary(yb, g0);
  forward_differences(
      [&](std::span<const double> z, std::span<double> out) { right_boundary(z, out); }, yb, g0,
      rows, dg);
}

FunctionProblem::FunctionProblem(ProblemFunctions functions) : fn_(std::move(functions)) {
  if (fn_.components < 1) throw InputError("a boundary-value problem needs at least 1 component");
  if (fn_.left_conditions < 0 || fn_.left_conditions > fn_.components) {
    throw InputError("left_conditions must be between 0 and the number of components");
  }
  if (!(fn_.right_end > fn_.left_end)) throw InputError("the interval [a, b] needs b > a");
  if (!fn_.rhs) throw InputError("the problem has no right-hand side f(x, y)");
  if (fn_.left_conditions > 0 && !fn_.left_boundary) {
    throw InputError("the problem has left boundary conditions but no left_boundary function");
  }
  if (fn_.left_conditions < fn_.components && !fn_.right_boundary) {
    throw InputError("the problem has right boundary conditions but no right_boundary function");
  }
}

void FunctionProblem::rhs(double x, std::span<const double> y, std::span<double> f) const {
  fn_.rhs(x, y, f);
}

void FunctionProblem::rhs_jacobian(double x, std::span<const double> y, std::span<double> f,
                                   std::span<double> dfdy) const {
  if (fn_.rhs_jacobian) {
    fn_.rhs_jacobian(x, y, f, dfdy);
  } else {
    Problem::rhs_jacobian(x, y, f, dfdy);
  }
}

void FunctionProblem::left_boundary(std::span<const double> ya, std::span<double> g) const {
  if (fn_.left_conditions > 0) fn_.left_boundary(ya, g);
}

void FunctionProblem::right_boundary(std::span<const double> yb, std::span<double> g) const {
  if (fn_.left_conditions < fn_.components) fn_.right_boundary(yb, g);
}

void FunctionProblem::left_boundary_jacobian(std::span<const double> ya,
                                             std::span<double> dg) const {
  if (fn_.left_boundary_jacobian) {
    fn_.left_boundary_jacobian(ya, dg);
  } else if (fn_.left_conditions > 0) {
    Problem::left_boundary_jacobian(ya, dg);
  }
}

void FunctionProblem::right_boundary_jacobian(std::span<const double> yb,
                                              std::span<double> dg) const {
  if (fn_.right_boundary_jacobian) {
    fn_.right_boundary_jacobian(yb, dg);
  } else if (fn_.left_conditions < fn_.components) {
    Problem::right_boundary_jacobian(yb, dg);
  }
}

namespace {

class SeparatedProblem final : public Problem {
 public:
  SeparatedProblem(std::shared_ptr<const Problem> system, CoupledBoundary boundary)
      : system_(std::move(system)), boundary_(std::move(boundary)), n_(system_->components()) {
    if (!boundary_.condition) throw InputError("coupled boundary conditions need a condition g");
  }

  int components() const override { return 2 * n_; }
  double left_end() const override { return system_->left_end(); }
  double right_end() const override { return system_->right_end(); }
  int left_conditions() const override { return n_; }

  void rhs(double x, std::span<const double> y, std::span<double> f) const override {
    system_->rhs(x, y.first(n_), f.first(n_));
    std::fill(f.begin() + n_, f.end(), 0.0);  // w' = 0
  }
  void rhs_jacobian(double x, std::span<const double> y, std::span<double> f,
                    std::span<double> dfdy) const override {
    std::vector<double> inner(n_ * n_);
    system_->rhs_jacobian(x, y.first(n_), f.first(n_), inner);
    std::fill(f.begin() + n_, f.end(), 0.0);
    std::fill(dfdy.begin(), dfdy.end(), 0.0);
    const int m = 2 * n_;
    for (int i = 0; i < n_; ++i) {
      for (int j = 0; j < n_; ++j) dfdy[i * m + j] = inner[i * n_ + j];
    }
  }
  // at a: w − y = 0
  void left_boundary(std::span<const double> ya, std::span<double> g) const override {
    for (int i = 0; i < n_; ++i) g[i] = ya[n_ + i] - ya[i];
  }
  void left_boundary_jacobian(std::span<const double>, std::span<double> dg) const override {
    const int m = 2 * n_;
    std::fill(dg.begin(), dg.end(), 0.0);
    for (int i = 0; i < n_; ++i) {
      dg[i * m + i] = -1.0;
      dg[i * m + n_ + i] = 1.0;
    }
  }
  // at b: g(w(b), y(b)) = 0, w(b) = y(a)
  void right_boundary(std::span<const double> yb, std::span<double> g) const override {
    boundary_.condition(yb.subspan(n_), yb.first(n_), g);
  }
  void right_boundary_jacobian(std::span<const double> yb, std::span<double> dg) const override {
    if (!boundary_.jacobian) {
      Problem::right_boundary_jacobian(yb, dg);
      return;
    }
    std::vector<double> dya(n_ * n_), dyb(n_ * n_);
    boundary_.jacobian(yb.subspan(n_), yb.first(n_), dya, dyb);
    const int m = 2 * n_;
    for (int i = 0; i < n_; ++i) {
      for (int j = 0; j < n_; ++j) {
        dg[i * m + j] = dyb[i * n_ + j];
        dg[i * m + n_ + j] = dya[i * n_ + j];
      }
    }
  }

 private:
  std::shared_ptr<const Problem> system_;
  CoupledBoundary boundary_;
  int n_;
};

}  // namespace

std::unique_ptr<Problem> separate(std::shared_ptr<const Problem> system, CoupledBoundary boundary) {
  return std::make_unique<SeparatedProblem>(std::move(system), std::move(boundary));
}

}  // namespace knudsen::bvp
