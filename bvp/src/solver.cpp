#include "knudsen/bvp/solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "knudsen/bvp/collocation.hpp"
#include "knudsen/common/error.hpp"

namespace knudsen::bvp {

Guess guess_from(const Solution& solution) {
  auto kept = std::make_shared<const Solution>(solution);
  const auto& mesh = solution.adapted_mesh.empty() ? solution.mesh() : solution.adapted_mesh;
  return {mesh, [kept](double x, std::span<double> y) { kept->evaluate(x, y); }};
}

Guess guess_from(const Problem& problem, int intervals,
                 std::function<void(double, std::span<double>)> values) {
  return {uniform_mesh(problem.left_end(), problem.right_end(), intervals), std::move(values)};
}

namespace {

using Clock = std::chrono::steady_clock;

NewtonOptions newton_options(const SolverOptions& options) {
  NewtonOptions newton = options.newton;
  newton.tolerance = std::max(options.newton_tolerance_factor * options.tolerance, 1e-13);
  // A Newton that stops contracting has reached round-off: accepted below a tenth of the tolerance
  // or a thousand rounding units, whichever is larger (a component that crosses zero, such as the
  // conduction problem's heat flux at the centre, is measured absolutely there).
  newton.stagnation_tolerance =
      std::max(0.1 * options.tolerance, 1e3 * std::numeric_limits<double>::epsilon());
  return newton;
}

void check_options(const Problem& problem, const SolverOptions& options) {
  if (!(options.tolerance > 0.0) || !std::isfinite(options.tolerance)) {
    throw InputError(fmt::format("the tolerance must be positive, got {}", options.tolerance));
  }
  if (problem.components() < 1) throw InputError("the problem has no components");
}

struct MeshSolve {
  bool converged = false;
  Solution solution;
  NewtonReport report;
};

MeshSolve solve_mesh(const Problem& problem, const Scheme& scheme, const std::vector<double>& mesh,
                     const std::function<void(double, std::span<double>)>& guess, Newton& newton,
                     const NewtonOptions& options, SolveStatistics& statistics) {
  Collocation collocation(problem, scheme, mesh);
  std::vector<double> u = collocation.sample(guess);
  MeshSolve result;
  result.report = newton.solve(collocation, u, options);
  statistics.newton_iterations += result.report.iterations;
  statistics.jacobian_evaluations += result.report.jacobians;
  if (result.report.converged) {
    result.converged = true;
    result.solution = collocation.solution(u);
  }
  return result;
}

double shortest_interval(const std::vector<double>& mesh) {
  double shortest = INFINITY;
  for (std::size_t i = 0; i + 1 < mesh.size(); ++i)
    shortest = std::min(shortest, mesh[i + 1] - mesh[i]);
  return shortest;
}

double maximum(const std::vector<double>& v) {
  double worst = 0.0;
  for (double x : v) worst = std::max(worst, std::isnan(x) ? INFINITY : x);
  return worst;
}

// Weighted difference at the coarse nodes between a solution and its halved-mesh counterpart,
// per coarse node.
std::vector<double> node_differences(const Solution& coarse, const Solution& fine) {
  const int n = coarse.components();
  std::vector<double> difference(coarse.intervals() + 1);
  for (int i = 0; i <= coarse.intervals(); ++i) {
    const auto yc = coarse.node(i);
    const auto yf = fine.node(2 * i);
    double worst = 0.0;
    for (int c = 0; c < n; ++c)
      worst = std::max(worst, std::abs(yc[c] - yf[c]) / (1.0 + std::abs(yf[c])));
    difference[i] = worst;
  }
  return difference;
}

}  // namespace

Solution solve_on_mesh(const Problem& problem, const Guess& guess, const SolverOptions& options) {
  check_options(problem, options);
  const auto start = Clock::now();
  const Scheme& scheme = Scheme::of_order(options.order);
  Newton newton;
  SolveStatistics statistics;
  MeshSolve result = solve_mesh(problem, scheme, guess.mesh, guess.values, newton,
                                newton_options(options), statistics);
  if (!result.converged) {
    throw SolverError(
        fmt::format("Newton's method did not converge on the mesh of {} intervals: {}",
                    guess.mesh.size() - 1, result.report.failure));
  }
  Solution solution = std::move(result.solution);
  statistics.converged = true;
  statistics.residual_estimate = maximum(residual_indicator(problem, solution));
  statistics.error_estimate = NAN;
  statistics.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  solution.statistics = statistics;
  return solution;
}

Solution solve(const Problem& problem, const Guess& guess, const SolverOptions& options) {
  check_options(problem, options);
  const auto start = Clock::now();
  const Scheme& scheme = Scheme::of_order(options.order);
  const NewtonOptions newton_settings = newton_options(options);
  const double tol = options.tolerance;
  Newton newton;
  SolveStatistics statistics;

  std::vector<double> mesh = guess.mesh;
  if (mesh.size() < 2) mesh = uniform_mesh(problem.left_end(), problem.right_end(), 10);
  std::function<void(double, std::span<double>)> values = guess.values;

  // 1. The first mesh, refined uniformly if Newton cannot solve the discrete problem on it.
  MeshSolve current =
      solve_mesh(problem, scheme, mesh, values, newton, newton_settings, statistics);
  std::string first_failure = current.report.failure;
  for (int factor : {4, 16}) {
    if (current.converged || !options.refine_on_failure) break;
    if ((static_cast<int>(mesh.size()) - 1) * factor > options.mesh.max_intervals) break;
    std::vector<double> finer = refined(mesh, factor);
    current = solve_mesh(problem, scheme, finer, values, newton, newton_settings, statistics);
    if (current.converged) {
      statistics.notes.push_back(
          fmt::format("Newton failed on the initial mesh ({}); solved on it refined {}x",
                      first_failure, factor));
      mesh = std::move(finer);
    }
  }
  if (!current.converged) {
    throw SolverError(fmt::format(
        "Newton's method did not converge from the initial guess on the initial mesh of {} "
        "intervals{}: {}",
        mesh.size() - 1, options.refine_on_failure ? " nor on it refined 4x and 16x" : "",
        first_failure));
  }

  double residual = INFINITY, error = INFINITY;
  // The residual reported is the adapted mesh's: a finer solution's is smaller (it falls as h^s),
  // so it bounds it without another sweep of f over the finer mesh.
  const auto accept = [&](Solution accepted, double error_estimate, int adaptations,
                          std::vector<double> adapted_mesh) {
    statistics.converged = true;
    statistics.residual_estimate = residual;
    statistics.error_estimate = error_estimate;
    statistics.mesh_adaptations = adaptations;
    statistics.seconds = std::chrono::duration<double>(Clock::now() - start).count();
    accepted.statistics = statistics;
    accepted.adapted_mesh = std::move(adapted_mesh);
    return accepted;
  };
  int coarsenings = 0;
  constexpr int max_coarsenings = 4;
  for (int adaptation = 0;; ++adaptation) {
    const Solution& solution = current.solution;
    std::vector<double> next_mesh;
    const std::vector<double> indicator = residual_indicator(problem, solution);
    residual = maximum(indicator);
    std::vector<double> last_indicator;
    std::vector<double> coarser;
    if (residual <= tol && coarsenings < max_coarsenings) {
      // A guess can come on a mesh finer than needed (a neighbour's solution, a halved mesh):
      // drop the nodes the residual does not need before paying for the error estimate.
      coarser = adapt_mesh(mesh, indicator, tol, scheme.residual_order(), options.mesh);
    }
    if (residual > tol) {  // 2. residual control
      next_mesh = adapt_mesh(mesh, indicator, tol, scheme.residual_order(), options.mesh);
      last_indicator = indicator;
    } else if (!coarser.empty() && 4 * (coarser.size() - 1) < 3 * (mesh.size() - 1)) {
      next_mesh = std::move(coarser);
      last_indicator.assign(indicator.size(), 0.0);
      ++coarsenings;
    } else if (!options.estimate_error) {
      return accept(Solution(solution), NAN, adaptation, {});
    } else {  // 3. error control on the halved mesh
      const Guess from_coarse = guess_from(solution);
      MeshSolve fine = solve_mesh(problem, scheme, halved(mesh), from_coarse.values, newton,
                                  newton_settings, statistics);
      if (!fine.converged) {
        throw SolverError(fmt::format(
            "Newton's method did not converge on the halved mesh ({} intervals) used for the error "
            "estimate: {}",
            2 * (mesh.size() - 1), fine.report.failure));
      }
      const std::vector<double> difference = node_differences(solution, fine.solution);
      // plus the finer solution's own algebraic error: about its next Newton correction
      error = maximum(difference) + fine.report.correction;
      if (error <= tol) return accept(std::move(fine.solution), error, adaptation, mesh);
      // The nodal error is global: it is made where the residual is large and carried along, so
      // it is not reduced by refining where it shows. Tighten the residual target by the factor
      // the error misses the tolerance by — to the power s/p, the residual falling as h^s and the
      // error as h^p — and refine on the residual.
      const double exponent =
          static_cast<double>(scheme.residual_order()) / static_cast<double>(scheme.order());
      const double target =
          std::min(tol, options.mesh.safety * residual * std::pow(tol / error, exponent));
      MeshOptions refine_only = options.mesh;
      refine_only.max_coarsening = 1.0;
      next_mesh = adapt_mesh(mesh, indicator, target, scheme.residual_order(), refine_only);
      last_indicator = indicator;
      for (double& v : last_indicator) v *= tol / target;  // "failing" in the gentle fallback
      current.solution = std::move(fine.solution);  // the better interpolant for the next guess
    }
    if (next_mesh == mesh) {
      throw SolverError(fmt::format(
          "the tolerance {:.1e} was not met and the mesh cannot be refined further: residual "
          "{:.2e}, error estimate {:.2e} on {} intervals, the shortest of length {:.1e} (f may "
          "not be smooth there)",
          tol, residual, error, mesh.size() - 1, shortest_interval(mesh)));
    }
    if (adaptation + 1 >= options.max_adaptations ||
        static_cast<int>(next_mesh.size()) - 1 > options.mesh.max_intervals) {
      throw SolverError(fmt::format(
          "the tolerance {:.1e} was not met: residual {:.2e}, error estimate {:.2e} on a mesh of "
          "{} "
          "intervals after {} adaptations (the next mesh would have {} intervals; limit {})",
          tol, residual, error, mesh.size() - 1, adaptation, next_mesh.size() - 1,
          options.mesh.max_intervals));
    }
    const Guess from_current = guess_from(current.solution);
    MeshSolve next = solve_mesh(problem, scheme, next_mesh, from_current.values, newton,
                                newton_settings, statistics);
    if (!next.converged) {
      // The interpolant of a poorly resolved solution can be too far from the new discrete
      // solution: step there more gently, bisecting only the intervals that failed.
      const std::vector<double>& failing = last_indicator;
      std::vector<double> gentle;
      gentle.push_back(mesh.front());
      for (std::size_t i = 0; i + 1 < mesh.size(); ++i) {
        if (failing[i] > tol) gentle.push_back(0.5 * (mesh[i] + mesh[i + 1]));
        gentle.push_back(mesh[i + 1]);
      }
      MeshSolve retry = solve_mesh(problem, scheme, gentle, from_current.values, newton,
                                   newton_settings, statistics);
      if (!retry.converged) {
        // A converged but poorly resolved solution can be worse than the user's guess.
        retry = solve_mesh(problem, scheme, next_mesh, guess.values, newton, newton_settings,
                           statistics);
        if (retry.converged) gentle = next_mesh;
      }
      if (!retry.converged) {
        throw SolverError(fmt::format(
            "Newton's method did not converge on the adapted mesh of {} intervals, nor on the "
            "gentler one of {}, from a converged solution on {} intervals (residual {:.2e}) nor "
            "from the initial guess: {}",
            next_mesh.size() - 1, gentle.size() - 1, mesh.size() - 1, residual,
            next.report.failure));
      }
      statistics.notes.push_back(fmt::format(
          "Newton failed on an adapted mesh of {} intervals from the last solution; converged on "
          "{} intervals",
          next_mesh.size() - 1, gentle.size() - 1));
      next_mesh = std::move(gentle);
      next = std::move(retry);
    }
    mesh = std::move(next_mesh);
    current = std::move(next);
  }
}

}  // namespace knudsen::bvp
