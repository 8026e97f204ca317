#pragma once
// Independent runs of one system (different seeds, e.g. one per core) combined into one profile:
// the mean of each column over the runs, and for a column with a standard error (name_se) the
// standard error of that mean, √(Σ σ_i²)/n. The runs are weighted equally (weights from noisy
// standard errors would bias the mean), so they should be of equal length.
//
// The runs' single-run standard errors are checked against their actual scatter (check_scatter):
// where the runs scatter significantly more than their errors say (errors too small), or
// significantly less (errors too large), name_se is multiplied by the Birge ratio R, the factor
// the runs' own scatter measures: an error bar is a measurement, too large as wrong as too small.

#include <cstddef>
#include <string>
#include <vector>

#include "knudsen/common/csv.hpp"

namespace knudsen::compare {

// How far independent runs of one quantity scatter about their mean, against their standard
// errors: R² = Σ_strips Σ_runs (x_ri − x̄_i)² / ((runs − 1) Σ_strips mean_runs σ_ri²), recorded as
// χ² = dof·R² with dof = (strips used) × (runs − 1), so that E[χ²] = dof when the σ_ri are right
// (combine.cpp says why a ratio of sums and not Σ (x − x̃)²/σ_ri²).
//
// Strips are not independent: a slow mode of the system moves many strips of one run at once (for
// the heat flux, nearly the whole profile). That leaves E[χ²] = dof, so R estimates the errors'
// scale without bias, but χ²'s spread is that of fewer degrees of freedom: with C the correlation
// of one run's strip errors, Var χ² = 2 (runs − 1) tr(C²) instead of 2 dof, i.e. the spread of
// dof · tr(C)²/(strips · tr(C²)) independent terms (Satterthwaite). knudsen md writes tr(C)²/tr(C²)
// per quantity in its header ("independent strips of …", md/output.hpp), and the significance
// limits and R's uncertainty use that effective_dof. Without that line (a profile not from
// knudsen md) the strips are taken as independent. Two runs of a q profile worth
// ~1.3 independent strips give dof_eff ≈ 1.3: no rescaling on the chance value of one χ²₁.
struct ScatterCheck {
  double chi2 = 0;
  std::size_t dof = 0;
  std::vector<std::size_t> left_out;  // rows with a standard error ≤ 0 in some run: no weight
  // The degrees of freedom of R²'s spread: (Σ t1)²/Σ t2 (combine.cpp; = dof when the runs' errors
  // are equal), times (independent strips)/strips when every run says what its strips are worth
  // together; at least 1.
  double effective_dof = 0;
  bool strips_correlated = false;  // the runs said, and effective_dof counts it

  // R = √(χ²/dof): the factor by which the runs scatter more than their errors say (0 if dof = 0)
  double birge_ratio() const;
  // R above which the excess is significant: χ²/dof beyond 1 + 2√(2/dof_eff), two standard
  // deviations of χ²/dof
  double significant_ratio() const;
  bool significant() const { return dof > 0 && birge_ratio() > significant_ratio(); }
  // R below which the shortfall is significant: χ²/dof below 1 − 2√(2/dof_eff) (0 when
  // dof_eff < 8, where no χ²/dof is that far below its mean)
  double significant_low_ratio() const;
  // The runs scatter significantly less than their errors say: the errors are too large.
  bool significantly_low() const { return dof > 0 && birge_ratio() < significant_low_ratio(); }
  // R's own standard deviation, R/√(2 dof_eff) (the delta method on χ²/dof)
  double birge_ratio_uncertainty() const;
};

// The check of column `name` against `name`_se over all rows of the runs (equal rows assumed).
ScatterCheck check_scatter(const std::vector<Table>& runs, const std::string& name);

// InputError naming the file when the runs do not describe the same profile: different columns,
// a different number of rows, or x differing anywhere. `warnings` receives, e.g., that two runs
// share a seed (then they are not independent), or that a quantity's errors were rescaled. The
// output's comments say, per quantity with an _se column, R, dof and whether it was applied.
Table combine_runs(const std::vector<Table>& runs, std::vector<std::string>& warnings);

}  // namespace knudsen::compare
