// Uniform gravity along x, a motion component of the event loop (policies.hpp: UniformGravity):
// the parabola's face-crossing times, the exact strip integrals of a parabolic path, conservation
// of kinetic plus potential energy between specular walls, and the equilibrium between two thermal
// walls at the same temperature — uniform T and the hydrostatic (barometric) density profile.

#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "knudsen/common/error.hpp"
#include "knudsen/md/engine.hpp"
#include "knudsen/md/measurements.hpp"
#include "knudsen/md/policies.hpp"
#include "knudsen/md/run.hpp"
#include "knudsen/md/sphere_slab.hpp"
#include "md_helpers.hpp"
#include "scenes.hpp"

using namespace knudsen;
using namespace knudsen::md;
using namespace knudsen::md::testing;

TEST_CASE("gravity: a parabola's predicted crossing is its first contact with a face of its cell") {
  Random random;
  random.reseed(3);
  const double lo = 2.0, hi = 3.05;  // one cell
  for (double g : {-0.3, 0.7}) {
    const UniformGravity motion{g};
    for (int k = 0; k < 20000; ++k) {
      double x = random.uniform(lo, hi);
      double v = random.uniform(-2.0, 2.0) * (k % 3 == 0 ? 1e-3 : 1.0);
      if (k % 50 == 0) v = 0.0;
      if (k % 70 == 0) x = k % 140 == 0 ? lo : hi;  // starting on a face, as after a crossing
      bool up = false;
      const double tau = motion.parabola_face_delay(x, v, lo, hi, up);
      REQUIRE(std::isfinite(tau));
      REQUIRE(tau >= 0.0);
      const double at = x + v * tau + 0.5 * g * tau * tau;
      CHECK(std::abs(at - (up ? hi : lo)) < 1e-12);
      const double v_then = v + g * tau;
      if (std::abs(v_then) > 1e-9) CHECK((v_then > 0.0) == up);
      // no earlier contact: the centre stays inside the cell before τ
      bool inside = true;
      for (int m = 1; m < 64; ++m) {
        const double t = tau * m / 64.0;
        const double xm = x + v * t + 0.5 * g * t * t;
        inside = inside && xm > lo - 1e-12 && xm < hi + 1e-12;
      }
      CHECK(inside);
    }
  }
}

TEST_CASE("gravity: the strip integrals of a parabolic path are exact") {
  SceneText text;
  text.Lx = 12.0;
  text.walls = true;
  text.strips = 10;  // width 1.2 d
  text.gravity = -0.4;
  const Scene scene = text.scene();
  const Geometry geometry = make_geometry(scene.box, scene.walls, 0.0, scene.nu_bar);
  const Measurements arcs(scene, geometry, 1);
  SceneText straight_text = text;
  straight_text.gravity = 0.0;
  const Scene straight_scene = straight_text.scene();
  const Measurements segments(straight_scene, geometry, 1);
  const double g = scene.gravity, vt2 = 0.7;
  // (x0, vx0, duration): rising and turning inside a strip, rising across several strips and
  // falling back, falling from rest, a short arc near its apex
  for (auto [x0, vx0, duration] : {std::tuple{3.0, 0.2, 1.5}, std::tuple{1.1, 2.1, 9.0},
                                   std::tuple{9.7, 0.0, 6.0}, std::tuple{6.1, 0.01, 0.05}}) {
    StripSums exact;
    exact.reset(scene.strips);
    arcs.add_arc(exact, x0, vx0, vt2, duration);
    // the same path as many short straight pieces (the midpoint velocity of each): second order
    // in the piece length, so 2e5 pieces agree to about 1e-9 of the totals
    StripSums pieces;
    pieces.reset(scene.strips);
    const int n = 200000;
    const double h = duration / n;
    for (int k = 0; k < n; ++k) {
      const double t = k * h, vx = vx0 + g * (t + 0.5 * h);
      segments.add_segment(pieces, x0 + (vx0 + 0.5 * g * t) * t, vx, vt2 + vx * vx, h);
    }
    double total_time = 0.0, total_volume = 0.0;
    for (int f = 0; f < StripSums::field_count; ++f) {
      double scale = 0.0;
      for (int s = 0; s < scene.strips; ++s) scale = std::max(scale, std::abs(pieces.field(f)[s]));
      // a field the path does not touch (the collisions'), or one that cancels (the flux of an arc
      // symmetric about its apex) is compared absolutely
      scale = std::max(scale, 1e-6 * duration);
      for (int s = 0; s < scene.strips; ++s) {
        CHECK(exact.field(f)[s] == doctest::Approx(pieces.field(f)[s]).scale(scale).epsilon(1e-8));
      }
    }
    for (int s = 0; s < scene.strips; ++s) {
      total_time += exact.field(StripSums::centre_time)[s];
      total_volume += exact.field(StripSums::volume_time)[s];
    }
    CHECK(total_time == doctest::Approx(duration).epsilon(1e-14));
    CHECK(total_volume == doctest::Approx(sphere_volume * duration).epsilon(1e-14));
  }
}

