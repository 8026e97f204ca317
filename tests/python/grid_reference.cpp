// The C++ library's map of the conduction problem, for the Python module's tests (test_bvp.py
// compares knudsen.solve_grid with it bit for bit): conduction::sweep_grid over ν̄ = 0.05, 0.1,
// 0.15 (rows) by e = 0.9, 0.95, 1 (columns) at T_H/T_C = 2, L/d = 35, Garzó–Dufty, tol 1e-6,
// order 6; one line per point, row by row,
//   row column nodes error_estimate T_0 T_half T_1 nu_0 nu_half nu_1 q_0 q_1 mass_defect
// every number in the shortest form that reads back exactly.
#include <vector>

#include <fmt/format.h>

#include "knudsen/bvp/conduction.hpp"
#include "knudsen/bvp/conduction_sweep.hpp"

int main() {
  using namespace knudsen;
  const std::vector<double> rows{0.05, 0.1, 0.15}, columns{0.9, 0.95, 1.0};
  conduction::Parameters base;
  base.theory = "garzo-dufty";
  base.temperature_ratio = 2.0;
  base.L_over_d = 35.0;
  std::vector<conduction::Parameters> points;
  for (double nu_bar : rows) {
    conduction::Parameters row = base;
    conduction::set_parameter(row, "nu_bar", nu_bar);
    for (auto& p : conduction::sweep_points(row, "e", columns)) points.push_back(p);
  }
  conduction::sweep_grid(
      points, columns.size(), conduction::solver_options(1e-6, 6),
      [&](std::size_t k, const conduction::Parameters&, const conduction::Result* result,
          const SolverError* failure) {
        if (!result) {
          fmt::print("{} {} failed: {}\n", k / columns.size(), k % columns.size(), failure->what());
          return;
        }
        const conduction::Summary s = conduction::summarize(*result);
        fmt::print("{} {} {} {} {} {} {} {} {} {} {} {} {}\n", k / columns.size(),
                   k % columns.size(), s.nodes, s.error_estimate, s.T_0, s.T_half, s.T_1, s.nu_0,
                   s.nu_half, s.nu_1, s.q_0, s.q_1, s.mass_defect);
      });
}
