// knudsen_md_speed: pair collisions per second of the md engine on one core, median of repeated
// timings, for the paper's systems (thermal walls T_H/T_C = 2, L/d = 35, all measurements on) and
// the bare elastic periodic box; the engine's memory per particle; and the cost per collision from
// N = 10³ to 10⁶. Prints markdown tables (docs/md.md shows them).
//
//   knudsen_md_speed [--repeats R] [--collisions C] [--scaling] [--quick] [--only NAME]
//   knudsen_md_speed --rss NAME    (one system alone, for the process's peak resident memory)

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "knudsen/md/run.hpp"
#include "knudsen/md/scene.hpp"

using namespace knudsen::md;

namespace {

struct System {
  std::string name;
  double L;
  double nu;
  double e;
  bool walls;
  bool measured;
};

double cell_size = 0.0;  // --cell-size: 0 for the engine's choice

std::string scene_text(const System& s) {
  std::string text = fmt::format(
      "[system]\nL_over_d = [{0}, {0}, {0}]\nnu_bar = {1}\ne = {2}\nseed = 1\n", s.L, s.nu, s.e);
  if (s.walls)
    text +=
        "[walls]\nx_low = { type = \"thermal\", T = 1.0 }\nx_high = { type = \"thermal\", T = 2.0 "
        "}\n";
  text += "[run]\nequilibrate = 0\ncollect = 1e6\n";  // (the benchmark stops it long before)
  text += s.measured ? fmt::format(
                           "[measure]\nstrips = {}\nquantities = [\"nu\", \"T\", \"q\", \"gamma\", "
                           "\"Z\"]\nseries_every = 10\n",
                           std::min(30, static_cast<int>(s.L)))
                     : "[measure]\nquantities = []\nseries_every = 0\n";
  if (cell_size > 0.0) text += fmt::format("[engine]\ncell_size = {}\n", cell_size);
  return text;
}

long peak_rss_kib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;
}

struct Timed {
  System system;
  std::unique_ptr<Run> run;
  std::vector<double> rates;  // pair collisions per second, one per repetition
};