TEST_CASE("gravity: a scene asks for it along x, between walls") {
  SceneText text;
  text.gravity = -0.1;
  try {
    (void)text.scene();  // periodic in x
    FAIL("expected an InputError");
  } catch (const InputError& error) {
    CHECK(std::string(error.what()).find("system.gravity") != std::string::npos);
  }
  text.walls = true;
  CHECK(text.scene().gravity == -0.1);
  CHECK(features_for(text.scene()).gravity);
}

namespace {
// A scene between specular walls with no measurements; `system` is the [system] table's body.
std::string between_specular_walls(const std::string& system) {
  return "[system]\n" + system + R"([walls]
x_low = { type = "specular" }
x_high = { type = "specular" }
[run]
equilibrate = 0
collect = 10
[measure]
quantities = []
)";
}

}  // namespace

TEST_CASE("gravity: between specular walls an elastic gas keeps its energy, no pair overlaps") {
  const Scene scene =
      parse_scene(between_specular_walls(
                      "L_over_d = [20.0, 8.0, 8.0]\nnu_bar = 0.1\nseed = 5\ngravity = -0.2\n"),
                  "gravity.toml");
  auto engine = make_engine(scene);
  CHECK(engine->features().gravity);
  const double start = total_energy(engine->state());
  engine->run(1'000'000, ~std::uint64_t{0});
  const EngineState& s = engine->state();
  CHECK(s.counters.pair_collisions == 1'000'000);
  CHECK(s.counters.wall_hits > 10'000);
  CHECK(std::abs(total_energy(s) - start) / start < 1e-10);
  CHECK(closest_pair(s) > 1.0 - 1e-9);
  double lowest = 1e300, highest = -1e300, x_sum = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double x = s.position_at(i, s.now).x;
    lowest = std::min(lowest, x);
    highest = std::max(highest, x);
    x_sum += x;
  }
  CHECK(lowest >= 0.5 - 1e-9);
  CHECK(highest <= scene.box.x - 0.5 + 1e-9);
  // and it has settled: the centre of mass well below the middle of the box (it started there)
  CHECK(x_sum / static_cast<double>(s.size()) < 0.45 * scene.box.x);
}

TEST_CASE(
    "gravity: between two walls at one temperature, T is uniform and the density barometric") {
  // An elastic gas between thermal walls at the same T is in equilibrium (each wall emits the
  // flux of a Maxwellian at its T), so in gravity it is isothermal with the density of
  // hydrostatic balance dP/dx = n g. In the local-density approximation, with the
  // Carnahan–Starling excess chemical potential βμ_ex(ν) = (8ν − 9ν² + 3ν³)/(1 − ν)³, that is
  // ln n + βμ_ex(ν) − g x / T = constant. It ignores the structure within a few d of a wall
  // (the two strips next to each wall are left out) and the density gradient's own (square
  // gradient) correction, of order ν (g d / T)² ≈ 2e-4 here, well below the statistical error
  // (about 3e-3 per strip). Leaving out βμ_ex would shift the levels by 0.5 across the box.
  SceneText text;
  text.Lx = 24.0;
  text.Ly = text.Lz = 16.0;
  text.nu_bar = 0.03;  // N = 352
  text.walls = true;
  text.T_low = text.T_high = 1.0;
  text.gravity = -0.08;  // g L_x / T ≈ 1.9: the density falls by a factor of about 7
  text.strips = 20;      // width 1.2 d
  text.equilibrate = 400.0;
  text.collect = 8000.0;
  text.quantities = R"(["nu", "T", "q"])";
  text.blocks = 32;
  Run run(text.scene());
  const RunResults r = run_to_end(run);
  const StripProfiles& strips = r.strips;
  const ProfileColumn& T = *strips.find("T");
  const ProfileColumn& n = *strips.find("n");
  const ProfileColumn& q = *strips.find("q");
  const double L3 = text.Lx * text.Lx * text.Lx;
  std::vector<double> level, level_se;
  for (std::size_t s : strips.reported()) {
    CHECK(std::abs(T.value[s] - 1.0) < 4.0 * T.error[s]);
    CHECK(std::abs(q.value[s]) < 4.0 * q.error[s]);
    if (s < 2 || s + 2 >= strips.x.size()) continue;
    const double density = n.value[s] / L3, nu = density * sphere_volume;
    const double excess = (8.0 * nu - 9.0 * nu * nu + 3.0 * nu * nu * nu) / std::pow(1.0 - nu, 3);
    // d βμ_ex / d ln n, for the error of the level from the error of n
    const double slope = (8.0 * nu - 2.0 * nu * nu) / std::pow(1.0 - nu, 4);
    level.push_back(std::log(density) + excess - text.gravity * strips.x[s] * text.Lx);
    level_se.push_back((1.0 + slope) * n.error[s] / n.value[s]);
  }
  REQUIRE(level.size() >= 12);
  double sum = 0.0, weights = 0.0;
  for (std::size_t k = 0; k < level.size(); ++k) {
    sum += level[k] / (level_se[k] * level_se[k]);
    weights += 1.0 / (level_se[k] * level_se[k]);
  }
  const double mean = sum / weights;
  for (std::size_t k = 0; k < level.size(); ++k) {
    INFO("strip ", k + 3, ": level ", level[k], " mean ", mean, " se ", level_se[k]);
    CHECK(std::abs(level[k] - mean) < 4.0 * level_se[k]);
  }
  // The global time averages, whose running sums integrate K and Σ x along the parabolas: the
  // mean T is the walls' T, and the centre of mass is that of the strip densities (each strip's
  // own centroid lies within κ w²/12 ≈ 0.01 d of its centre, κ = |g|/T, w = 1.2 d).
  CHECK(std::abs(r.T_mean->value - 1.0) < 4.0 * r.T_mean->error);
  double count = 0.0, moment = 0.0;  // ∫ n_s dt over every strip, from the raw blocks
  for (const Block& block : run.engine().measurements()->blocks()) {
    for (std::size_t s = 0; s < strips.x.size(); ++s) {
      const double centre_time = block.strips.field(StripSums::centre_time)[s];
      count += centre_time;
      moment += centre_time * strips.x[s];
    }
  }
  INFO("x_cm ", r.x_cm->value, " +- ", r.x_cm->error, ", from the strips ", moment / count);
  CHECK(std::abs(r.x_cm->value - moment / count) < 4.0 * r.x_cm->error + 0.01 / text.Lx);
  // the density really falls between the first and last strips used, 18 d apart: by e^{1.44} = 4.2
  // in an ideal gas, less where the excluded volume pushes the denser gas up (3.1 measured)
  const std::size_t first = 2, last = strips.x.size() - 3;
  CHECK(n.value[first] / n.value[last] > 2.5);
}

