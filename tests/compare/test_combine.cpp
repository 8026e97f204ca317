#include <cmath>
#include <random>
#include <string>

#include <doctest/doctest.h>

#include "knudsen/common/error.hpp"
#include "knudsen/compare/combine.hpp"

using namespace knudsen;

namespace {
Table run(const char* name, int seed, std::vector<double> T, std::vector<double> T_se) {
  Table t({"x", "T", "T_se"}, name);
  t.comments = {"knudsen md " + std::string(name) +
                ": N = 10, nu_bar = 0.1, e = 1, L/d = [35, 35, "
                "35], seed = " +
                std::to_string(seed)};
  for (std::size_t i = 0; i < T.size(); ++i) t.add_row({0.1 * double(i + 1), T[i], T_se[i]});
  return t;
}
}  // namespace

TEST_CASE("combine: the mean of the runs and the standard error of the mean") {
  std::vector<std::string> warnings;
  // T = 1.0 ± 0.03 and 1.05 ± 0.04: mean 1.025, se √(0.03² + 0.04²)/2 = 0.05/2 = 0.025; the runs
  // agree within their errors (χ² = 0.05²/0.05² + 0.1²/0.02 = 1.5 for 2 dof), so nothing is scaled
  const Table c = compare::combine_runs(
      {run("a.csv", 1, {1.0, 2.0}, {0.03, 0.1}), run("b.csv", 2, {1.05, 2.1}, {0.04, 0.1})},
      warnings);
  CHECK(c.column("x") == std::vector<double>{0.1, 0.2});
  CHECK(c.column("T")[0] == doctest::Approx(1.025));
  CHECK(c.column("T_se")[0] == doctest::Approx(0.025));
  CHECK(c.column("T_se")[1] == doctest::Approx(0.1 / std::sqrt(2.0)));
  CHECK(warnings.empty());
  CHECK(c.comments.front().find("e = 1, L/d = [35") != std::string::npos);  // e, L/d still readable
}

TEST_CASE("combine: mismatched runs are refused, a shared seed is flagged") {
  std::vector<std::string> warnings;
  Table shifted = run("b.csv", 2, {1.2, 2.2}, {0.04, 0.1});
  Table other({"x", "T", "T_se"}, "c.csv");
  other.add_row({0.1, 1, 0.1});
  other.add_row({0.25, 1, 0.1});
  CHECK_THROWS_WITH_AS(
      compare::combine_runs({run("a.csv", 1, {1, 2}, {0.1, 0.1}), other}, warnings),
      doctest::Contains("x = 0.25 where a.csv has x = 0.2"), InputError);
  CHECK_THROWS_AS(compare::combine_runs({run("a.csv", 1, {1, 2}, {0.1, 0.1})}, warnings),
                  InputError);
  compare::combine_runs({run("a.csv", 3, {1, 2}, {0.1, 0.1}), run("b.csv", 3, {1, 2}, {0.1, 0.1})},
                        warnings);
  REQUIRE(warnings.size() == 1);
  CHECK(warnings[0].find("not independent") != std::string::npos);
}

// ------------------------------------------------------------------ the runs' scatter, checked
//
// Synthetic runs of one profile T(x) = 1 + x (and q(x) = 2): run r states the error
// σ_ri = 0.01 (1 + r)(1 + 0.5 sin 7x_i) — unequal between runs and strips — and its values scatter,
// Gaussian, by k_T σ_ri (and k_q σ_ri) about the truth, independently from strip to strip. Then
// R² = Σ (x − x̄)²/Σ t1 has mean k² and, to the Satterthwaite approximation, standard deviation
// k² √(2/dof_eff) with dof_eff = (Σ t1)²/Σ t2 (combine.cpp), so R = k ± k/√(2 dof_eff); the
// tolerances below are three of these. (The probabilities quoted are from 20,000 draws of the same
// statistic in numpy.)

