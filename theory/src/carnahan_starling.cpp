// Carnahan & Starling (1969), eq 16 of the paper: g0 = (2 − ν) / (2 (1 − ν)³).
// Its pole is at ν = 1, beyond any physical packing: above random close packing (0.64) it stays
// finite but describes no real granular state.

#include "knudsen/theory/radial_distribution.hpp"

namespace knudsen::theory {

std::array<double, 4> carnahan_starling(double nu) {
  const double u = 1.0 - nu;
  const double u2 = u * u;
  const double u3 = u2 * u;
  return {(2.0 - nu) / (2.0 * u3),            // eq 16
          (5.0 - 2.0 * nu) / (2.0 * u3 * u),  // dg0/dν
          (9.0 - 3.0 * nu) / (u3 * u2),       // d²g0/dν²
          (42.0 - 12.0 * nu) / (u3 * u3)};    // d³g0/dν³
}

namespace {

class CarnahanStarling final : public RadialDistribution {
 public:
  std::string_view name() const override { return "carnahan-starling"; }
  double pole() const override { return 1.0; }
  std::array<double, 4> derivatives(double nu) const override { return carnahan_starling(nu); }
};

const bool registered = radial_distribution_registry().add(
    "carnahan-starling", [] { return std::make_unique<CarnahanStarling>(); });

}  // namespace

}  // namespace knudsen::theory
