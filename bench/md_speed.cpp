// knudsen_md_speed: pair collisions per second of the md engine on one core, median of repeated
// timings, for the paper's systems (thermal walls T_H/T_C = 2, L/d = 35, all measurements on) and
// the bare elastic periodic box; the engine's memory per particle; and the cost per collision from
// N = 10³ to 10⁶. Prints markdown tables (docs/md.md shows them).
//
//   knudsen_md_speed [--repeats R] [--collisions C] [--quick] [--only NAME] [--cell-size W]
//                    [--scaling [--numbering LIST] [--prefetch LIST] [--sizes LIST] [--window P]
//                     [--rounds R]]
//   knudsen_md_speed --rss NAME    (one system alone, for the process's peak resident memory)
//
// --numbering (with --scaling) times each system under several numberings of its particles, in
// interleaved rounds: `lattice` (the initial lattice's order, loosened only by the short
// relaxation: neighbours in space are near in memory), `mixed` (a random permutation: what a long
// run's diffusion does to the lattice order) and `sorted` (by cell: EngineState::cell_order).
// Default: lattice. --sizes: the particle numbers (default 1e3,1e4,1e5,1e6).
// --window P: time P collisions per particle each time (default: half of --collisions, at least
// N pair collisions); --window 128 spans a whole interval between two time-origin resets.
// --prefetch (with --scaling) times each system with prefetching `off`, `on` (at any N) and/or at
// the engine's `default` threshold (prefetch_min_particles), in the same interleaved rounds.
// --rounds R: rounds per size in --scaling (default 3).

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "knudsen/md/event_loop.hpp"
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
  double gravity = 0.0;  // along x, T_C/(m d): what the parabolic paths cost
};

double cell_size = 0.0;  // --cell-size: 0 for the engine's choice