namespace {
std::vector<Table> synthetic_runs(std::size_t runs, std::size_t strips, double k_T, double k_q,
                                  std::mt19937_64& rng) {
  std::normal_distribution<double> gauss;
  std::vector<Table> out;
  for (std::size_t r = 0; r < runs; ++r) {
    Table t({"x", "T", "q", "T_se", "q_se"}, "run" + std::to_string(r + 1) + ".csv");
    for (std::size_t i = 0; i < strips; ++i) {
      const double x = (double(i) + 0.5) / double(strips);
      const double se = 0.01 * double(1 + r) * (1 + 0.5 * std::sin(7 * x));
      t.add_row({x, 1 + x + k_T * se * gauss(rng), 2 + k_q * se * gauss(rng), se, se});
    }
    out.push_back(std::move(t));
  }
  return out;
}

double three_sigma_of_R(double k, double effective_dof) {
  return 3 * k / std::sqrt(2.0 * effective_dof);
}

// √(Σ σ²)/n, the combined standard error before any scaling
double unscaled_se(const std::vector<Table>& runs, const std::string& name, std::size_t i) {
  double sum = 0;
  for (const auto& run : runs) sum += std::pow(run.column(name + "_se")[i], 2);
  return std::sqrt(sum) / double(runs.size());
}

// a copy of t with one entry changed
Table with_entry(const Table& t, const std::string& name, std::size_t row, double value) {
  Table out(t.names(), t.source());
  for (std::size_t i = 0; i < t.rows(); ++i) {
    std::vector<double> values;
    for (std::size_t c = 0; c < t.columns(); ++c) values.push_back(t.column(c)[i]);
    if (i == row) values[t.index(name)] = value;
    out.add_row(values);
  }
  return out;
}

bool has_comment(const Table& t, const std::string& text) {
  for (const auto& c : t.comments)
    if (c.find(text) != std::string::npos) return true;
  return false;
}
}  // namespace

TEST_CASE("combine: with unequal errors, R^2 has mean 1 and the spread of its effective dof") {
  // 200 independent combinations of 4 runs × 28 strips with right errors (k = 1, dof = 84): the
  // errors differ by up to 4× between runs, so dof_eff = 44.95 (by the formula; the spread of R²
  // over 20,000 draws is 0.2107 = √(2/44.95)). The mean of R² over the 200 is 1 ± 0.211/√200 =
  // 1 ± 0.0149. R² > 1 + 2√(2/dof_eff) happens with probability 0.036: 7.2 ± 2.6 of 200; below
  // 1 − 2√(2/dof_eff) with 0.008: 1.6 ± 1.3.
  std::mt19937_64 rng(20261213);
  const int repetitions = 200;
  double mean_reduced_chi2 = 0;
  int significant = 0, significantly_low = 0;
  for (int m = 0; m < repetitions; ++m) {
    const auto check = compare::check_scatter(synthetic_runs(4, 28, 1.0, 1.0, rng), "T");
    REQUIRE(check.dof == 84);
    REQUIRE(check.effective_dof == doctest::Approx(44.953).epsilon(1e-4));
    CHECK_FALSE(check.strips_correlated);
    mean_reduced_chi2 += check.chi2 / double(check.dof) / repetitions;
    significant += check.significant();
    significantly_low += check.significantly_low();
  }
  CHECK(std::abs(mean_reduced_chi2 - 1) < 3 * 0.0149);
  CHECK(significant <= int(7.2 + 3 * 2.6));
  CHECK(significantly_low <= int(1.6 + 3 * 1.3));
}

