// The cost of a sweep's point against a warm single solve (docs/library.md, Speed; issue 22):
//
//   build/bench/bvp_sweep [REPEATS]
//
// prints, as medians over REPEATS (default 7) runs:
//   - a warm solve of Fig. 8a (Garzó–Dufty and Jenkins, e = 0.99, ν̄ = 0.15, T_H/T_C = 1, L/d = 35,
//     tol 1e-6, order 6) from scratch, repeated in one process;
//   - the sweep, e from 0.9 to 1 in 100 points at ν̄ = 0.05, T_H/T_C = 2, L/d = 35
//     (Garzó–Dufty), through conduction::sweep as `knudsen bvp --sweep` runs it: per point, and the
//     same 100 points each solved from scratch;
//   - a map of 100 × 100 points (ν̄ from 0.05 to 0.15 by rows, e from 0.9 to 1 along a row, at
//     T_H/T_C = 2) through conduction::sweep_grid: in all and per point (once per run).
// Times are wall-clock around the library calls (no output), with the process's CPU time beside
// them (CLOCK_PROCESS_CPUTIME_ID: what a loaded machine's waits for a core leave out); mesh nodes
// and Newton iterations a point beside them.
//
//   build/bench/bvp_sweep fig8a REPEATS
//
// the warm Fig. 8a solves alone.
//
//   build/bench/bvp_sweep one-sweep K
//
// runs the sweep once, each point from the up to K points before it (0: from scratch, 1:
// the neighbour alone, 2: the secant, 3: the quadratic, as conduction::sweep does), for
// instruction counts: valgrind --tool=callgrind --callgrind-out-file=/dev/null
// build/bench/bvp_sweep one-sweep 3 (docs/bvp.md, Strategy, quotes them).

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <deque>
#include <vector>

#include "knudsen/bvp/conduction.hpp"
#include "knudsen/bvp/conduction_sweep.hpp"

namespace {

using namespace knudsen;
using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Wall and CPU time since it was made.
struct Stopwatch {
  Clock::time_point wall_start = Clock::now();
  double cpu_start = cpu_seconds();
  double wall() const { return std::chrono::duration<double>(Clock::now() - wall_start).count(); }
  double cpu() const { return cpu_seconds() - cpu_start; }
};

// Medians of repeated runs, wall and CPU, per unit of work.
struct Runs {
  std::vector<double> wall, cpu;
  void add(const Stopwatch& watch, double per) {
    wall.push_back(watch.wall() / per);
    cpu.push_back(watch.cpu() / per);
  }
};

conduction::Parameters parameters(const char* theory, double nu_bar, double e, double ratio) {
  conduction::Parameters p;
  p.theory = theory;
  p.nu_bar = nu_bar;
  p.restitution = e;
  p.temperature_ratio = ratio;
  p.L_over_d = 35.0;
  return p;
}

struct Counts {
  double nodes = 0, newton = 0, points = 0, failed = 0;
  void add(const conduction::Result* r) {
    ++points;
    if (!r) {
      ++failed;
      return;
    }
    nodes += r->solution.mesh().size();
    newton += r->solution.statistics.newton_iterations;
  }
};

}  // namespace

