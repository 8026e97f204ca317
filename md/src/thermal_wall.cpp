// The thermal wall of the paper (eqs 1–3; Cercignani 1987, Pöschel & Schwager 2005): diffuse
// re-emission at the wall's temperature. Tangential components Gaussian with variance T/m; the
// normal component from the flux-weighted (Rayleigh) law v_n = sqrt(−2 T ln z / m), directed into
// the domain. A half-Gaussian normal component would be wrong: it re-emits 3T/2 per particle on
// average instead of 2T.

#include <cmath>

#include <fmt/format.h>

#include "knudsen/common/error.hpp"
#include "knudsen/md/wall_law.hpp"

namespace knudsen::md {

namespace {

class ThermalWall final : public WallLaw {
 public:
  explicit ThermalWall(double temperature)
      : temperature_(temperature), scale_(std::sqrt(temperature)) {}

  Vec3 emit(const Vec3& /*incoming*/, double inward, Random& random) const override {
    Vec3 v;
    // eqs 1–2 with (z3, z4) = (z1, z2): the two outputs of one Box–Muller transform are
    // independent Gaussians, so one pair of random numbers serves both tangential components.
    random.normal_pair(v.y, v.z);
    v.y *= scale_;
    v.z *= scale_;
    // eq 3, z5 in (0, 1] so that the logarithm is finite; z5 = 1 would give v_n = 0, a particle
    // that never leaves the wall, so it is drawn again.
    double normal = 0.0;
    while (normal == 0.0) normal = std::sqrt(-2.0 * std::log(random.uniform_positive()));
    v.x = inward * scale_ * normal;
    return v;
  }

  double temperature() const override { return temperature_; }
  std::string name() const override { return "thermal"; }

 private:
  double temperature_;
  double scale_;
};

const bool registered = wall_law_registry().add(
    "thermal", [](const WallSpec& spec, double temperature_unit) -> std::unique_ptr<WallLaw> {
      check_wall_parameters(spec, {"T"});
      const double T = wall_parameter(spec, "T");
      if (!(T > 0.0)) {
        throw InputError(fmt::format("{}.T: temperature must be positive, got {}", spec.where, T));
      }
      return std::make_unique<ThermalWall>(T / temperature_unit);
    });

}  // namespace

}  // namespace knudsen::md
