#pragma once
// Natural-parameter continuation: reach a hard problem through a family of easier ones.
//
// From a solution at λ = from, march towards λ = to. Each step predicts along the tangent on the
// current mesh — J du/dλ = −∂F/∂λ, one solve with the collocation Jacobian, ∂F/∂λ by a difference
// of residuals — and corrects with the adaptive solver at a loose tolerance (residual control
// only). An easy step (few Newton iterations) doubles the step, a hard one halves the next, a
// failed one is retried at half the size. At λ = to a last solve meets the full tolerance and error
// control. When the step falls below min_step the continuation gives up with a SolverError that
// names the last parameter value reached.

#include <functional>
#include <memory>
#include <string>

#include "knudsen/bvp/problem.hpp"
#include "knudsen/bvp/solution.hpp"
#include "knudsen/bvp/solver.hpp"

namespace knudsen::bvp {

struct Family {
  std::function<std::shared_ptr<const Problem>(double lambda)> at;
  std::function<std::string(double lambda)> describe;  // "ε = 1e-3", for messages
};

struct ContinuationOptions {
  double initial_step = 0.25;  // in λ (the sign is taken from to − from)
  double min_step = 1e-7;
  double max_step = 1.0;
  int max_steps = 400;
  double intermediate_tolerance = 1e-3;  // of the corrector solves before λ = to
  // The collocation order of those corrector solves, at most the solve's own (the last solve, at
  // λ = to, has the solve's order). At their tolerance order 6 is the fastest: a continuation to
  // Garzó–Dufty at e = 0.5 (tol 1e-3 … 1e-9) took 6.9–8.4 ms at order 10 with order-10
  // correctors and 3.1–4.3 ms with order-6 ones (docs/bvp.md, Speed).
  int intermediate_order = 6;
  // Mesh adaptations a corrector solve may take before its step counts as failed (and is retried
  // at half the size). A step that needs more is too long for the layers it moves; without the
  // cap a hopeless continuation spent minutes adapting each failing step (a fuzzed case: 221 s,
  // 11 s with it), while every hard case of docs/bvp-hard-cases.md needs fewer.
  int corrector_adaptations = 12;
  // Called after every accepted step (a caller can keep the last solution reached for its own
  // diagnostics when the continuation fails).
  std::function<void(double lambda, const Solution& solution)> on_step;
};

// Throws SolverError (with the last λ reached) when the step falls below min_step or max_steps is
// exceeded.
Solution continuation(const Family& family, double from, double to, const Solution& start,
                      const SolverOptions& options, const ContinuationOptions& continuation = {});

// The tangent du/dλ of the family's collocation solution at `solution` (same mesh, nodal values):
// false if the Jacobian is singular there. `step` is the difference quotient's increment.
bool tangent(const Family& family, double lambda, double step, const Solution& solution,
             std::vector<double>& derivative);

}  // namespace knudsen::bvp
