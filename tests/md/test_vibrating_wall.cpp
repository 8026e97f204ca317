// The vibrating wall (vibrating_wall.cpp) and the boundary component for walls that move
// (moving_wall.hpp): the contact search against brute force, bouncing balls against an independent
// integrator, a vibrated bed that never enters its floor and whose energy bookkeeping closes, the
// steady state's energy balance, and the scene's checks.

#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "knudsen/common/error.hpp"
#include "knudsen/md/engine.hpp"
#include "knudsen/md/moving_wall.hpp"
#include "knudsen/md/pair_collision.hpp"
#include "knudsen/md/run.hpp"
#include "knudsen/md/wall_law.hpp"
#include "md_helpers.hpp"

using namespace knudsen;
using namespace knudsen::md;
using namespace knudsen::md::testing;

namespace {

std::unique_ptr<WallLaw> plate(double A, double omega, double phase = 0.0) {
  WallSpec spec;
  spec.type = "vibrating";
  spec.parameters = {{"A", A}, {"omega", omega}, {"phase", phase}};
  spec.where = "test: walls.x_low";
  return make_wall_law(spec, 1.0);
}

// The gap between a centre on u(τ) = u0 + w0 τ + ½ a τ² and the plate's contact plane.
double gap(const WallLaw& wall, double T0, double u0, double w0, double a, double tau) {
  return u0 + (w0 + 0.5 * a * tau) * tau - wall.surface_at(T0 + tau).displacement;
}

// The first τ in (0, horizon] with a negative gap, by steps of h and bisection: independent of
// the conservative advancement under test (it can miss a dip shorter than h, which the caller
// allows for).
double brute_force_contact(const WallLaw& wall, double T0, double u0, double w0, double a,
                           double horizon, double h) {
  for (double t = h; t <= horizon + h; t += h) {
    if (gap(wall, T0, u0, w0, a, t) <= 0.0) {
      double lo = t - h, hi = t;
      for (int k = 0; k < 200 && hi - lo > 1e-15; ++k) {
        const double mid = 0.5 * (lo + hi);
        (gap(wall, T0, u0, w0, a, mid) <= 0.0 ? hi : lo) = mid;
      }
      return hi <= horizon ? hi : never;
    }
  }
  return never;
}

std::string scene_with_walls(const std::string& system, const std::string& low,
                             const std::string& high, const std::string& rest) {
  return "[system]\n" + system + "[walls]\nx_low = " + low + "\nx_high = " + high + "\n" + rest;
}

// A bed under gravity g = −1 on the floor `floor` below a specular lid, with the strip
// measurements.
std::string bed(const std::string& system, const std::string& floor, double equilibrate,
                double collect) {
  return scene_with_walls(
      system + "gravity = -1.0\n", floor, "{ type = \"specular\" }",
      fmt::format("[run]\nequilibrate = {}\ncollect = {}\n[measure]\n"
                  "quantities = [\"nu\", \"T\", \"q\", \"gamma\"]\nblocks = 16\n",
                  equilibrate, collect));
}

}  // namespace

TEST_CASE("vibrating wall: the contact search finds the first contact, as brute force does") {
  // Random plates, centres and accelerations; brute force steps by h = 1e-4 (a dip below the
  // contact plane shorter than that can escape it, but never the search: then the search's
  // contact must be a real one, earlier).
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  int contacts = 0, nevers = 0, grazes = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const double A = 0.05 + 1.5 * uniform(random), omega = 0.5 + 6.0 * uniform(random);
    const auto wall = plate(A, omega, 6.283 * uniform(random));
    const double T0 = 50.0 * uniform(random);
    const double a = trial % 3 == 0 ? 0.0 : (trial % 3 == 1 ? -1.0 : 0.3) * 2.0 * uniform(random);
    const double u0 = wall->surface_at(T0).displacement + 3.0 * uniform(random) * A + 1e-9;
    const double w0 = -3.0 + 6.0 * uniform(random);
    const double horizon = 4.0 * uniform(random);
    const double got = surface_contact_delay(*wall, T0, u0, w0, a, horizon);
    const double expected = brute_force_contact(*wall, T0, u0, w0, a, horizon, 1e-4);
    if (expected == never && got == never) {
      ++nevers;
      continue;
    }
    REQUIRE(got <= horizon);
    // a contact: touching (to 1e-12 d) and closing
    CHECK(std::abs(gap(*wall, T0, u0, w0, a, got)) < 1e-11);
    const double closing = w0 + a * got - wall->surface_at(T0 + got).rate;
    CHECK(closing < 0.0);
    if (got < expected - 1e-9) {
      ++grazes;  // a dip brute force stepped over: it must be short and shallow
      CHECK(gap(*wall, T0, u0, w0, a, got + 1e-4) > -1e-6);
    } else {
      CHECK(std::abs(got - expected) < 1e-9);
      ++contacts;
    }
  }
  // beyond the plate's reach, at rest along x with nothing pulling it back: never, at once
  const auto wall = plate(0.5, 2.0);
  CHECK(surface_contact_delay(*wall, 3.0, 2.5, 0.0, 0.0, never) == never);
  CHECK(surface_contact_delay(*wall, 3.0, 2.5, 0.1, 0.0, never) == never);
  CHECK(surface_contact_delay(*wall, 3.0, 2.5, 0.1, 0.5, never) == never);
  CHECK(contacts > 1000);
  CHECK(nevers > 100);
  CHECK(grazes < 30);
}

