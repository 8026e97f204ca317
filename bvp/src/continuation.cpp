#include "knudsen/bvp/continuation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "knudsen/bvp/collocation.hpp"
#include "knudsen/bvp/mesh.hpp"
#include "knudsen/common/error.hpp"

namespace knudsen::bvp {

bool tangent(const Family& family, double lambda, double step, const Solution& solution,
             std::vector<double>& derivative) {
  const auto here_problem = family.at(lambda);
  const auto there_problem = family.at(lambda + step);
  const Scheme& scheme = solution.scheme();
  const Guess interpolant = guess_from(solution);
  Collocation here(*here_problem, scheme, solution.mesh());
  std::vector<double> u = here.sample(interpolant.values);
  std::vector<double> F0(u.size()), F1(u.size());
  if (!here.residual(u, F0)) return false;
  Collocation there(*there_problem, scheme, solution.mesh());
  if (!there.residual(u, F1)) return false;
  derivative.resize(u.size());
  for (std::size_t i = 0; i < u.size(); ++i) derivative[i] = -(F1[i] - F0[i]) / step;
  Newton newton;
  return newton.solve_linear(here, u, derivative);
}

namespace {

// The solution shifted by Δλ · du/dλ: exact shift at the nodes, linear in between.
Guess predicted(const Solution& solution, const std::vector<double>& derivative, double delta) {
  auto kept = std::make_shared<const Solution>(solution);
  auto shift = std::make_shared<std::vector<double>>(derivative);
  return {solution.mesh(), [kept, shift, delta](double x, std::span<double> y) {
            kept->evaluate(x, y);
            const auto& mesh = kept->mesh();
            const int n = kept->components();
            const int N = kept->intervals();
            int i =
                static_cast<int>(std::upper_bound(mesh.begin(), mesh.end(), x) - mesh.begin()) - 1;
            i = std::clamp(i, 0, N - 1);
            const double t = std::clamp((x - mesh[i]) / (mesh[i + 1] - mesh[i]), 0.0, 1.0);
            for (int c = 0; c < n; ++c) {
              y[c] += delta * ((1 - t) * (*shift)[i * n + c] + t * (*shift)[(i + 1) * n + c]);
            }
          }};
}

void accumulate(SolveStatistics& total, const SolveStatistics& step) {
  total.newton_iterations += step.newton_iterations;
  total.jacobian_evaluations += step.jacobian_evaluations;
  total.mesh_adaptations += step.mesh_adaptations;
}

}  // namespace

Solution continuation(const Family& family, double from, double to, const Solution& start,
                      const SolverOptions& options, const ContinuationOptions& settings) {
  const auto started = std::chrono::steady_clock::now();
  const double direction = to >= from ? 1.0 : -1.0;
  const double span = std::abs(to - from);
  SolverOptions loose = options;
  loose.tolerance = std::max(options.tolerance, settings.intermediate_tolerance);
  loose.estimate_error = false;
  loose.order = std::min(options.order, settings.intermediate_order);
  loose.refine_on_failure = false;  // a failed step is retried smaller, not on a finer mesh
  loose.max_adaptations = std::min(loose.max_adaptations, settings.corrector_adaptations);

  double lambda = from;
  Solution current = start;
  std::vector<double> coarsened = start.mesh();
  double step = std::min(settings.initial_step, settings.max_step);
  SolveStatistics total;
  int steps = 0;
  std::string last_failure;
  while (std::abs(to - lambda) > 1e-14 * std::max(1.0, span)) {
    if (steps >= settings.max_steps) {
      throw SolverError(fmt::format("continuation: {} steps without reaching {}; stopped at {}",
                                    settings.max_steps, family.describe(to),
                                    family.describe(lambda)));
    }
    const double delta = direction * std::min(step, std::abs(to - lambda));
    const double next = std::abs(to - lambda) <= step ? to : lambda + delta;
    // ∂F/∂λ by a difference over a fixed increment (not the step: a small step would drown it
    // in rounding), backwards at the end of the path.
    double difference = direction * 1e-7 * std::max(1.0, std::abs(lambda));
    if ((lambda + difference - to) * direction > 0.0) difference = -difference;
    std::vector<double> derivative;
    std::vector<Guess> attempts;  // tried in order until one converges
    if (tangent(family, lambda, difference, current, derivative)) {
      Guess along_tangent = predicted(current, derivative, next - lambda);
      if (coarsened != current.mesh()) {
        attempts.push_back(along_tangent);
        attempts.back().mesh = coarsened;
      }
      attempts.push_back(std::move(along_tangent));
    }
    attempts.push_back(guess_from(current));  // the tangent can mislead near a fold
    try {
      const auto problem = family.at(next);
      Solution solution;
      for (std::size_t k = 0; k < attempts.size(); ++k) {
        try {
          solution = solve(*problem, attempts[k], loose);
          break;
        } catch (const SolverError&) {
          if (k + 1 == attempts.size()) throw;
        }
      }
      accumulate(total, solution.statistics);
      ++steps;
      const int iterations = solution.statistics.newton_iterations;
      lambda = next;
      current = std::move(solution);
      if (settings.on_step) settings.on_step(lambda, current);
      // Layers move along the path: let the mesh lose the nodes the last step no longer needs.
      coarsened = adapt_mesh(current.mesh(), residual_indicator(*family.at(lambda), current),
                             loose.tolerance, current.scheme().residual_order(), loose.mesh);
      if (iterations <= 6) {
        step = std::min(2.0 * step, settings.max_step);
      } else if (iterations >= 15) {
        step *= 0.5;
      }
    } catch (const SolverError& error) {
      last_failure = error.what();
      step *= 0.5;
      if (step < settings.min_step) {
        throw SolverError(fmt::format(
            "continuation stalled at {} (reached after {} steps; a step of {:.1e} towards {} "
            "failed): {}",
            family.describe(lambda), steps, step, family.describe(to), last_failure));
      }
    }
  }
  Solution final_solution = solve(*family.at(to), guess_from(current), options);
  SolveStatistics& statistics = final_solution.statistics;
  accumulate(statistics, total);
  statistics.continuation_steps = steps;
  statistics.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  statistics.notes.push_back(fmt::format("continuation from {} to {} in {} steps",
                                         family.describe(from), family.describe(to), steps));
  return final_solution;
}

}  // namespace knudsen::bvp
