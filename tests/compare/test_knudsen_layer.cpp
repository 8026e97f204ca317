#include <algorithm>
#include <cmath>
#include <random>

#include <doctest/doctest.h>

#include "knudsen/bvp/conduction.hpp"
#include "knudsen/common/csv.hpp"
#include "knudsen/common/error.hpp"
#include "knudsen/compare/knudsen_layer.hpp"
#include "knudsen/compare/layer_report.hpp"
#include "knudsen/compare/profile_source.hpp"

using namespace knudsen;
using namespace knudsen::compare;

namespace {

constexpr double L_over_d = 35.0;

std::unique_ptr<theory::Closure> jenkins() {
  return theory::make_closure("jenkins", {.restitution = 1.0, .diameter = 1.0 / L_over_d});
}

// The Jenkins solution at e = 1, ν̄ = 0.05, T_H/T_C = 2, L/d = 35 on the 28 interior strips of 30,
// with the theory's own q (examples/profiles/sample-jenkins-e1-ratio2.csv).
Profile sample() {
  return profile_from_table(
      read_csv(KNUDSEN_SOURCE_DIR "/examples/profiles/sample-jenkins-e1-ratio2.csv"));
}

// Replace q by the theory's q divided by (1 + bump(s)), s the distance from `wall`: the theory's
// error (q_t − q)/q is then bump(s) there.
template <class Bump>
Profile with_layer(Profile p, Wall wall, Bump bump) {
  const auto model = jenkins();
  const TheoryFlux flux = theory_heat_flux(*model, p);
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    const double s = wall == Wall::cold ? p.x[i] : 1.0 - p.x[i];
    (*p.q)[i] = flux.q_theory[i] / (1.0 + bump(s));
  }
  return p;
}

}  // namespace

TEST_CASE("the 2.5 lambda_wall rule at a hand-computed case") {
  // Uniform ν = 0.05, d = 1/35: ℓ/λ = 6νℓ/d, so ℓ = 2.5 d/(6ν) = 2.5/(35 · 0.3) = 0.238095238
  std::vector<double> x, nu;
  for (int i = 0; i < 19; ++i) {
    x.push_back(0.05 + 0.05 * i);
    nu.push_back(0.05);
  }
  const double d = 1.0 / 35;
  CHECK(*mean_free_path_distance(x, nu, d, Wall::cold, 2.5) ==
        doctest::Approx(2.5 / 10.5).epsilon(1e-12));
  CHECK(*mean_free_path_distance(x, nu, d, Wall::hot, 5.0) ==
        doctest::Approx(5.0 / 10.5).epsilon(1e-12));
  // Linear ν = 0.1 − 0.05x sampled at x = 0.05 … 0.95, ν held at ν(0.05) = 0.0975 between the
  // wall and the first point. Cold wall, target ∫ν = 2.5 d/6 = 0.0119047619:
  //   0.0975 · 0.05 + [0.1x − 0.025x²] from 0.05 to ℓ = 0.1ℓ − 0.025ℓ² − 0.0000625
  //   ⇒ 0.025ℓ² − 0.1ℓ + 0.0119672619 = 0 ⇒ ℓ = (0.1 − √0.0088032738)/0.05 = 0.1234847393
  for (std::size_t i = 0; i < x.size(); ++i) nu[i] = 0.1 - 0.05 * x[i];
  const double target = 2.5 * d / 6;
  const double c = target + 0.0000625;
  const double ell = (0.1 - std::sqrt(0.01 - 4 * 0.025 * c)) / 0.05;
  CHECK(ell == doctest::Approx(0.1234847393).epsilon(1e-9));
  CHECK(*mean_free_path_distance(x, nu, d, Wall::cold, 2.5) == doctest::Approx(ell).epsilon(1e-12));
  CHECK(mean_free_paths(x, nu, d, Wall::cold, ell) == doctest::Approx(2.5).epsilon(1e-12));
  // The hot wall sees the dilute side: ν(0.95) = 0.0525 held to x = 1, then linear.
  const double hot = *mean_free_path_distance(x, nu, d, Wall::hot, 2.5);
  CHECK(mean_free_paths(x, nu, d, Wall::hot, hot) == doctest::Approx(2.5).epsilon(1e-12));
  CHECK(hot > ell);  // a thicker layer where the gas is more dilute
  // beyond the profile: no number
  CHECK_FALSE(mean_free_path_distance(x, nu, d, Wall::cold, 100.0));
}

