// The conduction problem (paper Section 3.2): exact Jacobian, the invariants the issue names, and
// the hard cases, each either verified independently (mass, energy, CVODES shooting, error
// estimate) or refused with a message that says why.

#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "../theory/finite_difference.hpp"
#include "knudsen/bvp/conduction.hpp"
#include "knudsen/bvp/mesh.hpp"
#include "knudsen/bvp/shooting.hpp"
#include "knudsen/common/error.hpp"

using namespace knudsen;
using conduction::Parameters;

namespace {

Parameters case_of(std::string theory, double nu_bar, double e, double ratio, double L_over_d,
                   std::string g0 = "carnahan-starling") {
  Parameters p;
  p.theory = std::move(theory);
  p.nu_bar = nu_bar;
  p.restitution = e;
  p.temperature_ratio = ratio;
  p.L_over_d = L_over_d;
  p.radial_distribution = std::move(g0);
  return p;
}

bvp::SolverOptions tolerance(double tol, int order = 6) {
  bvp::SolverOptions options;
  options.tolerance = tol;
  options.order = order;
  return options;
}

bool mentions(const std::vector<std::string>& lines, const std::string& fragment) {
  for (const auto& line : lines) {
    if (line.find(fragment) != std::string::npos) return true;
  }
  return false;
}

// Every check of a converged hard case, independent of the collocation equations where possible.
void verify(const conduction::Result& result, double tol) {
  const auto& s = result.solution.statistics;
  CHECK(s.converged);
  CHECK(s.error_estimate <= tol);
  CHECK(s.residual_estimate <= tol);
  // eq 23 and eq 18 by 5-point Gauss quadrature of the interpolant
  CHECK(std::abs(result.checks.mass_defect) <= tol);
  CHECK(std::abs(result.checks.energy_defect) <= tol);
  // CVODES from every node to the next
  const conduction::ConductionProblem problem(result.parameters);
  const bvp::ShootingCheck shooting = bvp::shooting_check(problem, result.solution);
  CAPTURE(shooting.max_mismatch);
  CAPTURE(shooting.worst_x);
  CHECK(shooting.failed_intervals == 0);
  CHECK(shooting.sum_mismatch <= tol);
  // ν beyond random close packing with Carnahan–Starling is always announced
  if (result.checks.max_nu > 0.64 && result.parameters.radial_distribution == "carnahan-starling") {
    CHECK(mentions(result.warnings, "random close packing"));
  } else {
    CHECK_FALSE(mentions(result.warnings, "random close packing"));
  }
}

}  // namespace

TEST_CASE("the conduction problem's Jacobian equals central differences of its right-hand side") {
  for (const char* theory : {"jenkins", "garzo-dufty"}) {
    for (const char* g0 : {"carnahan-starling", "lun-savage"}) {
      const conduction::ConductionProblem problem(case_of(theory, 0.2, 0.7, 2, 35, g0));
      for (auto state : {std::array<double, 4>{0.3, -1.5, 250.0, 0.05},
                         std::array<double, 4>{-4.0, 3.0, -12.0, 0.1},
                         std::array<double, 4>{1.2, -6.0, 3000.0, 0.0}}) {
        double f[4], J[16];
        problem.rhs_jacobian(0.5, state, f, J);
        for (int column = 0; column < 4; ++column) {
          for (int row = 0; row < 4; ++row) {
            const auto component = [&](double v) {
              std::array<double, 4> shifted = state;
              shifted[column] = v;
              double g[4];
              problem.rhs(0.5, shifted, g);
              return g[row];
            };
            const auto d = knudsen::testing::central_difference(
                component, state[column], 1e-4 * (1 + std::abs(state[column])));
            CAPTURE(theory);
            CAPTURE(g0);
            CAPTURE(row);
            CAPTURE(column);
            CHECK(std::abs(J[row * 4 + column] - d.value) <= d.tolerance);
          }
        }
      }
    }
  }
}

