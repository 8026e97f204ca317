// The standard error of a time average from its block series (md/time_average_error.hpp),
// against processes whose variance of the mean is known exactly.
//
// Each case draws 200 independent series and compares the root mean square of the reported
// errors with the true standard deviation of the mean, σ_true: an unbiased variance gives
// √(mean SE²)/σ_true = 1. The ratio's sampling spread over 200 draws is about 1/√(2 × 200 ×
// (effective groups)/...) — a few per cent (printed with `-s`) — and the method has a bias of its
// own where a run holds few correlation times; the tolerance ±12% covers both for these cases
// (n/τ ≥ 40) with room, and a variance estimate off by a quarter (ratio 0.87 or 1.12 in SE)
// fails it. The cases are the shapes the MD shows: white (ν, Z), positively correlated (T, the
// mean temperature: the slow energy mode between thermal walls), and anti-correlated with a
// bounded integral (q: q_block = w − ΔE/t with the energy between a strip and a wall bounded).

#include <cmath>
#include <random>
#include <vector>

#include <doctest/doctest.h>

#include "knudsen/md/time_average_error.hpp"

using knudsen::md::time_average_error;
using knudsen::md::time_average_errors;

namespace {

// x_b = AR(1) with ρ and unit innovations, stationary from the first block.
std::vector<double> ar1(std::size_t n, double rho, std::mt19937_64& rng) {
  std::normal_distribution<double> gauss;
  std::vector<double> x(n);
  x[0] = gauss(rng) / std::sqrt(1.0 - rho * rho);
  for (std::size_t b = 1; b < n; ++b) x[b] = rho * x[b - 1] + gauss(rng);
  return x;
}

// Var of the mean of n values of a stationary AR(1) with unit innovations:
// (σ²/n) [1 + 2 Σ_{k<n} (1 − k/n) ρ^k], σ² = 1/(1 − ρ²).
double ar1_variance_of_mean(std::size_t n, double rho) {
  double sum = 1.0;
  for (std::size_t k = 1; k < n; ++k)
    sum += 2.0 * (1.0 - double(k) / double(n)) * std::pow(rho, double(k));
  return sum / (1.0 - rho * rho) / double(n);
}

double rms_ratio(std::size_t n, std::vector<double> (*draw)(std::size_t, std::mt19937_64&),
                 double truth, std::uint64_t seed, int draws = 200) {
  std::mt19937_64 rng(seed);
  double sum = 0.0;
  for (int k = 0; k < draws; ++k) {
    const double se = time_average_error(draw(n, rng));
    sum += se * se;
  }
  return std::sqrt(sum / draws) / std::sqrt(truth);
}

}  // namespace

TEST_CASE("time-average error: white noise gives sigma/sqrt(n)") {
  auto white = [](std::size_t n, std::mt19937_64& rng) {
    std::normal_distribution<double> gauss(3.0, 2.0);
    std::vector<double> x(n);
    for (double& v : x) v = gauss(rng);
    return x;
  };
  const double ratio = rms_ratio(1024, white, 4.0 / 1024.0, 11);
  MESSAGE("white noise, n = 1024: reported/true = " << ratio);
  CHECK(std::abs(ratio - 1.0) < 0.12);
}

TEST_CASE("time-average error: positively correlated blocks (AR(1), tau = 6 blocks, plus white)") {
  auto draw = [](std::size_t n, std::mt19937_64& rng) {
    std::normal_distribution<double> gauss;
    std::vector<double> x = ar1(n, std::exp(-1.0 / 6.0), rng);
    for (double& v : x) v += 1.5 * gauss(rng);
    return x;
  };
  const std::size_t n = 1024;
  const double truth = ar1_variance_of_mean(n, std::exp(-1.0 / 6.0)) + 2.25 / double(n);
  const double ratio = rms_ratio(n, draw, truth, 12);
  MESSAGE("AR(1) tau = 6 + white, n = 1024: reported/true = " << ratio);
  CHECK(std::abs(ratio - 1.0) < 0.12);
  // plain block averaging over single blocks would be far too small: the series' own variance
  // over n is below the truth by the factor 1 + 2τ-ish
  std::mt19937_64 rng(13);
  const std::vector<double> x = draw(n, rng);
  double mean = 0.0, ss = 0.0;
  for (double v : x) mean += v / double(n);
  for (double v : x) ss += (v - mean) * (v - mean);
  CHECK(std::sqrt(ss / double(n - 1) / double(n)) < 0.7 * std::sqrt(truth));
}

