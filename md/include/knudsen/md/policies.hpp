#pragma once
// The event loop's components, chosen when a scene is set up so that a run pays only for what it
// asks for: the boundary in x (periodic, or walls with a wall law each), the dissipation (none at
// e = 1; constant e with the TC model otherwise), the observer (none, or the measurements) and the
// motion between events (straight, or parabolic under gravity).
// The loop is a template on these; each combination is compiled separately, so a disabled feature
// is absent from the instructions, not skipped by a branch.
//
// A new effect is a new component with the same members, not an edit of the loop.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "knudsen/md/pair_collision.hpp"
#include "knudsen/md/parabola.hpp"
#include "knudsen/md/state.hpp"
#include "knudsen/md/wall_law.hpp"

namespace knudsen::md {

// ---- boundaries in x (y and z are always periodic)

struct PeriodicBoundary {
  static constexpr bool has_walls = false;
  static constexpr bool moving = false;
};

// Walls that stay put: a hit is a crossing of the grid's outer face in x. (Walls that move:
// MovingWallBoundary, moving_wall.hpp.)
struct WallBoundary {
  static constexpr bool has_walls = true;
  static constexpr bool moving = false;
  std::shared_ptr<const WallLaw> low;   // x = 0
  std::shared_ptr<const WallLaw> high;  // x = L_x
  Vec3 emit(int side, const Vec3& incoming, Random& random) const {
    return side == 0 ? low->emit(incoming, +1.0, random) : high->emit(incoming, -1.0, random);
  }
};

// ---- dissipation

struct Elastic {
  static constexpr bool dissipative = false;
  double restitution(EngineState&, std::int32_t, std::int32_t, double) const { return 1.0; }
};

// Constant restitution e with the TC model of Luding & McNamara (Granular Matter 1, 113, 1998)
// against inelastic collapse: a collision is elastic when either partner's previous pair collision
// happened less than t_c ago. In a collapsing cluster the collision intervals shrink geometrically,
// so they soon fall below t_c and the cluster stops dissipating and disperses; in a dilute gas
// almost no collision is affected (the fraction is counted in Counters::elastic_by_tc).
struct InelasticTC {
  static constexpr bool dissipative = true;
  double e = 1.0;
  double collapse_time = 0.0;  // t_c
  double restitution(EngineState& state, std::int32_t i, std::int32_t j, double t) const {
    double& last_i = state.last_collision[static_cast<std::size_t>(i)];
    double& last_j = state.last_collision[static_cast<std::size_t>(j)];
    const bool recent = t - last_i < collapse_time || t - last_j < collapse_time;
    last_i = t;
    last_j = t;
    if (recent) ++state.counters.elastic_by_tc;
    return recent ? 1.0 : e;
  }
};

// ---- motion between events
//
// A motion component says how a particle moves between events: `advance` moves it to a time,
// `sooner_contact` predicts a pair's contact, `face_time<Axis>` the time at which the centre of p
// reaches the face of its cell below (lo) or above (hi) it along Axis, and `moving_up` the
// direction of the crossing chosen next.

// On a straight path: (face − x)/v after p's clock towards the face ahead, never at v = 0.
// Round-off can put a centre a hair beyond a face; the delay is then 0.
template <int Axis>
KNUDSEN_HOT_INLINE double straight_face_time(const Particle& p, double lo, double hi) {
  const double v = component<Axis>(p.velocity);
  if (v > 0.0) return p.time + std::max((hi - component<Axis>(p.position)) / v, 0.0);
  if (v < 0.0) return p.time + std::max((lo - component<Axis>(p.position)) / v, 0.0);
  return never;
}

// Straight paths: nothing acts on a particle between events.
struct FreeFlight {
  static constexpr bool accelerated = false;
  KNUDSEN_HOT_INLINE void advance(Particle& p, double t) const {
    p.position += (t - p.time) * p.velocity;
    p.time = t;
  }
  KNUDSEN_HOT_INLINE bool sooner_contact(const Particle& a, const Particle& b, const Vec3& offset,
                                         double now, double& best) const {
    return md::sooner_contact(a, b, offset, now, best);
  }
  template <int Axis>
  KNUDSEN_HOT_INLINE double face_time(const Particle& p, double lo, double hi,
                                      Schedule& /*next*/) const {
    return straight_face_time<Axis>(p, lo, hi);
  }
  KNUDSEN_HOT_INLINE bool moving_up(const Particle& p, const Schedule& /*next*/, int axis) const {
    return p.velocity[axis] > 0.0;
  }
};

// Uniform gravity: acceleration g along x (g < 0 pulls towards the wall at x = 0), so paths are
// parabolas in x. Pair predictions are unchanged (both partners fall alike; sooner_contact brings
// the partner to `now`); only crossings and wall contacts in x change, and the x-crossing's
// direction is decided by the prediction (Schedule::x_up). Used only with walls in x.
struct UniformGravity {
  static constexpr bool accelerated = true;
  double g = 0.0;