TEST_CASE("on the theory's own solution the error is zero and no layer is reported") {
  const auto model = jenkins();
  const LayerReport r = analyse_knudsen_layers(*model, sample());
  // The sample's q is the BVP's q to 1e-8; the profile error is that of the second-order
  // differences on 28 strips: ~(Δx)² T'''/(6T') ≈ 1e-4 relative, i.e. 0.01%.
  for (double e : r.q_error_percent) CHECK(std::abs(e) < 0.02);
  CHECK(r.error_failure.empty());
  CHECK_FALSE(r.cold.error_edge.distance);
  CHECK_FALSE(r.hot.error_edge.distance);
  CHECK(r.cold.error_edge.note.find("none resolved") != std::string::npos);
  CHECK(std::abs(*r.interior_error_percent) < 0.02);
  // The theory's own dT/dx has no abrupt change either.
  CHECK_FALSE(r.cold.dTdx_edge.distance);
  CHECK_FALSE(r.hot.dTdx_edge.distance);
  // The rules still give their positions; the layers share is from them.
  REQUIRE(r.cold.rule_2_5);
  REQUIRE(r.hot.rule_2_5);
  CHECK(*r.hot.rule_2_5 > *r.cold.rule_2_5);  // hot side dilute
  CHECK(r.layer_share_method == "rule_2_5");
  CHECK(*r.layer_share == doctest::Approx(*r.cold.rule_2_5 + *r.hot.rule_2_5));
  CHECK(*r.cold.lambda_wall == doctest::Approx(*r.cold.rule_2_5 / 2.5));
}

TEST_CASE("a jump in q within a chosen distance of one wall is found within one strip") {
  const auto model = jenkins();
  const double strip = 1.0 / 30;
  for (Wall wall : {Wall::cold, Wall::hot}) {
    for (double depth : {0.06, 0.1, 0.15, 0.2, 0.25}) {
      CAPTURE(depth);
      CAPTURE(int(wall));
      const Profile p =
          with_layer(sample(), wall, [depth](double s) { return s < depth ? 0.3 : 0.0; });
      const LayerReport r = analyse_knudsen_layers(*model, p);
      const WallLayers& in = wall == Wall::cold ? r.cold : r.hot;
      const WallLayers& other = wall == Wall::cold ? r.hot : r.cold;
      REQUIRE(in.error_edge.distance);
      CHECK(std::abs(*in.error_edge.distance - depth) <= strip);
      CHECK_FALSE(other.error_edge.distance);
      CHECK(in.error_edge.uncertainty > 0.0);
      CHECK(in.error_edge.uncertainty < strip);
      CHECK(*in.error_edge_mean_free_paths ==
            doctest::Approx(mean_free_paths(p.x, p.nu, 1.0 / 35, wall, *in.error_edge.distance)));
    }
  }
  // Both walls at once: the layers' share comes from the error edges.
  Profile p = with_layer(sample(), Wall::cold, [](double s) { return s < 0.1 ? 0.3 : 0.0; });
  p = with_layer(p, Wall::hot, [](double s) { return s < 0.2 ? -0.25 : 0.0; });
  // with_layer recomputes q from the theory, so the second call replaced the first: redo both.
  const auto flux = theory_heat_flux(*model, p);
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    const double bump = p.x[i] < 0.1 ? 0.3 : (1 - p.x[i] < 0.2 ? -0.25 : 0.0);
    (*p.q)[i] = flux.q_theory[i] / (1 + bump);
  }
  const LayerReport r = analyse_knudsen_layers(*model, p);
  REQUIRE(r.cold.error_edge.distance);
  REQUIRE(r.hot.error_edge.distance);
  CHECK(std::abs(*r.cold.error_edge.distance - 0.1) <= strip);
  CHECK(std::abs(*r.hot.error_edge.distance - 0.2) <= strip);
  CHECK(r.layer_share_method == "error_edge");
  CHECK(*r.layer_share ==
        doctest::Approx(*r.cold.error_edge.distance + *r.hot.error_edge.distance));
}

