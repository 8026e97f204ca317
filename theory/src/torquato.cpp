// Torquato (1995), Phys. Rev. E 51, 3170: Carnahan–Starling up to the freezing point ν_f = 0.49,
// then g0 = g0_CS(ν_f) (ν_c − ν_f)/(ν_c − ν) with ν_c = 0.64, divergent at random close packing.
// g0 is continuous at ν_f but its derivative jumps there: Newton iterations that cross ν_f may
// converge more slowly. Prefer lun-savage when smoothness matters.

#include "knudsen/theory/radial_distribution.hpp"

namespace knudsen::theory {

namespace {

class Torquato final : public RadialDistribution {
 public:
  static constexpr double freezing = 0.49;

  std::string_view name() const override { return "torquato"; }
  double pole() const override { return random_close_packing; }

  std::array<double, 4> derivatives(double nu) const override {
    if (nu < freezing) return carnahan_starling(nu);
    const double c = carnahan_starling(freezing)[0] * (random_close_packing - freezing);
    const double r = 1.0 / (random_close_packing - nu);
    return {c * r, c * r * r, 2.0 * c * r * r * r, 6.0 * c * r * r * r * r};
  }
};

const bool registered =
    radial_distribution_registry().add("torquato", [] { return std::make_unique<Torquato>(); });

}  // namespace

}  // namespace knudsen::theory