int main(int argc, char** argv) {
  const bvp::SolverOptions options;  // tol 1e-6, order 6
  if (argc == 3 && std::strcmp(argv[1], "one-sweep") == 0) {
    const std::size_t keep = std::strtoul(argv[2], nullptr, 10);
    std::deque<conduction::Result> line;
    Counts counts;
    for (int k = 0; k < 100; ++k) {
      std::vector<const conduction::Result*> earlier;
      for (const auto& r : line) earlier.push_back(&r);
      auto result = conduction::solve(parameters("garzo-dufty", 0.05, 0.9 + 0.1 * k / 99, 2.0),
                                      options, earlier);
      counts.add(&result);
      line.push_front(std::move(result));
      if (line.size() > keep) line.pop_back();
    }
    std::printf(
        "100 points, each from up to %zu before it: %.1f mesh nodes, %.2f Newton iterations "
        "a point\n",
        keep, counts.nodes / counts.points, counts.newton / counts.points);
    return 0;
  }
  // `fig8a REPEATS`: the warm solves alone (bench/python_overhead.py runs it between its own
  // Python calls, so that both see the same load)
  const bool fig8a_only = argc == 3 && std::strcmp(argv[1], "fig8a") == 0;
  const int repeats = fig8a_only ? std::atoi(argv[2]) : argc > 1 ? std::atoi(argv[1]) : 7;

  for (const char* theory : {"garzo-dufty", "jenkins"}) {
    const auto fig8a = parameters(theory, 0.15, 0.99, 1.0);
    conduction::solve(fig8a, options);  // warm-up
    Runs runs;
    for (int r = 0; r < repeats; ++r) {
      constexpr int solves = 200;
      const Stopwatch watch;
      for (int k = 0; k < solves; ++k) conduction::solve(fig8a, options);
      runs.add(watch, solves);
    }
    std::printf("warm Fig. 8a solve (%s): %.1f us (CPU %.1f us)\n", theory, 1e6 * median(runs.wall),
                1e6 * median(runs.cpu));
  }
  if (fig8a_only) return 0;

  std::vector<double> e_values;
  for (int k = 0; k < 100; ++k) e_values.push_back(0.9 + 0.1 * k / 99);
  const auto base = parameters("garzo-dufty", 0.05, 0.9, 2.0);
  const auto points = conduction::sweep_points(base, "e", e_values);
  {
    Runs swept, scratch;
    Counts sweep_counts, scratch_counts;
    for (int r = 0; r < repeats; ++r) {
      Counts counts;
      const Stopwatch sweep_watch;
      conduction::sweep(
          points, options,
          [&](std::size_t, const conduction::Parameters&, const conduction::Result* result,
              const SolverError*) { counts.add(result); });
      swept.add(sweep_watch, points.size());
      sweep_counts = counts;
      counts = {};
      const Stopwatch scratch_watch;
      for (const auto& p : points) {
        try {
          const auto result = conduction::solve(p, options);
          counts.add(&result);
        } catch (const SolverError&) {
          counts.add(nullptr);
        }
      }
      scratch.add(scratch_watch, points.size());
      scratch_counts = counts;
    }
    const auto report = [](const char* what, const Runs& runs, const Counts& c) {
      std::printf(
          "%s: %.1f us a point (CPU %.1f us), %.1f mesh nodes, %.2f Newton iterations a point, %g "
          "failed\n",
          what, 1e6 * median(runs.wall), 1e6 * median(runs.cpu), c.nodes / (c.points - c.failed),
          c.newton / (c.points - c.failed), c.failed);
    };
    report("sweep e = 0.9:1.0:100 (nu-bar 0.05, ratio 2), each point from those before", swept,
           sweep_counts);
    report("the same points, each from scratch", scratch, scratch_counts);
  }

  {
    std::vector<conduction::Parameters> map;
    for (int i = 0; i < 100; ++i) {
      for (int j = 0; j < 100; ++j) {
        map.push_back(parameters("garzo-dufty", 0.05 + 0.1 * i / 99, 0.9 + 0.1 * j / 99, 2.0));
      }
    }
    Counts counts;
    const Stopwatch watch;
    conduction::sweep_grid(
        map, 100, options,
        [&](std::size_t, const conduction::Parameters&, const conduction::Result* result,
            const SolverError*) { counts.add(result); });
    const double seconds = watch.wall(), cpu = watch.cpu();
    std::printf(
        "map 100 x 100 (nu-bar 0.05:0.15 by e 0.9:1.0, ratio 2): %.2f s (CPU %.2f s), %.1f us a "
        "point, %.1f mesh nodes, %.2f Newton iterations a point, %g failed\n",
        seconds, cpu, 1e6 * seconds / map.size(), counts.nodes / (counts.points - counts.failed),
        counts.newton / (counts.points - counts.failed), counts.failed);
  }
}
