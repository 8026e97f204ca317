// The change-point detector on synthetic profiles with a known truth: the coverage of its 95%
// intervals, the bias of its edges, the calibration of its one-standard-deviation uncertainty,
// its false-layer rate, and the coverage of the decay length's interval (docs/knudsen-layer.md
// quotes these). The synthetic profiles are MD-like: a theory's solution (ν, T) on the 28
// reported strips of 30, with the measured q chosen so that the theory's heat-flux error is a
// planted plateau plus planted departures, and noise at the standard errors of the paper's MD
// runs put on q, T and ν — so that the error reaches the detector through the same q/T/ν → E
// path (the differences dT/dx, dν/dx, the division by q) as real data.
//
// Tolerances from the binomial spread of the draws: 200 profiles give 400 intervals (two walls);
// at a true coverage of 95% their share has a standard deviation of √(0.95·0.05/400) = 1.1%, so
// the window 90–98% is 4.5 and 2.7 standard deviations wide. A layer is reported at a
// wall when p < 0.01, so a profile without layers shows one at either wall with probability about
// 2%: in 200 profiles 4 ± 2, against the bound of 5% (10 profiles).
#include <algorithm>
#include <cmath>
#include <random>

#include <doctest/doctest.h>

#include "knudsen/bvp/conduction.hpp"
#include "knudsen/common/csv.hpp"
#include "knudsen/compare/change_point.hpp"
#include "knudsen/compare/knudsen_layer.hpp"

using namespace knudsen;
using namespace knudsen::compare;