TEST_CASE("combine: right errors are not scaled") {
  std::mt19937_64 rng(2);
  const auto runs = synthetic_runs(4, 28, 1.0, 1.0, rng);
  std::vector<std::string> warnings;
  const Table c = compare::combine_runs(runs, warnings);
  const auto check = compare::check_scatter(runs, "T");
  CHECK(check.dof == 84);
  CHECK(check.left_out.empty());
  CHECK(std::abs(check.birge_ratio() - 1) < three_sigma_of_R(1.0, check.effective_dof));
  // √(1 + 2√(2/44.95)) = 1.1924; this seed falls below, as 96% of seeds do
  CHECK(check.significant_ratio() == doctest::Approx(1.1924).epsilon(1e-4));
  CHECK_FALSE(check.significant());
  for (std::size_t i = 0; i < c.rows(); ++i)
    CHECK(c.column("T_se")[i] == doctest::Approx(unscaled_se(runs, "T", i)).epsilon(1e-14));
  CHECK(warnings.empty());
  CHECK(has_comment(c, "T: R = "));
  CHECK(has_comment(c, "dof = 84, effective dof = 45"));
  CHECK(has_comment(c, "T_se not scaled"));
}

TEST_CASE("combine: errors 1.5 times too small are scaled by R, and the result is honest") {
  // 4 runs × 100 strips (dof = 300, dof_eff = 160.5): T scatters 1.5 times its stated errors, q
  // by its errors. R² = 2.25 ± 0.25 against the limit 1.22: missing T's excess has a probability
  // below 1e-9.
  std::mt19937_64 rng(2);
  const std::size_t strips = 100, dof = 300;
  const auto runs = synthetic_runs(4, strips, 1.5, 1.0, rng);
  std::vector<std::string> warnings;
  const Table c = compare::combine_runs(runs, warnings);
  const auto T = compare::check_scatter(runs, "T");
  CHECK(T.dof == dof);
  CHECK(std::abs(T.birge_ratio() - 1.5) < three_sigma_of_R(1.5, T.effective_dof));
  REQUIRE(T.significant());
  for (std::size_t i = 0; i < strips; ++i) {
    CHECK(c.column("T_se")[i] ==
          doctest::Approx(T.birge_ratio() * unscaled_se(runs, "T", i)).epsilon(1e-14));
  }
  CHECK_FALSE(compare::check_scatter(runs, "q").significant());
  CHECK(c.column("q_se")[0] == doctest::Approx(unscaled_se(runs, "q", 0)).epsilon(1e-14));
  REQUIRE(warnings.size() == 1);  // T's scaling; no md comments here, so no system checks
  CHECK(warnings[0].find("T: the runs scatter") != std::string::npos);
  CHECK(has_comment(c, "T_se multiplied by"));
  CHECK(has_comment(c, "q_se not scaled"));
  // The scaled errors describe the combined mean's real error: Σ ((T̄ − T_true)/T_se)²/strips is a
  // χ²_100/100 (1 ± 3√(2/100)) times (k/R)² (1 ± 2 × 3/√(2 dof_eff)); before scaling it is 2.25
  // times that
  double chi2_of_mean = 0;
  for (std::size_t i = 0; i < strips; ++i) {
    const double x = c.column("x")[i];
    chi2_of_mean += std::pow((c.column("T")[i] - (1 + x)) / c.column("T_se")[i], 2) / strips;
  }
  CHECK(std::abs(chi2_of_mean - 1) <
        3 * std::sqrt(2.0 / strips) + 6 / std::sqrt(2 * T.effective_dof));
}

