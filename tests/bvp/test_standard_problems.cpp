// The solver on standard problems with exact solutions: it converges, the returned error estimate
// bounds the true error at the nodes, the estimate meets the tolerance, and on uniform meshes the
// error falls at the scheme's order.

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

#include "knudsen/bvp/collocation.hpp"
#include "knudsen/bvp/continuation.hpp"
#include "knudsen/bvp/newton.hpp"
#include "knudsen/bvp/solver.hpp"
#include "knudsen/common/error.hpp"
#include "standard_problems.hpp"

using namespace knudsen;
using testing::StandardProblem;

namespace {

// max over the nodes of |y − y_exact| / (1 + |y_exact|), both components: the measure the error
// estimate is stated in.
double nodal_error(const StandardProblem& p, const bvp::Solution& s) {
  double worst = 0.0;
  for (int i = 0; i <= s.intervals(); ++i) {
    const double x = s.mesh()[i];
    const double y = p.exact(x), slope = p.exact_slope(x);
    worst = std::max(worst, std::abs(s.node(i)[0] - y) / (1 + std::abs(y)));
    worst = std::max(worst, std::abs(s.node(i)[1] - slope) / (1 + std::abs(slope)));
  }
  return worst;
}

bvp::Solution solve(const StandardProblem& p, int order, double tol) {
  bvp::SolverOptions options;
  options.order = order;
  options.tolerance = tol;
  return bvp::solve(*p.problem, bvp::guess_from(*p.problem, 10, p.guess), options);
}

void check_bounded(const StandardProblem& p, const bvp::Solution& s, double tol) {
  const double error = nodal_error(p, s);
  CAPTURE(s.intervals());
  CAPTURE(error);
  CAPTURE(s.statistics.error_estimate);
  CHECK(s.statistics.converged);
  CHECK(s.statistics.residual_estimate <= tol);
  CHECK(s.statistics.error_estimate <= tol);
  CHECK(error <= s.statistics.error_estimate);
}

}  // namespace

TEST_CASE("linear singular-perturbation problems T1, T2, T4, T6, T9 at eps = 1e-2 ... 1e-4") {
  constexpr double tol = 1e-6;
  for (int order : {4, 6, 8, 10}) {
    for (double eps : {1e-2, 1e-3, 1e-4}) {
      for (const StandardProblem& p : {testing::t1(eps), testing::t2(eps), testing::t4(eps),
                                       testing::t6(eps), testing::t9(eps)}) {
        CAPTURE(p.name);
        CAPTURE(order);
        CAPTURE(eps);
        check_bounded(p, solve(p, order, tol), tol);
      }
    }
  }
}

TEST_CASE("thin boundary layers: eps y'' = y' (T2) at eps = 1e-5 and 1e-6") {
  for (double eps : {1e-5, 1e-6}) {
    CAPTURE(eps);
    const StandardProblem p = testing::t2(eps);
    check_bounded(p, solve(p, 6, 1e-6), 1e-6);
  }
}

TEST_CASE("nonlinear T21 at eps = 1e-2 ... 1e-4, and T9 where a residual test alone is fooled") {
  for (int order : {4, 6, 8, 10}) {
    for (double eps : {1e-2, 1e-3, 1e-4}) {
      CAPTURE(order);
      CAPTURE(eps);
      const StandardProblem p = testing::t21(eps);
      check_bounded(p, solve(p, order, 1e-6), 1e-6);
    }
  }
  // At a loose tolerance T9's residual passes on meshes whose error is far larger; the error
  // control does not let that through.
  const StandardProblem p = testing::t9(1e-4);
  check_bounded(p, solve(p, 4, 1e-3), 1e-3);
}

TEST_CASE("the corner layer T20: directly at eps = 1e-2, by continuation in eps to 1e-4") {
  const StandardProblem direct = testing::t20(1e-2);
  check_bounded(direct, solve(direct, 6, 1e-6), 1e-6);
  const bvp::Family family{
      [](double lambda) -> std::shared_ptr<const bvp::Problem> {
        return testing::t20(std::pow(10.0, lambda)).problem;
      },
      [](double lambda) { return "eps = " + std::to_string(std::pow(10.0, lambda)); }};
  for (int order : {4, 6, 8, 10}) {
    CAPTURE(order);
    bvp::SolverOptions options;
    options.order = order;
    const StandardProblem start = testing::t20(1e-1);
    const bvp::Solution first =
        bvp::solve(*start.problem, bvp::guess_from(*start.problem, 10, start.guess), options);
    for (double eps : {1e-3, 1e-4}) {
      CAPTURE(eps);
      // the steps before the last at order min(order, 6), the last at the order asked for
      bvp::ContinuationOptions settings;
      std::vector<int> step_orders;
      settings.on_step = [&](double, const bvp::Solution& step) {
        step_orders.push_back(step.scheme().order());
      };
      const bvp::Solution s =
          bvp::continuation(family, -1.0, std::log10(eps), first, options, settings);
      check_bounded(testing::t20(eps), s, 1e-6);
      CHECK(s.scheme().order() == order);
      REQUIRE(!step_orders.empty());
      for (int step_order : step_orders) CHECK(step_order == std::min(order, 6));
      CHECK(s.statistics.continuation_steps >= 1);
    }
  }
}