std::string scene_text(const System& s) {
  std::string text = fmt::format(
      "[system]\nL_over_d = [{0}, {0}, {0}]\nnu_bar = {1}\ne = {2}\nseed = 1\n", s.L, s.nu, s.e);
  if (s.gravity != 0.0) text += fmt::format("gravity = {}\n", s.gravity);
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

// Particle numberings for --scaling --numbering. `original[c]` is the lattice index of the
// particle now numbered c.
enum class Numbering { lattice, mixed, sorted };

struct Labels {
  std::vector<std::int32_t> original;
  std::vector<std::int32_t> mixed;  // a fixed random permutation of the lattice indices
};

Labels make_labels(std::size_t n) {
  Labels labels;
  labels.original.resize(n);
  for (std::size_t k = 0; k < n; ++k) labels.original[k] = static_cast<std::int32_t>(k);
  labels.mixed = labels.original;
  std::uint64_t x = 0x9e3779b97f4a7c15U;  // splitmix64, so that every platform mixes alike
  for (std::size_t k = n; k > 1; --k) {
    x += 0x9e3779b97f4a7c15U;
    std::uint64_t z = x;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9U;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebU;
    z ^= z >> 31;
    std::swap(labels.mixed[k - 1], labels.mixed[z % k]);
  }
  return labels;
}

// Renumbers the run's particles to `numbering` (not timed).
void renumber(Run& run, Labels& labels, Numbering numbering) {
  Engine& engine = run.engine();
  const std::size_t n = labels.original.size();
  std::vector<std::int32_t> order(n);
  if (numbering == Numbering::sorted) {
    order = engine.state().cell_order();
  } else {
    std::vector<std::int32_t> where(n);  // current number of each lattice index
    for (std::size_t c = 0; c < n; ++c)
      where[static_cast<std::size_t>(labels.original[c])] = static_cast<std::int32_t>(c);
    bool same = true;
    for (std::size_t k = 0; k < n; ++k) {  // number k goes to lattice index mixed[k], or k
      order[k] =
          where[numbering == Numbering::mixed ? static_cast<std::size_t>(labels.mixed[k]) : k];
      same = same && order[k] == static_cast<std::int32_t>(k);
    }
    if (same) return;
  }
  std::vector<std::int32_t> original(n);
  for (std::size_t k = 0; k < n; ++k)
    original[k] = labels.original[static_cast<std::size_t>(order[k])];
  labels.original.swap(original);
  engine.renumber(order);
}

const char* numbering_name(Numbering n) {
  return n == Numbering::lattice ? "lattice" : n == Numbering::mixed ? "mixed" : "sorted";
}

std::vector<std::string> split(const std::string& list) {  // at commas
  std::vector<std::string> items;
  for (std::size_t at = 0; at <= list.size();) {
    const std::size_t comma = std::min(list.find(',', at), list.size());
    items.push_back(list.substr(at, comma - at));
    at = comma + 1;
  }
  return items;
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
  std::vector<Numbering> numberings{Numbering::lattice};
  std::vector<std::string> prefetches{"default"};
  std::vector<double> sizes{1e3, 1e4, 1e5, 1e6};
  double window = 0.0;  // --window: collisions per particle per timing in --scaling
  int scaling_rounds = 3;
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
    else if (arg == "--numbering" && k + 1 < argc) {
      numberings.clear();
      for (const std::string& name : split(argv[++k])) {
        if (name == "lattice")
          numberings.push_back(Numbering::lattice);
        else if (name == "mixed")
          numberings.push_back(Numbering::mixed);
        else if (name == "sorted")
          numberings.push_back(Numbering::sorted);
        else {
          std::fprintf(stderr, "--numbering: lattice, mixed or sorted, not '%s'\n", name.c_str());
          return 2;
        }
      }
    } else if (arg == "--prefetch" && k + 1 < argc) {
      prefetches = split(argv[++k]);
      for (const std::string& name : prefetches) {
        if (name != "on" && name != "off" && name != "default") {
          std::fprintf(stderr, "--prefetch: on, off or default, not '%s'\n", name.c_str());
          return 2;
        }
      }
    } else if (arg == "--rounds" && k + 1 < argc) {
      scaling_rounds = std::max(1, std::atoi(argv[++k]));
    } else if (arg == "--window" && k + 1 < argc) {
      window = std::atof(argv[++k]);
    } else if (arg == "--sizes" && k + 1 < argc) {
      sizes.clear();
      for (const std::string& size : split(argv[++k])) sizes.push_back(std::atof(size.c_str()));
    } else {
      std::fprintf(stderr,
                   "usage: %s [--repeats R] [--collisions C] [--quick] [--rss NAME] [--only NAME] "
                   "[--cell-size W] [--scaling [--numbering LIST] [--prefetch LIST] [--sizes LIST] "
                   "[--window P] [--rounds R]]\n",
                   argv[0]);
      return 2;
    }
  }
  const std::vector<System> systems = {
      {"walls, nu 0.05, e 1", 35.0, 0.05, 1.0, true, true},
      {"walls, nu 0.05, e 0.99", 35.0, 0.05, 0.99, true, true},
      // the same under weak gravity (g L_x / T_C = 0.35: the density varies by about 30%)
      {"walls, gravity -0.01, nu 0.05, e 0.99", 35.0, 0.05, 0.99, true, true, -0.01},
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
  // pair collisions per timing in --scaling: half of --collisions but at least N, or --window
  const auto window_pairs = [&](std::size_t N) {
    if (window > 0.0) return static_cast<std::uint64_t>(window * static_cast<double>(N) / 2.0);
    return std::max<std::uint64_t>(collisions / 2, static_cast<std::uint64_t>(N));
  };
  const std::size_t default_prefetch = knudsen::md::prefetch_min_particles;
  if (scaling) {  // cost per collision against N, ν = 0.05 and 0.15, walls and measurements on
    std::string header = "\n|", rule = "|";
    for (const char* nu : {"0.05", "0.15"}) {
      header += fmt::format(" N (nu {}) |", nu);
      rule += "---|";
      for (Numbering n : numberings) {
        for (const std::string& p : prefetches) {
          header += fmt::format(" ns per collision, {}{} |", numbering_name(n),
                                p == "default" ? "" : ", prefetch " + p);
          rule += "---|";
        }
      }
    }
    std::printf("%s\n%s\n", header.c_str(), rule.c_str());
    for (double N : sizes) {
      std::string row = "|";
      for (double nu : {0.05, 0.15}) {
        const double L = std::cbrt(N * (3.14159265358979 / 6.0) / nu);
        const System s{"scaling", L, nu, 1.0, true, true};
        Run run(parse_scene(scene_text(s), "scaling"));
        time_collisions(run, static_cast<std::uint64_t>(5.0 * static_cast<double>(run.scene().N)));
        Labels labels = make_labels(run.scene().N);
        std::vector<std::vector<double>> rates(numberings.size() * prefetches.size());
        for (int r = 0; r < scaling_rounds; ++r) {
          for (std::size_t v = 0; v < numberings.size(); ++v) {
            renumber(run, labels, numberings[v]);
            for (std::size_t q = 0; q < prefetches.size(); ++q) {
              knudsen::md::prefetch_min_particles = prefetches[q] == "default" ? default_prefetch
                                                    : prefetches[q] == "off"   ? SIZE_MAX
                                                                               : 0;
              rates[v * prefetches.size() + q].push_back(
                  time_collisions(run, window_pairs(run.scene().N)));
            }
          }
        }
        knudsen::md::prefetch_min_particles = default_prefetch;
        row += fmt::format(" {} |", run.scene().N);
        for (const auto& r : rates) row += fmt::format(" {:.0f} |", 1e9 / median(r));
      }
      std::printf("%s\n", row.c_str());
      std::fflush(stdout);
    }
  }
  return 0;
}