TEST_CASE("a plateau away from zero (inelastic-like interior error) does not hide the layer") {
  const auto model = jenkins();
  // The theory 30% off everywhere (as the paper finds at e = 0.9), and 60% off within 0.15 of the
  // hot wall: the layer is the departure from the 30% plateau.
  const Profile p = with_layer(sample(), Wall::hot, [](double s) { return s < 0.15 ? 0.6 : 0.3; });
  const LayerReport r = analyse_knudsen_layers(*model, p);
  REQUIRE(r.hot.error_edge.distance);
  CHECK(std::abs(*r.hot.error_edge.distance - 0.15) <= 1.0 / 30);
  CHECK_FALSE(r.cold.error_edge.distance);
  CHECK(*r.interior_error_percent == doctest::Approx(30.0).epsilon(1e-3));  // q_t/q − 1 = 0.3
}

TEST_CASE("threshold method, noisy input: the edge stays within its reported uncertainty") {
  const auto model = jenkins();
  LayerSettings threshold;
  threshold.method = EdgeMethod::threshold;
  // A smooth layer: the theory off by 50% e^{−s/0.05} near the cold wall; the 5-point threshold
  // is crossed at s = 0.05 ln 10 = 0.115. Standard errors: 1.5% of q, 2e-4 in T.
  Profile clean =
      with_layer(sample(), Wall::cold, [](double s) { return 0.5 * std::exp(-s / 0.05); });
  const std::size_t n = clean.x.size();
  clean.q_se = std::vector<double>(n);
  clean.T_se = std::vector<double>(n, 2e-4);
  for (std::size_t i = 0; i < n; ++i) (*clean.q_se)[i] = 0.015 * std::abs((*clean.q)[i]);
  const LayerReport reference = analyse_knudsen_layers(*model, clean, threshold);
  REQUIRE(reference.cold.error_edge.distance);
  CHECK(reference.cold.error_edge.method == "threshold");
  CHECK(*reference.cold.error_edge.distance == doctest::Approx(0.05 * std::log(10.0)).epsilon(0.1));

  std::mt19937_64 random(42);
  std::normal_distribution<double> normal(0.0, 1.0);
  int draws = 0, within_one = 0, within_two = 0;
  double sum_miss2 = 0, sum_unc = 0;
  for (int draw = 0; draw < 100; ++draw) {
    Profile noisy = clean;
    for (std::size_t i = 0; i < n; ++i) {
      (*noisy.q)[i] += (*clean.q_se)[i] * normal(random);
      noisy.T[i] += (*clean.T_se)[i] * normal(random);
    }
    const LayerReport r = analyse_knudsen_layers(*model, noisy, threshold);
    if (!r.cold.error_edge.distance) continue;
    ++draws;
    const double miss = std::abs(*r.cold.error_edge.distance - *reference.cold.error_edge.distance);
    sum_miss2 += miss * miss;
    sum_unc += r.cold.error_edge.uncertainty;
    within_one += miss <= r.cold.error_edge.uncertainty;
    within_two += miss <= 2 * r.cold.error_edge.uncertainty;
  }
  // A one-standard-deviation uncertainty covers 68% of draws, two cover 95%. With 100 draws the
  // binomial spread is ±5%: require ≥ 55% and ≥ 85% (over 2.5 binomial standard deviations).
  MESSAGE("draws ", draws, " within 1 sigma ", within_one, " within 2 ", within_two, " sigma ",
          reference.cold.error_edge.uncertainty, " edge ", *reference.cold.error_edge.distance,
          " rms miss ", std::sqrt(sum_miss2 / draws), " mean unc ", sum_unc / draws);
  CHECK(draws >= 95);
  CHECK(within_one >= 0.55 * draws);
  CHECK(within_two >= 0.85 * draws);
  // and it is not grossly inflated: a doubled uncertainty would cover ~95% of draws in one.
  // (Measured: 81% in one, 98% in two; the resolution term spacing/√12 is part of the reported
  // uncertainty but not of this clean-vs-noisy difference, so some excess coverage is expected.)
  CHECK(within_one <= 0.95 * draws);
  CHECK(reference.cold.error_edge.uncertainty < 0.05);
}

