#pragma once
// The event loop: exact event-driven dynamics of hard spheres with cell lists, local clocks and
// one event per particle (see docs/md.md). Three kinds of event:
//   pair collision   — valid if the partner has not changed course since it was predicted
//                      (its collision count is unchanged); otherwise stale, and only the
//                      particle's collision prediction is redone;
//   cell crossing    — the particle moves to the next cell and looks only at the newly adjacent
//                      layer of 9 cells, keeping the collision it had already found;
//   wall hit         — a crossing out of the grid in x, when there are walls.
// The components (policies.hpp) decide what else happens — including how a particle moves between
// events — and nothing here knows about files.

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>

#include "knudsen/md/moving_wall.hpp"
#include "knudsen/md/pair_collision.hpp"
#include "knudsen/md/policies.hpp"
#include "knudsen/md/state.hpp"

namespace knudsen::md {

// From how many particles on each event asks for the data of the next few (prefetch_upcoming):
// below, the state sits in the caches and the requests would only cost instructions. Read at
// each EventLoop::run; the speed benchmark and a test change it.
extern std::size_t prefetch_min_particles;

template <class Boundary, class Dissipation, class Observer, class Motion = FreeFlight>
class EventLoop {
 public:
  EventLoop(EngineState& state, Boundary boundary, Dissipation dissipation, Observer& observer,
            Motion motion = {})
      : s_(state),
        boundary_(std::move(boundary)),
        dissipation_(dissipation),
        observer_(observer),
        motion_(motion) {}

  // Predicts every particle's next event and fills the calendar (at the start of a run).
  void predict_all() {
    for (std::size_t i = 0; i < s_.size(); ++i) {
      predict_collision(static_cast<std::int32_t>(i));
      predict_crossing(static_cast<std::int32_t>(i));
    }
    rebuild_calendar();
  }

  void rebuild_calendar() {
    std::vector<double> times(s_.size());
    for (std::size_t i = 0; i < s_.size(); ++i) times[i] = event_time(s_.schedule[i]);
    s_.calendar.rebuild(times, s_.now);
  }

  // Processes events until `pair_target` pair collisions have happened in all, or `max_events`
  // events have been processed by this call. Stopping and resuming changes nothing.
  void run(std::uint64_t pair_target, std::uint64_t max_events) {
    prefetch_ = s_.size() >= prefetch_min_particles;
    for (std::uint64_t n = 0; s_.counters.pair_collisions < pair_target && n < max_events; ++n) {
      step();
      if (s_.counters.pair_collisions >= s_.next_origin_reset) reset_time_origin();
    }
  }

  void step() {
    const std::int32_t i = s_.calendar.pop();
    const double t = s_.calendar.time(i);
    s_.now = t;
    ++s_.counters.events;
    if (prefetch_) prefetch_upcoming();
    const Schedule& next = s_.schedule[static_cast<std::size_t>(i)];
    if (next.collision_time <= next.crossing_time) {
      const std::int32_t j = next.partner;
      if (s_.particles[static_cast<std::size_t>(j)].collisions == next.partner_collisions) {
        collide(i, j, t);
      } else {  // the partner changed course: look again (the crossing stays valid)
        ++s_.counters.stale;
        advance(i, t);
        predict_collision(i);
        reschedule(i);
      }
    } else {
      cross(i, t);
    }
  }

  // Subtracts the current time from every stored time, so that event times keep full precision
  // in long runs. Done every few hundred collisions per particle, at a pair-collision count, so
  // that a resumed run does it at the same events.
  void reset_time_origin() {
    const double t0 = s_.now;
    for (std::size_t i = 0; i < s_.size(); ++i) {
      s_.particles[i].time -= t0;
      Schedule& next = s_.schedule[i];
      next.collision_time -= t0;
      next.crossing_time -= t0;
      for (double& t : next.axis_time) t -= t0;
    }
    if constexpr (Dissipation::dissipative) {
      for (double& t : s_.last_collision) t -= t0;
    }
    if constexpr (Observer::active) observer_.shift_time(t0);
    s_.time_origin += t0;
    s_.now = 0.0;
    s_.next_origin_reset = s_.counters.pair_collisions + origin_reset_interval();
    rebuild_calendar();
  }

