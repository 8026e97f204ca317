#pragma once
// Pair kinematics of smooth hard spheres (d = 1, m = 1): when two spheres on straight lines touch,
// and what a collision with restitution e does to them.

#include <cmath>
#include <limits>

#include "knudsen/md/state.hpp"
#include "knudsen/md/vec3.hpp"

namespace knudsen::md {

constexpr double never = std::numeric_limits<double>::infinity();

// If two spheres with relative position r and relative velocity v now (b minus a) touch sooner
// than `best` from now, sets `best` to that delay and returns true.
//
// Contact is |r + v t| = 1, the earlier root t = (r² − 1) / (−r·v + sqrt((r·v)² − v² (r² − 1))),
// written so that nothing cancels. A pair that is moving apart (r·v ≥ 0) never touches. A pair
// that overlaps by round-off and approaches touches now (t = 0): the stable prediction, so that an
// overlap can never grow. The comparison with `best` is made before the square root and the
// division, which most candidates never reach.
KNUDSEN_HOT_INLINE bool sooner_contact(const Vec3& r, const Vec3& v, double& best) {
  const double rv = dot(r, v);
  if (rv >= 0.0) return false;
  const double gap = norm2(r) - 1.0;  // r² − d²
  if (gap <= 0.0) {                   // overlapping (by round-off) and approaching: collide at once
    best = 0.0;
    return true;
  }
  const double v2 = norm2(v);
  const double discriminant = rv * rv - v2 * gap;
  if (discriminant <= 0.0) return false;  // misses (or grazes with zero impulse)
  // t < best  ⇔  gap + rv·best < best·sqrt(discriminant)   (both sides of t's formula ×
  // denominator)
  const double lhs = gap + rv * best;
  if (lhs > 0.0 && lhs * lhs >= best * best * discriminant) return false;
  best = gap / (std::sqrt(discriminant) - rv);
  return true;
}

// The same for particles a (at time `now`) and b (at its own clock, seen through a periodic image)
// on straight paths. `offset` is the image shift minus a's position (the same for every candidate
// of a cell).
KNUDSEN_HOT_INLINE bool sooner_contact(const Particle& a, const Particle& b, const Vec3& offset,
                                       double now, double& best) {
  const double lag = now - b.time;
  const Vec3 r{b.position.x + b.velocity.x * lag + offset.x,
               b.position.y + b.velocity.y * lag + offset.y,
               b.position.z + b.velocity.z * lag + offset.z};
  return sooner_contact(r, b.velocity - a.velocity, best);
}

// The same under a uniform acceleration g along x: both fall alike, so their relative motion is
// straight once b is brought to `now` (its position gains ½ g lag², its velocity g lag).
KNUDSEN_HOT_INLINE bool sooner_contact(const Particle& a, const Particle& b, const Vec3& offset,
                                       double now, double g, double& best) {
  const double lag = now - b.time;
  const Vec3 r{b.position.x + (b.velocity.x + 0.5 * g * lag) * lag + offset.x,
               b.position.y + b.velocity.y * lag + offset.y,
               b.position.z + b.velocity.z * lag + offset.z};
  const Vec3 v{b.velocity.x + g * lag - a.velocity.x, b.velocity.y - a.velocity.y,
               b.velocity.z - a.velocity.z};
  return sooner_contact(r, v, best);
}

// The outcome of one pair collision, for the observers.
struct PairCollision {
  std::int32_t i = 0, j = 0;  // particle 1 and particle 2 of eq 5
  double time = 0.0;
  Vec3 position_i, position_j;  // at contact; position_j − position_i = distance × normal
  Vec3 normal;                  // unit vector k from particle 1 to particle 2
  double distance = 1.0;        // D of eq 5
  Vec3 velocity_i_before, velocity_j_before;
  double energy_change_i = 0.0;  // ΔE1 of eq 6
  double energy_change_j = 0.0;  // ΔE2 of eq 6
  double impulse = 0.0;          // |J| = m (1 + e)/2 |v_n|, for the collisional virial
  double energy_lost = 0.0;      // −(ΔE1 + ΔE2) = (1 − e²)/4 m v_n²
};

}  // namespace knudsen::md
