#pragma once
// A run's files: the profiles as CSV (what `knudsen flux` reads), the time series as CSV, the
// summary as JSON, and everything (profiles with errors, raw strip and block data, series, scene,
// metadata) as HDF5. Each is written to a temporary file and renamed: complete or absent.

#include <string>

#include "knudsen/common/csv.hpp"
#include "knudsen/md/measurements.hpp"
#include "knudsen/md/results.hpp"
#include "knudsen/md/scene.hpp"

namespace knudsen::md {

// The reported strips (wall-adjacent ones left out), columns x, nu, T, q, q_kin, q_coll, gamma
// (those measured) then their *_se, in paper units.
Table profiles_table(const Scene& scene, const RunResults& results);
void write_profiles_csv(const std::string& path, const Scene& scene, const RunResults& results);

// collisions_per_particle, time, T, Z, x_cm, energy_lost
Table series_table(const RunResults& results);
void write_series_csv(const std::string& path, const RunResults& results);

std::string summary_json(const Scene& scene, const RunResults& results);
void write_summary_json(const std::string& path, const Scene& scene, const RunResults& results);

// `measurements` (may be null) supplies the raw per-block sums.
void write_run_hdf5(const std::string& path, const Scene& scene, const RunResults& results,
                    const Measurements* measurements);

}  // namespace knudsen::md