  std::uint64_t origin_reset_interval() const { return 128 * s_.size(); }

  // Renumbers the particles (EngineState::renumber) and the observer's arrays alike.
  void renumber(const std::vector<std::int32_t>& order) {
    s_.renumber(order);
    if constexpr (Observer::active) observer_.renumber(order);
    rebuild_calendar();
  }

 private:
  // In a large system (state beyond the caches) each event's particle is a miss in memory: ask
  // for the data of the next few events while this one runs. Out of line, so that the hot loop
  // of a small system is compiled as if it were not there.
  [[gnu::noinline]] void prefetch_upcoming() const {
    s_.calendar.for_each_upcoming([this](std::int32_t j) {
      const auto k = static_cast<std::size_t>(j);
      prefetch(&s_.particles[k]);
      prefetch(&s_.schedule[k]);  // 56 bytes: its last byte may be on the next line
      prefetch(reinterpret_cast<const char*>(&s_.schedule[k]) + sizeof(Schedule) - 1);
      s_.calendar.prefetch_node(j);
    });
  }

  static double event_time(const Schedule& next) {
    return std::min(next.collision_time, next.crossing_time);
  }

  void advance(std::int32_t i, double t) {
    motion_.advance(s_.particles[static_cast<std::size_t>(i)], t);
  }

  void reschedule(std::int32_t i) {
    s_.calendar.schedule(i, event_time(s_.schedule[static_cast<std::size_t>(i)]));
  }

  // ---- the three events

  void collide(std::int32_t i, std::int32_t j, double t) {
    advance(i, t);
    advance(j, t);
    Particle& a = s_.particles[static_cast<std::size_t>(i)];
    Particle& b = s_.particles[static_cast<std::size_t>(j)];
    const Vec3 r = b.position + image_shift(i, j) - a.position;
    const double distance = norm(r);
    const Vec3 k = (1.0 / distance) * r;  // from particle 1 (i) to particle 2 (j)
    const double approach = dot(b.velocity - a.velocity, k);
    // A pair predicted to touch approaches; it can fail to only by round-off, and then there is
    // no collision: both simply look again.
    if (approach < 0.0) {
      const double e = dissipation_.restitution(s_, i, j, t);
      const double dv = 0.5 * (1.0 + e) * approach;
      const Vec3 va = a.velocity, vb = b.velocity;
      a.velocity += dv * k;
      b.velocity -= dv * k;
      if constexpr (Observer::active) {
        PairCollision c;
        c.i = i;
        c.j = j;
        c.time = t;
        c.position_i = a.position;
        c.position_j = a.position + r;
        c.normal = k;
        c.distance = distance;
        c.velocity_i_before = va;
        c.velocity_j_before = vb;
        c.energy_change_i = 0.5 * (norm2(a.velocity) - norm2(va));  // eq 6
        c.energy_change_j = 0.5 * (norm2(b.velocity) - norm2(vb));
        c.impulse = -dv;
        c.energy_lost = 0.25 * (1.0 - e * e) * approach * approach;
        observer_.on_pair_collision(s_, c);
      }
      ++a.collisions;
      ++b.collisions;
      ++s_.counters.pair_collisions;
    }
    predict_collision(i);
    predict_crossing(i);
    reschedule(i);
    predict_collision(j);
    predict_crossing(j);
    reschedule(j);
  }

  void cross(std::int32_t i, double t) {
    advance(i, t);
    switch (s_.schedule[static_cast<std::size_t>(i)].crossing) {
      case 0:
        cross_along<0>(i, -1, t);
        break;
      case 1:
        cross_along<0>(i, +1, t);
        break;
      case 2:
        cross_along<1>(i, -1, t);
        break;
      case 3:
        cross_along<1>(i, +1, t);
        break;
      case 4:
        cross_along<2>(i, -1, t);
        break;
      default:
        cross_along<2>(i, +1, t);
        break;
    }
  }

