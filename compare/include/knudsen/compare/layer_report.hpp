#pragma once
// The Knudsen-layer analysis as `knudsen layer` and `knudsen compare` report it, and as the Python
// module returns it: one function per report, so that every front end gives the same numbers and
// the same JSON keys.

#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "knudsen/compare/knudsen_layer.hpp"
#include "knudsen/compare/profile_source.hpp"

namespace knudsen::compare {

// InputError naming the option when a threshold is not positive.
void validate(const LayerSettings& settings);

// The detector's options as every front end takes them: `method` "change-point" or "threshold"
// (none given: the threshold method when a threshold is given — what --threshold meant before the
// change-point model became the default — else the change-point one), the threshold method's
// thresholds, the change-point model's onset power m (fixed; with `onset_power_max`, free
// between the onset power, default 2, and that). InputError naming the option for an unknown
// method, a threshold given with --edge-method change-point, a power outside [1, 10], or a largest
// power below the onset power.
LayerSettings layer_settings(const std::optional<std::string>& method,
                             const std::optional<double>& threshold,
                             const std::optional<double>& dTdx_threshold,
                             const std::optional<double>& onset_power,
                             const std::optional<double>& onset_power_max = std::nullopt);

// The analysis of `profile` for one closure, or for every closure when `theory` is "both".
// InputError naming the parameter for e outside (0, 1], L/d ≤ 1, an unknown theory or g0, bad
// settings.
std::vector<LayerReport> analyse_layers(const Profile& profile, const std::string& theory,
                                        double restitution, double L_over_d,
                                        const std::string& radial_distribution,
                                        const LayerSettings& settings = {});

// Distances from the walls are in units of L, or multiplied by `length` (L in another unit: the
// input's with --output-units input) and named by `unit` ("length_unit" in the JSON).
struct Lengths {
  double length = 1.0;
  std::string unit = "L";
};
// L, or with `input_units` the unit the profile's x was given in (profile_source.hpp).
Lengths report_lengths(const ProfileFile& file, bool input_units);

// One theory's report: {"convention", "theory", "walls": {"cold": {...}, "hot": {...}},
// "layer_share", ...}
nlohmann::json layer_report_json(const LayerReport& report, const Lengths& lengths = {});

// What `knudsen layer --json` writes: one theory's report, or {"convention", "theories": {name:
// report}} for several, with "input", "e" and "L_over_d", and "units" (how the input was
// converted on reading) when given.
nlohmann::json layer_json(const std::vector<LayerReport>& reports, const std::string& input,
                          double restitution, double L_over_d, const Lengths& lengths = {},
                          const std::string& units = {});

// `knudsen layer` from the profile read to the reports (and knudsen.layer, the same steps): e and
// L/d the caller's where given, else the file's (resolve_parameter: InputError naming --e or
// --L-over-d when neither gives one, a warning when both do and they differ), the analysis for
// `theory` (analyse_layers), distances in L or, with `input_units`, in the input's unit.
struct LayerAnalysis {
  std::vector<LayerReport> reports;
  double restitution = 0.0, L_over_d = 0.0;  // the values used
  Lengths lengths;
  std::string input;                  // what the reports call the profile: its path, or "profile"
  std::string units;                  // how the input was read (UnitSystem::describe_reading)
  std::vector<std::string> warnings;  // a given e or L/d that differs from the file's
};
LayerAnalysis analyse_layer_file(const ProfileFile& file, const std::string& input,
                                 const std::optional<double>& restitution,
                                 const std::optional<double>& L_over_d, const std::string& theory,
                                 const std::string& radial_distribution,
                                 const LayerSettings& settings, bool input_units);

// What `knudsen layer --json` writes for the analysis (layer_json above).
nlohmann::json layer_json(const LayerAnalysis& analysis);

// One row per wall and method: distance from the wall, uncertainty (one standard deviation), 95%
// interval, in units of lambda_wall, note; the decay lengths beside the edges.
void print_layer_table(std::ostream& out, const LayerReport& report, double e, double L_over_d,
                       const std::string& g0, const LayerSettings& settings,
                       const Lengths& lengths = {});

}  // namespace knudsen::compare
