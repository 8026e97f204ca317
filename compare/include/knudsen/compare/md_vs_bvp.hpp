#pragma once
// MD against the Navier–Stokes BVP with no-slip walls (paper Section 3.2, Figure 8): the BVP is
// solved on the paper's reduced domain (reduced_domain.hpp) and compared with the measured ν and T
// at the measured points.

#include <string>
#include <vector>

#include "knudsen/bvp/conduction.hpp"
#include "knudsen/compare/profile_flux.hpp"
#include "knudsen/compare/reduced_domain.hpp"

namespace knudsen::compare {

struct BvpComparison {
  conduction::Parameters parameters;  // of the reduced problem
  conduction::Result result;
  std::vector<double> nu_bvp;            // at the measured points
  std::vector<double> T_bvp;             // in the profile's temperature unit
  std::vector<double> nu_error_percent;  // 100 (BVP − MD)/MD
  std::vector<double> T_error_percent;
  double nu_max_error_percent = 0.0;  // largest |error|
  double nu_rms_error_percent = 0.0;
  double T_max_error_percent = 0.0;
  double T_rms_error_percent = 0.0;
  // The BVP on `curve_points` uniform points of the reduced domain, mapped back to the full
  // domain's x and the profile's temperature unit (for plotting).
  std::vector<double> curve_x, curve_nu, curve_T;
};

// Solves the reduced problem for `theory` and compares. SolverError if the BVP cannot be solved.
BvpComparison compare_with_bvp(const Profile& profile, const ReducedDomain& domain,
                               const std::string& theory, double restitution,
                               const std::string& radial_distribution,
                               const bvp::SolverOptions& options, int curve_points = 201);

}  // namespace knudsen::compare
