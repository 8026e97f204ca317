#pragma once
// Where the Knudsen layer ends at each wall (paper Section 4), by three methods:
//   - the error edge: where the error of the theory's heat flux (evaluated with the measured ν, T)
//     leaves its interior plateau — the paper's most robust criterion;
//   - the rule of thumb: the distance ℓ at which ℓ/λ_wall = 2.5 (and 5.0), with
//     λ_wall = d/(6 ν̄_wall) and ν̄_wall the mean ν between the wall and ℓ;
//   - the dT/dx edge: where dT/dx departs abruptly from its interior trend.
// The two edges come from the change-point model of change_point.hpp (the default: a fit with the
// profile's standard errors, a test for a layer at each wall, profile-likelihood intervals), or
// from the paper-style threshold detector (detect_edges below). Both are defined precisely in
// docs/knudsen-layer.md. Distances are from the wall in units of L (the cold wall at x = 0, the
// hot wall at x = 1).

#include <cstdint>
#include <functional>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "knudsen/compare/change_point.hpp"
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

// The edge detectors: the change-point model (the default) and the paper-style threshold.
enum class EdgeMethod { change_point, threshold };
const char* edge_method_name(EdgeMethod method);  // "change-point", "threshold"

// One layer edge found in a signal.
struct Edge {
  std::optional<double> distance;  // from the wall, in units of L; nullopt: no number (see note)
  double uncertainty = 0.0;  // one standard deviation, units of L; NaN when the data do not bound
                             // the edge (then see the interval)
  double detected_fraction = 0.0;    // threshold: share of the noise re-draws that found an edge
  std::string note;                  // why there is no distance, or a caveat about it
  std::string method;                // the detector that gave the distance: edge_method_name
  std::optional<Interval> interval;  // the 95% interval of the distance (an open end: nullopt)
  std::optional<double> p_value;     // change-point: the test of "no layer at this wall"
  // The decay length δ of the signal's excess over its plateau (∝ e^{−s/δ}; change_point.hpp),
  // whichever method gave the distance; nullopt where the change-point test finds no layer.
  std::optional<double> decay_length;
  double decay_length_uncertainty = 0.0;  // one standard deviation; NaN when unbounded
  std::optional<Interval> decay_length_interval;
  std::optional<double> departure_at_nearest;  // the fitted departure at the point nearest the wall
  std::optional<double> shape_power;           // change-point: m of the departure's shape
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
  EdgeMethod method = EdgeMethod::change_point;
  double error_threshold_percent = 5.0;  // threshold: departure of the heat-flux error
  double dTdx_threshold_relative = 0.2;  // threshold: departure of dT/dx from its interior trend
  DetectorSettings detector;             // of the threshold method
  ChangePointSettings error_model;       // change-point model of the heat-flux error
  ChangePointSettings dTdx_model = {.baseline_degree = 2};  // and of dT/dx (a curved interior)
  // A point's heat-flux error is left out (masked) where |q| < min_q_over_se σ_q or
  // |q| < min_q_fraction max|q|: near the q = 0 crossing of an inelastic system the percentage's
  // noise is skewed and unbounded.
  double min_q_over_se = 10.0;
  double min_q_fraction = 0.05;
};

// The fit of the change-point model to one signal, for reports and figures.
struct ModelSummary {
  std::string failure;                     // why the model was not fitted (then the rest is empty)
  std::vector<double> plateau;             // p(x) = Σ_k c_k (x − 1/2)^k, signal units
  std::vector<double> plateau_covariance;  // of the c_k, row-major
  double chi2 = 0.0;
  int dof = 0;
  double p_value = 0.0;  // of the fit's χ²: small when the model or the standard errors are wrong
  int used_points = 0;
  bool estimated_noise = false;  // no standard errors in the profile
};

struct WallLayers {
  Edge error_edge;
  std::optional<double> error_edge_mean_free_paths;          // ℓ/λ_wall at the error edge
  std::optional<double> error_decay_length_mean_free_paths;  // δ/λ̄ over [wall, wall ± δ]
  Edge dTdx_edge;
  std::optional<double> dTdx_edge_mean_free_paths;
  std::optional<double> dTdx_decay_length_mean_free_paths;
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
  std::vector<double> x;                         // the profile's points
  std::vector<double> q_error_percent;           // empty when the profile has no q
  std::vector<double> q_error_se;
  std::vector<bool> q_error_masked;  // left out of the error edge's analysis: |q| too small
  std::vector<double> dT_dx;
  ModelSummary error_model;  // the change-point fits (also under the threshold method: the
  ModelSummary dTdx_model;   // decay lengths come from them)
};

// InputError if x leaves [0, 1] (x in units of L, walls at 0 and 1).
LayerReport analyse_knudsen_layers(const theory::Closure& closure, const Profile& profile,
                                   const LayerSettings& settings = {});

}  // namespace knudsen::compare