TEST_CASE("gravity: a vibrated bed's energy bookkeeping closes exactly") {
  // An inelastic gas on a sawtooth (vibrating) floor under gravity, below a specular lid: the
  // kinetic plus potential energy changes only by what the floor gives and the collisions take,
  // so E(end) − E(start) = injected − dissipated, to round-off.
  const std::string text = R"([system]
L_over_d = [30.0, 10.0, 10.0]
nu_bar = 0.05
e = 0.8
seed = 9
gravity = -0.5
[walls]
x_low = { type = "sawtooth", U = 1.0 }
x_high = { type = "specular" }
[run]
equilibrate = 200
collect = 400
[measure]
quantities = ["nu", "T", "q", "gamma"]
blocks = 16
)";
  Run run(parse_scene(text, "bed.toml"));
  const double start = total_energy(run.engine().state());
  const RunResults r = run_to_end(run);
  const GlobalTotals& totals = run.engine().measurements()->totals();
  const double injected = totals.wall_energy[0] + totals.wall_energy[1];
  CHECK(totals.wall_energy[1] == 0.0);  // the lid does no work
  CHECK(injected > 0.0);
  CHECK(totals.energy_lost > 0.0);
  const double change = total_energy(run.engine().state()) - start;
  CHECK(std::abs(change - (injected - totals.energy_lost)) < 1e-9 * injected);
  // a steady bed: most of the injected energy is dissipated
  CHECK(totals.energy_lost > 0.8 * injected);
  CHECK(r.T_mean->value > 0.0);
}

TEST_CASE(
    "gravity: a particle at rest on a wall it is pressed against stops the run with a message") {
  // At rest exactly on the floor, its next wall contact is always now: events without time. The
  // run must say so, not hang.
  Run run(
      parse_scene(between_specular_walls("L_over_d = [10.0, 10.0, 10.0]\nN = 2\ngravity = -1.0\n"),
                  "rest.toml"));
  EngineState& state = run.engine().state();
  state.particles[0].position = {0.5, 5.0, 5.0};
  state.particles[0].velocity = {0.0, 0.0, 0.0};
  state.particles[1].position = {9.0, 2.0, 2.0};
  state.particles[1].velocity = {0.0, 0.3, 0.0};
  assign_cells(state);
  run.engine().predict_all();
  try {
    run_to_end(run);
    FAIL("expected a SolverError");
  } catch (const SolverError& error) {
    CHECK(std::string(error.what()).find("the run has stalled") != std::string::npos);
    CHECK(std::string(error.what()).find("rest.toml") != std::string::npos);
  }
}
