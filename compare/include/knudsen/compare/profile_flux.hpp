#pragma once
// The theory's heat flux evaluated with measured profiles (paper Section 3.1): the measured ν(x)
// and T(x) are the inputs of eq 7 or 8, so that an error in the theory's heat flux cannot come from
// an error in predicting ν and T.

#include <optional>
#include <vector>

#include "knudsen/common/csv.hpp"
#include "knudsen/theory/closure.hpp"

namespace knudsen::compare {

// dy/dx on a strictly increasing, possibly non-uniform grid, second order everywhere: the
// derivative of the three-point Lagrange interpolant, centred in the interior and one-sided at
// the two ends. Exact for quadratics. Needs at least 3 points.
std::vector<double> derivative(const std::vector<double>& x, const std::vector<double>& y);

// A measured profile: x in units of L, ν, T in units of T_C, and the measured heat flux if known.
struct Profile {
  std::vector<double> x;
  std::vector<double> nu;
  std::vector<double> T;
  std::optional<std::vector<double>> q;
};

// Reads columns x, nu, T (and q if present) and checks them: at least 3 rows, x strictly
// increasing, 0 < ν ≤ 0.64, T > 0. InputError naming the file, line and column otherwise.
Profile profile_from_table(const Table& table);

struct TheoryFlux {
  std::vector<double> dT_dx;
  std::vector<double> dnu_dx;
  std::vector<double> q_theory;  // −K dT/dx − M dn/dx (eq 7 or 8)
  // 100 (q_theory − q)/q where the profile has q; NaN where q = 0 (the error is undefined there).
  std::optional<std::vector<double>> q_error_percent;
};

TheoryFlux theory_heat_flux(const theory::Closure& closure, const Profile& profile);

}  // namespace knudsen::compare