  // i (at time t) leaves its cell through a face normal to Axis, moving by `step` = ±1 cells.
  template <int Axis>
  void cross_along(std::int32_t i, int step, double t) {
    Particle& p = s_.particles[static_cast<std::size_t>(i)];
    Schedule& next = s_.schedule[static_cast<std::size_t>(i)];
    const Geometry& g = s_.geometry;
    const int n = g.cells[Axis];
    int c = next.cell[Axis] + step;
    if constexpr (Axis == 0 && Boundary::has_walls) {
      if (c < 0 || c >= n) {  // the outer faces in x are the walls' contact planes
        hit_wall(i, c < 0 ? 0 : 1, t);
        return;
      }
    }
    ++s_.counters.crossings;
    if (c < 0) {  // periodic: leave through the low face, enter through the high one
      c = n - 1;
      component<Axis>(p.position) += component<Axis>(g.box);
    } else if (c >= n) {
      c = 0;
      component<Axis>(p.position) -= component<Axis>(g.box);
    }
    s_.unlink_from_cell(i);
    next.cell[Axis] = static_cast<std::int16_t>(c);
    p.cell = g.cell_index(next.cell[0], next.cell[1], next.cell[2]);
    s_.link_to_cell(i);
    // Only the layer of cells that has just become adjacent can hold a new partner; the collision
    // found before is kept.
    double best = next.collision_time - t;
    scan_layer<Axis>(i, step, best);
    predict_axis<Axis>(i);
    choose_crossing(i);
    reschedule(i);
  }

  void hit_wall(std::int32_t i, int side, double t) {
    Particle& p = s_.particles[static_cast<std::size_t>(i)];
    ++s_.counters.wall_hits;
    const Vec3 before = p.velocity;
    if constexpr (Boundary::moving) {
      p.velocity = boundary_.emit(side, before, s_.random, s_.time_origin + t);
    } else {
      p.velocity = boundary_.emit(side, before, s_.random);
    }
    ++p.collisions;
    if constexpr (Observer::active) {
      observer_.on_wall_hit(s_, i, side, before, t);
    }
    predict_collision(i);
    predict_crossing(i);
    reschedule(i);
  }

  // ---- predictions

  // The earliest collision of i (which is at s_.now) with anyone in the 27 surrounding cells.
  void predict_collision(std::int32_t i) {
    Schedule& next = s_.schedule[static_cast<std::size_t>(i)];
    next.collision_time = never;
    double best = never;
    scan_all(i, best);
  }

  // The 3 × 3 × 3 cells around a particle's cell, from the geometry's tables.
  struct Neighbourhood {
    const AxisNeighbours& x;
    const AxisNeighbours& y;
    const AxisNeighbours& z;
  };

  Neighbourhood neighbourhood(const Schedule& next) const {
    const auto& table = s_.geometry.neighbours;
    return {table[0][static_cast<std::size_t>(next.cell[0])],
            table[1][static_cast<std::size_t>(next.cell[1])],
            table[2][static_cast<std::size_t>(next.cell[2])]};
  }

  // Occupancy of the three cells of a row along x (offsets −1, 0, +1), as bits 0–2.
  std::uint32_t row_bits(const Neighbourhood& around, int base) const {
    if (around.x.in_row) return s_.occupied_run(static_cast<std::size_t>(base + around.x.index[0]));
    return static_cast<std::uint32_t>(
               s_.is_occupied(static_cast<std::size_t>(base + around.x.index[0]))) |
           static_cast<std::uint32_t>(
               s_.is_occupied(static_cast<std::size_t>(base + around.x.index[1])))
               << 1 |
           static_cast<std::uint32_t>(
               s_.is_occupied(static_cast<std::size_t>(base + around.x.index[2])))
               << 2;
  }

  // Bits 9z + 3y + x of the cells that exist at all (walls remove x offsets; y, z are periodic).
  static std::uint32_t existing(const Neighbourhood& around) {
    return around.x.exists * ((1U << 0) | (1U << 3) | (1U << 6) | (1U << 9) | (1U << 12) |
                              (1U << 15) | (1U << 18) | (1U << 21) | (1U << 24));
  }

