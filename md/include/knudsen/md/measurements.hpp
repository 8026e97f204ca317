#pragma once
// The paper's measurements (Section 2), as an observer of the event loop. Everything is an exact
// time average between events, accumulated per block of the collection period for block-averaged
// standard errors:
//
//  per strip s (slabs of width Δx ≥ d parallel to the walls, volume V_s = L_y L_z Δx)
//   ν_s      = ∫ (volume of all spheres inside the strip) dt / (V_s Δt) — sphere–slab intersections
//   T_s      = ∫ Σ_{centres in s} C² dt / (3 ∫ n_s dt),  T = ⟨C²⟩/3, C = c (no mean flow)
//   q_kin,s  = ∫ Σ_{centres in s} ½ m C² C_x dt / (V_s Δt)                              (eq 4)
//   q_coll,s = Σ_{collisions} (ΔE2 − ΔE1) D k_x / (2 V_s Δt), k from particle 1 to particle 2,
//              shared equally between the two strips when the centres lie in different strips
//              (eqs 5–6; the printed ΔE1 − ΔE2 has the sign reversed)
//   γ_s      = Σ_{collisions} (energy lost) / (V_s Δt), shared the same way
//  global
//   Z = P/(nT) = 1 + Σ D |J| / (2 ∫ K dt)   (collisional virial; K = Σ ½ m v²)
//   collision rate per particle ω = 2 N_coll / (N Δt); mean T; x of the centre of mass;
//   energy lost to inelasticity; energy given to the gas by each wall.
//
// A particle's path between two velocity changes is a straight segment: the time its centre spends
// in each strip, and the time integral of each sphere–slab volume (a cubic in x between kinks, so
// Simpson's rule is exact), are computed once per segment — O(1) per collision, not per snapshot.
// Under gravity the path is a parabola in x, integrated exactly by Gauss–Legendre between its
// kinks (add_arc).

#include <array>
#include <cstdint>
#include <vector>

#include "knudsen/md/binary_io.hpp"
#include "knudsen/md/pair_collision.hpp"
#include "knudsen/md/scene.hpp"
#include "knudsen/md/state.hpp"

namespace knudsen::md {

// Running totals since the start of the run (never reset; blocks and series intervals are
// differences of them).
struct GlobalTotals {
  double pair_collisions = 0.0;
  double virial = 0.0;                  // Σ D |J|
  double kinetic_energy_time = 0.0;     // ∫ K dt
  double x_sum_time = 0.0;              // ∫ Σ x_i dt
  double energy_lost = 0.0;             // Σ energy lost in pair collisions
  std::array<double, 2> wall_energy{};  // energy given to particles by the wall at x = 0, x = L_x
  std::array<double, 2> wall_hits{};
  double duration = 0.0;  // time covered
};
GlobalTotals operator+(GlobalTotals a, const GlobalTotals& b);
GlobalTotals operator-(const GlobalTotals& a, const GlobalTotals& b);

// The strip sums of one block, field-major: field(f)[s].
struct StripSums {
  enum Field : int {
    centre_time,       // ∫ n_s dt
    volume_time,       // ∫ (sphere volume inside s) dt
    v2_time,           // ∫ Σ C² dt
    kinetic_flux,      // ∫ Σ ½ C² C_x dt
    collisional_flux,  // Σ (ΔE2 − ΔE1) D k_x, shared
    dissipation,       // Σ energy lost, shared
    field_count
  };
  int strips = 0;
  std::vector<double> data;
  void reset(int strip_count) {
    strips = strip_count;
    data.assign(static_cast<std::size_t>(field_count * strip_count), 0.0);
  }
  double* field(int f) { return data.data() + static_cast<std::size_t>(f * strips); }
  const double* field(int f) const { return data.data() + static_cast<std::size_t>(f * strips); }
};

struct Block {
  double start = 0.0, end = 0.0;  // absolute times
  GlobalTotals global;            // this block's share
  StripSums strips;
};

struct SeriesRow {
  double collisions_per_particle, time, T, Z, x_cm, energy_lost;
};

class Measurements {
 public:
  static constexpr bool active = true;

  Measurements(const Scene& scene, const Geometry& geometry, std::size_t particle_count);

  // ---- hooks of the event loop
  void on_pair_collision(const EngineState& state, const PairCollision& c);
  void on_wall_hit(const EngineState& state, std::int32_t i, int side, const Vec3& before,
                   double t);
  void shift_time(double t0);
  // The particles were renumbered: the one now at k was at order[k] (EngineState::renumber).
  void renumber(const std::vector<std::int32_t>& order);

  // ---- called by the run at milestones (pair-collision counts), with the state at the event
  void start(const EngineState& state);  // at the start of a run: the running sums
  void begin_collection(const EngineState& state);
  void close_block(const EngineState& state);
  void end_collection();
  void sample_series(const EngineState& state);

  const std::vector<Block>& blocks() const { return blocks_; }
  const std::vector<SeriesRow>& series() const { return series_; }
  const GlobalTotals& totals() const { return totals_; }
  bool collecting() const { return collecting_; }
  const Quantities& quantities() const { return quantities_; }
  double strip_width() const { return strip_width_; }
  int strip_count() const { return strips_; }
  std::size_t memory_bytes() const;

  // The path of a centre from x0 over `duration` at speed squared v2 and x-velocity vx, added to
  // `sums` (exposed for the tests).
  void add_segment(StripSums& sums, double x0, double vx, double v2, double duration) const;
  // Under gravity (g along x) the path is a parabola: from x0 at x-velocity vx0 with tangential
  // speed squared vt2 (exposed for the tests).
  void add_arc(StripSums& sums, double x0, double vx0, double vt2, double duration) const;

  // Everything needed to continue a run bit for bit.
  void save(BinaryWriter& out) const;
  void load(BinaryReader& in);
  template <class Io, class Self>
  static void exchange(Io& io, Self& m);  // the fields, for writing and reading

 private:
  void integrate_to(double t);
  void integrate_under_gravity_to(double t);
  void end_segment(const EngineState& state, std::int32_t i, const Vec3& velocity, double t);
  // A path that started at x0 and ends `duration` later with `end_velocity`: straight or
  // parabolic.
  void add_path(StripSums& sums, double x0, const Vec3& end_velocity, double duration) const;
  void add_monotone_arc(StripSums& sums, double x0, double vx0, double vt2, double duration) const;
  int strip_of(double x) const;
  void share(double* field, int strip_i, int strip_j, double value);

  Quantities quantities_;
  int strips_ = 0;
  double strip_width_ = 1.0;
  double inverse_strip_width_ = 1.0;
  double box_x_ = 1.0;
  bool walls_ = false;
  double gravity_ = 0.0;  // acceleration along x
  std::size_t N_ = 0;

  // running global state
  GlobalTotals totals_;
  double kinetic_energy_ = 0.0;  // K now (kept exact by resynchronising at samples)
  double x_sum_ = 0.0;           // Σ x_i now (x unwrapped through momentum)
  double momentum_x_ = 0.0;      // Σ v_x
  double last_change_ = 0.0;     // time up to which the totals are integrated

  // collection
  bool collecting_ = false;
  LargeArray<double> segment_x_;  // where each particle's current segment started
  LargeArray<double> segment_t_;
  StripSums current_;
  double block_start_ = 0.0;  // since the time origin
  GlobalTotals totals_at_block_start_;
  std::vector<Block> blocks_;

  // time series
  std::vector<SeriesRow> series_;
  GlobalTotals totals_at_sample_;
};

}  // namespace knudsen::md
