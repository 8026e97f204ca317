// knudsen::conduction: the conduction problem of Section 3.2, one case, then a sweep along e with
// each point started from the points before it (what `knudsen bvp --sweep` does).
#include <cstdio>

#include <knudsen/bvp/conduction.hpp>
#include <knudsen/bvp/conduction_sweep.hpp>

int main() {
  using namespace knudsen;
  conduction::Parameters p;  // m = 1, L = 1, T in units of T_C
  p.theory = "garzo-dufty";
  p.nu_bar = 0.05;
  p.restitution = 0.9;
  p.temperature_ratio = 2.0;  // T_H / T_C
  p.L_over_d = 35.0;
  const bvp::SolverOptions options;  // tol 1e-6, order 6
  const conduction::Result result = conduction::solve(p, options);
  for (const conduction::State& s : conduction::profile(result, 5)) {
    std::printf("x = %.2f  T = %.6f  nu = %.6f  q = %.6g\n", s.x, s.T, s.nu, s.q);
  }
  const double e[] = {0.9, 0.925, 0.95, 0.975, 1.0};
  conduction::sweep(conduction::sweep_points(p, "e", e), options,
                    [](std::size_t, const conduction::Parameters& point,
                       const conduction::Result* solved, const SolverError* failure) {
                      if (!solved) {
                        std::printf("e = %.3f: %s\n", point.restitution, failure->what());
                        return;
                      }
                      std::printf("e = %.3f: T(L/2) = %.6f, %zu nodes, %s\n", point.restitution,
                                  conduction::summarize(*solved).T_half,
                                  solved->solution.mesh().size(), solved->strategy.c_str());
                    });
}