TEST_CASE("time-average error: anti-correlated blocks with a bounded integral (a heat flux)") {
  // x_b = w_b − (E_{b+1} − E_b): white w plus the increments of a bounded AR(1) E (τ = 4 blocks,
  // variance σ_E² = 16/(1 − ρ²)); the mean telescopes, Var = σ_w²/n + 2 σ_E² (1 − ρ^n)/n².
  auto draw = [](std::size_t n, std::mt19937_64& rng) {
    std::normal_distribution<double> gauss;
    std::vector<double> E = ar1(n + 1, std::exp(-1.0 / 4.0), rng);
    std::vector<double> x(n);
    for (std::size_t b = 0; b < n; ++b) x[b] = gauss(rng) - 4.0 * (E[b + 1] - E[b]);
    return x;
  };
  const std::size_t n = 1024;
  const double rho = std::exp(-1.0 / 4.0);
  const double sigma_E2 = 16.0 / (1.0 - rho * rho);
  const double truth =
      1.0 / double(n) + 2.0 * sigma_E2 * (1.0 - std::pow(rho, double(n))) / (double(n) * double(n));
  const double ratio = rms_ratio(n, draw, truth, 14);
  MESSAGE("bounded-integral flux, n = 1024: reported/true = " << ratio);
  CHECK(std::abs(ratio - 1.0) < 0.12);
  // the blocks' own scatter overstates it several times: what block averaging reported before
  std::mt19937_64 rng(15);
  const std::vector<double> x = draw(n, rng);
  double mean = 0.0, ss = 0.0;
  for (double v : x) mean += v / double(n);
  for (double v : x) ss += (v - mean) * (v - mean);
  CHECK(std::sqrt(ss / double(n - 1) / double(n)) > 2.0 * std::sqrt(truth));
}

TEST_CASE("time-average error: series share the correlation time; constant series have none") {
  std::mt19937_64 rng(16);
  const double rho = std::exp(-1.0 / 8.0);
  std::vector<std::vector<double>> series;
  for (int s = 0; s < 10; ++s) {
    std::vector<double> x = ar1(1024, rho, rng);
    for (double& v : x) v *= 1.0 + 0.3 * s;
    series.push_back(x);
  }
  series.push_back(std::vector<double>(1024, 2.5));
  const auto e = time_average_errors(series);
  REQUIRE(e.standard_error.size() == 11);
  CHECK(e.standard_error.back() == 0.0);
  // the shared τ comes out near 8 blocks (one exponential is exact for AR(1)); within 30%
  CHECK(e.correlation_time == doctest::Approx(8.0).epsilon(0.3));
  CHECK_FALSE(e.at_bound);
  // errors scale with their series' amplitude
  CHECK(e.standard_error[9] / e.standard_error[0] == doctest::Approx(3.7).epsilon(0.25));
  // a correlation time as long as the run is flagged, not silently trusted
  std::vector<double> slow = ar1(256, std::exp(-1.0 / 200.0), rng);
  CHECK(time_average_errors({slow}).at_bound);
  // too short to say anything
  CHECK(std::isnan(time_average_error({1.0, 2.0, 3.0})));
}