namespace {

constexpr double strip = 1.0 / 30.0;

// A departure of the model's shape, A ((ℓ − s)/(ℓ − s₀))² for s < ℓ, or an exponential excess
// B e^{−(s − s₀)/δ}; s₀ = 0.05 the point nearest the wall. The edge of the first is ℓ by
// definition (the model's change point); the second has no edge, only a decay length.
struct Planted {
  enum class Shape { onset, exponential };
  Shape shape = Shape::onset;
  double edge_or_decay;  // ℓ or δ
  double at_nearest;     // A or B, percentage points
  double power = 2.0;    // of the onset
  double at(double s) const {
    if (shape == Shape::exponential) return at_nearest * std::exp(-(s - 0.05) / edge_or_decay);
    const double l = edge_or_decay;
    return s >= l ? 0.0 : at_nearest * std::pow((l - s) / (l - 0.05), power);
  }
};

// An MD-like system: ν and T from a BVP solution on the strip centres, and relative standard
// errors of q, T, ν at the levels of a paper-length `knudsen md` run of that figure.
struct System {
  std::string theory;
  double restitution;
  Profile base;  // x, ν, T and the theory's own q
  double q_relative_se, T_relative_se, nu_relative_se;
  std::unique_ptr<theory::Closure> closure() const {
    return theory::make_closure(theory, {.restitution = restitution, .diameter = 1.0 / 35.0});
  }
};

// Fig. 2: e = 1, ν̄ = 0.05, T_H/T_C = 2 (the Jenkins solution, examples/profiles); standard errors
// of out/md/fig2 at 100,000 collisions per particle: 0.13% of q, 0.045% of T, 0.03% of ν.
System fig2() {
  return {"jenkins",
          1.0,
          profile_from_table(
              read_csv(KNUDSEN_SOURCE_DIR "/examples/profiles/sample-jenkins-e1-ratio2.csv")),
          0.0013,
          0.00045,
          0.0003};
}

// Fig. 8a: e = 0.99, ν̄ = 0.15, T_H/T_C = 1 (Garzó–Dufty's solution): q changes sign at the
// centre, where the percentage error is undefined and the detector leaves points out. Standard
// errors of out/md/fig8a at 10,000 collisions per particle: 0.26% of the largest |q|, 0.16% of
// T, 0.085% of ν.
System fig8a() {
  conduction::Parameters parameters;
  parameters.theory = "garzo-dufty";
  parameters.nu_bar = 0.15;
  parameters.restitution = 0.99;
  parameters.temperature_ratio = 1.0;
  bvp::SolverOptions options;
  options.tolerance = 1e-9;
  const conduction::Result solved = conduction::solve(parameters, options);
  const conduction::ConductionProblem problem(parameters);
  Profile p;
  p.q = std::vector<double>{};
  for (int k = 1; k <= 28; ++k) {
    const double x = (k + 0.5) / 30.0;
    const conduction::State s = conduction::state_at(problem, solved.solution, x);
    p.x.push_back(x);
    p.nu.push_back(s.nu);
    p.T.push_back(s.T);
    p.q->push_back(s.q);
  }
  return {"garzo-dufty", 0.99, p, 0.0026, 0.0016, 0.00085};
}

struct Scenario {
  double plateau_centre = 0.0;  // percent, at x = 1/2
  double plateau_slope = 0.0;   // percentage points per L
  std::optional<Planted> cold, hot;
};

// The model fitted to out/md/fig2 (Jenkins, 100,000 collisions per particle): the plateau −1.4% at
// the centre, 2.6 per L; 24 percentage points at the cold wall's nearest point with the edge at
// 0.222, 32 at the hot wall's with the edge at 0.279.
Scenario fig2_layers() {
  return {-1.4, 2.6, Planted{Planted::Shape::onset, 0.222, 24.0},
          Planted{Planted::Shape::onset, 0.279, 32.0}};
}

// The model fitted to out/md/fig8a (Garzó–Dufty, 10,000 collisions per particle): the plateau
// −8.2% at the centre, 0.3 per L; 21 percentage points at the cold wall's nearest point with the
// edge at 0.240, 22 at the hot wall's with the edge at 0.203.
Scenario fig8a_layers() {
  return {-8.2, 0.3, Planted{Planted::Shape::onset, 0.240, 21.0},
          Planted{Planted::Shape::onset, 0.203, 22.0}};
}

// A plateau alone.
Scenario no_layer() {
  return {-3.0, 4.0, std::nullopt, std::nullopt};
}

// An excess that never vanishes, B e^{−(s − s₀)/δ}, at Fig. 2's sizes (the decay lengths fitted to
// out/md/fig2: 0.061 L at both walls). The change point has no truth here; the decay length does.
Scenario fig2_excess() {
  return {-1.4, 2.6, Planted{Planted::Shape::exponential, 0.061, 25.0},
          Planted{Planted::Shape::exponential, 0.061, 40.0}};
}

// The noise-free profile: q = q_theory/(1 + E/100), E the planted error; with standard errors.
Profile planted_profile(const System& system, const Scenario& sc) {
  Profile p = system.base;
  const TheoryFlux flux = theory_heat_flux(*system.closure(), p);
  const std::size_t n = p.x.size();
  p.q_se = p.T_se = p.nu_se = std::vector<double>(n);
  double q_largest = 0.0;
  for (std::size_t i = 0; i < n; ++i) q_largest = std::max(q_largest, std::abs(flux.q_theory[i]));
  for (std::size_t i = 0; i < n; ++i) {
    double error = sc.plateau_centre + sc.plateau_slope * (p.x[i] - 0.5);
    if (sc.cold) error += sc.cold->at(p.x[i]);
    if (sc.hot) error += sc.hot->at(1.0 - p.x[i]);
    (*p.q)[i] = flux.q_theory[i] / (1.0 + error / 100.0);
    // The MD's q_se is nearly uniform across the strips (the heat flux's noise does not shrink
    // with it): a share of the largest |q|.
    (*p.q_se)[i] = system.q_relative_se * q_largest;
    (*p.T_se)[i] = system.T_relative_se * p.T[i];
    (*p.nu_se)[i] = system.nu_relative_se * p.nu[i];
  }
  return p;
}

Profile noisy(const Profile& clean, std::mt19937_64& random) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Profile p = clean;
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    (*p.q)[i] += (*clean.q_se)[i] * normal(random);
    p.T[i] += (*clean.T_se)[i] * normal(random);
    p.nu[i] += (*clean.nu_se)[i] * normal(random);
  }
  return p;
}

bool inside(const Interval& i, double value) {
  return (!i.low || *i.low <= value) && (!i.high || value <= *i.high);
}

struct Tally {
  int profiles = 0;
  int with_layer = 0;  // profiles with a layer reported at a wall that has none planted
  int edges = 0, missed = 0, covered = 0, within_sd = 0;
  int bounded = 0;  // edges whose one-sd interval is bounded
  double bounded_sum2 = 0.0;
  double sum = 0.0, sum2 = 0.0, sum_sd = 0.0;
  int decay_lengths = 0, decay_covered = 0;
  double mean() const { return sum / edges; }
  double rms() const { return std::sqrt(sum2 / edges); }
  double coverage() const { return double(covered) / edges; }
};