TEST_CASE("e = 1 and T_H/T_C = 1: the uniform state with q = 0 comes out exactly") {
  for (const char* theory : {"jenkins", "garzo-dufty"}) {
    const auto result = conduction::solve(case_of(theory, 0.15, 1.0, 1.0, 35), tolerance(1e-6));
    for (const auto& s : conduction::profile(result, 51)) {
      CHECK(s.T == doctest::Approx(1.0).epsilon(1e-14));
      CHECK(s.nu == doctest::Approx(0.15).epsilon(1e-14));
      CHECK(std::abs(s.q) <= 1e-9);
      CHECK(s.nu_cum == doctest::Approx(0.15 * s.x).epsilon(1e-13));
    }
  }
}

TEST_CASE("e = 1: q is constant across the domain, and Jenkins and Garzo-Dufty agree") {
  const double tol = 1e-8;
  const auto jenkins = conduction::solve(case_of("jenkins", 0.1, 1.0, 2.0, 35), tolerance(tol));
  const auto gd = conduction::solve(case_of("garzo-dufty", 0.1, 1.0, 2.0, 35), tolerance(tol));
  const auto a = conduction::profile(jenkins, 101), b = conduction::profile(gd, 101);
  const double q0 = a.front().q;
  CHECK(q0 < 0.0);  // heat flows from the hot wall at x = 1 to the cold one
  for (std::size_t k = 0; k < a.size(); ++k) {
    CHECK(std::abs(a[k].q - q0) <= tol * std::abs(q0));
    CHECK(std::abs(a[k].T - b[k].T) <= tol * (1 + a[k].T));
    CHECK(std::abs(a[k].nu - b[k].nu) <= tol * (1 + a[k].nu));
    CHECK(std::abs(a[k].q - b[k].q) <= tol * (1 + std::abs(a[k].q)));
  }
}

TEST_CASE("T_H/T_C = 1, e < 1: T is symmetric with its minimum at x = L/2; mass and energy hold") {
  const double tol = 1e-8;
  for (const char* theory : {"jenkins", "garzo-dufty"}) {
    CAPTURE(theory);
    const auto result = conduction::solve(case_of(theory, 0.15, 0.99, 1.0, 35), tolerance(tol));
    const auto states = conduction::profile(result, 1001);
    std::size_t coldest = 0;
    for (std::size_t k = 0; k < states.size(); ++k) {
      const auto& mirror = states[states.size() - 1 - k];
      CHECK(std::abs(states[k].T - mirror.T) <= tol * (1 + states[k].T));
      CHECK(std::abs(states[k].q + mirror.q) <= tol * (1 + std::abs(states[k].q)));
      if (states[k].T < states[coldest].T) coldest = k;
    }
    CHECK(std::abs(states[coldest].x - 0.5) <= 1e-3);
    CHECK(std::abs(result.checks.mass_defect) <= tol);
    CHECK(std::abs(result.checks.energy_defect) <= tol);
  }
}