TEST_CASE("time-average error: two fluxes that share their correlation time, fitted together") {
  // The two walls' heat fluxes (md/results.cpp): each a bounded-integral flux as above, with its
  // own white and bounded parts but one correlation time, here τ = 16 blocks (n/τ = 64, where a
  // single series' τ is poorly determined). Fitted apart, a run often misses the anti-correlation
  // and reports white noise: the rms error comes out ~1.4–1.5 × the truth; fitted together the
  // shared τ is found and the errors lie in the calibration window 0.8–1.25 (1.07–1.22 over four
  // seeds of 200 draws; this seed 1.07).
  const std::size_t n = 1024;
  const double rho = std::exp(-1.0 / 16.0);
  const double sigma_E2 = 4.0 / (1.0 - rho * rho);
  const double truth =
      1.0 / double(n) + 2.0 * sigma_E2 * (1.0 - std::pow(rho, double(n))) / (double(n) * double(n));
  std::mt19937_64 rng(1);
  std::normal_distribution<double> gauss;
  double apart = 0.0, together = 0.0;
  const int draws = 200;
  for (int k = 0; k < draws; ++k) {
    std::vector<std::vector<double>> walls(2, std::vector<double>(n));
    for (auto& x : walls) {
      const std::vector<double> E = ar1(n + 1, rho, rng);
      for (std::size_t b = 0; b < n; ++b) x[b] = gauss(rng) - 2.0 * (E[b + 1] - E[b]);
    }
    const double one = time_average_errors({walls[0]}).standard_error[0];
    const double both = time_average_errors(walls).standard_error[0];
    apart += one * one;
    together += both * both;
  }
  apart = std::sqrt(apart / draws / truth);
  together = std::sqrt(together / draws / truth);
  MESSAGE("two walls, tau = 16 blocks: reported/true apart " << apart << ", together " << together);
  CHECK(apart > 1.25);
  CHECK(together > 0.8);
  CHECK(together < 1.25);
}

TEST_CASE("time-average error: a fast bounded part below the finest scale is absorbed") {
  // x_b = w_b − 6 (E_{b+1} − E_b) + slow AR(1): a heat flux's fast ringing (E with τ = 0.7
  // blocks, its integral bounded) on top of a positively correlated part (τ = 20 blocks). The
  // truth is the sum of the three parts' variances of the mean (independent). Fitted from
  // scale 8 on, the fast part is part of the block means and one exponential describes the rest.
  const std::size_t n = 2048;
  const double rho_fast = std::exp(-1.0 / 0.7), rho_slow = std::exp(-1.0 / 20.0);
  auto draw = [&](std::size_t m, std::mt19937_64& rng) {
    std::normal_distribution<double> gauss;
    std::vector<double> E = ar1(m + 1, rho_fast, rng), S = ar1(m, rho_slow, rng);
    std::vector<double> x(m);
    for (std::size_t b = 0; b < m; ++b) x[b] = gauss(rng) - 6.0 * (E[b + 1] - E[b]) + 0.3 * S[b];
    return x;
  };
  const double sigma_E2 = 36.0 / (1.0 - rho_fast * rho_fast);
  const double truth =
      1.0 / double(n) +
      2.0 * sigma_E2 * (1.0 - std::pow(rho_fast, double(n))) / (double(n) * double(n)) +
      0.09 * ar1_variance_of_mean(n, rho_slow);
  auto ratio_from = [&](std::size_t finest) {
    std::mt19937_64 rng(17);
    double sum = 0.0;
    const int draws = 200;
    for (int k = 0; k < draws; ++k) {
      const double se = time_average_errors({draw(n, rng)}, finest).standard_error.front();
      sum += se * se;
    }
    return std::sqrt(sum / draws / truth);
  };
  const double ratio = ratio_from(8), every_scale = ratio_from(1);
  MESSAGE("fast bounded + slow, n = 2048: reported/true = " << ratio << " from scale 8, "
                                                            << every_scale << " from scale 1");
  CHECK(std::abs(ratio - 1.0) < 0.12);
  // fitted at every scale, the one exponential goes to the fast part and misses the slow one
  CHECK(every_scale < 0.8);
  // the finest scale is kept coarse enough for four scales: asking for more than n/16 is n/16
  std::mt19937_64 rng2(18);
  const std::vector<double> x = draw(64, rng2);
  CHECK(time_average_errors({x}, 1000).standard_error.front() ==
        time_average_errors({x}, 4).standard_error.front());
}