Tally run(const System& system, const Scenario& sc, int draws, std::uint64_t seed,
          const LayerSettings& settings = {}) {
  const auto closure = system.closure();
  const Profile clean = planted_profile(system, sc);
  std::mt19937_64 random(seed);
  Tally t;
  for (int k = 0; k < draws; ++k) {
    const LayerReport r = analyse_knudsen_layers(*closure, noisy(clean, random), settings);
    ++t.profiles;
    const Edge* edges[2] = {&r.cold.error_edge, &r.hot.error_edge};
    const std::optional<Planted>* planted[2] = {&sc.cold, &sc.hot};
    bool false_layer = false;
    for (int w = 0; w < 2; ++w) {
      const Edge& e = *edges[w];
      if (!*planted[w]) {
        false_layer = false_layer || e.distance.has_value();
        continue;
      }
      const Planted& truth = **planted[w];
      if (!e.distance) {
        ++t.missed;
        continue;
      }
      if (truth.shape == Planted::Shape::exponential) {
        ++t.decay_lengths;
        if (e.decay_length_interval && inside(*e.decay_length_interval, truth.edge_or_decay))
          ++t.decay_covered;
        continue;
      }
      ++t.edges;
      const double miss = *e.distance - truth.edge_or_decay;
      t.sum += miss;
      t.sum2 += miss * miss;
      if (std::isfinite(e.uncertainty)) {  // NaN: the data do not bound the edge (see interval)
        t.sum_sd += e.uncertainty;
        t.bounded_sum2 += miss * miss;
        ++t.bounded;
      }
      if (inside(*e.interval, truth.edge_or_decay)) ++t.covered;
      if (std::abs(miss) <= e.uncertainty) ++t.within_sd;
    }
    if (false_layer) ++t.with_layer;
  }
  MESSAGE("profiles ", t.profiles, ", edges ", t.edges, " (missed ", t.missed, "), 95% coverage ",
          t.covered, ", within one sd ", t.within_sd, ", bias ", t.edges ? t.mean() : 0.0,
          ", rms miss ", t.edges ? t.rms() : 0.0, ", bounded ", t.bounded, " with rms miss ",
          t.bounded ? std::sqrt(t.bounded_sum2 / t.bounded) : 0.0, " and mean sd ",
          t.bounded ? t.sum_sd / t.bounded : 0.0, ", profiles with a false layer ", t.with_layer,
          ", decay lengths covered ", t.decay_covered, " of ", t.decay_lengths);
  return t;
}

// The checks on one planted-layer scenario with layers at both walls.
void check_edges(const Tally& t) {
  CHECK(t.missed == 0);  // layers of these sizes are always found
  REQUIRE(t.edges == 2 * t.profiles);
  // 95% intervals cover the planted edge in 90–98% of the draws.
  CHECK(t.coverage() >= 0.90);
  CHECK(t.coverage() <= 0.98);
  // Bias under half a strip (the mean miss's own spread is rms/√400, about 0.001 L).
  CHECK(std::abs(t.mean()) < 0.5 * strip);
  // The one-standard-deviation uncertainty matches the scatter: the ratio within 0.8–1.25 (the
  // project's standard for standard errors; the rms of 400 misses is itself uncertain by 3.5%),
  // over the edges whose one-sd interval is bounded — at most 2% are not (their intervals are
  // open towards the centre; they count in the coverage above).
  CHECK(t.bounded >= 0.98 * t.edges);
  const double ratio = (t.sum_sd / t.bounded) / std::sqrt(t.bounded_sum2 / t.bounded);
  CAPTURE(ratio);
  CHECK(ratio > 0.8);
  CHECK(ratio < 1.25);
}

}  // namespace

TEST_CASE("change point, Fig. 2-like layers: 95% intervals cover the planted edges") {
  check_edges(run(fig2(), fig2_layers(), 200, 1));
}

TEST_CASE("change point, Fig. 8a-like inelastic layers, the q = 0 crossing left out") {
  const Scenario sc = fig8a_layers();
  const System system = fig8a();
  // The points next to the centre, where |q| is below 5% of its largest value, are left out.
  const LayerReport clean = analyse_knudsen_layers(*system.closure(), planted_profile(system, sc));
  const auto masked = std::count(clean.q_error_masked.begin(), clean.q_error_masked.end(), true);
  CHECK(masked == 2);
  for (std::size_t i = 0; i < clean.x.size(); ++i) {
    if (clean.q_error_masked[i]) CHECK(std::abs(clean.x[i] - 0.5) < 0.02);
  }
  check_edges(run(system, sc, 200, 2));
}

