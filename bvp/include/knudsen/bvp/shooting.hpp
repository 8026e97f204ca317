#pragma once
// Shooting: a second method for the two-point BVP of problem.hpp, independent of the collocation
// solver — an adaptive integrator (SUNDIALS CVODES, variable-order BDF) between nodes instead of a
// collocation polynomial — for cross-checks and the accuracy-vs-time comparison.
//
// shooting_check integrates from every node of a collocation solution to the next and compares
// with the collocation's value there: the interval's local error, measured by a different method;
// for a stable problem their sum bounds the global error up to the problem's stability constant.
//
// solve_by_shooting is multiple shooting. Unknowns: y at the shooting nodes x_0 < … < x_M.
// Equations, in the collocation solver's row order (so that the Jacobian has the same band): the
// k left conditions, the continuity of every interval, Y_i(x_{i+1}; y_i) − y_{i+1} = 0 (CVODES at
// rtol = atol = the integration tolerance), the n − k right conditions. The Jacobian's blocks
// ∂Y_i/∂y_i are CVODES forward sensitivities from the problem's ∂f/∂y; Newton is the collocation
// solver's (KINSOL, then the damped Newton: newton.hpp) with a band LU of the whole system. There
// is no mesh adaptation and no error estimate of its own: the integrator controls the local error,
// and the nodes are the caller's. Where a mode of the linearised problem grows by more than about
// 1/tolerance over one interval the continuity equations lose that accuracy: more nodes cure it.

#include <functional>
#include <span>
#include <vector>

#include "knudsen/bvp/newton.hpp"
#include "knudsen/bvp/problem.hpp"
#include "knudsen/bvp/solution.hpp"

namespace knudsen::bvp {

struct ShootingCheck {
  double max_mismatch = 0.0;  // max_i |Y(x_{i+1}) − y_{i+1}| / (1 + |y_{i+1}|), max over components
  double sum_mismatch = 0.0;  // Σ_i of the same
  double worst_x = 0.0;       // the end of the interval with the largest mismatch
  int failed_intervals = 0;   // intervals on which CVODES gave up (counted as infinite mismatch)
};

ShootingCheck shooting_check(const Problem& problem, const Solution& solution,
                             double integration_tolerance = 1e-12);

struct ShootingOptions {
  double integration_tolerance = 1e-8;  // CVODES rtol = atol
  // Newton's tolerance on the nodal values' last correction: at least the integration tolerance
  // (below it the integrator's end values are not smooth in its start values).
  NewtonOptions newton;
};

struct ShootingSolution {
  std::vector<double> nodes;
  std::vector<double> values;  // node-major, n per node
  int components = 0;
  NewtonReport report;
  std::span<const double> node(int i) const {
    return {values.data() + static_cast<std::size_t>(i) * components,
            static_cast<std::size_t>(components)};
  }
};

// Multiple shooting on `nodes` (at least two, increasing, from a to b) from the guess y(x) at the
// nodes. Throws SolverError when Newton does not converge, with its report.
ShootingSolution solve_by_shooting(const Problem& problem, const std::vector<double>& nodes,
                                   const std::function<void(double, std::span<double>)>& guess,
                                   const ShootingOptions& options = {});

// The solution at the points xs (increasing, within [a, b]), node-major (n per point): from each
// node the integrator runs through the points up to the next node.
std::vector<double> shooting_values(const Problem& problem, const ShootingSolution& solution,
                                    const std::vector<double>& xs, double integration_tolerance);

}  // namespace knudsen::bvp