// ---- independent_count: what correlated strips are worth together

namespace {
// 28 series of 1,024 blocks: correlation rho between any two (a common mode), AR(1) in time with
// coefficient phi (correlation time ~ 1/(1 − phi) blocks, short against a group of 64).
std::vector<std::vector<double>> correlated_series(double rho, double phi, std::mt19937_64& rng) {
  std::normal_distribution<double> gauss;
  const std::size_t S = 28, n = 1024;
  std::vector<std::vector<double>> x(S, std::vector<double>(n));
  std::vector<double> previous(S, 0.0);
  for (std::size_t b = 0; b < n; ++b) {
    const double common = gauss(rng);
    for (std::size_t s = 0; s < S; ++s) {
      const double w = std::sqrt(rho) * common + std::sqrt(1 - rho) * gauss(rng);
      previous[s] = b == 0 ? w : phi * previous[s] + std::sqrt(1 - phi * phi) * w;
      x[s][b] = previous[s];
    }
  }
  return x;
}

double mean_independent_count(double rho, double phi, int draws) {
  std::mt19937_64 rng(31);
  double sum = 0;
  for (int k = 0; k < draws; ++k)
    sum += knudsen::md::independent_count(correlated_series(rho, phi, rng));
  return sum / draws;
}
}  // namespace

TEST_CASE("independent_count: tr(C)^2/tr(C^2) of the strips' correlation, from 16 groups") {
  // The truth for a common mode of correlation rho among S = 28: S/(1 + rho²(S − 1)) = 28, 8.16,
  // 1.224 at rho = 0, 0.3, 0.9. Over 200 draws of this estimator (numpy, the same algorithm):
  // rho = 0: mean 23.3, sd 2.3 (the clipping of the bias-corrected sum at 0 and Jensen's
  // inequality lean low: fewer degrees of freedom, the cautious side); rho = 0.3 with phi = 0.9:
  // mean 9.3, sd 3.3; rho = 0.9 with phi = 0.9: mean 1.257, sd 0.123. Tolerances: the bias seen
  // there plus 3 sd of the mean of 100 draws.
  const int draws = 100;
  const double independent = mean_independent_count(0.0, 0.0, draws);
  CHECK(independent > 23.3 - 3 * 2.3 / 10);
  CHECK(independent <= 28.0);
  CHECK(std::abs(mean_independent_count(0.3, 0.9, draws) - 8.16) < 1.2 + 3 * 3.3 / 10);
  CHECK(std::abs(mean_independent_count(0.9, 0.9, draws) - 1.224) < 0.035 + 3 * 0.123 / 10);
  // one series, or too few blocks for 16 groups: the count itself; series without variance: left
  // out
  std::mt19937_64 rng(32);
  auto x = correlated_series(0.9, 0.0, rng);
  CHECK(knudsen::md::independent_count({x[0]}) == 1.0);
  CHECK(knudsen::md::independent_count(
            {std::vector<double>(20, 1.0), std::vector<double>(20, 2.0)}) == 2.0);
  x.resize(3);
  x.push_back(std::vector<double>(1024, 5.0));
  const double three = knudsen::md::independent_count(x);
  CHECK(three >= 1.0);
  CHECK(three < 1.5);  // three strongly correlated series, the constant one left out
  CHECK(knudsen::md::independent_count(
            {std::vector<double>(1024, 5.0), std::vector<double>(1024, 1.0)}) == 0.0);
}