  KNUDSEN_HOT_INLINE void advance(Particle& p, double t) const {
    const double dt = t - p.time;
    p.position += dt * p.velocity;
    p.position.x += 0.5 * g * dt * dt;
    p.velocity.x += g * dt;
    p.time = t;
  }
  KNUDSEN_HOT_INLINE bool sooner_contact(const Particle& a, const Particle& b, const Vec3& offset,
                                         double now, double& best) const {
    return md::sooner_contact(a, b, offset, now, g, best);
  }
  // Along x the parabola (parabola_face_delay, which also gives the direction, kept in
  // next.x_up); along y and z straight lines.
  template <int Axis>
  KNUDSEN_HOT_INLINE double face_time(const Particle& p, double lo, double hi,
                                      Schedule& next) const {
    if constexpr (Axis == 0) {
      bool up = false;
      const double delay = parabola_face_delay(p.position.x, p.velocity.x, lo, hi, up);
      next.x_up = up ? 1 : 0;
      return p.time + delay;
    } else {
      return straight_face_time<Axis>(p, lo, hi);
    }
  }
  KNUDSEN_HOT_INLINE bool moving_up(const Particle& p, const Schedule& next, int axis) const {
    return axis == 0 ? next.x_up != 0 : p.velocity[axis] > 0.0;
  }

  // The delay until a centre at x with x-velocity v reaches the face below (lo) or above (hi)
  // it, and whether it is then moving up. x(τ) = x + v τ + ½ g τ². The face ahead (in the
  // direction of v, or of g when v = 0) is reached first unless the particle turns round
  // before it, which happens when v² + 2 g Δ < 0 (Δ its signed distance); it then reaches the
  // face behind on the way back. Each delay is the positive root of ½ g τ² + v τ − Δ = 0 in
  // the form that does not cancel: 2Δ / (v + sign(v) sqrt(v² + 2gΔ)) for the face ahead, and
  // (v + sign(v) sqrt(v² + 2gΔ)) / (−g) for the face behind (there v and g have opposite signs).
  // Round-off can put a centre a hair beyond a face; its distance is then 0.
  double parabola_face_delay(double x, double v, double lo, double hi, bool& up) const {
    const double above = std::max(hi - x, 0.0);
    const double below = std::min(lo - x, 0.0);
    const bool rising = v > 0.0 || (v == 0.0 && g > 0.0);
    const double ahead = rising ? above : below;
    const double reach = v * v + 2.0 * g * ahead;
    if (reach >= 0.0) {
      up = rising;
      return parabola_time_to(ahead, v, g, rising);
    }
    up = !rising;
    const double back = std::sqrt(v * v + 2.0 * g * (rising ? below : above));
    return (v + (rising ? back : -back)) / (-g);
  }
};

// ---- observers

struct NoObserver {
  static constexpr bool active = false;
  void on_pair_collision(const EngineState&, const PairCollision&) {}
  void on_wall_hit(const EngineState&, std::int32_t, int, const Vec3&, double) {}
  void renumber(const std::vector<std::int32_t>&) {}
};

}  // namespace knudsen::md
