#pragma once
// An independent check of a collocation solution by shooting: on every mesh interval, integrate
// the initial-value problem y' = f(x, y), y(x_i) = y_i, with SUNDIALS CVODES (variable-order BDF,
// tight tolerances) and compare its end value with the collocation solution's y_{i+1}. The
// mismatch is the interval's local error, measured by a different method; for a stable problem
// their sum bounds the global error up to the problem's stability constant. Shooting interval by
// interval (multiple shooting on the solver's own mesh) keeps unstable modes from amplifying it.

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

}  // namespace knudsen::bvp
