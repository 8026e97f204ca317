// Prefetching (EventLoop::prefetch_upcoming, on from prefetch_min_particles on) only asks for cache
// lines: a run with it forced on is bit-identical to the same run with it off. Run on a small
// system, where it is normally off, so that the path is exercised (and checked by the sanitizers
// in a debug build) in the suite.
#include <doctest/doctest.h>

#include <cstdint>
#include <cstring>

#include "knudsen/md/event_loop.hpp"
#include "knudsen/md/run.hpp"
#include "md_helpers.hpp"
#include "scenes.hpp"

using namespace knudsen::md;
using namespace knudsen::md::testing;

namespace {
// Sets the threshold for one scope.
struct PrefetchFrom {
  explicit PrefetchFrom(std::size_t n) : saved(prefetch_min_particles) {
    prefetch_min_particles = n;
  }
  ~PrefetchFrom() { prefetch_min_particles = saved; }
  PrefetchFrom(const PrefetchFrom&) = delete;
  PrefetchFrom& operator=(const PrefetchFrom&) = delete;
  std::size_t saved;
};

RunResults run_with(const Scene& scene, std::size_t prefetch_from, std::vector<Particle>& end) {
  const PrefetchFrom setting(prefetch_from);
  Run run(scene);
  RunResults results = run_to_end(run);
  const EngineState& s = run.engine().state();
  end.assign(s.particles.begin(), s.particles.end());
  return results;
}
}  // namespace

TEST_CASE(
    "prefetch: forcing it on changes nothing in a run with walls, dissipation and measurements") {
  const Scene scene = small_walled_scene().scene();
  std::vector<Particle> off_end, on_end;
  const RunResults off = run_with(scene, SIZE_MAX, off_end);
  const RunResults on = run_with(scene, 0, on_end);
  CHECK(on.collisions == off.collisions);
  CHECK(on.events == off.events);
  REQUIRE(on_end.size() == off_end.size());
  CHECK(std::memcmp(on_end.data(), off_end.data(), on_end.size() * sizeof(Particle)) == 0);
  REQUIRE(on.strips.columns.size() == off.strips.columns.size());
  for (std::size_t c = 0; c < on.strips.columns.size(); ++c) {
    const auto& x = on.strips.columns[c].value;
    const auto& y = off.strips.columns[c].value;
    REQUIRE(x.size() == y.size());
    CHECK(std::memcmp(x.data(), y.data(), x.size() * sizeof(double)) == 0);
  }
}
