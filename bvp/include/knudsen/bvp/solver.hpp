#pragma once
// The adaptive collocation solver: Newton on a mesh, then error control, then a new mesh.
//
//   1. Solve the collocation equations on the current mesh (newton.hpp). If Newton fails on the
//      first mesh, the discrete problem may be the obstacle (a layer the mesh cannot carry): try
//      again on that mesh refined uniformly 4× and 16× (as COLNEW halves its mesh). A Newton
//      failure on a later mesh is an error: a mesh is never refined on the residual of an
//      unconverged iteration.
//   2. Residual control (bvp4c's and scipy's criterion, on the solution returned): the RMS over
//      each interval of the collocation residual |u' − f(x, u)| / (1 + |f|). The returned
//      solution lives on this mesh halved (step 3), where the residual is about 2^s times
//      smaller, so this mesh must meet 2^(s−1) tol (tol itself without step 3); otherwise
//      re-mesh by equidistributing it (mesh.hpp, indicator order s) and go to 1. Intervals far
//      below it are merged first.
//   3. Error control: solve again on the mesh with every interval halved, from the interpolant.
//      The difference max |u_h − u_{h/2}| / (1 + |u_{h/2}|) over the finer solution's nodes and
//      interior stages (where its error between nodes peaks) bounds the finer solution's error
//      there whenever halving the mesh at least halves the error (asymptotically it divides it by
//      2^p at the nodes, 2^(s+1) between them); the finer solution's last Newton correction is
//      added. It must be ≤ tol, and so must the finer solution's residual, measured on the
//      children of the intervals above tol. The finer solution is returned, with both estimates.
//      A mesh that meets tol itself and is the halving of a coarser one is compared with the
//      solution on that coarser mesh instead, and returned (half a solve, not a solve on it
//      halved). Otherwise: intervals whose difference between the nodes exceeds that at their nodes
//      (local interpolation error) are refined by it; a nodal error (global, made where the
//      residual is large) tightens the residual target by (tol/error)^(s/p); go to 1.
//
// Every failure is a SolverError that says where it stopped: the residual or error reached, the
// mesh size, and Newton's reason.

#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "knudsen/bvp/mesh.hpp"
#include "knudsen/bvp/newton.hpp"
#include "knudsen/bvp/problem.hpp"
#include "knudsen/bvp/solution.hpp"

namespace knudsen::bvp {

struct SolverOptions {
  int order = 6;                  // 4, 6, 8 or 10 (Lobatto IIIA with 3, 4, 5, 6 stages)
  double tolerance = 1e-6;        // on the returned solution's residual and error estimate
  bool estimate_error = true;     // step 3 above; without it the error estimate is not computed
  bool refine_on_failure = true;  // the 4× and 16× retries of step 1 (continuation turns them off)
  // When Newton fails on an adapted mesh: retry on a gentler one, then from the initial guess.
  bool retry_gentler = true;
  int max_adaptations = 40;
  MeshOptions mesh;
  // Newton's tolerance on its last correction is newton_tolerance_factor × tol (but not below
  // 1e-13); newton.max_iterations and newton.use_kinsol are taken from `newton`.
  double newton_tolerance_factor = 1e-3;
  NewtonOptions newton;
};

// The residual the adaptive solve asks of the mesh it adapts (step 2): with the error estimate,
// that mesh is halved for the returned solution, whose residual is about 2^s times smaller, so it
// is held to 2^(s−1) tol (a factor 2 to spare); without it, to tol. s = the scheme's residual
// order.
double adaptation_target(const SolverOptions& options);

// An initial guess: a mesh and a function y(x) (nodal values and interior stage values are
// sampled from it).
struct Guess {
  std::vector<double> mesh;
  std::function<void(double, std::span<double>)> values;
};

// The solution's own mesh and interpolant (kept alive by the guess).
Guess guess_from(const Solution& solution);
// A uniform mesh of `intervals` and a function.
Guess guess_from(const Problem& problem, int intervals,
                 std::function<void(double, std::span<double>)> values);

// The adaptive solve. Throws SolverError when it cannot meet the tolerance (see above).
Solution solve(const Problem& problem, const Guess& guess, const SolverOptions& options);

// One Newton solve on the guess's mesh, no adaptation (for convergence studies and tests); the
// residual estimate is computed, the error estimate is not. Throws SolverError if Newton fails.
Solution solve_on_mesh(const Problem& problem, const Guess& guess, const SolverOptions& options);

}  // namespace knudsen::bvp
