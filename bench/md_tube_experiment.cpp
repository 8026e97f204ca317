// An experiment, not part of the engine: would "tube" registration beat cell-crossing events?
//
// docs/md.md named it as the next redesign to try. At the paper's dilute densities a particle
// crosses about three cell faces per free path, so most of the engine's events are crossings
// (7.1 events per pair collision at ν = 0.05). In the tube design there are no crossing events.
// Whenever a particle predicts (after a collision, a stale prediction or the end of its tube), it:
//   1. walks the cells its centre will pass through, from now until its soonest collision, for
//      at most `cells_per_tube` cells;
//   2. registers itself in each of them;
//   3. tests everyone registered in the 27-neighbourhood of those cells (the whole neighbourhood
//      for the first cell, the newly adjacent layer of 9 for each next one).
// A pair that will touch is found by whichever of the two registered later. Events are pair
// collisions (lazily invalidated by the partner's collision count, as in the engine), stale
// predictions, and tube ends. It trades the crossing events for longer candidate lists: every
// particle sits in several cells at once, so a scan meets more registrations.
//
// This is a minimal elastic, periodic cubic box with no measurements, and a binary-heap calendar.
// It checks itself: energy, the closest pair, and the collision rate against Enskog's.
//
//   build/bench/md_tube_experiment [L_over_d] [nu] [pair_collisions] [repeats] [cells_per_tube]
//
// (cells_per_tube ≥ 1, default 8).
//
// It prints pair collisions per second, and per pair collision the events, the pair tests and the
// cells walked. The figures to compare it with are the engine's: `knudsen_md_speed --only "bare
// periodic, nu 0.05, e 1"`. The result (docs/md.md): the tube needs 1.9–2.6× the engine's pair
// tests at ν = 0.05 and 1.4–1.8× at 0.15, which cancels what the missing crossings save.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <queue>
#include <random>
#include <vector>

namespace {

constexpr double never = INFINITY;

// Nearest integer and floor with a truncating conversion: without SSE4.1 (the default x86-64
// target) std::nearbyint and std::floor are calls into libm.
double round_to_integer(double q) {
  return static_cast<double>(static_cast<std::int64_t>(q + (q >= 0 ? 0.5 : -0.5)));
}
double floor_of(double q) {
  const double t = static_cast<double>(static_cast<std::int64_t>(q));
  return t > q ? t - 1.0 : t;
}

struct Particle {
  double position[3];  // unwrapped, at `time`
  double time;
  double velocity[3];
  std::uint32_t collisions;
};
struct Schedule {
  double collision_time = never, tube_end = never;
  std::int32_t partner = -1;
  std::uint32_t partner_collisions = 0;
  std::uint32_t version = 0;  // of the calendar entry (lazy deletion in the heap)
  std::int32_t cells = 0;     // in the tube
};
struct Event {
  double time;
  std::int32_t particle;
  std::uint32_t version;
  bool operator<(const Event& o) const {  // the heap's top is the earliest
    return time > o.time || (time == o.time && particle > o.particle);
  }
};

struct TubeBox {
  int N = 0, cells = 0;  // particles, cells per axis
  int cells_per_tube = 8;
  // Registration slots per particle, 2^slot_shift: cells_per_tube, plus up to three more while the
  // tube would end now (a centre exactly on faces, as on the initial lattice), so that every tube
  // reaches beyond the present and the run makes progress.
  int slot_shift = 4;
  double L = 0, width = 0, inverse_width = 0, inverse_L = 0;
  std::vector<Particle> particles;
  std::vector<Schedule> schedule;
  // Registrations: node k of particle i is i * 2^slot_shift + k, listed in its cell.
  std::vector<std::int32_t> cell_head, node_next, node_cell, tested;
  std::vector<std::uint64_t> occupied;  // a bit per cell with a registration
  std::vector<int> wrap;                // wrap[c + 1], c in −1 … cells
  std::priority_queue<Event> calendar;
  std::int32_t scan = 0;  // the current walk, to test each registered particle once
  double now = 0;
  std::uint64_t collisions = 0, stale = 0, tube_ends = 0, events = 0, pair_tests = 0,
                cells_walked = 0;

  int cell_index(int cx, int cy, int cz) const { return (cz * cells + cy) * cells + cx; }
  void mark(int c, bool on) {
    const std::uint64_t bit = std::uint64_t{1} << (c & 63);
    occupied[static_cast<std::size_t>(c >> 6)] =
        on ? occupied[static_cast<std::size_t>(c >> 6)] | bit
           : occupied[static_cast<std::size_t>(c >> 6)] & ~bit;
  }
  bool is_occupied(int c) const {
    return occupied[static_cast<std::size_t>(c >> 6)] >> (c & 63) & 1;
  }