TEST_CASE("Bratu's problem: both solutions at lambda = 1, from different guesses") {
  // exact: y(½) = 2 ln cosh(θ/4), θ = 1.5171645990507544 (lower), 10.938702772122107 (upper)
  const StandardProblem lower = testing::bratu(1.0, 1.5171645990507544, 0.0);
  const StandardProblem upper = testing::bratu(1.0, 10.938702772122107, 4.0);
  for (int order : {4, 6, 8, 10}) {
    CAPTURE(order);
    const bvp::Solution low = solve(lower, order, 1e-8);
    check_bounded(lower, low, 1e-8);
    double mid[2];
    low.evaluate(0.5, mid);
    CHECK(mid[0] == doctest::Approx(0.1405392144004718).epsilon(1e-7));
    const bvp::Solution up = solve(upper, order, 1e-8);
    check_bounded(upper, up, 1e-8);
    up.evaluate(0.5, mid);
    CHECK(mid[0] == doctest::Approx(2 * std::log(std::cosh(10.938702772122107 / 4))).epsilon(1e-7));
  }
}

TEST_CASE("Troesch's problem at mu = 5 and 10 from a straight line") {
  // y'(0) from the literature (solver-lessons.md)
  for (auto [mu, slope] :
       {std::pair{5.0, 0.0457504614063187}, std::pair{10.0, 3.58337784630814e-4}}) {
    for (int order : {4, 6, 8, 10}) {
      CAPTURE(mu);
      CAPTURE(order);
      const StandardProblem p = testing::troesch(mu);
      const bvp::Solution s = solve(p, order, 1e-8);
      CHECK(s.statistics.converged);
      CHECK(std::abs(s.node(0)[1] - slope) <= s.statistics.error_estimate * (1 + slope));
      CHECK(s.node(0)[1] == doctest::Approx(slope).epsilon(1e-6));
    }
  }
}

TEST_CASE("on uniform meshes the nodal error falls at the scheme's order") {
  // Bratu (lower branch) and T1 at eps = 0.1: smooth, so the asymptotic order shows on coarse
  // meshes; the observed order log2(e_N / e_2N) must be within 0.35 of 2s − 2.
  for (const StandardProblem& p :
       {testing::bratu(1.0, 1.5171645990507544, 0.0), testing::t1(0.1)}) {
    for (int order : {4, 6, 8, 10}) {
      CAPTURE(p.name);
      CAPTURE(order);
      // At order 10 the lower Bratu solution is too smooth for this: its nodal error reaches
      // rounding (6e-15 at N = 4) while the observed order is still above its limit (10.7 from
      // N = 1 to 2, 10.4 from 2 to 4). T1 shows the order from N = 1 (10.2, then 10.1).
      if (order == 10 && p.name == "Bratu") continue;
      bvp::SolverOptions options;
      options.order = order;
      options.tolerance = 1e-10;
      // the coarsest meshes whose errors stay well above rounding at the finest (4 × first)
      const int first = order == 10 ? 1 : order == 8 ? 2 : 4;
      std::vector<double> errors;
      for (int N = first; N <= 4 * first; N *= 2) {
        const bvp::Solution s =
            bvp::solve_on_mesh(*p.problem, bvp::guess_from(*p.problem, N, p.guess), options);
        errors.push_back(nodal_error(p, s));
      }
      for (std::size_t k = 0; k + 1 < errors.size(); ++k) {
        const double observed = std::log2(errors[k] / errors[k + 1]);
        CAPTURE(errors[k]);
        CHECK(observed == doctest::Approx(order).epsilon(0.35 / order));
      }
    }
  }
}

TEST_CASE("non-separated boundary conditions through separate()") {
  // y'' = y with y(0) + y(1) = 1 + e and y'(1) − y(0) = e − 1: the unique solution is e^x.
  bvp::ProblemFunctions f;
  f.components = 2;
  f.left_conditions = 0;
  f.rhs = [](double, std::span<const double> y, std::span<double> dy) {
    dy[0] = y[1];
    dy[1] = y[0];
  };
  f.right_boundary = [](std::span<const double>, std::span<double>) {};
  const auto system = std::make_shared<bvp::FunctionProblem>(f);
  const auto problem = bvp::separate(
      system, {[](std::span<const double> ya, std::span<const double> yb, std::span<double> g) {
                 g[0] = ya[0] + yb[0] - (1 + std::numbers::e);
                 g[1] = yb[1] - ya[0] - (std::numbers::e - 1);
               },
               {}});
  const bvp::Solution s = bvp::solve(*problem,
                                     bvp::guess_from(*problem, 8,
                                                     [](double, std::span<double> y) {
                                                       for (double& v : y) v = 1.0;
                                                     }),
                                     {});
  for (double x : {0.0, 0.3, 1.0}) {
    double y[4];
    s.evaluate(x, y);
    CHECK(y[0] == doctest::Approx(std::exp(x)).epsilon(1e-6));
  }
}

