// One pair collision in the engine: momentum conserved, the loss (1 − e²)/4 m v_n², the normal
// velocity reversed times e; and the sign of eq 5 (energy carried along k from particle 1 to 2).

#include <doctest/doctest.h>

#include <cmath>

#include "knudsen/md/engine.hpp"
#include "scenes.hpp"

using namespace knudsen::md;
using namespace knudsen::md::testing;

namespace {
// Two spheres in a 10 d periodic box, `a` moving at v along +x towards `b` at rest, offset in y
// by `offset` (an oblique collision).
std::unique_ptr<Engine> pair(double e, double v, double offset) {
  SceneText text;
  text.Lx = text.Ly = text.Lz = 10.0;
  text.N = 2;
  text.e = e;
  text.strips = 10;
  text.quantities = R"(["T", "q", "gamma", "Z"])";
  text.extra = "[engine]\ncollapse_time = 0\n";
  auto engine = make_engine(text.scene());
  EngineState& s = engine->state();
  s.particles[0].position = {3.0, 5.0, 5.0};
  s.particles[0].velocity = {v, 0.0, 0.0};
  s.particles[1].position = {5.0, 5.0 + offset, 5.0};
  s.particles[1].velocity = {0.0, 0.0, 0.0};
  assign_cells(s);
  engine->predict_all();
  if (engine->measurements()) {
    engine->measurements()->start(s);
    engine->measurements()->begin_collection(s);
  }
  return engine;
}
}  // namespace

TEST_CASE("collision rule: momentum, the normal restitution, the energy lost") {
  const double e = 0.7, v = 1.3, offset = 0.6;
  auto engine = pair(e, v, offset);
  engine->run(1, 1000);
  const EngineState& s = engine->state();
  REQUIRE(s.counters.pair_collisions == 1);
  const Vec3 va = s.particles[0].velocity, vb = s.particles[1].velocity;
  CHECK(va.x + vb.x == doctest::Approx(v).epsilon(1e-14));
  CHECK(std::abs(va.y + vb.y) < 1e-14);
  // contact normal: centres 1 apart, y offset 0.6 → k = (0.8, 0.6, 0)
  const Vec3 k{std::sqrt(1.0 - offset * offset), offset, 0.0};
  const double vn_before = -v * k.x;  // (v_b − v_a)·k
  const double vn_after = dot(vb - va, k);
  CHECK(vn_after == doctest::Approx(-e * vn_before).epsilon(1e-12));
  const double lost = 0.5 * v * v - 0.5 * (norm2(va) + norm2(vb));
  CHECK(lost == doctest::Approx(0.25 * (1.0 - e * e) * vn_before * vn_before).epsilon(1e-12));
  CHECK(engine->measurements()->totals().energy_lost == doctest::Approx(lost).epsilon(1e-12));
}

TEST_CASE("eq 5's sign: energy passed from particle 1 to particle 2 along +x is a positive flux") {
  // Elastic head-on: a (particle 1 of whichever label) stops, b takes its energy and sits at
  // larger x. Energy moved in +x: the collisional flux must be positive. The printed eq 5,
  // (ΔE1 − ΔE2) D k_x, would give a negative number.
  auto engine = pair(1.0, 1.0, 0.0);
  engine->run(1, 1000);
  Measurements& m = *engine->measurements();
  m.close_block(engine->state());
  double flux = 0.0;
  for (int s = 0; s < m.strip_count(); ++s)
    flux += m.blocks().back().strips.field(StripSums::collisional_flux)[s];
  // Σ (ΔE2 − ΔE1) D k_x = (½ v² − (−½ v²)) · 1 · 1 = v²
  CHECK(flux == doctest::Approx(1.0).epsilon(1e-12));
}
