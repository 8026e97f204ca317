#pragma once
// Where the Knudsen layer ends at each wall (paper Section 4), by three methods:
//   - the error edge: where the error of the theory's heat flux (evaluated with the measured ν, T)
//     leaves its interior plateau — the paper's most robust criterion;
//   - the rule of thumb: the distance ℓ at which ℓ/λ_wall = 2.5 (and 5.0), with
//     λ_wall = d/(6 ν̄_wall) and ν̄_wall the mean ν between the wall and ℓ;
//   - the dT/dx edge: where dT/dx departs abruptly from its interior trend.
// The detector is defined precisely in docs/knudsen-layer.md. Distances are from the wall in
// units of L (the cold wall at x = 0, the hot wall at x = 1).

#include <cstdint>
#include <functional>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "knudsen/compare/profile_flux.hpp"
#include "knudsen/theory/closure.hpp"

namespace knudsen::compare {

enum class Wall { cold, hot };  // x = 0 and x = L

// The mean free path convention of the paper's Section 4 and its quoted Knudsen numbers
// (Section 2 prints d/(6√2 ν̄), but its numbers use this one).
inline constexpr const char* mean_free_path_convention = "lambda_wall = d/(6 nu_wall)";

// ℓ/λ_wall for the layer [wall, wall ± ℓ]: with λ_wall = d/(6 ν̄_wall) and ν̄_wall = (1/ℓ)∫ν dx,
// ℓ/λ_wall = (6/d) ∫ν dx over the layer. ν is interpolated linearly between the profile's points
// and held at the nearest point's value between the wall and that point.
double mean_free_paths(const std::vector<double>& x, const std::vector<double>& nu, double diameter,
                       Wall wall, double distance);

// The distance ℓ from `wall` at which ℓ/λ_wall = `ratio` (the rule of thumb uses 2.5; the paper
// also draws 5.0); nullopt when the profile ends first.
std::optional<double> mean_free_path_distance(const std::vector<double>& x,
                                              const std::vector<double>& nu, double diameter,
                                              Wall wall, double ratio);

// One layer edge found in a signal.
struct Edge {
  std::optional<double> distance;  // from the wall, in units of L; nullopt: no number (see note)
  double uncertainty = 0.0;        // one standard deviation, units of L (noise and resolution)
  double detected_fraction = 0.0;  // share of the noise re-draws in which an edge was found
  std::string note;                // why there is no distance, or a caveat about it
};

// A signal examined for layers: values at the profile's points with their standard errors
// (estimated from the interior scatter when the source gives none).
struct Signal {
  std::vector<double> x;
  std::vector<double> value;
  std::optional<std::vector<double>> sigma;
  // One new realisation of the signal within its noise, for the uncertainty. When the signal is
  // computed from measured quantities (the heat-flux error from q, T, ν), re-draw those and
  // recompute it, so that the noise keeps its correlations. Default: value + sigma · N(0, 1).
  std::function<std::vector<double>(std::mt19937_64&)> redraw;
};

struct EdgeCriterion {
  // A point lies in a layer when its value departs from the interior plateau by more than the
  // threshold: an absolute amount (percentage points of heat-flux error) or a fraction of the
  // plateau's largest magnitude in the interior (for dT/dx).
  enum class Kind { absolute, relative_to_plateau };
  Kind kind = Kind::absolute;
  double threshold = 5.0;
};

struct DetectorSettings {
  int min_points = 8;          // fewer points cannot separate two layers from an interior
  int bootstrap_draws = 200;   // noise re-draws for the uncertainty
  std::uint64_t seed = 1;      // of those re-draws: the same input gives the same report
  double dip_tolerance = 2.0;  // a single point inside a layer may dip below the threshold by this
                               // many standard errors without ending the layer
};

struct EdgePair {
  Edge cold;
  Edge hot;
  std::optional<double> plateau_at_centre;  // the interior trend at the middle of the profile
  double plateau_uncertainty = 0.0;         // its spread over the noise re-draws (one sd)
  std::string failure;                      // set when no plateau could be established
};

EdgePair detect_edges(const Signal& signal, const EdgeCriterion& criterion,
                      const DetectorSettings& settings = {});

struct LayerSettings {
  double error_threshold_percent = 5.0;  // departure of the heat-flux error from its plateau
  double dTdx_threshold_relative = 0.2;  // departure of dT/dx from its interior trend
  DetectorSettings detector;
};

struct WallLayers {
  Edge error_edge;
  std::optional<double> error_edge_mean_free_paths;  // ℓ/λ_wall at the error edge
  Edge dTdx_edge;
  std::optional<double> dTdx_edge_mean_free_paths;
  std::optional<double> rule_2_5;  // ℓ with ℓ/λ_wall = 2.5
  std::optional<double> rule_5_0;
  std::optional<double> lambda_wall;  // d/(6 ν̄_wall) over [wall, rule_2_5]
};

struct LayerReport {
  std::string theory;
  WallLayers cold;
  WallLayers hot;
  // Share of the domain both layers cover: from the error edges when both are found, else from
  // the 2.5 λ_wall rule.
  std::optional<double> layer_share;
  std::string layer_share_method;                // "error_edge", "rule_2_5" or "" (none)
  std::optional<double> interior_error_percent;  // the error plateau at the middle of the profile
  double interior_error_uncertainty = 0.0;       // one standard deviation, percentage points
  std::string error_failure;                     // why the error edge could not be examined
  std::vector<double> q_error_percent;           // empty when the profile has no q
  std::vector<double> q_error_se;
  std::vector<double> dT_dx;
};

// InputError if x leaves [0, 1] (x in units of L, walls at 0 and 1).
LayerReport analyse_knudsen_layers(const theory::Closure& closure, const Profile& profile,
                                   const LayerSettings& settings = {});

}  // namespace knudsen::compare