TEST_CASE("without a Jacobian the forward-difference fallback finds the same solution") {
  const StandardProblem p = testing::t21(1e-3);
  bvp::ProblemFunctions f;
  f.components = 2;
  f.left_conditions = 1;
  const double eps = 1e-3, r = 1 / std::sqrt(eps);
  f.rhs = [=](double x, std::span<const double> y, std::span<double> dy) {
    dy[0] = y[1];
    dy[1] = (y[0] + y[0] * y[0] - std::exp(-2 * x * r)) / eps;
  };
  f.left_boundary = [](std::span<const double> y, std::span<double> g) { g[0] = y[0] - 1; };
  f.right_boundary = [=](std::span<const double> y, std::span<double> g) {
    g[0] = y[0] - std::exp(-r);
  };
  const bvp::FunctionProblem without(f);
  bvp::SolverOptions options;
  const bvp::Solution s = bvp::solve(without, bvp::guess_from(without, 10, p.guess), options);
  check_bounded(p, s, 1e-6);
}

TEST_CASE("failures are SolverErrors that say why, not profiles") {
  // Bratu beyond the fold (λ = 4 > λc ≈ 3.5138) has no solution.
  const StandardProblem none = testing::bratu(4.0, 1.0, 0.0);
  try {
    solve(none, 6, 1e-6);
    FAIL("a problem without solution returned one");
  } catch (const SolverError& error) {
    CHECK(std::string(error.what()).find("Newton") != std::string::npos);
  }
  // A tolerance out of reach of the mesh limit says where it stopped.
  const StandardProblem p = testing::t2(1e-4);
  bvp::SolverOptions options;
  options.tolerance = 1e-10;
  options.mesh.max_intervals = 40;
  try {
    bvp::solve(*p.problem, bvp::guess_from(*p.problem, 10, p.guess), options);
    FAIL("the mesh limit was ignored");
  } catch (const SolverError& error) {
    const std::string message = error.what();
    CHECK(message.find("was not met") != std::string::npos);
    CHECK(message.find("intervals") != std::string::npos);
  }
  // Continuation across the fold stalls and names the last parameter value reached.
  const bvp::Family bratu{[](double lambda) -> std::shared_ptr<const bvp::Problem> {
                            return testing::bratu(lambda, 1.0, 0.0).problem;
                          },
                          [](double lambda) { return "lambda = " + std::to_string(lambda); }};
  const StandardProblem start = testing::bratu(1.0, 1.5171645990507544, 0.0);
  const bvp::Solution first = solve(start, 6, 1e-6);
  bvp::ContinuationOptions settings;
  settings.min_step = 1e-4;
  try {
    bvp::continuation(bratu, 1.0, 4.0, first, {}, settings);
    FAIL("continuation went through a fold");
  } catch (const SolverError& error) {
    const std::string message = error.what();
    CAPTURE(message);
    CHECK(message.find("continuation stalled at lambda = 3.5") != std::string::npos);
  }
  CHECK_THROWS_AS(solve(testing::t1(0.1), 6, 0.0), InputError);
}

TEST_CASE("kinsol_max_iterations hands a slow KINSOL over to the damped Newton, same answer") {
  // Troesch at mu = 10 from a straight line on 20 intervals: KINSOL needs 11 steps; allowed 2,
  // the error-based damped Newton finishes from its iterate.
  const StandardProblem p = testing::troesch(10.0);
  bvp::Collocation collocation(*p.problem, bvp::Scheme::of_order(6), bvp::uniform_mesh(0, 1, 20));
  bvp::NewtonOptions options;
  options.tolerance = 1e-10;
  std::vector<std::vector<double>> answers;
  std::vector<bvp::NewtonReport> reports;
  for (int budget : {0, 2}) {
    options.kinsol_max_iterations = budget;
    std::vector<double> u = collocation.sample(p.guess);
    bvp::Newton newton;
    reports.push_back(newton.solve(collocation, u, options));
    answers.push_back(u);
  }
  CHECK(reports[0].converged);
  CHECK(reports[0].method == "kinsol");
  CHECK(reports[0].iterations > 2);  // (else the budget below would not bind)
  CHECK(reports[1].converged);
  CHECK(reports[1].method == "damped newton");
  double difference = 0.0;
  for (std::size_t i = 0; i < answers[0].size(); ++i) {
    difference = std::max(difference,
                          std::abs(answers[0][i] - answers[1][i]) / (1 + std::abs(answers[0][i])));
  }
  CHECK(difference < 1e-9);  // both within their Newton tolerance, 1e-10, of the same root
}