TEST_CASE("vibrating wall: bouncing balls follow an independent integrator") {
  // Two particles moving only along x (never near each other in y, z) under gravity, between a
  // vibrating floor and a specular lid: each is a bouncing ball. A reference integrator that
  // finds the floor by stepping and bisection, and the lid from the parabola, must give the same
  // hit times and velocities.
  const double A = 0.5, omega = 2.0, g = -1.0, L = 12.0;  // Γ = A ω² / |g| = 2
  const Scene scene = parse_scene(
      scene_with_walls("L_over_d = [12.0, 10.0, 10.0]\nN = 2\ngravity = -1.0\n",
                       "{ type = \"vibrating\", A = 0.5, omega = 2.0 }", "{ type = \"specular\" }",
                       "[run]\nequilibrate = 0\ncollect = 10\n[measure]\nquantities = []\n"),
      "balls.toml");
  auto engine = make_engine(scene);
  EngineState& state = engine->state();
  state.particles[0].position = {3.0, 2.0, 2.0};
  state.particles[0].velocity = {0.5, 0.0, 0.0};
  state.particles[1].position = {6.0, 7.0, 7.0};
  state.particles[1].velocity = {-0.3, 0.0, 0.0};
  assign_cells(state);
  engine->predict_all();
  const auto wall = plate(A, omega);

  struct Hit {
    double time, velocity;
  };
  std::vector<Hit> seen[2];
  for (int event = 0; event < 200000 && (seen[0].size() < 12 || seen[1].size() < 12); ++event) {
    const std::uint32_t before[2] = {state.particles[0].collisions, state.particles[1].collisions};
    engine->run(~std::uint64_t{0}, 1);
    for (std::size_t k = 0; k < 2; ++k) {  // a wall hit counts as a change of course
      if (state.particles[k].collisions != before[k]) {
        seen[k].push_back({state.now, state.particles[k].velocity.x});
      }
    }
  }
  CHECK(state.counters.pair_collisions == 0);
  for (std::size_t k = 0; k < 2; ++k) {
    REQUIRE(seen[k].size() >= 12);
    double t = 0.0, x = k == 0 ? 3.0 : 6.0, v = k == 0 ? 0.5 : -0.3;
    for (std::size_t hit = 0; hit < 12; ++hit) {
      // the lid: x = L − 1/2 on the way up, if the parabola gets there
      double lid = never;
      const double climb = L - 0.5 - x, reach = v * v + 2.0 * g * climb;
      if (v > 0.0 && reach >= 0.0) lid = 2.0 * climb / (v + std::sqrt(reach));
      // the floor, after leaving it (the first step is past the contact just made)
      const double floor = brute_force_contact(*wall, t, x - 0.5, v, g, 1e3, 1e-4);
      const double delay = std::min(lid, floor);
      REQUIRE(delay < never);
      x += (v + 0.5 * g * delay) * delay;
      v += g * delay;
      t += delay;
      v = delay == lid ? -v : 2.0 * wall->surface_at(t).rate - v;
      CAPTURE(k);
      CAPTURE(hit);
      // Both find contacts to about 1e-12 d (times to about 1e-12 / |closing speed|), and each
      // bounce can amplify a difference by a few (about 2Γ at most): 1e-9 after twelve bounces
      // leaves room for that (measured: at most 3e-12).
      CHECK(std::abs(seen[k][hit].time - t) < 1e-9);
      CHECK(std::abs(seen[k][hit].velocity - v) < 1e-9);
    }
  }
}

