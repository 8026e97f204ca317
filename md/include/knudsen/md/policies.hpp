#pragma once
// The event loop's components, chosen when a scene is set up so that a run pays only for what it
// asks for: the boundary in x (periodic, or walls with a wall law each), the dissipation (none at
// e = 1; constant e with the TC model otherwise), and the observer (none, or the measurements).
// The loop is a template on these; each combination is compiled separately, so a disabled feature
// is absent from the instructions, not skipped by a branch.
//
// A new effect is a new component with the same members, not an edit of the loop.

#include <cstdint>
#include <memory>
#include <vector>

#include "knudsen/md/pair_collision.hpp"
#include "knudsen/md/state.hpp"
#include "knudsen/md/wall_law.hpp"

namespace knudsen::md {

// ---- boundaries in x (y and z are always periodic)

struct PeriodicBoundary {
  static constexpr bool has_walls = false;
};

struct WallBoundary {
  static constexpr bool has_walls = true;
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

// ---- observers

struct NoObserver {
  static constexpr bool active = false;
  void on_pair_collision(const EngineState&, const PairCollision&) {}
  void on_wall_hit(const EngineState&, std::int32_t, int, const Vec3&, double) {}
  void renumber(const std::vector<std::int32_t>&) {}
};

}  // namespace knudsen::md