TEST_CASE("profiles converge at the scheme's order under uniform mesh refinement") {
  // Fig. 8a's case on uniform meshes halved in turn: the differences between successive meshes at
  // the coarse nodes fall by 2^p. The meshes are the finest whose differences stay well above
  // rounding: 8, 16, 32 intervals at orders 4 and 6, 4, 8, 16 at order 8 (the last difference
  // 5e-10), and 2 to 16 at order 10, whose rate is taken over the three halvings: step by step it
  // is still pre-asymptotic there (9.3, 11.3, then 4.6 at 4e-14, rounding), over 2 to 16 10.3.
  const Parameters p = case_of("garzo-dufty", 0.15, 0.99, 1.0, 35);
  const conduction::ConductionProblem problem(p);
  const auto reference = conduction::solve(p, tolerance(1e-10));
  for (int order : {4, 6, 8, 10}) {
    CAPTURE(order);
    const std::vector<int> meshes = order <= 6   ? std::vector<int>{8, 16, 32}
                                    : order == 8 ? std::vector<int>{4, 8, 16}
                                                 : std::vector<int>{2, 4, 8, 16};
    std::vector<bvp::Solution> solutions;
    for (int N : meshes) {
      bvp::Guess guess = bvp::guess_from(reference.solution);
      guess.mesh = bvp::uniform_mesh(0.0, 1.0, N);
      solutions.push_back(bvp::solve_on_mesh(problem, guess, tolerance(1e-12, order)));
    }
    std::vector<double> differences;
    for (std::size_t k = 0; k + 1 < solutions.size(); ++k) {
      double worst = 0.0;
      for (int i = 0; i <= solutions[k].intervals(); ++i) {
        for (int c = 0; c < 4; ++c) {
          const double coarse = solutions[k].node(i)[c], fine = solutions[k + 1].node(2 * i)[c];
          worst = std::max(worst, std::abs(coarse - fine) / (1 + std::abs(fine)));
        }
      }
      differences.push_back(worst);
    }
    const double halvings = static_cast<double>(differences.size() - 1);
    CHECK(std::log2(differences.front() / differences.back()) / halvings ==
          doctest::Approx(order).epsilon(0.5 / order));
  }
}

TEST_CASE("the hard cases converge to verified solutions") {
  // All at L/d = 35, e = 0.9, nu-bar = 0.1, T_H/T_C = 2 unless named (issue 3).
  const double tol = 1e-6;
  const std::vector<Parameters> cases = {
      case_of("", 0.1, 0.7, 2, 35),  case_of("", 0.1, 0.5, 2, 35),  case_of("", 0.1, 0.3, 2, 35),
      case_of("", 0.3, 0.9, 2, 35),  case_of("", 0.45, 0.9, 2, 35), case_of("", 0.5, 0.9, 2, 35),
      case_of("", 0.1, 0.9, 15, 35), case_of("", 0.1, 0.9, 50, 35), case_of("", 0.1, 0.9, 100, 35),
      case_of("", 0.1, 0.9, 1, 200), case_of("", 0.1, 0.7, 1, 200), case_of("", 0.1, 0.9, 1, 1000),
      case_of("", 0.1, 0.9, 2, 5),   case_of("", 0.001, 0.9, 2, 35)};
  for (const char* theory : {"jenkins", "garzo-dufty"}) {
    for (Parameters p : cases) {
      p.theory = theory;
      CAPTURE(conduction::describe(p));
      verify(conduction::solve(p, tolerance(tol)), tol);
    }
  }
}

TEST_CASE("orders 8 and 10 (order-6 far phase, order-6 continuation steps) verify, agree with 6") {
  // Fig. 8a from the elastic profile: at order 10 its far phase on two intervals runs at order 6
  // (conduction_solve.cpp). Garzó–Dufty at e = 0.5 needs the continuation from the uniform
  // elastic state; its steps before the last run at order 6 whatever the order asked for
  // (ContinuationOptions::intermediate_order), the last solve at that order. Each profile is
  // verified independently, and the two orders' nodal values differ by at most the sum of their
  // error bounds.
  const double tol = 1e-6;
  for (const Parameters& base : {case_of("", 0.15, 0.99, 1, 35), case_of("", 0.1, 0.5, 2, 35)}) {
    for (const char* theory : {"jenkins", "garzo-dufty"}) {
      Parameters p = base;
      p.theory = theory;
      const conduction::Result six = conduction::solve(p, tolerance(tol, 6));
      for (int order : {8, 10}) {
        CAPTURE(conduction::describe(p));
        CAPTURE(order);
        const conduction::Result other = conduction::solve(p, tolerance(tol, order));
        CHECK(other.solution.scheme().order() == order);
        // the paths this test is for: Fig. 8a from the elastic profile, Garzó–Dufty at e = 0.5 by
        // continuation (Jenkins there is solved either way: by continuation at order 8, from the
        // elastic profile at orders 6 and 10)
        const int steps = other.solution.statistics.continuation_steps;
        if (p.restitution > 0.9) CHECK(steps == 0);
        if (p.restitution < 0.9 && p.theory == "garzo-dufty") CHECK(steps >= 1);
        verify(other, tol);
        std::vector<double> y(4);
        double worst = 0.0;
        for (int i = 0; i <= other.solution.intervals(); ++i) {
          six.solution.evaluate(other.solution.mesh()[i], y);
          for (int c = 0; c < 4; ++c) {
            const double v = other.solution.node(i)[c];
            worst = std::max(worst, std::abs(v - y[c]) / (1 + std::abs(v)));
          }
        }
        CHECK(worst <= 2 * tol);
      }
    }
  }
}