TEST_CASE(
    "vibrating wall: a vibrated bed never enters its floor, and its energy bookkeeping closes") {
  // An inelastic gas under gravity on a vibrating floor below a specular lid. At every event no
  // centre is below the floor's contact plane (beyond round-off), and the kinetic plus potential
  // energy changes only by what the floor gives and the collisions take.
  Run run(parse_scene(bed("L_over_d = [24.0, 10.0, 10.0]\nnu_bar = 0.08\ne = 0.8\nseed = 3\n",
                          "{ type = \"vibrating\", A = 0.7, omega = 2.5, phase = 1.0 }", 100, 300),
                      "bed.toml"));
  const EngineState& state = run.engine().state();
  const auto wall = plate(0.7, 2.5, 1.0);
  const double start = total_energy(state);
  double deepest = 0.0;
  while (!run.finished()) {
    run.advance(1);
    if (state.counters.events % 7 != 0) continue;  // every seventh event: enough to see a leak
    for (std::size_t i = 0; i < state.size(); ++i) {
      if (state.schedule[i].cell[0] != 0) continue;  // only the edge cell can reach the floor
      const double x = state.position_at(i, state.now).x;
      deepest = std::min(deepest, x - 0.5 - wall->surface_at(state.time()).displacement);
    }
  }
  CHECK(deepest > -1e-9);
  const RunResults r = run.results(1.0);
  const GlobalTotals& totals = run.engine().measurements()->totals();
  const double injected = totals.wall_energy[0] + totals.wall_energy[1];
  CHECK(totals.wall_energy[1] == 0.0);  // the lid does no work
  CHECK(injected > 0.0);
  CHECK(totals.energy_lost > 0.0);
  const double change = total_energy(state) - start;
  CHECK(std::abs(change - (injected - totals.energy_lost)) < 1e-9 * injected);
  CHECK(r.T_mean->value > 0.0);
}

TEST_CASE(
    "vibrating wall: in the steady state the floor's power is what the collisions dissipate") {
  // Energy balance of the whole bed (eq 18 integrated over x): the heat flux the vibrating floor
  // drives in equals the total dissipation rate, within their standard errors.
  Run run(parse_scene(bed("L_over_d = [30.0, 12.0, 12.0]\nnu_bar = 0.05\ne = 0.9\nseed = 11\n",
                          "{ type = \"vibrating\", A = 1.0, omega = 2.0 }", 800, 1600),
                      "bed.toml"));
  const RunResults r = run_to_end(run);
  REQUIRE(r.heat_flux_wall_low);
  REQUIRE(r.dissipation_rate);
  const double flux = r.heat_flux_wall_low->value, dissipation = r.dissipation_rate->value;
  const double se = std::hypot(r.heat_flux_wall_low->error, r.dissipation_rate->error);
  CAPTURE(flux);
  CAPTURE(dissipation);
  CAPTURE(se);
  CHECK(flux > 0.0);
  CHECK(std::abs(flux - dissipation) < 4.0 * se);
  CHECK(se < 0.05 * dissipation);  // a test that can fail
}

TEST_CASE("vibrating wall: the scene checks its parameters and the room it leaves") {
  const auto scene_text = [](const std::string& low, double Lx) {
    return scene_with_walls(fmt::format("L_over_d = [{}, 10.0, 10.0]\nN = 10\n", Lx), low,
                            "{ type = \"specular\" }",
                            "[run]\nequilibrate = 0\ncollect = 10\n[measure]\nquantities = []\n");
  };
  const auto refused = [&](const std::string& low, double Lx, const std::string& key) {
    try {
      parse_scene(scene_text(low, Lx), "v.toml");
      FAIL("expected an InputError");
    } catch (const InputError& error) {
      CAPTURE(error.what());
      CHECK(std::string(error.what()).find(key) != std::string::npos);
    }
  };
  refused("{ type = \"vibrating\", omega = 2.0 }", 20.0, "walls.x_low.A");
  refused("{ type = \"vibrating\", A = 0.0, omega = 2.0 }", 20.0, "walls.x_low.A");
  refused("{ type = \"vibrating\", A = 1.0, omega = -2.0 }", 20.0, "walls.x_low.omega");
  refused("{ type = \"vibrating\", A = 1.0 }", 20.0, "walls.x_low.omega");
  refused("{ type = \"vibrating\", A = 1.0, omega = 2.0, f = 3.0 }", 20.0, "walls.x_low.f");
  refused("{ type = \"vibrating\", A = 4.0, omega = 2.0 }", 12.0, "walls.x_low");  // 8 + 5 > 12
  // It fits: the particles start beyond the plate's reach, the edge cell spans the sweep.
  const Scene scene =
      parse_scene(scene_text("{ type = \"vibrating\", A = 4.0, omega = 2.0 }", 14.0), "v.toml");
  CHECK(scene.wall_reach[0] == 8.0);
  CHECK(scene.wall_reach[1] == 0.0);
  auto engine = make_engine(scene);
  const EngineState& state = engine->state();
  CHECK(state.geometry.faces[0][1] > 0.5 + 8.0);
  CHECK(state.geometry.cells[0] >= 3);
  for (std::size_t i = 0; i < state.size(); ++i) CHECK(state.particles[i].position.x > 8.5);
}
