// A specular (elastic, smooth) hard wall: the normal component is reversed, nothing else changes.
// No energy crosses it; next to it the contact density satisfies n(d/2) = P/T, a check of the
// engine's pressure.

#include "knudsen/md/wall_law.hpp"

namespace knudsen::md {

namespace {

class SpecularWall final : public WallLaw {
 public:
  Vec3 emit(const Vec3& incoming, double inward, Random& /*random*/) const override {
    Vec3 v = incoming;
    v.x = inward * std::abs(incoming.x);
    return v;
  }
  std::string name() const override { return "specular"; }
};

const bool registered = wall_law_registry().add(
    "specular", [](const WallSpec& spec, double /*temperature_unit*/) -> std::unique_ptr<WallLaw> {
      check_wall_parameters(spec, {});
      return std::make_unique<SpecularWall>();
    });

}  // namespace

}  // namespace knudsen::md
