#pragma once
// The engine's state, as compact arrays indexed by particle. Everything a run needs to continue is
// here (and in the observers), so that a checkpoint is these arrays written out and a resumed run
// is bit-identical to an uninterrupted one.
//
// Units inside the engine: d = 1, m = 1, temperatures in units of the scene's temperature unit
// (T_C), so velocities in sqrt(T_C / m) and times in d / sqrt(T_C / m).

#include <array>
#include <cstdint>
#include <cstring>
#include <vector>

#include "knudsen/md/event_calendar.hpp"
#include "knudsen/md/large_array.hpp"
#include "knudsen/md/random.hpp"
#include "knudsen/md/vec3.hpp"

// For the few helpers of the event loop's hot path that the compiler would otherwise call.
#define KNUDSEN_HOT_INLINE [[gnu::always_inline]] inline

namespace knudsen::md {

// One particle's trajectory: position at its local clock `time` (local clocks: a particle is
// moved only when an event touches it), velocity, and the number of velocity changes so far, which
// tells a partner whether a collision predicted with this particle is still valid. One cache line.
struct Particle {
  Vec3 position;  // at `time`; wrapped into [0, L) on periodic axes
  double time = 0.0;
  Vec3 velocity;
  std::uint32_t collisions = 0;  // velocity changes (pair collisions and wall hits)
  std::int32_t cell = 0;         // linear index of the cell holding the centre
};
static_assert(sizeof(Particle) == 64, "one particle, one cache line");

// A particle's next event: the earliest predicted pair collision (which may have gone stale: the
// partner's collision count has changed) and its next cell-face crossing (or wall contact). The
// calendar holds min(collision_time, crossing_time): one event per particle. The crossing time
// along each axis is kept, so that after a crossing only that axis is predicted again.
struct Schedule {
  double collision_time = 0.0;
  double crossing_time = 0.0;         // min over the axes
  std::array<double, 3> axis_time{};  // next face crossing along each axis
  std::int32_t partner = -1;
  std::uint32_t partner_collisions = 0;  // the partner's count when the collision was predicted
  std::array<std::int16_t, 3> cell{};    // cell coordinates of the centre
  std::int8_t crossing = 0;              // face crossed next: 2 × axis + (1 if moving up)
  // Under gravity, whether the next crossing in x is upwards: a particle rising slowly can turn
  // round and leave through the lower face, so the direction comes from the prediction, not
  // from the velocity's sign.
  std::int8_t x_up = 0;
};
static_assert(sizeof(Schedule) == 56);

// Box and cell grid. Cells are at least d wide (plus a margin for round-off), so that a pair in
// contact has its centres in the same or neighbouring cells. faces[a][c] is the lower face of
// cell c along axis a; with walls, faces[0][0] = d/2 and faces[0][n] = L_x − d/2 are the planes
// where a centre touches a wall, so that a wall hit is a "crossing" out of the grid.
// The neighbours of cell coordinate c along one axis, for offsets −1, 0, +1: the term each adds to
// the linear cell index, the periodic image shift, and whether it exists (not beyond a wall).
// Tabulated once, so that a scan never computes a wrap.
struct AxisNeighbours {
  std::array<int, 3> index{};          // term of the linear (x-major) cell index
  std::array<int, 3> index_y_major{};  // term of the y-major index ((z n_x + x) n_y + y)
  std::array<double, 3> shift{};
  unsigned exists = 0;  // bit k: offset k − 1
  bool in_row = false;  // offsets −1, 0, +1 are three consecutive cells (no wrap, no wall)
};

struct Geometry {
  Vec3 box;
  bool walls = false;  // walls at x = 0 and x = L_x; otherwise periodic in x
  std::array<int, 3> cells{};
  Vec3 cell_width;  // of the uniform grid; the x cells next to moving walls are wider (see faces)
  std::array<std::vector<double>, 3> faces;
  std::array<std::vector<AxisNeighbours>, 3> neighbours;  // [axis][coordinate]

