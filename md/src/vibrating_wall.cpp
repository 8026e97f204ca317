// A wall that vibrates: a flat plate moving sinusoidally along x, the energy source of vibrated
// (vibro-fluidised) granular beds (McNamara & Barrat, Phys. Rev. E 55, 7767, 1997; the beds of
// Wildman and co-workers' PEPT experiments). Its surface is displaced into the box by
//
//   δ(t) = A (1 + sin(ω t + φ)),   0 ≤ δ ≤ 2A,
//
// from the box's end, so that the surface never leaves the box (at t = 0 with φ = 0 it is at
// mid-stroke, moving in). A hit is elastic in the plate's frame: the normal velocity relative to
// the plate is reversed, v_n' = 2 δ'(t) − v_n along the inward normal, and the tangential
// components are unchanged. Where it meets particles is the boundary component's work
// (moving_wall.hpp): the hit comes with the absolute time of the contact.
//
// Scene entry: { type = "vibrating", A = amplitude (d), omega = angular frequency in units of
// sqrt(T / m) / d with T in the scene's own numbers (as the sawtooth wall's U), phase = φ (radians,
// default 0) }. The plate's peak speed is A ω and its peak acceleration A ω².

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "knudsen/common/error.hpp"
#include "knudsen/md/wall_law.hpp"

namespace knudsen::md {

namespace {

class VibratingWall final : public WallLaw {
 public:
  VibratingWall(double amplitude, double omega, double phase)
      : amplitude_(amplitude), omega_(omega), phase_(phase) {}

  Vec3 emit(const Vec3&, double, Random&) const override {
    throw std::logic_error("a vibrating wall needs the time of the hit (emit_at)");
  }
  Vec3 emit_at(const Vec3& incoming, double inward, double time,
               Random& /*random*/) const override {
    const double plate = surface_at(time).rate;  // the plate's velocity along the inward normal
    Vec3 v = incoming;
    v.x = inward * (2.0 * plate - inward * incoming.x);
    return v;
  }
  double reach() const override { return 2.0 * amplitude_; }
  SurfaceMotion surface_at(double time) const override {
    const double angle = omega_ * time + phase_;
    return {amplitude_ * (1.0 + std::sin(angle)), amplitude_ * omega_ * std::cos(angle)};
  }
  double largest_acceleration() const override { return amplitude_ * omega_ * omega_; }
  std::string name() const override { return "vibrating"; }

 private:
  double amplitude_;  // A, in d
  double omega_;      // ω, in sqrt(T_unit / m) / d
  double phase_;      // φ
};

const bool registered = wall_law_registry().add(
    "vibrating", [](const WallSpec& spec, double temperature_unit) -> std::unique_ptr<WallLaw> {
      check_wall_parameters(spec, {"A", "omega", "phase"});
      const double A = wall_parameter(spec, "A");
      if (!(A > 0.0) || !std::isfinite(A)) {
        throw InputError(fmt::format(
            "{}.A: the plate's amplitude must be finite and > 0 (in d), got {}", spec.where, A));
      }
      const double omega = wall_parameter(spec, "omega");
      if (!(omega > 0.0) || !std::isfinite(omega)) {
        throw InputError(
            fmt::format("{}.omega: the plate's angular frequency must be finite and > 0, got {}",
                        spec.where, omega));
      }
      const auto phase = spec.parameters.find("phase");
      const double phi = phase == spec.parameters.end() ? 0.0 : phase->second;
      if (!std::isfinite(phi)) {
        throw InputError(fmt::format("{}.phase: must be finite, got {}", spec.where, phi));
      }
      // ω in the engine's units: the scene's times are d / sqrt(T / m) in its own numbers, the
      // engine's d / sqrt(T_unit / m), sqrt(T_unit) times shorter (as U of the sawtooth wall)
      return std::make_unique<VibratingWall>(A, omega / std::sqrt(temperature_unit), phi);
    });

}  // namespace

}  // namespace knudsen::md