TEST_CASE("a pooled KINSOL instance gives the answer of a fresh one, whatever it solved before") {
  // Newton keeps KINSOL instances for reuse by size (newton.cpp): one that last solved Bratu on
  // 7 intervals, or that a Newton had for another size, must leave no trace in Troesch's
  // iterates on 7 intervals, where KINSOL's line search shortens steps (its scaling and step
  // bound then matter). A new thread has an empty pool: its instance is fresh.
  const StandardProblem troesch = testing::troesch(10.0);
  const StandardProblem bratu = testing::bratu(1.0, 1.5171645990507544, 0.1);
  const bvp::Scheme& scheme = bvp::Scheme::of_order(6);
  bvp::Collocation troesch_system(*troesch.problem, scheme, bvp::uniform_mesh(0, 1, 7));
  bvp::Collocation bratu_system(*bratu.problem, scheme, bvp::uniform_mesh(0, 1, 7));
  bvp::Collocation finer_system(*troesch.problem, scheme, bvp::uniform_mesh(0, 1, 20));
  REQUIRE(troesch_system.size() == bratu_system.size());
  bvp::NewtonOptions options;
  options.tolerance = 1e-10;
  const auto solve = [&](bvp::Newton& newton, bvp::Collocation& system, const StandardProblem& p) {
    std::vector<double> u = system.sample(p.guess);
    const bvp::NewtonReport report = newton.solve(system, u, options);
    REQUIRE(report.converged);
    return std::make_pair(u, report);
  };
  std::pair<std::vector<double>, bvp::NewtonReport> fresh;
  std::thread([&] {
    bvp::Newton newton;
    fresh = solve(newton, troesch_system, troesch);
  }).join();
  {
    bvp::Newton first;
    solve(first, bratu_system, bratu);  // its instance goes back to the pool
  }
  bvp::Newton newton;
  const auto reused = solve(newton, troesch_system, troesch);  // takes Bratu's instance
  solve(newton, finer_system, troesch);                        // another size: another instance
  const auto again = solve(newton, troesch_system, troesch);   // and back
  for (const auto& run : {reused, again}) {
    CHECK(run.first == fresh.first);  // bit for bit
    CHECK(run.second.iterations == fresh.second.iterations);
    CHECK(run.second.jacobians == fresh.second.jacobians);
    CHECK(run.second.method == fresh.second.method);
  }
  CHECK(fresh.second.iterations > 3);  // KINSOL did enough for leftover state to show
}

TEST_CASE("without retry_gentler, a Newton failure on an adapted mesh ends the solve at once") {
  // T2 at eps = 1e-2, made non-evaluable for x in (0.96, 0.964): the first mesh's collocation
  // points miss the gap, the adapted mesh's do not. By default the solver then retries on a
  // gentler mesh and from the initial guess; without the retries it stops there.
  const StandardProblem t2 = testing::t2(1e-2);
  const auto base = t2.problem;
  const auto in_gap = [](double x) { return x > 0.96 && x < 0.964; };
  bvp::ProblemFunctions f;
  f.components = 2;
  f.left_end = 0.0;
  f.right_end = 1.0;
  f.left_conditions = 1;
  f.rhs = [base, in_gap](double x, std::span<const double> y, std::span<double> out) {
    base->rhs(x, y, out);
    if (in_gap(x)) out[1] = NAN;
  };
  f.rhs_jacobian = [base, in_gap](double x, std::span<const double> y, std::span<double> out,
                                  std::span<double> J) {
    base->rhs_jacobian(x, y, out, J);
    if (in_gap(x)) out[1] = NAN;
  };
  f.left_boundary = [base](std::span<const double> y, std::span<double> g) {
    base->left_boundary(y, g);
  };
  f.right_boundary = [base](std::span<const double> y, std::span<double> g) {
    base->right_boundary(y, g);
  };
  const bvp::FunctionProblem gapped(f);
  for (bool retry : {true, false}) {
    bvp::SolverOptions options;
    options.retry_gentler = retry;
    CAPTURE(retry);
    try {
      bvp::solve(gapped, bvp::guess_from(gapped, 10, t2.guess), options);
      FAIL("a problem that cannot be evaluated on the adapted mesh was solved");
    } catch (const SolverError& error) {
      const std::string message = error.what();
      CAPTURE(message);
      CHECK(message.find("did not converge on the adapted mesh") != std::string::npos);
      CHECK((message.find("gentler") != std::string::npos) == retry);
    }
  }
}