  bool periodic(int axis) const { return axis > 0 || !walls; }
  int cell_index(int cx, int cy, int cz) const { return (cz * cells[1] + cy) * cells[0] + cx; }
  std::size_t cell_count() const {
    return static_cast<std::size_t>(cells[0]) * cells[1] * cells[2];
  }
};

// Cells, target width `cell_size` in d (0: automatic, chosen for the density). `wall_reach`:
// how far the contact planes of moving walls at x = 0 and x = L_x sweep into the box (0 for fixed
// walls); the cell next to such a wall spans the sweep.
Geometry make_geometry(const Vec3& box, bool walls, double cell_size, double nu_bar,
                       std::array<double, 2> wall_reach = {0.0, 0.0});

// Event counts, for diagnostics and the benchmarks.
struct Counters {
  std::uint64_t pair_collisions = 0;
  std::uint64_t wall_hits = 0;
  std::uint64_t crossings = 0;
  std::uint64_t stale = 0;  // predicted collisions whose partner had meanwhile changed course
  std::uint64_t events = 0;
  std::uint64_t elastic_by_tc = 0;  // collisions made elastic by the TC model
};

struct EngineState {
  Geometry geometry;
  LargeArray<Particle> particles;
  LargeArray<Schedule> schedule;
  LargeArray<std::int32_t> cell_head;  // first particle of each cell, −1 if empty
  LargeArray<std::int32_t> cell_next;  // next particle in the same cell, −1 at the end
  // One bit per cell, set if it holds a particle: a scan tests 9 or 27 bits in a few kB of L1
  // cache and follows only occupied cells (in a dilute gas almost every cell is empty). Kept twice:
  // x-major (the linear cell index) and y-major, so that the three cells of any row of a scan —
  // along x, or along y for the layer met after a crossing in x — are three adjacent bits.
  LargeArray<std::uint64_t> occupied;
  LargeArray<std::uint64_t> occupied_y;
  KNUDSEN_HOT_INLINE static bool bit(const LargeArray<std::uint64_t>& map, std::size_t k) {
    return (map[k >> 6] >> (k & 63)) & 1U;
  }
  // Bits k, k + 1, k + 2 of a map: one unaligned load of the 16 bits around them (the maps have a
  // spare word at the end).
  KNUDSEN_HOT_INLINE static std::uint32_t three_bits(const LargeArray<std::uint64_t>& map,
                                                     std::size_t k) {
    std::uint16_t bits;
    std::memcpy(&bits, reinterpret_cast<const unsigned char*>(map.data()) + (k >> 3), sizeof bits);
    return (static_cast<std::uint32_t>(bits) >> (k & 7)) & 7U;
  }
  KNUDSEN_HOT_INLINE static void set_bit(LargeArray<std::uint64_t>& map, std::size_t k, bool on) {
    const std::uint64_t mask = std::uint64_t{1} << (k & 63);
    map[k >> 6] = on ? (map[k >> 6] | mask) : (map[k >> 6] & ~mask);
  }
  bool is_occupied(std::size_t cell) const { return bit(occupied, cell); }
  std::uint32_t occupied_run(std::size_t cell) const { return three_bits(occupied, cell); }
  // The y-major index of a cell: ((z n_x + x) n_y + y).
  KNUDSEN_HOT_INLINE std::size_t y_major(const std::array<std::int16_t, 3>& c) const {
    return static_cast<std::size_t>((c[2] * geometry.cells[0] + c[0]) * geometry.cells[1] + c[1]);
  }
  KNUDSEN_HOT_INLINE void mark(std::int32_t i, bool full) {
    set_bit(occupied, static_cast<std::size_t>(particles[static_cast<std::size_t>(i)].cell), full);
    set_bit(occupied_y, y_major(schedule[static_cast<std::size_t>(i)].cell), full);
  }
  KNUDSEN_HOT_INLINE void link_to_cell(std::int32_t i) {
    const auto cell = static_cast<std::size_t>(particles[static_cast<std::size_t>(i)].cell);
    cell_next[static_cast<std::size_t>(i)] = cell_head[cell];
    if (cell_head[cell] < 0) mark(i, true);
    cell_head[cell] = i;
  }
  KNUDSEN_HOT_INLINE void unlink_from_cell(
      std::int32_t i) {  // cells hold a few particles: walk the list
    const auto cell = static_cast<std::size_t>(particles[static_cast<std::size_t>(i)].cell);
    std::int32_t* link = &cell_head[cell];
    while (*link != i) link = &cell_next[static_cast<std::size_t>(*link)];
    *link = cell_next[static_cast<std::size_t>(i)];
    if (cell_head[cell] < 0) mark(i, false);
  }
  LargeArray<double> last_collision;  // TC model: time of each particle's last pair collision
  EventCalendar calendar;
  Random random;

  // Acceleration along x (uniform gravity), in engine units; 0 for straight paths.
  double gravity = 0.0;

  double now = 0.0;                     // time of the last event, since the time origin
  double time_origin = 0.0;             // absolute time of the origin (reset from time to time)
  std::uint64_t next_origin_reset = 0;  // pair-collision count of the next time-origin reset
  Counters counters;

  std::size_t size() const { return particles.size(); }
  // Absolute time now.
  double time() const { return time_origin + now; }
  // Where particle i is at time t (since the origin), without moving it.
  Vec3 position_at(std::size_t i, double t) const {
    const Particle& p = particles[i];
    const double dt = t - p.time;
    Vec3 r = p.position + dt * p.velocity;
    if (gravity != 0.0) r.x += 0.5 * gravity * dt * dt;
    return r;
  }
  // Its velocity at time t.
  Vec3 velocity_at(std::size_t i, double t) const {
    Vec3 v = particles[i].velocity;
    if (gravity != 0.0) v.x += gravity * (t - particles[i].time);
    return v;
  }
  // Renumbers the particles: the one now at k is the one that was at order[k] (order is a
  // permutation of 0 … N−1). Moves every per-particle array of the state and maps the partners and
  // the cell lists through it (each cell's list keeps its order), so that the dynamics is the same
  // up to the calendar's tie-break by index. The caller rebuilds the calendar and moves the
  // observer's per-particle arrays the same way (EventLoop::renumber does both).
  void renumber(const std::vector<std::int32_t>& order);
  // The particles in the order of their cells (x-major linear index; within a cell, by index).
  std::vector<std::int32_t> cell_order() const;
  // Σ ½ m v² at `now`, summed exactly.
  double kinetic_energy() const;
  // Bytes held by the state's arrays (particles, schedules, cells, calendar).
  std::size_t memory_bytes() const;
};

}  // namespace knudsen::md
