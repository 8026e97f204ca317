// Time of knudsen::conduction::solve for the paper's Fig. 8 cases and two hard cases, at tol 1e-3,
// 1e-6 and 1e-9, for each Lobatto IIIA order, with the error each achieves against a reference
// (the same solver at tol 1e-11, order 8): every solve from scratch, as `knudsen bvp` does it.
//
//   build/bench/bench_bvp --benchmark_repetitions=7 --benchmark_report_aggregates_only=true
//
// Counters: nodes (mesh nodes of the returned solution), error (max over 2001 uniform points of
// the relative error of T and ν), estimate (the solver's own error estimate), ok (1 if solved).
//
// The second method beside it, for the paper's cases: multiple shooting (bvp/shooting.hpp: CVODES
// BDF between 12 uniform nodes, KINSOL on the continuity equations) at integration tolerances
// 1e-4, 1e-6 and 1e-8, started from the order-4 collocation solution at tol 1e-2 (not timed),
// its error measured the same way at the same 2001 points (integrated from the nodes).

#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "knudsen/bvp/conduction.hpp"
#include "knudsen/bvp/mesh.hpp"
#include "knudsen/bvp/shooting.hpp"
#include "knudsen/common/error.hpp"

namespace {

using knudsen::conduction::Parameters;

struct Case {
  std::string name;
  Parameters parameters;
};

std::vector<Case> cases() {
  const auto make = [](std::string theory, double nu_bar, double e, double ratio, double L) {
    Parameters p;
    p.theory = std::move(theory);
    p.nu_bar = nu_bar;
    p.restitution = e;
    p.temperature_ratio = ratio;
    p.L_over_d = L;
    return p;
  };
  return {
      {"fig8a/garzo-dufty", make("garzo-dufty", 0.15, 0.99, 1, 35)},
      {"fig8a/jenkins", make("jenkins", 0.15, 0.99, 1, 35)},
      {"fig8c/garzo-dufty", make("garzo-dufty", 0.025, 0.99, 1, 35)},
      {"fig8c/jenkins", make("jenkins", 0.025, 0.99, 1, 35)},
      // hard: strong dissipation (continuation from the elastic state), and T_H/T_C = 100
      {"hard-e0.5/garzo-dufty", make("garzo-dufty", 0.1, 0.5, 2, 35)},
      {"hard-ratio100/garzo-dufty", make("garzo-dufty", 0.1, 0.9, 100, 35)},
  };
}

constexpr int sample_points = 2001;

// T and ν at the sample points of the reference solution, per case.
const std::vector<knudsen::conduction::State>& reference(const Case& c) {
  static std::map<std::string, std::vector<knudsen::conduction::State>> computed;
  auto found = computed.find(c.name);
  if (found == computed.end()) {
    knudsen::bvp::SolverOptions options;
    options.order = 8;
    options.tolerance = 1e-11;
    const auto result = knudsen::conduction::solve(c.parameters, options);
    found = computed.emplace(c.name, knudsen::conduction::profile(result, sample_points)).first;
  }
  return found->second;
}

double error_against(const knudsen::conduction::Result& result,
                     const std::vector<knudsen::conduction::State>& exact) {
  const auto states = knudsen::conduction::profile(result, sample_points);
  double worst = 0.0;
  for (std::size_t k = 0; k < states.size(); ++k) {
    worst = std::max(worst, std::abs(states[k].T - exact[k].T) / exact[k].T);
    worst = std::max(worst, std::abs(states[k].nu - exact[k].nu) / exact[k].nu);
  }
  return worst;
}

void solve(benchmark::State& state, const Case& c, int order, double tol) {
  knudsen::bvp::SolverOptions options;
  options.order = order;
  options.tolerance = tol;
  const auto& exact = reference(c);
  knudsen::conduction::Result last;
  bool solved = true;
  for (auto _ : state) {
    try {
      last = knudsen::conduction::solve(c.parameters, options);
    } catch (const knudsen::SolverError&) {
      solved = false;
    }
    benchmark::DoNotOptimize(last.solution.nodes().data());
  }
  state.counters["ok"] = solved ? 1 : 0;
  if (solved) {
    state.counters["nodes"] = static_cast<double>(last.solution.mesh().size());
    state.counters["error"] = error_against(last, exact);
    state.counters["estimate"] = last.solution.statistics.error_estimate;
  }
}

void shoot(benchmark::State& state, const Case& c, double tol) {
  const auto& exact = reference(c);
  knudsen::bvp::SolverOptions rough;
  rough.order = 4;
  rough.tolerance = 1e-2;
  const auto start = knudsen::conduction::solve(c.parameters, rough);
  const knudsen::conduction::ConductionProblem problem(c.parameters);
  const auto guess = [&](double x, std::span<double> y) { start.solution.evaluate(x, y); };
  knudsen::bvp::ShootingOptions options;
  options.integration_tolerance = tol;
  knudsen::bvp::ShootingSolution last;
  bool solved = true;
  for (auto _ : state) {
    try {
      last = knudsen::bvp::solve_by_shooting(problem, knudsen::bvp::uniform_mesh(0.0, 1.0, 12),
                                             guess, options);
    } catch (const knudsen::SolverError&) {
      solved = false;
    }
    benchmark::DoNotOptimize(last.values.data());
  }
  state.counters["ok"] = solved ? 1 : 0;
  if (solved) {
    std::vector<double> xs(sample_points);
    for (int k = 0; k < sample_points; ++k) xs[k] = static_cast<double>(k) / (sample_points - 1);
    const std::vector<double> y = knudsen::bvp::shooting_values(problem, last, xs, tol);
    double worst = 0.0;
    for (std::size_t k = 0; k < xs.size(); ++k) {
      const double T = std::exp(y[4 * k + knudsen::conduction::log_temperature]);
      const double nu = problem.packing_fraction(y[4 * k + knudsen::conduction::packing]);
      worst = std::max(worst, std::abs(T - exact[k].T) / exact[k].T);
      worst = std::max(worst, std::abs(nu - exact[k].nu) / exact[k].nu);
    }
    state.counters["nodes"] = 13;
    state.counters["error"] = worst;
  }
}

const bool registered = [] {
  for (const Case& c : cases()) {
    for (int order : {4, 6, 8, 10}) {
      for (double tol : {1e-3, 1e-6, 1e-9}) {
        benchmark::RegisterBenchmark(
            fmt::format("{}/order{}/tol{:.0e}", c.name, order, tol).c_str(),
            [c, order, tol](benchmark::State& state) { solve(state, c, order, tol); })
            ->Unit(benchmark::kMicrosecond);
      }
    }
  }
  for (const Case& c : cases()) {
    if (c.name.rfind("fig8", 0) != 0) continue;
    for (double tol : {1e-4, 1e-6, 1e-8}) {
      benchmark::RegisterBenchmark(fmt::format("{}/shooting/tol{:.0e}", c.name, tol).c_str(),
                                   [c, tol](benchmark::State& state) { shoot(state, c, tol); })
          ->Unit(benchmark::kMicrosecond);
    }
  }
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