// Advances `run` by `collisions` pair collisions; returns the rate.
double time_collisions(Run& run, std::uint64_t collisions) {
  const std::uint64_t target = run.pair_collisions() + collisions;
  const auto start = std::chrono::steady_clock::now();
  while (run.pair_collisions() < target)
    run.advance(std::min<std::uint64_t>(target - run.pair_collisions(), 1 << 20));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return static_cast<double>(collisions) / seconds;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 7;
  std::uint64_t collisions = 4000000;
  bool scaling = false;
  std::string rss, only;
  for (int k = 1; k < argc; ++k) {
    const std::string arg = argv[k];
    if (arg == "--repeats" && k + 1 < argc)
      repeats = std::atoi(argv[++k]);
    else if (arg == "--collisions" && k + 1 < argc)
      collisions = std::strtoull(argv[++k], nullptr, 10);
    else if (arg == "--scaling")
      scaling = true;
    else if (arg == "--quick") {
      repeats = 3;
      collisions = 1000000;
    } else if (arg == "--rss" && k + 1 < argc)
      rss = argv[++k];
    else if (arg == "--only" && k + 1 < argc)
      only = argv[++k];
    else if (arg == "--cell-size" && k + 1 < argc)
      cell_size = std::atof(argv[++k]);
    else {
      std::fprintf(stderr,
                   "usage: %s [--repeats R] [--collisions C] [--scaling] [--quick] [--rss NAME] "
                   "[--only NAME]\n",
                   argv[0]);
      return 2;
    }
  }
  const std::vector<System> systems = {
      {"walls, nu 0.05, e 1", 35.0, 0.05, 1.0, true, true},
      {"walls, nu 0.05, e 0.99", 35.0, 0.05, 0.99, true, true},
      {"walls, nu 0.15, e 1", 35.0, 0.15, 1.0, true, true},
      {"walls, nu 0.15, e 0.99", 35.0, 0.15, 0.99, true, true},
      {"bare periodic, nu 0.05, e 1", 35.0, 0.05, 1.0, false, false},
      {"bare periodic, nu 0.15, e 1", 35.0, 0.15, 1.0, false, false},
  };

  if (!rss.empty()) {  // one system alone: the process's peak memory
    for (const System& s : systems) {
      if (s.name != rss) continue;
      const long before = peak_rss_kib();
      Run run(parse_scene(scene_text(s), s.name));
      time_collisions(run, collisions);
      std::printf(
          "%s: N = %zu, peak RSS %.1f MiB (%.0f B/particle over the %.1f MiB before the engine); "
          "engine "
          "arrays %.0f B/particle\n",
          s.name.c_str(), run.scene().N, peak_rss_kib() / 1024.0,
          (peak_rss_kib() - before) * 1024.0 / static_cast<double>(run.scene().N), before / 1024.0,
          static_cast<double>(run.engine().memory_bytes()) / static_cast<double>(run.scene().N));
      return 0;
    }
    std::fprintf(stderr, "no system named '%s'\n", rss.c_str());
    return 2;
  }

  // Set up every system and let it relax from the lattice (20 collisions per particle), then time
  // them in interleaved rounds so that a change of machine load hits all alike.
  std::vector<Timed> timed;
  for (const System& s : systems) {
    if (!only.empty() && s.name != only) continue;
    Timed t{s, std::make_unique<Run>(parse_scene(scene_text(s), s.name)), {}};
    time_collisions(*t.run,
                    static_cast<std::uint64_t>(10.0 * static_cast<double>(t.run->scene().N)));
    timed.push_back(std::move(t));
  }
  for (int r = 0; r < repeats; ++r) {
    for (Timed& t : timed) t.rates.push_back(time_collisions(*t.run, collisions));
  }
  std::printf(
      "| system | N | pair collisions/s (median of %d × %.0e) | min–max | events per collision | "
      "engine memory (B/particle) |\n|---|---|---|---|---|---|\n",
      repeats, static_cast<double>(collisions));
  for (const Timed& t : timed) {
    const auto& c = t.run->engine().state().counters;
    std::printf("| %s | %zu | %.3f M | %.3f–%.3f M | %.2f | %.0f |\n", t.system.name.c_str(),
                t.run->scene().N, median(t.rates) * 1e-6,
                *std::min_element(t.rates.begin(), t.rates.end()) * 1e-6,
                *std::max_element(t.rates.begin(), t.rates.end()) * 1e-6,
                static_cast<double>(c.events) / static_cast<double>(c.pair_collisions),
                static_cast<double>(t.run->engine().memory_bytes()) /
                    static_cast<double>(t.run->scene().N));
  }

  std::fflush(stdout);
  if (scaling) {  // cost per collision against N, ν = 0.05 and 0.15, walls and measurements on
    std::printf(
        "\n| N (nu 0.05) | ns per collision | N (nu 0.15) | ns per collision "
        "|\n|---|---|---|---|\n");
    for (double N : {1e3, 1e4, 1e5, 1e6}) {
      std::string cells[2];
      std::size_t sizes[2];
      int k = 0;
      for (double nu : {0.05, 0.15}) {
        const double L = std::cbrt(N * (3.14159265358979 / 6.0) / nu);
        const System s{"scaling", L, nu, 1.0, true, true};
        Run run(parse_scene(scene_text(s), "scaling"));
        time_collisions(run, static_cast<std::uint64_t>(5.0 * static_cast<double>(run.scene().N)));
        std::vector<double> rates;
        for (int r = 0; r < 3; ++r)
          rates.push_back(time_collisions(
              run,
              std::max<std::uint64_t>(collisions / 2, static_cast<std::uint64_t>(run.scene().N))));
        cells[k] = fmt::format("{:.0f}", 1e9 / median(rates));
        sizes[k] = run.scene().N;
        ++k;
      }
      std::printf("| %zu | %s | %zu | %s |\n", sizes[0], cells[0].c_str(), sizes[1],
                  cells[1].c_str());
      std::fflush(stdout);
    }
  }
  return 0;
}
