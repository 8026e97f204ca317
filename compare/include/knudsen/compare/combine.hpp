#pragma once
// Independent runs of one system (different seeds, e.g. one per core) combined into one profile:
// the mean of each column over the runs, and for a column with a standard error (name_se) the
// standard error of that mean, √(Σ σ_i²)/n. The runs are weighted equally (weights from noisy
// standard errors would bias the mean), so they should be of equal length.

#include <string>
#include <vector>

#include "knudsen/common/csv.hpp"

namespace knudsen::compare {

// InputError naming the file when the runs do not describe the same profile: different columns,
// a different number of rows, or x differing anywhere. `warnings` receives, e.g., that two runs
// share a seed (then they are not independent).
Table combine_runs(const std::vector<Table>& runs, std::vector<std::string>& warnings);

}  // namespace knudsen::compare