TEST_CASE("L/d = 1000, e = 0.7: a plug within 1e-9 of g0's pole, solved or refused, never wrong") {
  const auto refuses = [](const Parameters& p, double tol) {
    try {
      conduction::solve(p, tolerance(tol));
      FAIL("a tolerance below the closure's precision was claimed");
    } catch (const SolverError& error) {
      const std::string message = error.what();
      CAPTURE(message);
      CHECK(message.find("double precision") != std::string::npos);
      CHECK(message.find("of g0's pole") != std::string::npos);
    }
  };
  // Jenkins: at tol 1e-6 double precision cannot deliver (the closure is evaluated within
  // 2e-10 of the pole, to about 4e-6): a refusal that says so. At tol 1e-3 the mathematically
  // correct profile, verified, with the close-packing warning: T below 1e-30 in the plug.
  const Parameters jenkins = case_of("jenkins", 0.1, 0.7, 1, 1000);
  refuses(jenkins, 1e-6);
  const auto result = conduction::solve(jenkins, tolerance(1e-3));
  verify(result, 1e-3);
  CHECK(result.checks.min_T < 1e-30);
  CHECK(1 - result.checks.max_nu < 1e-9);
  CHECK(std::abs(result.checks.x_max_nu - 0.5) < 1e-3);
  // Garzó–Dufty packs closer still (within 3e-12, T ~ 5e-39): refused even at tol 1e-3.
  refuses(case_of("garzo-dufty", 0.1, 0.7, 1, 1000), 1e-3);
}

TEST_CASE("dense-branch g0: Lun-Savage keeps nu below 0.64; out-of-reach plugs are refused") {
  const auto dense =
      conduction::solve(case_of("jenkins", 0.5, 0.9, 2, 35, "lun-savage"), tolerance(1e-6));
  verify(dense, 1e-6);
  CHECK(dense.checks.max_nu < 0.64);
  CHECK(dense.checks.max_nu > 0.63);
  // at L/d = 1000 the plug would need nu/0.64 closer to 1 than double precision can tell
  try {
    conduction::solve(case_of("jenkins", 0.1, 0.9, 1, 1000, "lun-savage"), tolerance(1e-6));
    FAIL("an unreachable plug was returned");
  } catch (const SolverError& error) {
    CHECK(std::string(error.what()).find("double precision") != std::string::npos);
  }
}

TEST_CASE("bad parameters are InputErrors that name them") {
  const auto rejects = [](Parameters p, const std::string& fragment) {
    try {
      conduction::validate(p);
      FAIL("accepted " << conduction::describe(p));
    } catch (const InputError& error) {
      CHECK(std::string(error.what()).find(fragment) != std::string::npos);
    }
  };
  rejects(case_of("jenkins", 0.0, 0.9, 2, 35), "--nu-bar");
  rejects(case_of("jenkins", 0.64, 0.9, 2, 35), "--nu-bar");
  rejects(case_of("jenkins", 0.1, 0.0, 2, 35), "--e");
  rejects(case_of("jenkins", 0.1, 1.1, 2, 35), "--e");
  rejects(case_of("jenkins", 0.1, 0.9, 0, 35), "--ratio");
  rejects(case_of("jenkins", 0.1, 0.9, 2, 1), "--L-over-d");
  rejects(case_of("jenkin", 0.1, 0.9, 2, 35), "did you mean 'jenkins'");
  rejects(case_of("jenkins", 0.1, 0.9, 2, 35, "cs"), "radial distribution");
}

