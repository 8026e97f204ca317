// The elastic periodic box: energy conservation, the equation of state, the collision-rate
// identity, overlaps in a long dense run, and bit-identical reproducibility.

#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "knudsen/md/engine.hpp"
#include "knudsen/md/run.hpp"
#include "md_helpers.hpp"
#include "scenes.hpp"

using namespace knudsen::md;
using namespace knudsen::md::testing;

TEST_CASE("elastic box: total energy conserved to 1e-10 over 1e6 collisions") {
  SceneText text;
  text.Lx = text.Ly = text.Lz = 20.0;
  text.nu_bar = 0.1;  // N = 1528
  text.quantities = "[]";
  const Scene scene = text.scene();
  auto engine = make_engine(scene);
  const double before = engine->state().kinetic_energy();
  engine->run(1000000, ~std::uint64_t{0});
  const double after = engine->state().kinetic_energy();
  MESSAGE("relative energy change over 1e6 collisions: ", std::abs(after - before) / before);
  CHECK(std::abs(after - before) / before < 1e-10);
  CHECK(engine->state().counters.pair_collisions == 1000000);
}

// Z = P/(nT) from the collisional virial against the accurate hard-sphere equation of state
// (Kolafa, Labík & Malijevský, PCCP 6, 2335 (2004); Clisby & McCoy virial series): Z = 1.52165 at
// ν = 0.10 and 1.90505 at ν = 0.15. N ≈ 3000–4500 (finite-size shifts are O(1/N) ≈ 3e-4, ten
// times below the tolerance); 1.2e6 collisions give a standard error of about 0.04% in Z, so the
// issue's 0.3% is some eight standard errors. The collision rate must satisfy the exact identity
// ω = 6 (Z − 1) √T / (d √π) within 4 standard errors of the residual (jackknife over blocks,
// which accounts for the correlation of ω and Z).
TEST_CASE("elastic box: Z within 0.3% of the accurate EOS, and the collision-rate identity") {
  for (auto [nu, reference] : {std::pair{0.10, 1.52165}, std::pair{0.15, 1.90505}}) {
    SceneText text;
    text.Lx = text.Ly = text.Lz = 25.0;
    text.nu_bar = nu;
    text.equilibrate = 100.0;
    text.collect = nu < 0.12 ? 800.0 : 550.0;  // 1.2e6 collisions
    text.quantities = R"(["Z"])";
    text.seed = 3;
    Run run(text.scene());
    const RunResults r = run_to_end(run);
    REQUIRE(r.Z);
    const double Lx = text.Lx;
    MESSAGE("nu = ", nu, ": Z = ", r.Z->value, " +- ", r.Z->error, " (reference ", reference, ", ",
            (r.Z->value - reference) / r.Z->error, " standard errors); collision rate ",
            r.collision_rate->value / Lx, " per unit time (d = T = 1)");
    CHECK(r.Z->error < 0.001 * reference);  // the test can resolve 0.3%
    CHECK(std::abs(r.Z->value - reference) < 0.003 * reference);
    const Estimate identity = *r.collision_rate_identity_residual;
    MESSAGE("  omega - 6 (Z - 1) sqrt(T/pi)/d = ", identity.value / Lx, " +- ",
            identity.error / Lx);
    CHECK(std::abs(identity.value) < 4.0 * identity.error);
    CHECK(*r.energy_drift_rel < 1e-10);
  }
}

// A dense elastic run: after 1e7 collisions at ν̄ = 0.4 no pair overlaps by more than 1e-9 d.
TEST_CASE("elastic box: 1e7 collisions at nu = 0.4 leave no overlap above 1e-9 d") {
  SceneText text;
  text.Lx = text.Ly = text.Lz = 14.0;
  text.nu_bar = 0.4;  // N = 2096
  text.quantities = "[]";
  const Scene scene = text.scene();
  auto engine = make_engine(scene);
  double closest = closest_pair(engine->state());
  for (int part = 1; part <= 4; ++part) {
    engine->run(2500000 * static_cast<std::uint64_t>(part), ~std::uint64_t{0});
    closest = std::min(closest, closest_pair(engine->state()));
  }
  MESSAGE("closest pair over 1e7 collisions at nu = 0.4: 1 - ", 1.0 - closest,
          " d; collisions made ", engine->state().counters.pair_collisions);
  CHECK(closest > 1.0 - 1e-9);
  CHECK(engine->state().counters.pair_collisions == 10000000);
}

TEST_CASE(
    "reproducible: the same scene and seed give bit-identical states; another seed does not") {
  SceneText text;
  text.walls = true;
  text.e = 0.95;
  text.nu_bar = 0.08;
  text.quantities = R"(["nu", "T", "q", "gamma", "Z"])";
  auto a = make_engine(text.scene());
  auto b = make_engine(text.scene());
  a->run(300000, ~std::uint64_t{0});
  b->run(300000, ~std::uint64_t{0});
  CHECK(same_particles(a->state(), b->state()));
  CHECK(a->state().time() == b->state().time());
  text.seed = 2;
  auto c = make_engine(text.scene());
  c->run(300000, ~std::uint64_t{0});
  CHECK_FALSE(same_particles(a->state(), c->state()));
}
