#include "knudsen/md/measurements.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "knudsen/md/parabola.hpp"
#include "knudsen/md/sphere_slab.hpp"

namespace knudsen::md {

namespace {
// floor(x) as an integer without a libm call (baseline x86-64 has no rounding instruction, so
// std::floor is a function call, and this runs twice per collision and segment).
long floor_to_long(double x) {
  const auto truncated = static_cast<long>(x);
  return static_cast<double>(truncated) > x ? truncated - 1 : truncated;
}
}  // namespace

GlobalTotals operator+(GlobalTotals a, const GlobalTotals& b) {
  a.pair_collisions += b.pair_collisions;
  a.virial += b.virial;
  a.kinetic_energy_time += b.kinetic_energy_time;
  a.x_sum_time += b.x_sum_time;
  a.energy_lost += b.energy_lost;
  for (int side = 0; side < 2; ++side) {
    a.wall_energy[side] += b.wall_energy[side];
    a.wall_hits[side] += b.wall_hits[side];
  }
  a.duration += b.duration;
  return a;
}

GlobalTotals operator-(const GlobalTotals& a, const GlobalTotals& b) {
  GlobalTotals d;
  d.pair_collisions = a.pair_collisions - b.pair_collisions;
  d.virial = a.virial - b.virial;
  d.kinetic_energy_time = a.kinetic_energy_time - b.kinetic_energy_time;
  d.x_sum_time = a.x_sum_time - b.x_sum_time;
  d.energy_lost = a.energy_lost - b.energy_lost;
  for (int side = 0; side < 2; ++side) {
    d.wall_energy[side] = a.wall_energy[side] - b.wall_energy[side];
    d.wall_hits[side] = a.wall_hits[side] - b.wall_hits[side];
  }
  d.duration = a.duration - b.duration;
  return d;
}

Measurements::Measurements(const Scene& scene, const Geometry& geometry, std::size_t particle_count)
    : quantities_(scene.quantities),
      strips_(scene.strips),
      strip_width_(geometry.box.x / scene.strips),
      inverse_strip_width_(scene.strips / geometry.box.x),
      box_x_(geometry.box.x),
      walls_(geometry.walls),
      gravity_(scene.gravity),
      N_(particle_count) {
  current_.reset(strips_);
  if (quantities_.segments()) {
    segment_x_.assign(N_, 0.0);
    segment_t_.assign(N_, 0.0);
  }
}

// ---- running global sums

void Measurements::integrate_to(double t) {
  if (gravity_ != 0.0) [[unlikely]] {
    integrate_under_gravity_to(t);
    return;
  }
  const double dt = t - last_change_;
  totals_.duration += dt;
  totals_.kinetic_energy_time += kinetic_energy_ * dt;
  totals_.x_sum_time += (x_sum_ + 0.5 * momentum_x_ * dt) * dt;
  x_sum_ += momentum_x_ * dt;
  last_change_ = t;
}

// Under gravity g along x, between events Σ v_x = P + N g τ, so K = K₀ + g P τ + ½ N g² τ² and
// Σ x = X₀ + P τ + ½ N g τ²; their time integrals are exact cubics.
void Measurements::integrate_under_gravity_to(double t) {
  const double dt = t - last_change_;
  const double g = gravity_, n = static_cast<double>(N_);
  totals_.duration += dt;
  totals_.kinetic_energy_time +=
      (kinetic_energy_ + (0.5 * g * momentum_x_ + g * g * n * dt / 6.0) * dt) * dt;
  totals_.x_sum_time += (x_sum_ + (0.5 * momentum_x_ + g * n * dt / 6.0) * dt) * dt;
  x_sum_ += (momentum_x_ + 0.5 * g * n * dt) * dt;
  kinetic_energy_ += (g * momentum_x_ + 0.5 * g * g * n * dt) * dt;
  momentum_x_ += g * n * dt;
  last_change_ = t;
}

void Measurements::start(const EngineState& state) {
  kinetic_energy_ = state.kinetic_energy();
  x_sum_ = 0.0;
  momentum_x_ = 0.0;
  for (std::size_t i = 0; i < state.size(); ++i) {
    x_sum_ += state.position_at(i, state.now).x;
    momentum_x_ += state.velocity_at(i, state.now).x;
  }
  last_change_ = state.now;
}

void Measurements::shift_time(double t0) {
  last_change_ -= t0;
  for (double& t : segment_t_) t -= t0;
}

void Measurements::renumber(const std::vector<std::int32_t>& order) {
  permute(segment_x_, order);
  permute(segment_t_, order);
}

// ---- hooks

void Measurements::on_pair_collision(const EngineState& state, const PairCollision& c) {
  integrate_to(c.time);
  totals_.pair_collisions += 1.0;
  kinetic_energy_ -= c.energy_lost;
  totals_.energy_lost += c.energy_lost;
  if (quantities_.Z) totals_.virial += c.distance * c.impulse;  // r_ij · Δp_i
  if (!collecting_) return;
  if (quantities_.segments()) {
    end_segment(state, c.i, c.velocity_i_before, c.time);
    end_segment(state, c.j, c.velocity_j_before, c.time);
  }
  if (quantities_.q || quantities_.gamma) {
    const int strip_i = strip_of(c.position_i.x);
    const int strip_j = strip_of(state.particles[static_cast<std::size_t>(c.j)].position.x);
    if (quantities_.q) {  // eq 5 with k from 1 to 2: (ΔE2 − ΔE1) D k_x
      share(current_.field(StripSums::collisional_flux), strip_i, strip_j,
            (c.energy_change_j - c.energy_change_i) * c.distance * c.normal.x);
    }
    if (quantities_.gamma) {
      share(current_.field(StripSums::dissipation), strip_i, strip_j, c.energy_lost);
    }
  }
}

void Measurements::on_wall_hit(const EngineState& state, std::int32_t i, int side,
                               const Vec3& before, double t) {
  integrate_to(t);
  const Vec3& after = state.particles[static_cast<std::size_t>(i)].velocity;
  const double energy = 0.5 * (norm2(after) - norm2(before));
  kinetic_energy_ += energy;
  momentum_x_ += after.x - before.x;
  totals_.wall_energy[static_cast<std::size_t>(side)] += energy;
  totals_.wall_hits[static_cast<std::size_t>(side)] += 1.0;
  if (collecting_ && quantities_.segments()) end_segment(state, i, before, t);
}

KNUDSEN_HOT_INLINE void Measurements::add_path(StripSums& sums, double x0, const Vec3& end_velocity,
                                               double duration) const {
  if (gravity_ != 0.0) [[unlikely]] {
    add_arc(sums, x0, end_velocity.x - gravity_ * duration,
            end_velocity.y * end_velocity.y + end_velocity.z * end_velocity.z, duration);
  } else {
    add_segment(sums, x0, end_velocity.x, norm2(end_velocity), duration);
  }
}

KNUDSEN_HOT_INLINE void Measurements::end_segment(const EngineState& state, std::int32_t i,
                                                  const Vec3& velocity, double t) {
  const auto k = static_cast<std::size_t>(i);
  add_path(current_, segment_x_[k], velocity, t - segment_t_[k]);
  segment_x_[k] = state.particles[k].position.x;  // the particle is at time t
  segment_t_[k] = t;
}

// ---- strips

int Measurements::strip_of(double x) const {
  const int s = static_cast<int>(floor_to_long(x * inverse_strip_width_));
  if (walls_) return std::clamp(s, 0, strips_ - 1);
  return ((s % strips_) + strips_) % strips_;
}

void Measurements::share(double* field, int strip_i, int strip_j, double value) {
  if (strip_i == strip_j) {
    field[strip_i] += value;
  } else {
    field[strip_i] += 0.5 * value;
    field[strip_j] += 0.5 * value;
  }
}

// The straight path of a centre from x0 over `duration` at x-velocity vx (v2 = C²), split into
// pieces by the strip faces it crosses. Time is proportional to x-distance along the path, so
// each piece's time, and the time integral of each sphere–slab cap over it, are x-integrals times
// dt/dx = duration / |Δx|: exact, with no division by vx.
void Measurements::add_segment(StripSums& sums, double x0, double vx, double v2,
                               double duration) const {
  if (!(duration > 0.0)) return;
  const double w = strip_width_;
  constexpr double r = sphere_radius;
  const double x1 = x0 + vx * duration;
  const double lo = std::min(x0, x1);
  const double hi = std::max(x0, x1);
  const double length = hi - lo;
  double* centre_time = sums.field(StripSums::centre_time);
  double* volume_time = sums.field(StripSums::volume_time);
  double* v2_time = sums.field(StripSums::v2_time);
  double* kinetic_flux = sums.field(StripSums::kinetic_flux);
  const double energy_flux = 0.5 * v2 * vx;  // ½ C² C_x (eq 4)
  const bool T = quantities_.T, q = quantities_.q, nu = quantities_.nu;
  const int S = strips_;
  auto index = [&](long s) -> int {  // strip s, unwrapped: a periodic path may run past L_x
    if (walls_) return s < 0 || s >= S ? -1 : static_cast<int>(s);
    return static_cast<int>(((s % S) + S) % S);
  };
  // ∫ (cap beyond the face at distance h = |x − face|) dt over the part of [a, b] within r of it:
  // h runs over [h_near, h_far] and the x-integral is cap_moment(r − h_near) − cap_moment(r −
  // h_far).
  auto cap_time = [](double h_near, double h_far, double dt_dx) {  // (h_near < r)
    return dt_dx * (cap_moment(sphere_radius - h_near) -
                    cap_moment(sphere_radius - std::min(h_far, sphere_radius)));
  };
  // A path (almost) parallel to the walls is one piece at fixed x. Below 1e-8 d the error of that
  // (cap′ × length) is smaller than the round-off of the exact form (ε × cap_moment / length).
  if (length < 1e-8) {
    const double x = 0.5 * (lo + hi);
    const long s = floor_to_long(x * inverse_strip_width_);
    const int k = index(s);
    if (k < 0) return;
    centre_time[k] += duration;
    if (T) v2_time[k] += v2 * duration;
    if (q) kinetic_flux[k] += energy_flux * duration;
    if (nu) {
      volume_time[k] += sphere_volume * duration;
      const int below = index(s - 1), above = index(s + 1);
      const double cap_below = duration * cap_volume(std::max(x - static_cast<double>(s) * w, 0.0));
      const double cap_above =
          duration * cap_volume(std::max(static_cast<double>(s + 1) * w - x, 0.0));
      if (below >= 0) {
        volume_time[k] -= cap_below;
        volume_time[below] += cap_below;
      }
      if (above >= 0) {
        volume_time[k] -= cap_above;
        volume_time[above] += cap_above;
      }
    }
    return;
  }
  const double dt_dx = duration / length;
  long s = floor_to_long(lo * inverse_strip_width_);
  int k = index(s);
  double lower = static_cast<double>(s) * w;
  double a = lo;
  while (true) {
    const double upper = lower + w;
    const double b = std::min(hi, upper);
    if (b > a && k >= 0) {
      const double tau = (b - a) * dt_dx;
      centre_time[k] += tau;
      if (T) v2_time[k] += v2 * tau;
      if (q) kinetic_flux[k] += energy_flux * tau;
      if (nu) {
        volume_time[k] += sphere_volume * tau;
        // the cap below the lower face belongs to the strip below, the one above the upper face
        // to the strip above (none beyond a wall: a centre stays d/2 from it)
        const double near_lower = std::max(a - lower, 0.0);
        if (near_lower < r && (k > 0 || !walls_)) {
          const double transfer = cap_time(near_lower, b - lower, dt_dx);
          volume_time[k] -= transfer;
          volume_time[k > 0 ? k - 1 : S - 1] += transfer;
        }
        const double near_upper = std::max(upper - b, 0.0);
        if (near_upper < r && (k < S - 1 || !walls_)) {
          const double transfer = cap_time(near_upper, upper - a, dt_dx);
          volume_time[k] -= transfer;
          volume_time[k < S - 1 ? k + 1 : 0] += transfer;
        }
      }
    }
    if (b >= hi) break;
    a = std::max(a, b);
    lower = upper;
    ++s;
    k = walls_ ? (s < S ? static_cast<int>(s) : -1) : (k + 1 < S ? k + 1 : 0);
  }
}

// A parabolic path x(τ) = x0 + vx0 τ + ½ g τ², with the tangential speed squared vt2 constant.
// It is split where it turns (vx = 0) and, on each monotone piece, at the times its centre
// passes a strip face or comes within r of one (where the sphere–slab volume has a kink). On each
// sub-interval C² and ½ C² C_x, polynomials in v_x, are integrated in closed form, and the cap
// that reaches past a face (a cubic in x, x quadratic in τ: degree 6 in τ) by 4-point
// Gauss–Legendre, which is exact for it. Gravity comes only with walls, so strips do not wrap.
void Measurements::add_arc(StripSums& sums, double x0, double vx0, double vt2,
                           double duration) const {
  if (!(duration > 0.0)) return;
  const double g = gravity_;
  const double turn = -vx0 / g;
  if (turn > 0.0 && turn < duration) {
    add_monotone_arc(sums, x0, vx0, vt2, turn);
    add_monotone_arc(sums, x0 + 0.5 * vx0 * turn, 0.0, vt2, duration - turn);
  } else {
    add_monotone_arc(sums, x0, vx0, vt2, duration);
  }
}

void Measurements::add_monotone_arc(StripSums& sums, double x0, double vx0, double vt2,
                                    double duration) const {
  const double g = gravity_;
  const double w = strip_width_;
  constexpr double r = sphere_radius;
  const int S = strips_;
  const double x1 = x0 + (vx0 + 0.5 * g * duration) * duration;
  const double lo = std::min(x0, x1), hi = std::max(x0, x1);
  const bool rising = vx0 > 0.0 || (vx0 == 0.0 && g > 0.0);
  // The time at which the centre is at x on this piece.
  auto time_at = [&](double x) {
    return std::clamp(parabola_time_to(x - x0, vx0, g, rising), 0.0, duration);
  };
  // the break points in x: strip faces and the planes r either side of them
  std::array<double, 64> breaks_buffer;
  std::vector<double> breaks_heap;
  std::size_t count = 0;
  auto add_break = [&](double x) {
    if (!(x > lo && x < hi)) return;
    if (count < breaks_buffer.size()) {
      breaks_buffer[count] = x;
    } else {
      if (breaks_heap.empty()) breaks_heap.assign(breaks_buffer.begin(), breaks_buffer.end());
      breaks_heap.push_back(x);
    }
    ++count;
  };
  const long first = floor_to_long((lo - r) * inverse_strip_width_);
  const long last = floor_to_long((hi + r) * inverse_strip_width_) + 1;
  for (long f = first; f <= last; ++f) {
    const double face = static_cast<double>(f) * w;
    add_break(face - r);
    add_break(face);
    add_break(face + r);
  }
  double* breaks = breaks_heap.empty() ? breaks_buffer.data() : breaks_heap.data();
  if (w < 2.0 * r) std::sort(breaks, breaks + count);  // (otherwise generated in order)
  // the k-th break point along the motion, as a time
  auto break_time = [&](std::size_t k) {
    if (k >= count) return duration;
    return time_at(breaks[rising ? k : count - 1 - k]);
  };

  double* centre_time = sums.field(StripSums::centre_time);
  double* volume_time = sums.field(StripSums::volume_time);
  double* v2_time = sums.field(StripSums::v2_time);
  double* kinetic_flux = sums.field(StripSums::kinetic_flux);
  const bool T = quantities_.T, q = quantities_.q, nu = quantities_.nu;
  // 4-point Gauss–Legendre on [0, 1]: nodes ½(1 ± ξ), weights ½ ω
  constexpr double xi_inner = 0.33998104358485626, xi_outer = 0.86113631159405258;
  constexpr double w_inner = 0.65214515486254614, w_outer = 0.34785484513745386;
  constexpr std::array<double, 4> node{0.5 * (1 - xi_outer), 0.5 * (1 - xi_inner),
                                       0.5 * (1 + xi_inner), 0.5 * (1 + xi_outer)};
  constexpr std::array<double, 4> weight{0.5 * w_outer, 0.5 * w_inner, 0.5 * w_inner,
                                         0.5 * w_outer};
  double tb = 0.0;
  for (std::size_t k = 0; k <= count; ++k) {
    const double ta = tb;
    tb = break_time(k);
    const double tau = tb - ta;
    if (!(tau > 0.0)) continue;
    const double middle = 0.5 * (ta + tb);
    const double x_middle = x0 + (vx0 + 0.5 * g * middle) * middle;
    const int strip = strip_of(x_middle);
    const double lower = static_cast<double>(strip) * w, upper = lower + w;
    const int below = strip - 1;  // −1: the wall
    const int above = strip + 1 < S ? strip + 1 : -1;
    centre_time[strip] += tau;
    // C² and ½ C² C_x are polynomials in v_x = vx0 + g τ, integrated in closed form; the
    // divisions by g are done analytically (v_b − v_a = g τ), so nothing cancels as g → 0.
    const double va = vx0 + g * ta, vb = vx0 + g * tb;
    if (T) v2_time[strip] += (vt2 + (va * va + va * vb + vb * vb) / 3.0) * tau;
    if (q) {  // (eq 4)
      kinetic_flux[strip] += 0.25 * (va + vb) * (vt2 + 0.5 * (va * va + vb * vb)) * tau;
    }
    if (nu) {
      volume_time[strip] += sphere_volume * tau;
      // The sphere reaches past at most one face (strips are at least d wide), and whether it
      // does is fixed on a sub-interval (its ends include the planes r from each face). Only
      // that cap, a degree-6 polynomial in τ, needs the quadrature.
      const bool near_lower = x_middle - lower < r && below >= 0;
      const bool near_upper = upper - x_middle < r && above >= 0;
      if (near_lower || near_upper) {
        double cap = 0.0;
        for (int m = 0; m < 4; ++m) {
          const double t = ta + node[m] * tau;
          const double x = x0 + (vx0 + 0.5 * g * t) * t;
          cap += weight[m] *
                 cap_volume(near_lower ? std::max(x - lower, 0.0) : std::max(upper - x, 0.0));
        }
        const int other = near_lower ? below : above;
        volume_time[strip] -= cap * tau;
        volume_time[other] += cap * tau;
      }
    }
  }
}

// ---- milestones

void Measurements::begin_collection(const EngineState& state) {
  integrate_to(state.now);
  if (quantities_.segments()) {
    for (std::size_t i = 0; i < state.size(); ++i) {
      segment_x_[i] = state.position_at(i, state.now).x;
      segment_t_[i] = state.now;
    }
  }
  current_.reset(strips_);
  totals_at_block_start_ = totals_;
  block_start_ = state.time();
  collecting_ = true;
}

void Measurements::close_block(const EngineState& state) {
  const double t = state.now;
  integrate_to(t);
  if (quantities_.segments()) {
    for (std::size_t i = 0; i < state.size(); ++i) {
      add_path(current_, segment_x_[i], state.velocity_at(i, t), t - segment_t_[i]);
      segment_x_[i] = state.position_at(i, t).x;
      segment_t_[i] = t;
    }
  }
  Block block;
  block.start = block_start_;
  block.end = state.time();
  block.global = totals_ - totals_at_block_start_;
  block.strips = current_;
  blocks_.push_back(std::move(block));
  current_.reset(strips_);
  totals_at_block_start_ = totals_;
  block_start_ = state.time();
}

void Measurements::end_collection() {
  collecting_ = false;
}

void Measurements::sample_series(const EngineState& state) {
  const double t = state.now;
  integrate_to(t);
  // Resynchronise the running sums with exact ones, so that round-off cannot accumulate.
  kinetic_energy_ = state.kinetic_energy();
  momentum_x_ = 0.0;
  double x_sum = 0.0;
  for (std::size_t i = 0; i < state.size(); ++i) {
    momentum_x_ += state.velocity_at(i, t).x;
    x_sum += state.position_at(i, t).x;
  }
  if (walls_) x_sum_ = x_sum;  // (periodic in x: keep the unwrapped sum)
  const GlobalTotals interval = totals_ - totals_at_sample_;
  SeriesRow row;
  const double N = static_cast<double>(N_);
  row.collisions_per_particle = 2.0 * static_cast<double>(state.counters.pair_collisions) / N;
  row.time = state.time();
  row.T = 2.0 * kinetic_energy_ / (3.0 * N);
  row.Z = quantities_.Z && interval.kinetic_energy_time > 0.0
              ? 1.0 + interval.virial / (2.0 * interval.kinetic_energy_time)
              : std::numeric_limits<double>::quiet_NaN();
  row.x_cm = x_sum_ / N;
  row.energy_lost = totals_.energy_lost / N;
  series_.push_back(row);
  totals_at_sample_ = totals_;
}

std::size_t Measurements::memory_bytes() const {
  std::size_t bytes = (segment_x_.capacity() + segment_t_.capacity()) * sizeof(double) +
                      current_.data.capacity() * sizeof(double) +
                      series_.capacity() * sizeof(SeriesRow) + blocks_.capacity() * sizeof(Block);
  for (const Block& block : blocks_) bytes += block.strips.data.capacity() * sizeof(double);
  return bytes;
}

// ---- checkpoints

template <class Io, class Self>
void Measurements::exchange(Io& io, Self& m) {
  io.field(m.totals_);
  io.field(m.kinetic_energy_);
  io.field(m.x_sum_);
  io.field(m.momentum_x_);
  io.field(m.last_change_);
  io.field(m.collecting_);
  io.field(m.segment_x_);
  io.field(m.segment_t_);
  io.field(m.current_.data);
  io.field(m.block_start_);
  io.field(m.totals_at_block_start_);
  io.count(m.blocks_);
  for (auto& block : m.blocks_) {
    io.field(block.start);
    io.field(block.end);
    io.field(block.global);
    io.field(block.strips.data);
  }
  io.field(m.series_);
  io.field(m.totals_at_sample_);
}

void Measurements::save(BinaryWriter& out) const {
  exchange(out, *this);
}

void Measurements::load(BinaryReader& in) {
  exchange(in, *this);
  for (Block& block : blocks_) block.strips.strips = strips_;
  if (current_.data.size() != static_cast<std::size_t>(StripSums::field_count * strips_)) {
    throw InputError("checkpoint '" + in.source() + "' does not match the scene's strips");
  }
}

}  // namespace knudsen::md