TEST_CASE("when the data cannot support a detection, it says so") {
  const auto model = jenkins();
  SUBCASE("too few strips") {
    Profile p = sample();
    Profile few;
    for (std::size_t i = 0; i < p.x.size(); i += 5) {
      few.x.push_back(p.x[i]);
      few.nu.push_back(p.nu[i]);
      few.T.push_back(p.T[i]);
    }
    few.q = std::vector<double>(few.x.size(), (*p.q)[0]);
    const LayerReport r = analyse_knudsen_layers(*model, few);
    CHECK_FALSE(r.cold.error_edge.distance);
    CHECK(r.error_failure.find("too few points (6)") != std::string::npos);
  }
  SUBCASE("noise larger than the signal") {
    Profile p = with_layer(sample(), Wall::cold, [](double s) { return s < 0.1 ? 0.3 : 0.0; });
    // T known to 2%: dT/dx, and with it the theory's q, to about 45% at each point.
    p.T_se = std::vector<double>(p.x.size());
    for (std::size_t i = 0; i < p.x.size(); ++i) (*p.T_se)[i] = 0.02 * p.T[i];
    // The change-point test: a 30% departure at 3 points, each with a 45% error, is not
    // significant.
    const LayerReport r = analyse_knudsen_layers(*model, p);
    CHECK_FALSE(r.cold.error_edge.distance);
    CHECK_FALSE(r.hot.error_edge.distance);
    CAPTURE(r.cold.error_edge.note);
    CHECK(r.cold.error_edge.note.find("not significant") != std::string::npos);
    REQUIRE(r.cold.error_edge.p_value);
    CHECK(*r.cold.error_edge.p_value > 0.01);
    // The threshold detector: the interior's noise is above the threshold.
    LayerSettings threshold;
    threshold.method = EdgeMethod::threshold;
    const LayerReport t = analyse_knudsen_layers(*model, p, threshold);
    CHECK_FALSE(t.cold.error_edge.distance);
    CHECK(t.error_failure.find("too noisy") != std::string::npos);
  }
  SUBCASE("q too small for a percentage everywhere") {
    Profile p = sample();
    p.q_se = std::vector<double>(p.x.size());
    for (std::size_t i = 0; i < p.x.size(); ++i) (*p.q_se)[i] = 0.5 * std::abs((*p.q)[i]);
    const LayerReport r = analyse_knudsen_layers(*model, p);
    CHECK_FALSE(r.cold.error_edge.distance);
    CHECK(std::count(r.q_error_masked.begin(), r.q_error_masked.end(), true) == 28);
    CAPTURE(r.error_failure);
    CHECK(r.error_failure.find("left out") != std::string::npos);
  }
  SUBCASE("no temperature gradient") {
    Profile p = sample();
    for (double& T : p.T) T = 1.0;
    for (double& nu : p.nu) nu = 0.05;
    p.q.reset();
    const LayerReport r = analyse_knudsen_layers(*model, p);
    CHECK_FALSE(r.cold.dTdx_edge.distance);
    CAPTURE(r.cold.dTdx_edge.note);
    CHECK(r.cold.dTdx_edge.note.find("no gradient") != std::string::npos);
    CHECK(r.error_failure.find("no measured heat flux") != std::string::npos);
  }
  SUBCASE("x outside [0, 1]") {
    Profile p = sample();
    for (double& x : p.x) x *= 35;
    CHECK_THROWS_WITH_AS(analyse_knudsen_layers(*model, p), doctest::Contains("must lie in [0, 1]"),
                         InputError);
  }
}

