// Lun & Savage (1986): g0 = (1 − ν/ν_max)^(−2.5 ν_max), ν_max = 0.64 (random close packing).
// Smooth everywhere below ν_max and divergent at it, so a solution that would pack beyond random
// close packing with Carnahan–Starling stays physical with this form. Its low-density expansion
// 1 + 2.5ν + … agrees with Carnahan–Starling to first order.

#include <cmath>

#include "knudsen/theory/radial_distribution.hpp"

namespace knudsen::theory {

namespace {

class LunSavage final : public RadialDistribution {
 public:
  std::string_view name() const override { return "lun-savage"; }
  double pole() const override { return random_close_packing; }

  std::array<double, 4> derivatives(double nu) const override {
    constexpr double nu_max = random_close_packing;
    constexpr double a = 2.5 * nu_max;
    const double u = 1.0 - nu / nu_max;
    const double g = std::pow(u, -a);
    const double s = 1.0 / (nu_max * u);  // d/dν of −ln u
    return {g, a * s * g, a * (a + 1.0) * s * s * g, a * (a + 1.0) * (a + 2.0) * s * s * s * g};
  }
};

const bool registered =
    radial_distribution_registry().add("lun-savage", [] { return std::make_unique<LunSavage>(); });

}  // namespace

}  // namespace knudsen::theory