TEST_CASE("combine: errors twice too large are scaled down by R, and the result is honest") {
  // 4 runs × 100 strips (dof = 300, dof_eff = 160.5): T scatters half its stated errors (k = 0.5).
  // R² = 0.25 ± 0.03, far below the limit 1 − 2√(2/160.5) = 0.777 (missed with probability
  // < 1e-50).
  std::mt19937_64 rng(5);
  const std::size_t strips = 100, dof = 300;
  const auto runs = synthetic_runs(4, strips, 0.5, 1.0, rng);
  std::vector<std::string> warnings;
  const Table c = compare::combine_runs(runs, warnings);
  const auto T = compare::check_scatter(runs, "T");
  CHECK(T.dof == dof);
  CHECK(T.effective_dof == doctest::Approx(160.5).epsilon(1e-3));
  CHECK(std::abs(T.birge_ratio() - 0.5) < three_sigma_of_R(0.5, T.effective_dof));
  CHECK(T.birge_ratio_uncertainty() ==
        doctest::Approx(T.birge_ratio() / std::sqrt(2 * T.effective_dof)));
  CHECK(T.significant_low_ratio() ==
        doctest::Approx(std::sqrt(1 - 2 * std::sqrt(2.0 / T.effective_dof))));
  REQUIRE(T.significantly_low());
  CHECK_FALSE(T.significant());
  for (std::size_t i = 0; i < strips; ++i) {
    CHECK(c.column("T_se")[i] ==
          doctest::Approx(T.birge_ratio() * unscaled_se(runs, "T", i)).epsilon(1e-14));
  }
  REQUIRE(warnings.size() == 1);
  CHECK(warnings[0].find("T: the runs scatter ") != std::string::npos);
  CHECK(warnings[0].find("less than their standard errors say") != std::string::npos);
  CHECK(warnings[0].find("too large") != std::string::npos);
  CHECK(has_comment(c, "T_se multiplied by 0."));
  // After scaling the combined mean's errors are honest: Σ ((T̄ − T_true)/T_se)²/strips is 1 within
  // 3√(2/100) plus R's own uncertainty (2 × 3/√(2 dof_eff)); before scaling it is 0.25.
  double chi2_of_mean = 0;
  for (std::size_t i = 0; i < strips; ++i) {
    const double x = c.column("x")[i];
    chi2_of_mean += std::pow((c.column("T")[i] - (1 + x)) / c.column("T_se")[i], 2) / strips;
  }
  CHECK(std::abs(chi2_of_mean - 1) <
        3 * std::sqrt(2.0 / strips) + 6 / std::sqrt(2 * T.effective_dof));
  // fewer than 8 dof: no shortfall is significant
  const auto two = synthetic_runs(2, 3, 0.01, 1.0, rng);
  CHECK(compare::check_scatter(two, "T").significant_low_ratio() == 0.0);
  CHECK_FALSE(compare::check_scatter(two, "T").significantly_low());
}

TEST_CASE("combine: two runs: R^2 = sum (x1 - x2)^2 / sum (se1^2 + se2^2), by hand") {
  // by hand: Σ (x1 − x2)² = 0.09 + 0 + 0.16 = 0.25 over Σ (se1² + se2²) = 0.05 + 0.08 + 0.1 = 0.23:
  // R² = 1.08696, chi2 = 3 R² = 3.26087 for 3 dof. Two runs give each strip one dof, weighted by
  // s_i = (se1² + se2²)/2 = 0.025, 0.04, 0.05: dof_eff = (Σ s)²/Σ s² = 0.013225/0.004725 = 2.799,
  // and the limit √(1 + 2√(2/2.799)) = 1.6403 is not reached
  Table a({"x", "T", "T_se"}, "a.csv"), b({"x", "T", "T_se"}, "b.csv");
  a.add_row({0.1, 1.0, 0.1});
  a.add_row({0.2, 2.0, 0.2});
  a.add_row({0.3, 3.0, 0.1});
  b.add_row({0.1, 1.3, 0.2});
  b.add_row({0.2, 2.0, 0.2});
  b.add_row({0.3, 2.6, 0.3});
  const auto check = compare::check_scatter({a, b}, "T");
  CHECK(check.chi2 == doctest::Approx(3 * 0.25 / 0.23).epsilon(1e-12));
  CHECK(check.dof == 3);
  CHECK(check.birge_ratio() == doctest::Approx(std::sqrt(0.25 / 0.23)).epsilon(1e-12));
  CHECK(check.effective_dof == doctest::Approx(0.013225 / 0.004725).epsilon(1e-12));
  CHECK(check.significant_ratio() == doctest::Approx(1.6403).epsilon(1e-4));
  CHECK_FALSE(check.significant());

  // and on 2 runs × 200 strips (dof = 200, dof_eff = 147.9): right errors give R = 1 ± 0.17; errors
  // 1.5 times too small give R = 1.5 ± 0.26, beyond the limit 1.11 (missed with probability < 1e-6)
  std::mt19937_64 rng(3);
  const auto right = synthetic_runs(2, 200, 1.0, 1.0, rng);
  CHECK(std::abs(compare::check_scatter(right, "T").birge_ratio() - 1) <
        three_sigma_of_R(1.0, compare::check_scatter(right, "T").effective_dof));
  const auto small = synthetic_runs(2, 200, 1.5, 1.0, rng);
  const auto check_small = compare::check_scatter(small, "T");
  CHECK(std::abs(check_small.birge_ratio() - 1.5) <
        three_sigma_of_R(1.5, check_small.effective_dof));
  CHECK(check_small.significant());
  std::vector<std::string> warnings;
  const Table c = compare::combine_runs(small, warnings);
  CHECK(c.column("T_se")[0] ==
        doctest::Approx(check_small.birge_ratio() * unscaled_se(small, "T", 0)).epsilon(1e-14));
}