TEST_CASE("an abrupt change of dT/dx near a wall is found") {
  const auto model = jenkins();
  // A temperature jump near the hot wall: T rises an extra 0.03 · (1 − s/0.12)² within 0.12 of it,
  // so |dT/dx| there grows by up to 0.5, far beyond 20% of the interior's ~1.1.
  Profile p = sample();
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    const double s = 1.0 - p.x[i];
    if (s < 0.12) p.T[i] += 0.03 * std::pow(1 - s / 0.12, 2);
  }
  const LayerReport r = analyse_knudsen_layers(*model, p);
  REQUIRE(r.hot.dTdx_edge.distance);
  CHECK(*r.hot.dTdx_edge.distance > 0.03);
  CHECK(*r.hot.dTdx_edge.distance < 0.12 + 1.0 / 30);
  CHECK_FALSE(r.cold.dTdx_edge.distance);
}

TEST_CASE("on a BVP solution the heat-flux error vanishes at the differences' order, no layer") {
  // Garzó–Dufty at e = 0.9, ν̄ = 0.1, T_H/T_C = 2, L/d = 35, solved to 1e-10. Its own q is then
  // exact to ~1e-10, so the theory's q from the sampled ν, T differs from it only by the error of
  // the second-order differences: O(h²), a factor 4 per halving of h (measured: 0.060, 0.015,
  // 0.0037, 0.00093 % at 101 … 801 points).
  conduction::Parameters parameters;
  parameters.theory = "garzo-dufty";
  parameters.nu_bar = 0.1;
  parameters.restitution = 0.9;
  parameters.temperature_ratio = 2.0;
  bvp::SolverOptions options;
  options.tolerance = 1e-10;
  const conduction::Result solved = conduction::solve(parameters, options);
  const auto model = theory::make_closure(
      "garzo-dufty",
      {.restitution = 0.9, .diameter = 1.0 / 35, .radial_distribution = "carnahan-starling"});
  const conduction::ConductionProblem problem(parameters);
  const auto sampled = [&](int points) {
    Profile p;
    p.q = std::vector<double>{};
    for (int i = 0; i < points; ++i) {
      const double x = 0.05 + 0.9 * i / (points - 1.0);
      const conduction::State s = conduction::state_at(problem, solved.solution, x);
      p.x.push_back(x);
      p.nu.push_back(s.nu);
      p.T.push_back(s.T);
      p.q->push_back(s.q);
    }
    return p;
  };
  // q changes sign in this inelastic profile (the hot wall heats, dissipation cools): a percentage
  // is undefined at its zero, so compare where |q| is at least a fifth of its largest value.
  const auto largest_error = [&](const Profile& p) {
    const TheoryFlux flux = theory_heat_flux(*model, p);
    double q_largest = 0.0;
    for (double q : *p.q) q_largest = std::max(q_largest, std::abs(q));
    double largest = 0.0;
    for (std::size_t i = 0; i < p.x.size(); ++i) {
      if (std::abs((*p.q)[i]) >= 0.2 * q_largest) {
        largest = std::max(largest, std::abs((*flux.q_error_percent)[i]));
      }
    }
    return largest;
  };
  double previous = 0.0;
  for (int points : {101, 201, 401, 801}) {
    const double error = largest_error(sampled(points));
    CAPTURE(points);
    CAPTURE(error);
    if (previous > 0.0) CHECK(previous / error == doctest::Approx(4.0).epsilon(0.2));
    previous = error;
  }
  CHECK(previous < 2e-3);  // percent, at h = 0.9/800
  // At the paper's 28 strips the error is that of the differences, far below a layer's.
  const LayerReport r = analyse_knudsen_layers(*model, sampled(28));
  CHECK_FALSE(r.cold.error_edge.distance);
  CHECK_FALSE(r.hot.error_edge.distance);
  CHECK(std::abs(*r.interior_error_percent) < 0.5);
}

