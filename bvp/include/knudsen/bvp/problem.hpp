#pragma once
// A two-point boundary-value problem for a first-order system
//
//   y'(x) = f(x, y),  a ≤ x ≤ b,  y ∈ ℝⁿ,
//
// with separated boundary conditions g_a(y(a)) = 0 (k rows) and g_b(y(b)) = 0 (n − k rows), which
// keep the collocation Jacobian banded. General conditions g(y(a), y(b)) = 0 are turned into
// separated ones by separate() below. The solver knows nothing else about the problem.
//
// Conventions: Jacobians are row-major (dfdy[i*n + j] = ∂f_i/∂y_j); a right-hand side that cannot
// be evaluated at y (outside its domain) returns non-finite values there, and the Newton iteration
// then shortens its step.

#include <functional>
#include <memory>
#include <span>

namespace knudsen::bvp {

class Problem {
 public:
  virtual ~Problem() = default;

  virtual int components() const = 0;       // n
  virtual double left_end() const = 0;      // a
  virtual double right_end() const = 0;     // b
  virtual int left_conditions() const = 0;  // k, the rows of g_a; the other n − k are at b

  virtual void rhs(double x, std::span<const double> y, std::span<double> f) const = 0;
  // f and ∂f/∂y together (they usually share most of the work). The default differentiates rhs()
  // by forward differences: give the exact Jacobian where you can.
  virtual void rhs_jacobian(double x, std::span<const double> y, std::span<double> f,
                            std::span<double> dfdy) const;

  virtual void left_boundary(std::span<const double> ya, std::span<double> g) const = 0;
  virtual void right_boundary(std::span<const double> yb, std::span<double> g) const = 0;
  // ∂g_a/∂y(a) (k × n) and ∂g_b/∂y(b) ((n − k) × n); forward differences by default.
  virtual void left_boundary_jacobian(std::span<const double> ya, std::span<double> dg) const;
  virtual void right_boundary_jacobian(std::span<const double> yb, std::span<double> dg) const;
};

// A problem from functions, for users who do not want to write a class. rhs_jacobian and the
// boundary Jacobians may be left empty: forward differences are used then.
struct ProblemFunctions {
  int components = 0;
  double left_end = 0.0;
  double right_end = 1.0;
  int left_conditions = 0;
  std::function<void(double x, std::span<const double> y, std::span<double> f)> rhs;
  std::function<void(double x, std::span<const double> y, std::span<double> f,
                     std::span<double> dfdy)>
      rhs_jacobian;
  std::function<void(std::span<const double> ya, std::span<double> g)> left_boundary;
  std::function<void(std::span<const double> yb, std::span<double> g)> right_boundary;
  std::function<void(std::span<const double> ya, std::span<double> dg)> left_boundary_jacobian;
  std::function<void(std::span<const double> yb, std::span<double> dg)> right_boundary_jacobian;
};

class FunctionProblem final : public Problem {
 public:
  // InputError when a required function is missing or the counts are inconsistent.
  explicit FunctionProblem(ProblemFunctions functions);

  int components() const override { return fn_.components; }
  double left_end() const override { return fn_.left_end; }
  double right_end() const override { return fn_.right_end; }
  int left_conditions() const override { return fn_.left_conditions; }
  void rhs(double x, std::span<const double> y, std::span<double> f) const override;
  void rhs_jacobian(double x, std::span<const double> y, std::span<double> f,
                    std::span<double> dfdy) const override;
  void left_boundary(std::span<const double> ya, std::span<double> g) const override;
  void right_boundary(std::span<const double> yb, std::span<double> g) const override;
  void left_boundary_jacobian(std::span<const double> ya, std::span<double> dg) const override;
  void right_boundary_jacobian(std::span<const double> yb, std::span<double> dg) const override;

 private:
  ProblemFunctions fn_;
};

// General (non-separated) two-point conditions g(y(a), y(b)) = 0, n rows, with optional Jacobians
// ∂g/∂y(a) and ∂g/∂y(b) (n × n each; forward differences when empty).
struct CoupledBoundary {
  std::function<void(std::span<const double> ya, std::span<const double> yb, std::span<double> g)>
      condition;
  std::function<void(std::span<const double> ya, std::span<const double> yb,
                     std::span<double> dg_dya, std::span<double> dg_dyb)>
      jacobian;
};

// The equivalent problem with separated conditions: y(a) is carried along as n constant extra
// components w (w' = 0, w(a) = y(a), and g(w(b), y(b)) = 0 at b). Its solution has 2n components;
// the first n are y. `system` gives f (its own boundary conditions are ignored).
std::unique_ptr<Problem> separate(std::shared_ptr<const Problem> system, CoupledBoundary boundary);

}  // namespace knudsen::bvp