TEST_CASE("combine: zero standard errors are left out of the check, never a NaN") {
  std::mt19937_64 rng(4);
  auto runs = synthetic_runs(4, 28, 1.0, 1.0, rng);
  // γ at e = 1: zero in every strip, with a zero error
  for (auto& run : runs) run.add_column("gamma", std::vector<double>(28, 0.0));
  for (auto& run : runs) run.add_column("gamma_se", std::vector<double>(28, 0.0));
  // T: a zero error in one run at strip 5, where the runs differ; q: at strip 9, where they agree
  runs[1] = with_entry(runs[1], "T_se", 5, 0.0);
  runs[1] = with_entry(runs[1], "q_se", 9, 0.0);
  for (auto& run : runs) run = with_entry(run, "q", 9, 2.0);

  const auto gamma = compare::check_scatter(runs, "gamma");
  CHECK(gamma.dof == 0);
  CHECK(gamma.left_out.size() == 28);
  CHECK(gamma.birge_ratio() == 0.0);
  CHECK_FALSE(gamma.significant());
  const auto T = compare::check_scatter(runs, "T");
  CHECK(T.left_out == std::vector<std::size_t>{5});
  CHECK(T.dof == 27 * 3);
  CHECK(std::isfinite(T.birge_ratio()));
  CHECK(compare::check_scatter(runs, "q").left_out == std::vector<std::size_t>{9});

  std::vector<std::string> warnings;
  const Table c = compare::combine_runs(runs, warnings);
  for (const char* name : {"T_se", "q_se", "gamma_se"})
    for (double v : c.column(name)) CHECK(std::isfinite(v));
  CHECK(c.column("gamma_se") == std::vector<double>(28, 0.0));
  CHECK(has_comment(c, "gamma: scatter not checked"));
  CHECK(has_comment(c, "1 of 28 strips left out: a zero T_se in some run"));
  REQUIRE(warnings.size() == 1);  // T at strip 5 only: q agrees where its error is zero
  CHECK(warnings[0].find("T_se is zero in some run at x = ") != std::string::npos);
}

TEST_CASE("combine: a user's own table: any NAME with NAME_se is checked") {
  // columns y, y_se and an error column without its quantity (z_se): y is checked, z_se combined
  Table a({"x", "y", "y_se", "z_se"}, "mine-1.csv"), b({"x", "y", "y_se", "z_se"}, "mine-2.csv");
  a.add_row({0, 1.0, 0.1, 0.3});
  b.add_row({0, 1.1, 0.1, 0.4});
  std::vector<std::string> warnings;
  const Table c = compare::combine_runs({a, b}, warnings);
  CHECK(has_comment(c, "y: R = 0.707 +- 0.500 (chi2 = 0.5, dof = 1"));  // 0.1²/0.02 = 0.5
  CHECK_FALSE(has_comment(c, "z: "));
  CHECK(c.column("z_se")[0] == doctest::Approx(0.25));  // √(0.3² + 0.4²)/2
  CHECK(warnings.empty());
}