TEST_CASE("the interior error's uncertainty follows the noise: halving the noise halves it") {
  const auto model = jenkins();
  double previous = 0.0;
  for (double level : {0.02, 0.01, 0.005}) {
    // A plateau at 10% and a layer of the model's shape (30% at the nearest point, quadratic
    // onset at 0.2): the model fits the noise-free profile exactly.
    Profile p = with_layer(sample(), Wall::cold, [](double s) {
      return 0.1 + (s < 0.2 ? 0.3 * std::pow((0.2 - s) / 0.15, 2) : 0.0);
    });
    p.q_se = std::vector<double>(p.x.size());
    for (std::size_t i = 0; i < p.x.size(); ++i) (*p.q_se)[i] = level * std::abs((*p.q)[i]);
    const LayerReport r = analyse_knudsen_layers(*model, p);
    REQUIRE(r.interior_error_percent);
    CHECK(*r.interior_error_percent == doctest::Approx(10.0).epsilon(1e-6));
    CAPTURE(level);
    CAPTURE(r.interior_error_uncertainty);
    // The plateau's value at x = 1/2 from a straight line through points with independent errors
    // of 110·level percentage points (q_t/q = 1.1): with the 23 points beyond the layer alone,
    // 110·level √(1/23 + (1/2 − x̄)²/Σ(x − x̄)²) = 0.223 · 110·level; with all 28 points,
    // 110·level/√28 = 0.189 · 110·level. The layer's points inform it partly.
    CHECK(r.interior_error_uncertainty > 0.189 * 110 * level);
    CHECK(r.interior_error_uncertainty < 0.223 * 110 * level);
    // Linear in the noise: the noise-free profile is fitted exactly, whatever its errors (to the
    // 10⁻⁶ of the covariance's forward differences, 10⁻³ σ, through the curvature of q_t/q).
    if (previous > 0)
      CHECK(previous / r.interior_error_uncertainty == doctest::Approx(2.0).epsilon(1e-5));
    previous = r.interior_error_uncertainty;
  }
}

TEST_CASE(
    "analyse_layer_file: e and L/d from the caller or the file, and the report as layer_json") {
  // the sample read as `knudsen layer` reads it: a CSV that does not say e or L/d
  const ProfileFile file = read_profile_file(
      KNUDSEN_SOURCE_DIR "/examples/profiles/sample-jenkins-e1-ratio2.csv", ReadOptions{});
  const LayerSettings settings =
      layer_settings(std::nullopt, std::nullopt, std::nullopt, std::nullopt);
  const LayerAnalysis a = analyse_layer_file(file, "sample.csv", 1.0, 35.0, "both",
                                             "carnahan-starling", settings, false);
  CHECK(a.warnings.empty());
  CHECK(a.restitution == 1.0);
  CHECK(a.L_over_d == 35.0);
  REQUIRE(a.reports.size() == 2);
  const std::vector<LayerReport> direct =
      analyse_layers(file.profile, "both", 1.0, 35.0, "carnahan-starling", settings);
  CHECK(layer_json(a) ==
        layer_json(direct, "sample.csv", 1.0, 35.0, {}, file.units.describe_reading()));
  CHECK(layer_json(a)["input"] == "sample.csv");
  // neither the caller nor the file gives e: the option is named
  CHECK_THROWS_WITH_AS(analyse_layer_file(file, "sample.csv", std::nullopt, 35.0, "jenkins",
                                          "carnahan-starling", settings, false),
                       doctest::Contains("--e"), InputError);
  // a file that gives them: taken from it, and a warning where the caller's differ
  ProfileFile said = file;
  said.restitution = 1.0;
  said.L_over_d = 35.0;
  const LayerAnalysis from_file = analyse_layer_file(
      said, "run.csv", std::nullopt, std::nullopt, "jenkins", "carnahan-starling", settings, false);
  CHECK(from_file.restitution == 1.0);
  CHECK(from_file.L_over_d == 35.0);
  CHECK(from_file.warnings.empty());
  const LayerAnalysis differs = analyse_layer_file(said, "run.csv", 0.95, 40.0, "jenkins",
                                                   "carnahan-starling", settings, false);
  CHECK(differs.restitution == 0.95);
  CHECK(differs.L_over_d == 40.0);
  REQUIRE(differs.warnings.size() == 2);
  CHECK(differs.warnings[0].find("--e") != std::string::npos);
  CHECK(differs.warnings[1].find("--L-over-d") != std::string::npos);
}