  // All 27 cells around i: occupancy bits first, so that an empty cell costs a bit test.
  void scan_all(std::int32_t i, double& best) {
    const Neighbourhood around = neighbourhood(s_.schedule[static_cast<std::size_t>(i)]);
    std::uint32_t occupied = 0;
    for (std::size_t z = 0; z < 3; ++z) {
      for (std::size_t y = 0; y < 3; ++y) {
        occupied |= row_bits(around, around.z.index[z] + around.y.index[y]) << (9 * z + 3 * y);
      }
    }
    if constexpr (Boundary::has_walls) occupied &= existing(around);
    visit(i, around, occupied, best);
  }

  // The layer of 9 cells that has just become adjacent after a crossing along Axis, `step` = ±1:
  // three rows of three, along x for a layer normal to y or z, along y (the y-major bitmap) for
  // one normal to x.
  template <int Axis>
  void scan_layer(std::int32_t i, int step, double& best) {
    const Schedule& next = s_.schedule[static_cast<std::size_t>(i)];
    const Neighbourhood around = neighbourhood(next);
    const auto k = static_cast<std::size_t>(step + 1);
    std::uint32_t occupied = 0;
    if constexpr (Axis == 0) {
      if (!(around.x.exists >> k & 1U)) return;  // a wall is next
      for (std::size_t z = 0; z < 3; ++z) {
        const int row = around.z.index_y_major[z] + around.x.index_y_major[k];
        std::uint32_t bits;
        if (around.y.in_row) {
          bits = EngineState::three_bits(s_.occupied_y,
                                         static_cast<std::size_t>(row + around.y.index_y_major[0]));
        } else {
          bits = 0;
          for (std::size_t y = 0; y < 3; ++y) {
            bits |= static_cast<std::uint32_t>(EngineState::bit(
                        s_.occupied_y, static_cast<std::size_t>(row + around.y.index_y_major[y])))
                    << y;
          }
        }
        // spread bits y = 0, 1, 2 to positions 9z + 3y + k
        occupied |= ((bits & 1U) | (bits & 2U) << 2 | (bits & 4U) << 4) << (9 * z + k);
      }
    } else if constexpr (Axis == 1) {
      for (std::size_t z = 0; z < 3; ++z) {
        occupied |= row_bits(around, around.z.index[z] + around.y.index[k]) << (9 * z + 3 * k);
      }
    } else {
      for (std::size_t y = 0; y < 3; ++y) {
        occupied |= row_bits(around, around.z.index[k] + around.y.index[y]) << (9 * k + 3 * y);
      }
    }
    if constexpr (Boundary::has_walls) occupied &= existing(around);
    visit(i, around, occupied, best);
  }

  // Offsets (x, y, z) of bit 9z + 3y + x.
  struct BitOffsets {
    std::uint8_t x, y, z;
  };
  static constexpr std::array<BitOffsets, 27> bit_offsets = [] {
    std::array<BitOffsets, 27> table{};
    for (std::uint8_t b = 0; b < 27; ++b)
      table[b] = {static_cast<std::uint8_t>(b % 3), static_cast<std::uint8_t>(b / 3 % 3),
                  static_cast<std::uint8_t>(b / 9)};
    return table;
  }();

  // Tests i against every particle in the cells whose bits are set; records the soonest contact.
  void visit(std::int32_t i, const Neighbourhood& around, std::uint32_t occupied, double& best) {
    Schedule& next = s_.schedule[static_cast<std::size_t>(i)];
    const Particle& a = s_.particles[static_cast<std::size_t>(i)];
    const double now = s_.now;
    std::int32_t partner = -1;
    while (occupied != 0) {
      const BitOffsets o = bit_offsets[static_cast<std::size_t>(std::countr_zero(occupied))];
      occupied &= occupied - 1;
      const Vec3 offset{around.x.shift[o.x] - a.position.x, around.y.shift[o.y] - a.position.y,
                        around.z.shift[o.z] - a.position.z};
      const int cell = around.z.index[o.z] + around.y.index[o.y] + around.x.index[o.x];
      for (std::int32_t j = s_.cell_head[static_cast<std::size_t>(cell)]; j >= 0;
           j = s_.cell_next[static_cast<std::size_t>(j)]) {
        if (j != i && motion_.sooner_contact(a, s_.particles[static_cast<std::size_t>(j)], offset,
                                             now, best)) {
          partner = j;
        }
      }
    }
    if (partner >= 0) {
      next.collision_time = now + best;
      next.partner = partner;
      next.partner_collisions = s_.particles[static_cast<std::size_t>(partner)].collisions;
    }
  }

