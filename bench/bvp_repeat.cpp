// One conduction solve repeated, for profiling where a small solve's time goes (not a benchmark:
// bench_bvp times, this gives callgrind a clean count). The first solve warms up (lazy symbol
// binding, the schemes' tables); instructions per solve are the difference of two counts:
//
//   for n in 1 11; do valgrind --tool=callgrind --callgrind-out-file=cg.$n
//     build/bench/bvp_repeat jenkins 0.025 0.99 1 35 1e-6 6 $n; done   (one line)
//
// Arguments: theory, nu_bar, e, T_H/T_C, L/d, tol, order, repetitions after the warm-up, and
// optionally `residual-only`: residual control alone, as scipy's solve_bvp does (no error
// estimate, so no solve on the halved mesh; SolverOptions::estimate_error = false).

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "knudsen/bvp/conduction.hpp"

int main(int argc, char** argv) try {
  const bool residual_only = argc == 10 && std::string(argv[9]) == "residual-only";
  if (argc != 9 && !residual_only) {
    std::fprintf(stderr,
                 "usage: %s THEORY NU_BAR E RATIO L_OVER_D TOL ORDER REPETITIONS [residual-only]\n",
                 argv[0]);
    return 2;
  }
  knudsen::conduction::Parameters p;
  p.theory = argv[1];
  p.nu_bar = std::atof(argv[2]);
  p.restitution = std::atof(argv[3]);
  p.temperature_ratio = std::atof(argv[4]);
  p.L_over_d = std::atof(argv[5]);
  knudsen::bvp::SolverOptions options;
  options.tolerance = std::atof(argv[6]);
  options.order = std::atoi(argv[7]);
  const int repetitions = std::atoi(argv[8]);
  options.estimate_error = !residual_only;
  auto result = knudsen::conduction::solve(p, options);  // warm-up
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < repetitions; ++k) result = knudsen::conduction::solve(p, options);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("%d solves after the warm-up, %.1f us each, %zu mesh nodes\n", repetitions,
              repetitions > 0 ? 1e6 * seconds / repetitions : 0.0, result.solution.mesh().size());
  return 0;
} catch (const std::exception& error) {
  std::fprintf(stderr, "bvp_repeat: %s\n", error.what());
  return 1;
}