TEST_CASE("combine: strips that move together count as fewer degrees of freedom") {
  // Two runs × 28 strips with right errors whose strips share a common mode (correlation 0.9
  // between any two, as a run's q profile nearly is): each run says so in knudsen md's line,
  // "independent strips of 28 (...): T = 1.224" (28/(1 + 0.81 × 27)). Then dof_eff = max(1,
  // 20.71 × 1.224/28) = 1 and the limit R² > 1 + 2√2 is passed with probability 0.042 (200,000
  // draws of the same statistic, numpy): 16.9 ± 4.0 of 400. Without the line the same draws are
  // rescaled (R² beyond 1 ± 2√(2/20.71)) with probability 0.61: 244 ± 10 of 400.
  std::mt19937_64 rng(6);
  std::normal_distribution<double> gauss;
  const std::size_t strips = 28;
  const double rho = 0.9;
  int scaled_with = 0, scaled_without = 0;
  const int draws = 400;
  for (int m = 0; m < draws; ++m) {
    std::vector<Table> with, without;
    for (int r = 0; r < 2; ++r) {
      Table t({"x", "T", "T_se"}, "run" + std::to_string(r) + ".csv");
      const double common = gauss(rng);
      for (std::size_t i = 0; i < strips; ++i) {
        const double x = (double(i) + 0.5) / double(strips);
        const double se = 0.01 * (1 + 0.5 * std::sin(7 * x));
        t.add_row(
            {x, 1 + x + se * (std::sqrt(rho) * common + std::sqrt(1 - rho) * gauss(rng)), se});
      }
      without.push_back(t);
      t.comments.push_back("independent strips of 28 (a test): T = 1.224");
      with.push_back(std::move(t));
    }
    const auto a = compare::check_scatter(with, "T"), b = compare::check_scatter(without, "T");
    REQUIRE(a.strips_correlated);
    REQUIRE(a.effective_dof == 1.0);
    REQUIRE_FALSE(b.strips_correlated);
    REQUIRE(b.effective_dof == doctest::Approx(20.71).epsilon(1e-3));
    scaled_with += a.significant() || a.significantly_low();
    scaled_without += b.significant() || b.significantly_low();
  }
  MESSAGE("rescaled: " << scaled_with << " of 400 counting the correlation, " << scaled_without
                       << " without");
  CHECK(scaled_with <= int(16.9 + 3 * 4.0));
  CHECK(scaled_without >= int(244 - 3 * 10));
}

TEST_CASE("combine: the combined profile says what its strips are worth, the runs' mean") {
  std::mt19937_64 rng(7);
  auto runs = synthetic_runs(2, 28, 1.0, 1.0, rng);
  runs[0].comments.push_back("independent strips of 28 (one): T = 10, q = 1.5");
  runs[1].comments.push_back("independent strips of 28 (two): T = 12, q = 2.5");
  std::vector<std::string> warnings;
  const Table c = compare::combine_runs(runs, warnings);
  CHECK(has_comment(c, "independent strips of 28 (the mean of the runs'"));
  CHECK(has_comment(c, "): T = 11, q = 2"));
  int lines = 0;
  for (const auto& line : c.comments) lines += line.rfind("independent strips of", 0) == 0;
  CHECK(lines == 1);
  // dof_eff = (Satterthwaite's for the unequal errors) × the mean fraction 11/28
  const auto T = compare::check_scatter(runs, "T");
  std::vector<Table> plain = runs;
  for (auto& run : plain) run.comments.clear();
  CHECK(T.effective_dof ==
        doctest::Approx(compare::check_scatter(plain, "T").effective_dof * 11.0 / 28.0));
  // one run without the line: the strips are taken as independent
  runs[1].comments.pop_back();
  CHECK_FALSE(compare::check_scatter(runs, "T").strips_correlated);
}
