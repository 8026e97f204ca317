#include "knudsen/compare/profile_flux.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "knudsen/common/error.hpp"
#include "knudsen/theory/radial_distribution.hpp"

namespace knudsen::compare {

std::vector<double> derivative(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  if (n < 3 || y.size() != n) throw std::invalid_argument("derivative: needs 3 or more points");
  std::vector<double> dy(n);
  for (std::size_t i = 1; i + 1 < n; ++i) {  // centred: nodes i−1, i, i+1
    const double h1 = x[i] - x[i - 1];
    const double h2 = x[i + 1] - x[i];
    dy[i] = -h2 / (h1 * (h1 + h2)) * y[i - 1] + (h2 - h1) / (h1 * h2) * y[i] +
            h1 / (h2 * (h1 + h2)) * y[i + 1];
  }
  {  // left end, one-sided: nodes 0, 1, 2
    const double h1 = x[1] - x[0];
    const double h2 = x[2] - x[1];
    dy[0] = -(2.0 * h1 + h2) / (h1 * (h1 + h2)) * y[0] + (h1 + h2) / (h1 * h2) * y[1] -
            h1 / (h2 * (h1 + h2)) * y[2];
  }
  {  // right end, one-sided: nodes n−3, n−2, n−1
    const double h1 = x[n - 2] - x[n - 3];
    const double h2 = x[n - 1] - x[n - 2];
    dy[n - 1] = h2 / (h1 * (h1 + h2)) * y[n - 3] - (h1 + h2) / (h1 * h2) * y[n - 2] +
                (h1 + 2.0 * h2) / (h2 * (h1 + h2)) * y[n - 1];
  }
  return dy;
}

Profile profile_from_table(const Table& table) {
  Profile p;
  p.x = table.column("x");
  p.nu = table.column("nu");
  p.T = table.column("T");
  if (table.has("q")) p.q = table.column("q");
  if (table.rows() < 3) {
    throw InputError(
        fmt::format("{}: {} data rows; at least 3 are needed for second-order "
                    "derivatives",
                    table.source(), table.rows()));
  }
  for (std::size_t i = 0; i < table.rows(); ++i) {
    if (i > 0 && !(p.x[i] > p.x[i - 1])) {
      throw InputError(
          fmt::format("{}: x = {} is not greater than the previous x = {} (x must be "
                      "strictly increasing)",
                      table.where(i, "x"), p.x[i], p.x[i - 1]));
    }
    if (!(p.nu[i] > 0.0 && p.nu[i] <= theory::random_close_packing)) {
      throw InputError(fmt::format("{}: nu = {} is outside (0, {}]", table.where(i, "nu"), p.nu[i],
                                   theory::random_close_packing));
    }
    if (!(p.T[i] > 0.0)) {
      throw InputError(fmt::format("{}: T = {} must be positive", table.where(i, "T"), p.T[i]));
    }
  }
  return p;
}

TheoryFlux theory_heat_flux(const theory::Closure& closure, const Profile& profile) {
  TheoryFlux flux;
  flux.dT_dx = derivative(profile.x, profile.T);
  flux.dnu_dx = derivative(profile.x, profile.nu);
  const std::size_t n = profile.x.size();
  flux.q_theory.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    flux.q_theory[i] =
        closure.heat_flux(profile.nu[i], profile.T[i], flux.dnu_dx[i], flux.dT_dx[i]);
  }
  if (profile.q) {
    const auto& q = *profile.q;
    std::vector<double> error(n);
    for (std::size_t i = 0; i < n; ++i) {
      error[i] = q[i] != 0.0 ? 100.0 * (flux.q_theory[i] - q[i]) / q[i]
                             : std::numeric_limits<double>::quiet_NaN();
    }
    flux.q_error_percent = std::move(error);
  }
  return flux;
}

}  // namespace knudsen::compare