  void register_in(int i, int cell) {
    const int node = (i << slot_shift) + schedule[static_cast<std::size_t>(i)].cells++;
    node_cell[static_cast<std::size_t>(node)] = cell;
    node_next[static_cast<std::size_t>(node)] = cell_head[static_cast<std::size_t>(cell)];
    if (cell_head[static_cast<std::size_t>(cell)] < 0) mark(cell, true);
    cell_head[static_cast<std::size_t>(cell)] = node;
  }
  void deregister(int i) {
    Schedule& next = schedule[static_cast<std::size_t>(i)];
    for (int k = 0; k < next.cells; ++k) {
      const int node = (i << slot_shift) + k, cell = node_cell[static_cast<std::size_t>(node)];
      std::int32_t* link = &cell_head[static_cast<std::size_t>(cell)];
      while (*link != node) link = &node_next[static_cast<std::size_t>(*link)];
      *link = node_next[static_cast<std::size_t>(node)];
      if (cell_head[static_cast<std::size_t>(cell)] < 0) mark(cell, false);
    }
    next.cells = 0;
  }
  void advance(int i, double t) {
    Particle& p = particles[static_cast<std::size_t>(i)];
    for (int k = 0; k < 3; ++k) p.position[k] += (t - p.time) * p.velocity[k];
    p.time = t;
  }
  // The engine's contact test: i at `now`, j on its trajectory; keeps the soonest in best.
  void test_pair(int i, int j, double& best, int& partner) {
    ++pair_tests;
    const Particle& a = particles[static_cast<std::size_t>(i)];
    const Particle& b = particles[static_cast<std::size_t>(j)];
    const double dt = now - b.time;
    double r[3], v[3];
    for (int k = 0; k < 3; ++k) {
      const double gap = b.position[k] + dt * b.velocity[k] - a.position[k];
      r[k] = gap - L * round_to_integer(gap * inverse_L);
      v[k] = b.velocity[k] - a.velocity[k];
    }
    const double rv = r[0] * v[0] + r[1] * v[1] + r[2] * v[2];
    if (rv >= 0) return;  // receding
    const double excess = r[0] * r[0] + r[1] * r[1] + r[2] * r[2] - 1.0;
    if (excess > best * -2.0 * rv) return;  // t ≥ (r² − d²) / (−2 r·v): cannot beat best
    const double v2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    const double discriminant = rv * rv - v2 * excess;
    if (discriminant < 0) return;
    const double t = excess <= 0 ? 0.0 : excess / (-rv + std::sqrt(discriminant));
    if (t < best) {
      best = t;
      partner = j;
    }
  }
  void visit(int i, int cell, double& best, int& partner) {
    if (!is_occupied(cell)) return;
    for (int node = cell_head[static_cast<std::size_t>(cell)]; node >= 0;
         node = node_next[static_cast<std::size_t>(node)]) {
      const int j = node >> slot_shift;
      if (tested[static_cast<std::size_t>(j)] == scan) continue;
      tested[static_cast<std::size_t>(j)] = scan;
      test_pair(i, j, best, partner);
    }
  }
  // i (at `now`) walks its path: the new tube, its soonest collision, its next event.
  void walk(int i) {
    deregister(i);
    tested[static_cast<std::size_t>(i)] = ++scan;
    const Particle& p = particles[static_cast<std::size_t>(i)];
    int c[3];
    double exit[3], step_time[3];  // next face crossing per axis, and the time between faces
    for (int k = 0; k < 3; ++k) {
      const double f = floor_of(p.position[k] * inverse_width);
      c[k] = (static_cast<int>(f) % cells + cells) % cells;
      if (p.velocity[k] != 0) {
        const double face = (p.velocity[k] > 0 ? f + 1 : f) * width;
        exit[k] = now + (face - p.position[k]) / p.velocity[k];
        step_time[k] = width / std::abs(p.velocity[k]);
      } else {
        exit[k] = step_time[k] = never;
      }
    }
    const auto at = [&](int x, int y, int z) {
      return cell_index(wrap[static_cast<std::size_t>(x + 1)],
                        wrap[static_cast<std::size_t>(y + 1)],
                        wrap[static_cast<std::size_t>(z + 1)]);
    };
    double best = never;
    int partner = -1;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          visit(i, at(c[0] + dx, c[1] + dy, c[2] + dz), best, partner);
    register_in(i, cell_index(c[0], c[1], c[2]));
    double leaves = 0;
    for (int walked = 1;; ++walked) {
      const int axis =
          exit[0] <= exit[1] ? (exit[0] <= exit[2] ? 0 : 2) : (exit[1] <= exit[2] ? 1 : 2);
      leaves = exit[axis];
      // A collision later in the path would come after this cell is left.
      if (now + best <= leaves || (walked >= cells_per_tube && leaves > now)) break;
      ++cells_walked;
      const int step = p.velocity[axis] > 0 ? 1 : -1;
      c[axis] = wrap[static_cast<std::size_t>(c[axis] + step + 1)];
      exit[axis] += step_time[axis];
      const int layer = c[axis] + step;  // the newly adjacent layer of 9 cells
      for (int u = -1; u <= 1; ++u)
        for (int w = -1; w <= 1; ++w) {
          if (axis == 0) {
            visit(i, at(layer, c[1] + u, c[2] + w), best, partner);
          } else if (axis == 1) {
            visit(i, at(c[0] + u, layer, c[2] + w), best, partner);
          } else {
            visit(i, at(c[0] + u, c[1] + w, layer), best, partner);
          }
        }
      register_in(i, cell_index(c[0], c[1], c[2]));
    }
    Schedule& next = schedule[static_cast<std::size_t>(i)];
    next.tube_end = leaves;
    next.partner = partner;
    next.collision_time = partner >= 0 ? now + best : never;
    if (partner >= 0)
      next.partner_collisions = particles[static_cast<std::size_t>(partner)].collisions;
    calendar.push({std::min(next.collision_time, next.tube_end), i, ++next.version});
  }
  void collide(int i, int j) {
    advance(i, now);
    advance(j, now);
    Particle& a = particles[static_cast<std::size_t>(i)];
    Particle& b = particles[static_cast<std::size_t>(j)];
    double k[3], distance2 = 0, approach = 0;
    for (int q = 0; q < 3; ++q) {
      const double gap = b.position[q] - a.position[q];
      k[q] = gap - L * round_to_integer(gap * inverse_L);
      distance2 += k[q] * k[q];
    }
    for (int q = 0; q < 3; ++q) {
      k[q] /= std::sqrt(distance2);
      approach += (b.velocity[q] - a.velocity[q]) * k[q];
    }
    if (approach < 0) {  // elastic
      for (int q = 0; q < 3; ++q) {
        a.velocity[q] += approach * k[q];
        b.velocity[q] -= approach * k[q];
      }
      ++a.collisions;
      ++b.collisions;
      ++collisions;
    }
    deregister(i);
    deregister(j);
    walk(i);
    walk(j);  // finds i's new tube
  }
  void step() {
    const Event e = calendar.top();
    calendar.pop();
    const Schedule& next = schedule[static_cast<std::size_t>(e.particle)];
    if (e.version != next.version) return;  // replaced
    ++events;
    now = e.time;
    if (next.collision_time <= next.tube_end) {
      if (particles[static_cast<std::size_t>(next.partner)].collisions == next.partner_collisions) {
        collide(e.particle, next.partner);
        return;
      }
      ++stale;
    } else {
      ++tube_ends;
    }
    advance(e.particle, now);
    walk(e.particle);
  }
  double kinetic_energy() const {
    double sum = 0;
    for (const Particle& p : particles)
      for (double v : p.velocity) sum += 0.5 * v * v;
    return sum;
  }
  double closest_pair() {  // O(N²): a check for small boxes
    for (int i = 0; i < N; ++i) advance(i, now);
    double closest = INFINITY;
    for (std::size_t i = 0; i < particles.size(); ++i)
      for (std::size_t j = i + 1; j < particles.size(); ++j) {
        double r2 = 0;
        for (int k = 0; k < 3; ++k) {
          const double gap = particles[j].position[k] - particles[i].position[k];
          const double r = gap - L * round_to_integer(gap * inverse_L);
          r2 += r * r;
        }
        closest = std::min(closest, r2);
      }
    return std::sqrt(closest);
  }
};

}  // namespace

