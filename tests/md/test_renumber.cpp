// Renumbering the particles (Engine::renumber, used by the speed benchmark's mixed numberings)
// changes where they are in memory, not the physical state: every per-particle array moves with
// its particle, partners and cell lists are mapped through the permutation, and the run goes on
// as a valid hard-sphere run whose measurements agree with the run left alone.
//
// Not bit for bit: when both partners predicted their collision for exactly the same time the
// calendar pops the lower index first, and collide() computes the separation as
// (b + image shift) − a, which for a pair across a periodic boundary is not exactly the negative
// of the swapped form, so a renumbered run can differ from the original in the last bits from its
// first such tie on (then its trajectory diverges as any chaotic one does). Making collide()
// exactly antisymmetric, (b − a) + shift, removes this but changes every run's bits (branch
// md-locality); it is not needed while nothing on main renumbers.

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <stdexcept>
#include <vector>

#include "knudsen/md/run.hpp"
#include "md_helpers.hpp"
#include "scenes.hpp"

using namespace knudsen::md;
using namespace knudsen::md::testing;

namespace {
// e = 0.9: the TC model's per-particle clocks must move with the particles
SceneText renumber_scene() {
  return small_walled_scene();
}

// The members of each cell's list, in list order.
std::vector<std::vector<std::int32_t>> cell_lists(const EngineState& s) {
  std::vector<std::vector<std::int32_t>> lists(s.cell_head.size());
  for (std::size_t c = 0; c < lists.size(); ++c) {
    for (std::int32_t j = s.cell_head[c]; j >= 0; j = s.cell_next[static_cast<std::size_t>(j)]) {
      lists[c].push_back(j);
    }
  }
  return lists;
}
}  // namespace

TEST_CASE("renumber: a random permutation half-way moves every particle's data with it") {
  const Scene scene = renumber_scene().scene();
  Run straight(scene);
  const RunResults expected = run_to_end(straight);

  Run run(scene);
  const std::uint64_t half_way = expected.collisions * 3 / 5;  // in the collection
  while (run.pair_collisions() < half_way && !run.finished()) run.advance(1000);
  REQUIRE(run.engine().measurements()->collecting());
  const std::size_t N = scene.N;
  std::vector<std::int32_t> order(N);
  std::iota(order.begin(), order.end(), 0);
  Random random(7);
  for (std::size_t k = N; k > 1; --k) {
    std::swap(order[k - 1], order[static_cast<std::size_t>(random.uniform() * k)]);
  }
  std::vector<std::int32_t> renamed(N);  // the new index of each old one
  for (std::size_t k = 0; k < N; ++k) renamed[static_cast<std::size_t>(order[k])] = int(k);

  const EngineState& s = run.engine().state();
  const std::vector<Particle> particles(s.particles.begin(), s.particles.end());
  const std::vector<Schedule> schedule(s.schedule.begin(), s.schedule.end());
  const std::vector<double> clocks(s.last_collision.begin(), s.last_collision.end());
  REQUIRE(clocks.size() == N);
  const auto lists = cell_lists(s);
  run.engine().renumber(order);

  bool moved = true;
  for (std::size_t k = 0; k < N; ++k) {
    const auto old = static_cast<std::size_t>(order[k]);
    moved = moved && std::memcmp(&s.particles[k], &particles[old], sizeof(Particle)) == 0;
    Schedule expected_schedule = schedule[old];
    if (expected_schedule.partner >= 0) {
      expected_schedule.partner = renamed[static_cast<std::size_t>(expected_schedule.partner)];
    }
    moved = moved && std::memcmp(&s.schedule[k], &expected_schedule, sizeof(Schedule)) == 0;
    moved = moved && s.last_collision[k] == clocks[old];
  }
  CHECK(moved);
  const auto renumbered_lists = cell_lists(s);
  bool same_cells = renumbered_lists.size() == lists.size();
  for (std::size_t c = 0; same_cells && c < lists.size(); ++c) {
    std::vector<std::int32_t> mapped;
    for (std::int32_t j : lists[c]) mapped.push_back(renamed[static_cast<std::size_t>(j)]);
    same_cells = mapped == renumbered_lists[c];  // same members, same order
  }
  CHECK(same_cells);

  // The run goes on as a valid hard-sphere run ...
  const RunResults renumbered = run_to_end(run);
  CHECK(closest_pair(run.engine().state()) > 1.0 - 1e-9);
  CHECK(renumbered.collisions == expected.collisions);
  // ... whose measurements agree with the run left alone. The two share their first 60% and
  // then diverge, so their difference is at most about the uncorrelated one, √2 σ; 5σ per strip.
  int compared = 0;
  for (const char* name : {"nu", "T", "q"}) {
    const ProfileColumn* a = expected.strips.find(name);
    const ProfileColumn* b = renumbered.strips.find(name);
    REQUIRE(a != nullptr);
    REQUIRE(b != nullptr);
    for (std::size_t k : expected.strips.reported()) {
      const double sigma = std::hypot(a->error[k], b->error[k]);
      CHECK(std::abs(a->value[k] - b->value[k]) <= 5.0 * sigma);
      ++compared;
    }
  }
  CHECK(compared > 30);
  CHECK(std::abs(expected.Z->value - renumbered.Z->value) <=
        5.0 * std::hypot(expected.Z->error, renumbered.Z->error));
}

TEST_CASE("renumber: anything but a permutation of the particles is refused") {
  Run run(renumber_scene().scene());
  const std::size_t N = run.scene().N;
  std::vector<std::int32_t> order(N);
  std::iota(order.begin(), order.end(), 0);
  order[3] = 5;  // 5 twice, 3 never
  CHECK_THROWS_AS(run.engine().renumber(order), std::invalid_argument);
  order.pop_back();
  CHECK_THROWS_AS(run.engine().renumber(order), std::invalid_argument);
}
