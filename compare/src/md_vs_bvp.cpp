#include "knudsen/compare/md_vs_bvp.hpp"

#include <cmath>

namespace knudsen::compare {

BvpComparison compare_with_bvp(const Profile& profile, const ReducedDomain& domain,
                               const std::string& theory, double restitution,
                               const std::string& radial_distribution,
                               const bvp::SolverOptions& options, int curve_points) {
  BvpComparison c;
  c.parameters.theory = theory;
  c.parameters.nu_bar = domain.nu_bar;
  c.parameters.restitution = restitution;
  c.parameters.temperature_ratio = domain.temperature_ratio;
  c.parameters.L_over_d = domain.L_over_d;
  c.parameters.radial_distribution = radial_distribution;
  c.result = conduction::solve(c.parameters, options);

  const conduction::ConductionProblem problem(c.parameters);
  const std::size_t n = profile.x.size();
  double nu_square = 0.0, T_square = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const conduction::State s =
        conduction::state_at(problem, c.result.solution, domain.to_reduced(profile.x[i]));
    c.nu_bvp.push_back(s.nu);
    c.T_bvp.push_back(domain.T_cold * s.T);  // the reduced problem has T_C′ = 1
    c.nu_error_percent.push_back(100.0 * (c.nu_bvp[i] - profile.nu[i]) / profile.nu[i]);
    c.T_error_percent.push_back(100.0 * (c.T_bvp[i] - profile.T[i]) / profile.T[i]);
    c.nu_max_error_percent = std::max(c.nu_max_error_percent, std::abs(c.nu_error_percent[i]));
    c.T_max_error_percent = std::max(c.T_max_error_percent, std::abs(c.T_error_percent[i]));
    nu_square += c.nu_error_percent[i] * c.nu_error_percent[i];
    T_square += c.T_error_percent[i] * c.T_error_percent[i];
  }
  c.nu_rms_error_percent = std::sqrt(nu_square / double(n));
  c.T_rms_error_percent = std::sqrt(T_square / double(n));
  for (const conduction::State& s : conduction::profile(c.result, curve_points)) {
    c.curve_x.push_back(domain.from_reduced(s.x));
    c.curve_nu.push_back(s.nu);
    c.curve_T.push_back(domain.T_cold * s.T);
  }
  return c;
}

}  // namespace knudsen::compare
