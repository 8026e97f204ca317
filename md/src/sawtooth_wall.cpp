// A vibrating wall in the limit of small amplitude: an asymmetric sawtooth whose plate always
// moves into the gas at speed U when a particle hits it, while its position stays at the contact
// plane (amplitude → 0 at fixed U). The hit is elastic in the plate's frame: the normal velocity
// relative to the plate is reversed, v_n' = 2U − v_n along the inward normal, and the tangential
// components are unchanged. Each hit gives the particle 2U (U + |v_n|) of energy (m = 1), so the
// wall heats the gas without fixing its temperature — the standard energy source of vibrated
// granular gases (McNamara & Barrat, Phys. Rev. E 55, 7767, 1997, treat this and the sinusoidal
// wall). U = 0 is the specular wall.

#include <cmath>

#include <fmt/format.h>

#include "knudsen/common/error.hpp"
#include "knudsen/md/wall_law.hpp"

namespace knudsen::md {

namespace {

class SawtoothWall final : public WallLaw {
 public:
  explicit SawtoothWall(double speed) : speed_(speed) {}

  Vec3 emit(const Vec3& incoming, double inward, Random& /*random*/) const override {
    Vec3 v = incoming;
    v.x = inward * (2.0 * speed_ + std::abs(incoming.x));
    return v;
  }
  std::string name() const override { return "sawtooth"; }

 private:
  double speed_;  // U, in units of sqrt(T_unit / m)
};

const bool registered = wall_law_registry().add(
    "sawtooth", [](const WallSpec& spec, double temperature_unit) -> std::unique_ptr<WallLaw> {
      check_wall_parameters(spec, {"U"});
      const double U = wall_parameter(spec, "U");
      if (!(U >= 0.0) || !std::isfinite(U)) {
        throw InputError(fmt::format(
            "{}.U: the plate's speed into the gas must be finite and >= 0, got {}", spec.where, U));
      }
      return std::make_unique<SawtoothWall>(U / std::sqrt(temperature_unit));
    });

}  // namespace

}  // namespace knudsen::md