  // When i next crosses a face of its cell along Axis (or touches a wall: the outer faces in x
  // are then the contact planes); the motion component says when and in which direction.
  // With moving walls the boundary gives the x-event of a particle in a cell next to a wall (the
  // earlier of its contact with the moving surface and its crossing of the far face), and the
  // direction of every x-crossing is kept in the schedule (Schedule::x_up).
  template <int Axis>
  void predict_axis(std::int32_t i) {
    const Particle& p = s_.particles[static_cast<std::size_t>(i)];
    Schedule& next = s_.schedule[static_cast<std::size_t>(i)];
    const double* faces = s_.geometry.faces[Axis].data();
    const auto c = static_cast<std::size_t>(next.cell[Axis]);
    next.axis_time[Axis] = motion_.template face_time<Axis>(p, faces[c], faces[c + 1], next);
    if constexpr (Axis == 0 && Boundary::moving) {
      const bool up = motion_.moving_up(p, next, 0);
      const auto last = static_cast<std::size_t>(s_.geometry.cells[0] - 1);
      if (c == 0 || c == last) {
        const int side = c == 0 ? 0 : 1;
        bool event_up = up;
        const double delay = boundary_.edge_delay(
            side, p, s_.time_origin + p.time, s_.gravity, faces[side == 0 ? 0 : c + 1],
            next.axis_time[0] - p.time, (side == 0) == up, event_up);
        next.axis_time[0] = p.time + delay;
        next.x_up = event_up ? 1 : 0;
      } else {
        next.x_up = up ? 1 : 0;
      }
    }
  }

  // The next crossing: the earliest of the three axes.
  KNUDSEN_HOT_INLINE void choose_crossing(std::int32_t i) {
    Schedule& next = s_.schedule[static_cast<std::size_t>(i)];
    int axis = 0;
    if (next.axis_time[1] < next.axis_time[static_cast<std::size_t>(axis)]) axis = 1;
    if (next.axis_time[2] < next.axis_time[static_cast<std::size_t>(axis)]) axis = 2;
    next.crossing_time = next.axis_time[static_cast<std::size_t>(axis)];
    const bool up = Boundary::moving && axis == 0
                        ? next.x_up != 0
                        : motion_.moving_up(s_.particles[static_cast<std::size_t>(i)], next, axis);
    next.crossing = static_cast<std::int8_t>(2 * axis + (up ? 1 : 0));
  }

  void predict_crossing(std::int32_t i) {
    predict_axis<0>(i);
    predict_axis<1>(i);
    predict_axis<2>(i);
    choose_crossing(i);
  }

  // The periodic image of j nearest to i, from their cells (never from a division or remainder):
  // cells more than one apart along a periodic axis are neighbours through the boundary.
  Vec3 image_shift(std::int32_t i, std::int32_t j) const {
    const auto& ci = s_.schedule[static_cast<std::size_t>(i)].cell;
    const auto& cj = s_.schedule[static_cast<std::size_t>(j)].cell;
    Vec3 shift;
    for (int axis = 0; axis < 3; ++axis) {
      const int gap = cj[axis] - ci[axis];
      if (gap > 1)
        shift[axis] = -s_.geometry.box[axis];
      else if (gap < -1)
        shift[axis] = s_.geometry.box[axis];
    }
    return shift;
  }

  EngineState& s_;
  Boundary boundary_;
  Dissipation dissipation_;
  Observer& observer_;
  Motion motion_;
  bool prefetch_ = false;
};

}  // namespace knudsen::md
