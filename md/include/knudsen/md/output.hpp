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

// The profile quantities in the order of the files' columns (those measured, then their *_se).
inline constexpr const char* profile_quantities[] = {"nu", "T", "q", "q_kin", "q_coll", "gamma"};

// The header line that says what a profile's strips are worth together, their errors being
// correlated ("independent strips of 28 (...): nu = 19.7, T = 9.21, q = 1.24, ..."; see
// ProfileColumn::independent_strips): knudsen combine counts its degrees of freedom with it.
inline constexpr const char* independent_strips_prefix = "independent strips of";
std::string independent_strips_line(const StripProfiles& strips, std::size_t reported);

// The comment lines that head a profiles table: the scene's parameters (first, in the form
// "knudsen md <scene>: N = …, nu_bar = …, e = …, L/d = [x, y, z], seed = …"), units, definitions.
std::vector<std::string> profile_comments(const Scene& scene);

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

// A run of several replicas (knudsen md --replicas): `profiles` is their combination (with its
// header lines), `summary` the combined summary JSON; each replica's own run goes under
// /replicas/NNN/ in the layout of write_run_hdf5 (run_file_hdf5.cpp describes both).
struct ReplicaRun {
  const Scene* scene;
  const RunResults* results;
  const Measurements* measurements;  // may be null
};
void write_replicated_run_hdf5(const std::string& path, const Scene& scene, const Table& profiles,
                               const std::string& summary, const std::vector<std::string>& warnings,
                               double wall_seconds, const std::vector<ReplicaRun>& replicas);

// The profiles of a run file, as profiles_table gives them (same columns and comment lines, from
// the file's /profiles and /scene; a replicated run's combined profiles with the header lines of
// their combination). InputError naming the file when it is not a knudsen md run.
Table read_run_profiles(const std::string& path);

// What a run file holds for a reader (the Python module's knudsen.md.load): the scene's TOML
// text, the summary JSON (summary_json's), the profiles (read_run_profiles') and the time series
// (series_table's columns).
struct RunFile {
  std::string scene;
  std::string summary;
  Table profiles;
  Table series;
};
RunFile read_run_file(const std::string& path);

// A single run file's raw blocks, for analysing them again with compute_results (e.g. its first
// part as a shorter run): the scene, what the measurements collected (no time series), and the
// collisions of the collection. `facts.collisions` counts the collection only (the file's
// equilibration is not in the blocks). InputError naming the file when it has no blocks.
struct RunBlocks {
  Scene scene;
  Collection collection;
  RunFacts facts;
};
RunBlocks read_run_blocks(const std::string& path);

}  // namespace knudsen::md
