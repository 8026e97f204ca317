#pragma once
// The mesh rules, all in one place. From an error indicator ε_i per interval that scales as h^q
// (the residual: q = s; the nodal error: q = p), a mesh adapts locally:
//
//   refine   ε_i > tol:  split interval i into d = ⌈(ε_i / (safety · tol))^(1/q)⌉ equal parts
//            (at least 2, at most max_refinement);
//   coarsen  up to max_coarsening neighbours, all below tol, merge when the merged interval's
//            predicted indicator, max ε · (merged length / smallest length)^q, stays below
//            coarsening · tol;
//   grade    an interval more than max_neighbour_ratio times its neighbour is split, the piece next
//            to the small neighbour sized max_neighbour_ratio times it, until no such pair is left
//            (a geometric mesh towards a layer).
//
// The solver calls these only with indicators of a converged Newton iteration.

#include <span>
#include <vector>

namespace knudsen::bvp {

struct MeshOptions {
  int max_intervals = 20000;
  double safety = 0.5;       // refined intervals aim at safety × tol
  double coarsening = 0.05;  // merged intervals are predicted below coarsening × tol
  double max_refinement = 8.0;
  double max_coarsening = 4.0;  // intervals merged into one at most; 1 turns coarsening off
  int min_intervals = 8;        // no coarsening below this many intervals
  double max_neighbour_ratio = 2.0;
  // No interval is made shorter than this times (b − a): below it, nodes stop being distinct in
  // double precision. A layer that would need shorter intervals (or a kink in f) makes the solver
  // give up at the mesh limit instead of splitting forever.
  double min_relative_interval = 1e-12;
};

std::vector<double> uniform_mesh(double a, double b, int intervals);
// Every interval halved (for the Richardson error estimate).
std::vector<double> halved(const std::vector<double>& mesh);
// Every interval split into `factor` equal parts.
std::vector<double> refined(const std::vector<double>& mesh, int factor);
// The adapted mesh for indicator ε (per interval, scaling as h^order) and tolerance tol.
std::vector<double> adapt_mesh(const std::vector<double>& mesh, std::span<const double> indicator,
                               double tolerance, int order, const MeshOptions& options);
// Splits intervals until neighbours differ by at most `ratio` in length (never below
// `min_interval`).
void grade_mesh(std::vector<double>& mesh, double ratio, double min_interval);

}  // namespace knudsen::bvp
