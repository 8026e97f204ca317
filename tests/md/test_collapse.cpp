// Inelastic collapse: a column of spheres moving along one line with e = 0.3 collapses (infinitely
// many collisions in a finite time; McNamara & Young 1994). Without a remedy the run stalls — time
// stops advancing while collisions pile up. With the TC model (Luding & McNamara 1998) it goes on.

#include <doctest/doctest.h>

#include "knudsen/md/engine.hpp"
#include "md_helpers.hpp"
#include "scenes.hpp"

using namespace knudsen::md;
using namespace knudsen::md::testing;

namespace {
std::unique_ptr<Engine> column(double collapse_time) {
  SceneText text;
  text.Lx = 60.0;
  text.Ly = text.Lz = 5.0;
  text.N = 20;
  text.e = 0.3;
  text.quantities = "[]";
  text.extra = fmt::format("[engine]\ncollapse_time = {}\n", collapse_time);
  auto engine = make_engine(text.scene());
  EngineState& s = engine->state();
  Random random(4);
  Vec3 momentum;
  for (std::size_t i = 0; i < s.size(); ++i) {
    s.particles[i].position = {1.5 + 3.0 * static_cast<double>(i), 2.5, 2.5};
    s.particles[i].velocity = {random.uniform(-1.0, 1.0), 0.0, 0.0};
    momentum += s.particles[i].velocity;
  }
  for (auto& p : s.particles) p.velocity -= (1.0 / static_cast<double>(s.size())) * momentum;
  assign_cells(s);
  engine->predict_all();
  return engine;
}
}  // namespace

TEST_CASE("inelastic collapse stalls a run without a remedy and not with the TC model") {
  {  // no remedy: the last 10^4 of 10^5 collisions take (almost) no time
    auto engine = column(0.0);
    engine->run(90000, 10000000);
    const double t90 = engine->state().time();
    engine->run(100000, 10000000);
    const double t100 = engine->state().time();
    MESSAGE("without TC: collisions 90000 to 100000 took ", t100 - t90, " of ", t100,
            " time units");
    CHECK(engine->state().counters.pair_collisions == 100000);
    CHECK(t100 - t90 < 1e-6 * t100);
  }
  {  // TC model, t_c = 1e-6: time keeps going, no overlap, and the remedy was used
    auto engine = column(1e-6);
    engine->run(90000, 10000000);
    const double t90 = engine->state().time();
    engine->run(100000, 10000000);
    const double t100 = engine->state().time();
    MESSAGE("with TC: collisions 90000 to 100000 took ", t100 - t90, " of ", t100, " time units; ",
            engine->state().counters.elastic_by_tc, " collisions made elastic");
    CHECK(engine->state().counters.pair_collisions == 100000);
    CHECK(engine->state().counters.elastic_by_tc > 0);
    CHECK(t100 - t90 > 0.01 * t100);
    CHECK(closest_pair(engine->state()) > 1.0 - 1e-9);
  }
}