TEST_CASE("multiple shooting: on Fig. 8a it agrees with the collocation solver") {
  const Parameters p = case_of("garzo-dufty", 0.15, 0.99, 1.0, 35);
  const conduction::Result collocation = conduction::solve(p, tolerance(1e-10, 8));
  const conduction::ConductionProblem problem(p);
  // from a rough guess (the order-4 solution at tol 1e-2) on 12 uniform nodes
  const conduction::Result start = conduction::solve(p, tolerance(1e-2, 4));
  bvp::ShootingOptions shooting;
  shooting.integration_tolerance = 1e-10;
  const bvp::ShootingSolution s = bvp::solve_by_shooting(
      problem, bvp::uniform_mesh(0.0, 1.0, 12),
      [&](double x, std::span<double> y) { start.solution.evaluate(x, y); }, shooting);
  std::vector<double> xs;
  for (int k = 0; k <= 200; ++k) xs.push_back(k / 200.0);
  const std::vector<double> values = bvp::shooting_values(problem, s, xs, 1e-10);
  double worst[4] = {0.0, 0.0, 0.0, 0.0};  // ln T, z, q, nu_cum: |difference| / (1 + |y|)
  for (std::size_t k = 0; k < xs.size(); ++k) {
    double y[4];
    collocation.solution.evaluate(xs[k], y);
    for (int c = 0; c < 4; ++c) {
      worst[c] = std::max(worst[c], std::abs(values[k * 4 + c] - y[c]) / (1.0 + std::abs(y[c])));
    }
  }
  CAPTURE(worst[0]);
  CAPTURE(worst[1]);
  CAPTURE(worst[2]);
  CAPTURE(worst[3]);
  // The collocation solution is good to about 1e-11; the shooting one has BDF's global error, tens
  // of times its tolerance 1e-10 (measured: 4e-9 in ln T, 1e-9 in z, 2e-10 in nu_cum), and more in
  // q, which the walls' conditions tie to T' (measured 3e-6 of |q| ~ 2700): bounds 3-5 times those.
  CHECK(worst[0] < 2e-8);
  CHECK(worst[1] < 1e-8);
  CHECK(worst[2] < 1e-5);
  CHECK(worst[3] < 1e-9);
  CHECK(s.report.converged);
}

TEST_CASE("a Newton solve that starts at its answer factors its own Jacobian (no stale one)") {
  // Fig. 8a at tol 1e-2, order 4: the error estimate's coarse mesh starts from the finer solution,
  // which KINSOL accepts at once (KIN_INITIAL_GUESS_OK); its counters then still held the previous
  // call's Jacobians, on another system of the same size, whose factorisation was used: a crash
  // (SIGSEGV) or a wrong correction. Every order and both theories, at the tolerances around it.
  for (const char* theory : {"jenkins", "garzo-dufty"}) {
    for (int order : {4, 6, 8, 10}) {
      for (double tol : {3e-2, 1e-2, 3e-3}) {
        const Parameters p = case_of(theory, 0.15, 0.99, 1.0, 35);
        CAPTURE(theory);
        CAPTURE(order);
        CAPTURE(tol);
        const conduction::Result r = conduction::solve(p, tolerance(tol, order));
        CHECK(r.solution.statistics.converged);
        CHECK(r.solution.statistics.error_estimate <= tol);
        CHECK(std::abs(r.checks.mass_defect) < tol);  // ν to tol: its mean to tol ν̄
      }
    }
  }
}
