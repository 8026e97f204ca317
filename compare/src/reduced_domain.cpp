#include "knudsen/compare/reduced_domain.hpp"

namespace knudsen::compare {

ReducedDomain reduced_domain(const Profile& profile, double L_over_d) {
  ReducedDomain r;
  const auto& x = profile.x;
  r.x_begin = x.front();
  r.x_end = x.back();
  r.L_over_d = r.width() * L_over_d;
  r.T_cold = profile.T.front();
  r.temperature_ratio = profile.T.back() / profile.T.front();
  double solids = 0.0;
  for (std::size_t i = 1; i < x.size(); ++i) {
    solids += 0.5 * (profile.nu[i - 1] + profile.nu[i]) * (x[i] - x[i - 1]);
  }
  r.nu_bar = solids / r.width();
  return r;
}

}  // namespace knudsen::compare
