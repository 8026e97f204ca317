#pragma once
// A run's results in the paper's units: m = 1, lengths in units of L_x (x from 0 to 1,
// d = 1/(L_x/d)), temperatures in units of the scene's temperature unit (T_C), so velocities in
// sqrt(T_C/m) and times in L_x / sqrt(T_C/m). Every average comes with a standard error from the
// jackknife over the collection blocks (block averaging; valid when a block is much longer than
// the correlation time, which a few hundred collisions per particle per block assures).

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "knudsen/md/measurements.hpp"
#include "knudsen/md/scene.hpp"

namespace knudsen::md {

struct Estimate {
  double value = 0.0;
  double error = 0.0;  // standard error (jackknife over blocks); NaN with fewer than 2 blocks
};

struct ProfileColumn {
  std::string name;
  std::vector<double> value;
  std::vector<double> error;
  // How many independent measurements the reported strips' values are worth together, their
  // errors being correlated between strips (md::independent_count); NaN when not estimated.
  double independent_strips = std::numeric_limits<double>::quiet_NaN();
};

// One row per strip, all strips (the wall-adjacent ones marked).
struct StripProfiles {
  std::vector<double> x;      // strip centre
  std::vector<double> x_low;  // strip faces
  std::vector<double> x_high;
  std::vector<int> wall_adjacent;      // 1 for the strips touching a wall (not reported)
  std::vector<ProfileColumn> columns;  // nu, n, T, q, q_kin, q_coll, gamma, energy_balance_residual

  const ProfileColumn* find(const std::string& name) const;
  std::vector<std::size_t> reported() const;  // indices of the strips not adjacent to a wall
};

struct RunResults {
  std::size_t N = 0;
  std::uint64_t collisions = 0;          // pair collisions in all (equilibration + collection)
  double collisions_per_particle = 0.0;  // 2 × collisions / N
  std::uint64_t collect_collisions = 0;  // pair collisions during data collection
  double wall_seconds = 0.0;
  double collisions_per_second = 0.0;  // pair collisions per wall-clock second
  std::size_t blocks = 0;
  double collect_time = 0.0;  // duration of data collection

  std::optional<Estimate> T_mean;
  std::optional<Estimate> Z;
  std::optional<Estimate> collision_rate;  // per particle per unit time
  std::optional<Estimate> pressure;
  std::optional<Estimate> collision_rate_identity_residual;  // ω − 6 (Z − 1) √T / (d √π)
  std::optional<Estimate> x_cm;
  std::optional<Estimate> heat_flux_wall_low;   // q_x delivered at x = 0 (energy per area and time)
  std::optional<Estimate> heat_flux_wall_high;  // q_x delivered at x = L_x
  std::optional<Estimate> dissipation_rate;     // energy lost per volume and time, whole box
  std::optional<double> energy_drift_rel;       // |E_end − E_start| / E_start (elastic, no walls)
  double tc_elastic_fraction = 0.0;             // collisions made elastic by the TC model
  std::optional<double> T_drift_rel;  // linear trend over collection, relative to the mean
  std::optional<double> x_cm_drift_rel;

  // energy balance dq/dx = −γ (eq 18) over the reported strips
  std::optional<double> energy_balance_residual_max;     // max |dq/dx + γ|
  std::optional<double> energy_balance_residual_max_se;  // max |dq/dx + γ| / its standard error
  std::optional<double> energy_balance_residual_rms_se;  // rms of (dq/dx + γ) / standard error
  // The same without the two reported strips next to each wall, where the finite differences
  // meet profiles that bend on the scale of the mean free path (the Knudsen layer) and their
  // truncation error, not the balance, dominates.
  std::optional<double> energy_balance_residual_interior_max_se;
  std::optional<double> energy_balance_residual_interior_rms_se;

  StripProfiles strips;
  std::vector<SeriesRow> series;  // time in paper units, x_cm in units of L_x
  std::vector<std::string> warnings;
  std::uint64_t events = 0, crossings = 0, wall_hits = 0, stale = 0;
  std::size_t memory_bytes = 0;
};

// Computes everything from the blocks (`measurements` may be null when nothing was measured).
struct RunFacts {
  std::uint64_t collisions = 0, collect_collisions = 0, events = 0, crossings = 0, wall_hits = 0,
                stale = 0, elastic_by_tc = 0;
  std::optional<double> energy_drift_rel;
  double wall_seconds = 0.0;
  std::size_t memory_bytes = 0;
};
RunResults compute_results(const Scene& scene, const Measurements* measurements,
                           const RunFacts& facts);

// What the measurements collected, on its own: compute_results needs nothing else, so that a run
// file's blocks (read_run_blocks) can be analysed again, e.g. the first part of a long run as a
// shorter run (bench/md_error_calibration).
struct Collection {
  Quantities quantities;
  int strips = 0;
  double strip_width = 1.0;  // engine units (d)
  std::vector<Block> blocks;
  std::vector<SeriesRow> series;
};
RunResults compute_results(const Scene& scene, const Collection& collection, const RunFacts& facts);

// Jackknife standard error over blocks: `estimate(b)` is the estimate without block b, and
// `estimate(-1)` the estimate from all of them.
template <class Estimator>
Estimate jackknife(std::size_t blocks, Estimator&& estimate);

}  // namespace knudsen::md

#include <cmath>
#include <limits>

namespace knudsen::md {

template <class Estimator>
Estimate jackknife(std::size_t blocks, Estimator&& estimate) {
  Estimate result;
  result.value = estimate(-1);
  if (blocks < 2) {
    result.error = std::numeric_limits<double>::quiet_NaN();
    return result;
  }
  std::vector<double> partial(blocks);
  double mean = 0.0;
  for (std::size_t b = 0; b < blocks; ++b) {
    partial[b] = estimate(static_cast<long>(b));
    mean += partial[b];
  }
  mean /= static_cast<double>(blocks);
  double sum = 0.0;
  for (double p : partial) sum += (p - mean) * (p - mean);
  result.error = std::sqrt(static_cast<double>(blocks - 1) / static_cast<double>(blocks) * sum);
  return result;
}

}  // namespace knudsen::md