TEST_CASE("change point, no layer: a layer is reported in at most 5% of profiles") {
  for (const System& system : {fig2(), fig8a()}) {
    CAPTURE(system.theory);
    const Tally t = run(system, no_layer(), 200, 3);
    CHECK(t.with_layer <= 10);
  }
}

TEST_CASE("the decay length of an exponential excess: 95% intervals cover the planted one") {
  const Tally t = run(fig2(), fig2_excess(), 200, 4);
  CHECK(t.missed == 0);
  REQUIRE(t.decay_lengths == 400);
  CHECK(t.decay_covered >= 0.90 * 400);
  CHECK(t.decay_covered <= 0.98 * 400);
}

TEST_CASE("the heat-flux error's standard errors match its scatter over re-drawn profiles") {
  // The linearised covariance's diagonal against the scatter of E over 2,000 profiles re-drawn
  // within the standard errors (Fig. 2's planted layers on both systems, Fig. 8a with its q = 0
  // crossing left out). An sd estimated from 2,000 draws is itself uncertain by 1/√4000 = 1.6%: the
  // ratio must lie within 0.93–1.07 (4.4 of those) at every point used.
  for (const System& system : {fig2(), fig8a()}) {
    CAPTURE(system.theory);
    const Scenario sc = fig2_layers();
    const auto closure = system.closure();
    const Profile clean = planted_profile(system, sc);
    const LayerReport reference = analyse_knudsen_layers(*closure, clean);
    const std::size_t n = clean.x.size();
    std::vector<double> sum2(n, 0.0);
    std::mt19937_64 random(21);
    const int draws = 2000;
    for (int k = 0; k < draws; ++k) {
      const auto e = *theory_heat_flux(*closure, noisy(clean, random)).q_error_percent;
      for (std::size_t i = 0; i < n; ++i)
        sum2[i] += std::pow(e[i] - reference.q_error_percent[i], 2);
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (reference.q_error_masked[i]) continue;
      CAPTURE(clean.x[i]);
      const double ratio = reference.q_error_se[i] / std::sqrt(sum2[i] / draws);
      CHECK(ratio > 0.93);
      CHECK(ratio < 1.07);
    }
  }
}

// Not run by ctest (skipped): the same measurements over 1,000 profiles and other seeds, for
// docs/knudsen-layer.md. Run: build/tests/test_compare -tc="*over 1000*" --no-skip
TEST_CASE("change point, measured over 1000 profiles" * doctest::skip()) {
  MESSAGE("Fig. 2-like layers");
  run(fig2(), fig2_layers(), 1000, 11);
  MESSAGE("Fig. 8a-like layers");
  run(fig8a(), fig8a_layers(), 1000, 12);
  MESSAGE("Fig. 2-like, no layer");
  run(fig2(), no_layer(), 1000, 13);
  MESSAGE("Fig. 8a-like, no layer");
  run(fig8a(), no_layer(), 1000, 14);
  MESSAGE("Fig. 2-like exponential excess");
  run(fig2(), fig2_excess(), 1000, 15);
  // The shape free (1 ≤ m ≤ 3) on the same layers: the edge spreads along the shapes.
  LayerSettings free_shape;
  free_shape.error_model.min_power = 1.0;
  free_shape.error_model.max_power = 3.0;
  MESSAGE("Fig. 2-like layers, shape free in [1, 3]");
  run(fig2(), fig2_layers(), 1000, 11, free_shape);
  // The noise of q and ν divided by 1000: dT/dx's noise alone, whose alternating pattern vanishes
  // to first order (the covariance's floor of 10⁻³ keeps the intervals honest there).
  System quiet = fig2();
  quiet.q_relative_se /= 1000;
  quiet.nu_relative_se /= 1000;
  MESSAGE("Fig. 2-like layers, the noise of q and nu divided by 1000");
  run(quiet, fig2_layers(), 1000, 16);
}

