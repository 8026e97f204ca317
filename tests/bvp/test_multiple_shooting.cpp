// Multiple shooting (shooting.hpp), the second method: on problems with exact solutions its
// nodal error falls with the integration tolerance, it finds both of Bratu's solutions, it gets
// Troesch's y'(0) and a thin boundary layer (test_conduction.cpp: it agrees with the collocation
// solver on the paper's Fig. 8a).

#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "knudsen/bvp/mesh.hpp"
#include "knudsen/bvp/shooting.hpp"
#include "knudsen/common/error.hpp"
#include "standard_problems.hpp"

using namespace knudsen;
using knudsen::testing::StandardProblem;

namespace {

double nodal_error(const StandardProblem& p, const bvp::ShootingSolution& s) {
  double worst = 0.0;
  for (std::size_t i = 0; i < s.nodes.size(); ++i) {
    const double x = s.nodes[i];
    const auto y = s.node(static_cast<int>(i));
    worst = std::max(worst, std::abs(y[0] - p.exact(x)) / (1.0 + std::abs(p.exact(x))));
    worst = std::max(worst, std::abs(y[1] - p.exact_slope(x)) / (1.0 + std::abs(p.exact_slope(x))));
  }
  return worst;
}

bvp::ShootingSolution shoot(const StandardProblem& p, int intervals, double tolerance) {
  bvp::ShootingOptions options;
  options.integration_tolerance = tolerance;
  return bvp::solve_by_shooting(*p.problem, bvp::uniform_mesh(0.0, 1.0, intervals), p.guess,
                                options);
}

}  // namespace

TEST_CASE(
    "multiple shooting: the error falls with the integration tolerance, on both of Bratu's "
    "solutions") {
  // Exact solutions as in test_standard_problems.cpp. BDF controls the local error per step; the
  // global error is that accumulated over the steps and amplified by the problem (more on the
  // upper branch): measured 15-400 times the tolerance, falling with it.
  const StandardProblem lower = testing::bratu(1.0, 1.5171645990507544, 0.0);
  const StandardProblem upper = testing::bratu(1.0, 10.938702772122107, 4.0);
  for (const StandardProblem* p : {&lower, &upper}) {
    std::vector<double> errors;
    for (double tolerance : {1e-5, 1e-7, 1e-9}) {
      const bvp::ShootingSolution s = shoot(*p, 8, tolerance);
      CHECK(s.report.converged);
      errors.push_back(nodal_error(*p, s));
      CAPTURE(tolerance);
      CHECK(errors.back() < 1000.0 * tolerance);
    }
    CHECK(errors[2] < 0.01 * errors[0]);  // a tolerance 1e4 times tighter: 100 times smaller
  }
  // the two branches are distinct solutions
  const double mid_lower = shoot(lower, 8, 1e-10).node(4)[0];
  const double mid_upper = shoot(upper, 8, 1e-10).node(4)[0];
  CHECK(mid_lower == doctest::Approx(0.1405392144004718).epsilon(1e-7));
  CHECK(mid_upper ==
        doctest::Approx(2 * std::log(std::cosh(10.938702772122107 / 4))).epsilon(1e-7));
}

TEST_CASE("multiple shooting: Troesch's y'(0), and a boundary layer of width 1e-3") {
  // Troesch at mu = 5: single shooting fails (y'' = mu sinh(mu y) blows up within about 0.1 of x
  // near y = 1 for slopes away from the solution's); 40 nodes keep every interval shorter.
  const StandardProblem troesch = testing::troesch(5.0);
  const bvp::ShootingSolution s = shoot(troesch, 40, 1e-10);
  CHECK(s.node(0)[1] == doctest::Approx(0.0457504614063187).epsilon(1e-6));
  // T2, eps y'' = y' at eps = 1e-3: its growing mode exp(x/eps) grows by exp(h/eps) over every
  // interval, and the continuity equations lose that factor of the integrator's accuracy, so
  // multiple shooting needs h of a few eps everywhere (here exp(5), about 150), not only in the
  // layer; the stiff BDF integrator resolves the layer inside the last intervals.
  const StandardProblem t2 = testing::t2(1e-3);
  const std::vector<double> nodes = bvp::uniform_mesh(0.0, 1.0, 200);
  bvp::ShootingOptions options;
  options.integration_tolerance = 1e-10;
  const bvp::ShootingSolution layer = bvp::solve_by_shooting(*t2.problem, nodes, t2.guess, options);
  double worst = 0.0;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    worst = std::max(worst, std::abs(layer.node(static_cast<int>(i))[0] - t2.exact(nodes[i])));
  }
  CAPTURE(worst);
  CHECK(worst < 1e-6);  // about 150 x 1e-10 per interval, over the layer's few intervals
}

TEST_CASE("multiple shooting: bad input is refused, a failure says why") {
  const StandardProblem bratu = testing::bratu(1.0, 1.5171645990507544, 0.0);
  CHECK_THROWS_AS(bvp::solve_by_shooting(*bratu.problem, {0.0}, bratu.guess), InputError);
  CHECK_THROWS_AS(bvp::solve_by_shooting(*bratu.problem, {0.0, 0.5, 0.5, 1.0}, bratu.guess),
                  InputError);
  bvp::ShootingOptions bad;
  bad.integration_tolerance = 0.0;
  CHECK_THROWS_AS(bvp::solve_by_shooting(*bratu.problem, {0.0, 1.0}, bratu.guess, bad), InputError);
  // Bratu has no solution above lambda of about 3.51: Newton cannot converge
  const StandardProblem none = testing::bratu(4.0, 1.0, 0.0);
  try {
    bvp::solve_by_shooting(*none.problem, bvp::uniform_mesh(0.0, 1.0, 8), none.guess);
    FAIL("expected a SolverError");
  } catch (const SolverError& error) {
    CHECK(std::string(error.what()).find("multiple shooting on 8 intervals") != std::string::npos);
  }
}