int main(int argc, char** argv) {
  const double L = argc > 1 ? std::atof(argv[1]) : 35.0;
  const double nu = argc > 2 ? std::atof(argv[2]) : 0.05;
  const double pairs = argc > 3 ? std::atof(argv[3]) : 2e6;
  const int repeats = argc > 4 ? std::atoi(argv[4]) : 3;
  TubeBox box;
  box.cells_per_tube = argc > 5 ? std::atoi(argv[5]) : 8;
  box.slot_shift = 0;
  while ((1 << box.slot_shift) < box.cells_per_tube + 3 && box.slot_shift < 20) ++box.slot_shift;
  if (!(L >= 3) || !(nu > 0 && nu < 0.5) || !(pairs >= 1) || repeats < 1 ||
      box.cells_per_tube < 1 || box.cells_per_tube > 1000) {
    std::fprintf(stderr,
                 "usage: %s [L_over_d >= 3] [nu in (0, 0.5)] [pair_collisions] [repeats] "
                 "[cells_per_tube in 1 … 1000]\n",
                 argv[0]);
    return 2;
  }
  box.L = L;
  box.inverse_L = 1.0 / L;
  box.N = static_cast<int>(std::lround(nu * L * L * L / (M_PI / 6)));  // as the engine: N from ν
  box.cells = static_cast<int>(std::floor(L / (1.0 + 1e-9)));  // the engine's cells, just above d
  box.width = L / box.cells;
  box.inverse_width = 1.0 / box.width;
  const int n = box.cells, N = box.N;
  const auto total_cells = static_cast<std::size_t>(n) * n * n;
  for (int c = -1; c <= n; ++c) box.wrap.push_back((c + n) % n);
  box.particles.resize(static_cast<std::size_t>(N));
  box.schedule.assign(static_cast<std::size_t>(N), Schedule{});
  box.cell_head.assign(total_cells, -1);
  box.occupied.assign(total_cells / 64 + 2, 0);
  box.node_next.assign(static_cast<std::size_t>(N) << box.slot_shift, -1);
  box.node_cell.assign(static_cast<std::size_t>(N) << box.slot_shift, -1);
  box.tested.assign(static_cast<std::size_t>(N), 0);
  // a cubic lattice, Maxwellian velocities at T = 1 with no net momentum
  int m = 1;
  while (m * m * m < N) ++m;
  const double spacing = L / m;
  std::mt19937_64 random(1);
  std::normal_distribution<double> gauss;
  double momentum[3] = {0, 0, 0};
  for (int i = 0; i < N; ++i) {
    Particle& p = box.particles[static_cast<std::size_t>(i)];
    const int site[3] = {i % m, i / m % m, i / (m * m)};
    for (int k = 0; k < 3; ++k) {
      p.position[k] = (site[k] + 0.5) * spacing;
      p.velocity[k] = gauss(random);
      momentum[k] += p.velocity[k];
    }
    p.time = 0;
    p.collisions = 0;
  }
  for (Particle& p : box.particles)
    for (int k = 0; k < 3; ++k) p.velocity[k] -= momentum[k] / N;
  const double energy = box.kinetic_energy();
  for (int i = 0; i < N; ++i) box.walk(i);

  const auto run = [&](double count) {
    const std::uint64_t target = box.collisions + static_cast<std::uint64_t>(count);
    while (box.collisions < target) box.step();
  };
  run(20.0 * N);  // 40 collisions per particle away from the lattice
  const double t0 = box.now;
  const std::uint64_t c0 = box.collisions, e0 = box.events, s0 = box.stale, te0 = box.tube_ends,
                      p0 = box.pair_tests, w0 = box.cells_walked;
  std::vector<double> rates;
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    run(pairs);
    rates.push_back(
        pairs / std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(rates.begin(), rates.end());
  const double collided = static_cast<double>(box.collisions - c0);
  const auto per = [&](std::uint64_t now_count, std::uint64_t then) {
    return static_cast<double>(now_count - then) / collided;
  };
  const double T = 2.0 * box.kinetic_energy() / (3.0 * N);
  const double rate = 2.0 * collided / N / (box.now - t0);  // per particle per unit time
  const double g0 = (1 - nu / 2) / std::pow(1 - nu, 3);     // Carnahan–Starling
  const double enskog = 4 * (N / (L * L * L)) * g0 * std::sqrt(M_PI * T);
  std::printf("tube registration: N %d, %d^3 cells of %.4f d, at most %d cells per tube\n", N, n,
              box.width, box.cells_per_tube);
  std::printf("  pair collisions/s: median %.3f M (min %.3f, max %.3f) of %d x %.0e\n",
              rates[rates.size() / 2] * 1e-6, rates.front() * 1e-6, rates.back() * 1e-6, repeats,
              pairs);
  std::printf(
      "  per pair collision: %.2f events (%.2f stale, %.2f tube ends), %.2f pair tests, "
      "%.2f cells walked\n",
      per(box.events, e0), per(box.stale, s0), per(box.tube_ends, te0), per(box.pair_tests, p0),
      per(box.cells_walked, w0));
  const double closest = N <= 20000 ? box.closest_pair() : NAN;
  std::printf(
      "  checks: energy drift %.1e, closest pair %.15f d, collision rate / sqrt(T) %.4f "
      "(Enskog with Carnahan-Starling g0: %.4f)\n",
      box.kinetic_energy() / energy - 1, closest, rate / std::sqrt(T), enskog / std::sqrt(T));
  const bool ok = std::abs(box.kinetic_energy() / energy - 1) < 1e-9 && !(closest < 1 - 1e-9) &&
                  std::abs(rate / enskog - 1) < 0.02;
  if (!ok) std::printf("  CHECK FAILED\n");
  return ok ? 0 : 1;
}