// Not run by ctest (skipped): a steeper true onset (m = 3, the edges where the m = 3 fit puts them
// on the mean of two Fig. 2 seeds, docs/knudsen-layer.md) analysed with the default m = 2 and with
// m = 3: how far the shape's convention moves the edge. Run:
// build/tests/test_compare -tc="*steeper onset*" --no-skip
TEST_CASE("change point, a steeper onset than the model's, over 1000 profiles" * doctest::skip()) {
  Scenario steeper = fig2_layers();
  steeper.cold = Planted{Planted::Shape::onset, 0.274, 24.0, 3.0};
  steeper.hot = Planted{Planted::Shape::onset, 0.312, 32.0, 3.0};
  MESSAGE("Fig. 2-like layers with an m = 3 onset, fitted with m = 2");
  run(fig2(), steeper, 1000, 17);
  LayerSettings right_shape;
  right_shape.error_model.min_power = right_shape.error_model.max_power = 3.0;
  MESSAGE("the same, fitted with m = 3");
  run(fig2(), steeper, 1000, 17, right_shape);
  LayerSettings free_shape;
  free_shape.error_model.min_power = 2.0;
  free_shape.error_model.max_power = 6.0;
  MESSAGE("the same, m free in [2, 6] (200 profiles: a free shape costs ~80 times the fit's CPU)");
  run(fig2(), steeper, 200, 17, free_shape);
  MESSAGE("the m = 2 onset (Fig. 2-like layers), m free in [2, 6] (200 profiles)");
  run(fig2(), fig2_layers(), 200, 11, free_shape);
}

TEST_CASE("change point, Fig. 2's real profile shape: 95% intervals cover the noise-free edge") {
  // The planted layers above have the model's own shape. Real layers do not: on the mean profile
  // of 9 MD runs of Fig. 2 with independent noise at one run's actual error (the seeds' scatter
  // at 32,000 collisions per particle; tests/data/fig2-real-shape.csv), the profile likelihood's
  // 95% intervals alone covered the noise-free profile's edge in 84% (cold) and 78% (hot) of 200
  // draws, the edges scattering 1.6-2.3x their reported sd (bench/layer_coverage.py). With the
  // perturbation bootstrap (compare/src/change_point.cpp) they must cover in 90-98%, with the
  // bias under half a strip. The truth is the edge the detector finds on the mean profile itself
  // (its errors divided by 20: the same weights, no noise), the model's best fit to that shape.
  const auto closure =
      theory::make_closure("jenkins", {.restitution = 1.0, .diameter = 1.0 / 35.0});
  const Profile clean =
      profile_from_table(read_csv(KNUDSEN_SOURCE_DIR "/tests/data/fig2-real-shape.csv"));
  Profile precise = clean;
  for (auto* se : {&*precise.q_se, &*precise.T_se, &*precise.nu_se})
    for (double& v : *se) v /= 20.0;
  const LayerReport truth = analyse_knudsen_layers(*closure, precise);
  REQUIRE(truth.cold.error_edge.distance);
  REQUIRE(truth.hot.error_edge.distance);
  const double edge[2] = {*truth.cold.error_edge.distance, *truth.hot.error_edge.distance};
  const double decay[2] = {*truth.cold.error_edge.decay_length, *truth.hot.error_edge.decay_length};
  std::mt19937_64 random(5);
  int edges = 0, covered = 0, decays = 0, decay_covered = 0;
  double sum = 0.0;
  for (int k = 0; k < 200; ++k) {
    const LayerReport r = analyse_knudsen_layers(*closure, noisy(clean, random));
    const Edge* found[2] = {&r.cold.error_edge, &r.hot.error_edge};
    for (int w = 0; w < 2; ++w) {
      if (!found[w]->distance) continue;  // a layer this size is (nearly) always found
      ++edges;
      sum += *found[w]->distance - edge[w];
      if (inside(*found[w]->interval, edge[w])) ++covered;
      if (found[w]->decay_length_interval) {
        ++decays;
        if (inside(*found[w]->decay_length_interval, decay[w])) ++decay_covered;
      }
    }
  }
  MESSAGE("truth ", edge[0], ", ", edge[1], "; edges ", edges, ", covered ", covered, ", bias ",
          sum / edges, "; decay lengths ", decay[0], ", ", decay[1], ": ", decays, ", covered ",
          decay_covered);
  CHECK(edges >= 396);
  CHECK(covered >= 0.90 * edges);
  CHECK(covered <= 0.98 * edges);
  CHECK(std::abs(sum / edges) < 0.5 * strip);
  // the decay length, which needs no edge, the same way
  CHECK(decays == edges);
  CHECK(decay_covered >= 0.90 * decays);
  CHECK(decay_covered <= 0.98 * decays);
}
