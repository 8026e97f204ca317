// Reports of the Knudsen-layer analysis: JSON for scripts and a table for people.

#include "knudsen/compare/layer_report.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "knudsen/common/error.hpp"
#include "knudsen/theory/closure.hpp"

namespace knudsen::compare {

void validate(const LayerSettings& settings) {
  if (!(settings.error_threshold_percent > 0.0)) {
    throw InputError("--threshold must be positive");
  }
  if (!(settings.dTdx_threshold_relative > 0.0)) {
    throw InputError("--dTdx-threshold must be positive");
  }
}

LayerSettings layer_settings(const std::optional<std::string>& method,
                             const std::optional<double>& threshold,
                             const std::optional<double>& dTdx_threshold,
                             const std::optional<double>& onset_power,
                             const std::optional<double>& onset_power_max) {
  LayerSettings settings;
  const bool thresholds_given = threshold || dTdx_threshold;
  if (method && *method != "change-point" && *method != "threshold") {
    throw InputError(
        fmt::format("--edge-method must be change-point or threshold, got '{}'", *method));
  }
  settings.method = (method ? *method == "threshold" : thresholds_given) ? EdgeMethod::threshold
                                                                         : EdgeMethod::change_point;
  if (method && settings.method == EdgeMethod::change_point && thresholds_given) {
    throw InputError(
        "--threshold and --dTdx-threshold belong to --edge-method threshold; the change-point "
        "method has no threshold");
  }
  if (threshold) settings.error_threshold_percent = *threshold;
  if (dTdx_threshold) settings.dTdx_threshold_relative = *dTdx_threshold;
  if (onset_power) {
    if (!(*onset_power >= 1.0 && *onset_power <= 10.0)) {
      throw InputError(fmt::format("--onset-power must lie in [1, 10], got {}", *onset_power));
    }
    for (ChangePointSettings* model : {&settings.error_model, &settings.dTdx_model}) {
      model->min_power = model->max_power = *onset_power;
    }
  }
  if (onset_power_max) {  // m free in [onset power, largest]
    const double low = settings.error_model.min_power;
    if (!(*onset_power_max >= low && *onset_power_max <= 10.0)) {
      throw InputError(fmt::format("--onset-power-max must lie in [--onset-power ({}), 10], got {}",
                                   low, *onset_power_max));
    }
    for (ChangePointSettings* model : {&settings.error_model, &settings.dTdx_model}) {
      model->max_power = *onset_power_max;
    }
  }
  validate(settings);
  return settings;
}

std::vector<LayerReport> analyse_layers(const Profile& profile, const std::string& theory,
                                        double restitution, double L_over_d,
                                        const std::string& radial_distribution,
                                        const LayerSettings& settings) {
  validate(settings);
  if (!(L_over_d > 1.0)) {
    throw InputError(fmt::format("--L-over-d must be greater than 1, got {}", L_over_d));
  }
  const std::vector<std::string> theories =
      theory == "both" ? theory::closure_names() : std::vector<std::string>{theory};
  std::vector<LayerReport> reports;
  for (const auto& name : theories) {
    const auto closure = theory::make_closure(name, {.restitution = restitution,
                                                     .diameter = 1.0 / L_over_d,
                                                     .radial_distribution = radial_distribution});
    reports.push_back(analyse_knudsen_layers(*closure, profile, settings));
  }
  return reports;
}

namespace {

nlohmann::json optional_number(const std::optional<double>& value, double scale = 1.0) {
  return value ? nlohmann::json(*value * scale) : nlohmann::json(nullptr);
}

nlohmann::json number_or_null(double value, double scale = 1.0) {
  return std::isfinite(value) ? nlohmann::json(value * scale) : nlohmann::json(nullptr);
}

// [low, high] with null for an end the data do not bound; null for no interval.
nlohmann::json interval_json(const std::optional<Interval>& interval, double scale) {
  if (!interval) return nullptr;
  return nlohmann::json::array(
      {optional_number(interval->low, scale), optional_number(interval->high, scale)});
}

// For one detected edge: "<name>", "<name>_uncertainty" (one standard deviation), "<name>_lambda",
// "<name>_note", "<name>_interval" (95%), "<name>_method", "<name>_p_value", and the change-point
// model's decay length "<decay>", "<decay>_uncertainty", "<decay>_interval", "<decay>_lambda".
// Distances multiplied by `length`.
void add_edge(nlohmann::json& j, const std::string& name, const std::string& decay,
              const Edge& edge, const std::optional<double>& mean_free_paths,
              const std::optional<double>& decay_mean_free_paths, double length) {
  j[name] = optional_number(edge.distance, length);
  j[name + "_uncertainty"] = edge.distance ? number_or_null(edge.uncertainty, length) : nullptr;
  j[name + "_lambda"] = optional_number(mean_free_paths);
  j[name + "_note"] = edge.note;
  j[name + "_interval"] = edge.distance ? interval_json(edge.interval, length) : nullptr;
  j[name + "_method"] = edge.method;
  j[name + "_p_value"] = optional_number(edge.p_value);
  j[name + "_shape_power"] = edge.distance ? optional_number(edge.shape_power) : nullptr;
  j[name + "_departure_at_wall"] =
      edge.distance ? optional_number(edge.departure_at_nearest) : nullptr;
  j[decay] = optional_number(edge.decay_length, length);
  j[decay + "_uncertainty"] =
      edge.decay_length ? number_or_null(edge.decay_length_uncertainty, length) : nullptr;
  j[decay + "_interval"] = interval_json(edge.decay_length_interval, length);
  j[decay + "_lambda"] = optional_number(decay_mean_free_paths);
}

nlohmann::json wall_json(const WallLayers& wall, double length) {
  nlohmann::json j;
  add_edge(j, "error_edge", "error_decay_length", wall.error_edge, wall.error_edge_mean_free_paths,
           wall.error_decay_length_mean_free_paths, length);
  add_edge(j, "dTdx_edge", "dTdx_decay_length", wall.dTdx_edge, wall.dTdx_edge_mean_free_paths,
           wall.dTdx_decay_length_mean_free_paths, length);
  j["rule_2_5"] = optional_number(wall.rule_2_5, length);
  j["rule_5_0"] = optional_number(wall.rule_5_0, length);
  j["lambda_wall"] = optional_number(wall.lambda_wall, length);
  return j;
}

// The change-point fit of one signal: its plateau p(x) = Σ_k c_k (x − 1/2)^k with the
// coefficients' covariance, and the fit's χ².
nlohmann::json model_json(const ModelSummary& m) {
  nlohmann::json j;
  if (!m.failure.empty()) {
    j["failure"] = m.failure;
    return j;
  }
  j["plateau"] = m.plateau;
  const std::size_t k = m.plateau.size();
  nlohmann::json covariance = nlohmann::json::array();
  for (std::size_t a = 0; a < k; ++a) {
    covariance.push_back(std::vector<double>(m.plateau_covariance.begin() + long(a * k),
                                             m.plateau_covariance.begin() + long((a + 1) * k)));
  }
  j["plateau_covariance"] = covariance;
  j["plateau_form"] = "sum_k plateau[k] (x - 1/2)^k";
  j["chi2"] = m.chi2;
  j["dof"] = m.dof;
  j["p_value"] = number_or_null(m.p_value);
  j["used_points"] = m.used_points;
  return j;
}

}  // namespace

Lengths report_lengths(const ProfileFile& file, bool input_units) {
  if (!input_units || file.units.x_scale == 1.0) return {};
  const std::string& unit = file.units.x_unit;
  return {file.units.x_scale, unit == "length" ? "input length unit" : unit};
}

nlohmann::json layer_report_json(const LayerReport& report, const Lengths& lengths) {
  nlohmann::json j;
  j["convention"] = mean_free_path_convention;
  j["theory"] = report.theory;
  if (lengths.unit != "L") j["length_unit"] = lengths.unit;
  j["walls"]["cold"] = wall_json(report.cold, lengths.length);
  j["walls"]["hot"] = wall_json(report.hot, lengths.length);
  j["layer_share"] = optional_number(report.layer_share);
  j["layer_share_method"] = report.layer_share_method;
  j["interior_error_percent"] = optional_number(report.interior_error_percent);
  j["interior_error_uncertainty"] =
      report.interior_error_percent ? nlohmann::json(report.interior_error_uncertainty) : nullptr;
  if (!report.error_failure.empty()) j["error_edge_failure"] = report.error_failure;
  j["error_model"] = model_json(report.error_model);
  j["dTdx_model"] = model_json(report.dTdx_model);
  // The points left out of the error edge's analysis (|q| too small for a percentage).
  std::vector<double> masked;
  for (std::size_t i = 0; i < report.q_error_masked.size(); ++i) {
    if (report.q_error_masked[i]) masked.push_back(report.x[i] * lengths.length);
  }
  j["error_masked_x"] = masked;
  return j;
}

nlohmann::json layer_json(const std::vector<LayerReport>& reports, const std::string& input,
                          double restitution, double L_over_d, const Lengths& lengths,
                          const std::string& units) {
  nlohmann::json j;
  if (reports.size() == 1) {
    j = layer_report_json(reports.front(), lengths);
  } else {
    j["convention"] = mean_free_path_convention;
    if (lengths.unit != "L") j["length_unit"] = lengths.unit;
    for (const auto& r : reports) j["theories"][r.theory] = layer_report_json(r, lengths);
  }
  j["input"] = input;
  j["e"] = restitution;
  j["L_over_d"] = L_over_d;
  if (!units.empty()) j["units"] = units;  // the conversion applied on reading
  return j;
}

LayerAnalysis analyse_layer_file(const ProfileFile& file, const std::string& input,
                                 const std::optional<double>& restitution,
                                 const std::optional<double>& L_over_d, const std::string& theory,
                                 const std::string& radial_distribution,
                                 const LayerSettings& settings, bool input_units) {
  LayerAnalysis a;
  a.input = input;
  a.lengths = report_lengths(file, input_units);
  a.units = file.units.describe_reading();
  std::string warning;
  a.restitution = resolve_parameter(restitution, file.restitution, "--e", input, warning);
  if (!warning.empty()) a.warnings.push_back(std::exchange(warning, {}));
  a.L_over_d = resolve_parameter(L_over_d, file.L_over_d, "--L-over-d", input, warning);
  if (!warning.empty()) a.warnings.push_back(warning);
  a.reports = analyse_layers(file.profile, theory, a.restitution, a.L_over_d, radial_distribution,
                             settings);
  return a;
}

nlohmann::json layer_json(const LayerAnalysis& a) {
  return layer_json(a.reports, a.input, a.restitution, a.L_over_d, a.lengths, a.units);
}

namespace {

std::string cell(const std::optional<double>& value, const char* format = "{:.4f}",
                 double scale = 1.0) {
  return value ? fmt::format(fmt::runtime(format), *value * scale) : std::string("—");
}

std::string interval_cell(const std::optional<Interval>& interval, const char* format,
                          double scale) {
  if (!interval) return "—";
  return fmt::format("[{}, {}]", cell(interval->low, format, scale),
                     interval->high ? cell(interval->high, format, scale) : "open");
}

std::string sd_cell(bool present, double sd, const char* format, double scale) {
  return !present            ? "—"
         : std::isfinite(sd) ? fmt::format(fmt::runtime(format), sd * scale)
                             : "open";
}

}  // namespace

void print_layer_table(std::ostream& out, const LayerReport& report, double e, double L_over_d,
                       const std::string& g0, const LayerSettings& settings,
                       const Lengths& lengths) {
  const double s = lengths.length;
  const char* f = s == 1.0 ? "{:.4f}" : "{:.5g}";
  out << fmt::format("theory {}, e = {}, L/d = {}, g0 {}; {}\n", report.theory, e, L_over_d, g0,
                     mean_free_path_convention);
  if (settings.method == EdgeMethod::change_point) {
    out << fmt::format(
        "edges: change-point model (a layer where the test against the plateau alone gives p < "
        "{}; {:.0f}% intervals: the edge's the hull of the profile likelihood's and a "
        "bias-corrected bootstrap's, the decay length's the profile likelihood's; decay length "
        "delta of the departure)\n",
        settings.error_model.significance, 100 * settings.error_model.confidence);
  } else {
    out << fmt::format(
        "edges: threshold detector (the heat-flux error departs from its plateau by more than {} "
        "percentage points, dT/dx by more than {} of the interior's largest |dT/dx|); decay "
        "lengths from the change-point model\n",
        settings.error_threshold_percent, settings.dTdx_threshold_relative);
  }
  if (report.interior_error_percent) {
    out << fmt::format("interior heat-flux error {:+.2f}% ± {:.2f} (the plateau at x = 1/2)",
                       *report.interior_error_percent, report.interior_error_uncertainty);
    const ModelSummary& m = report.error_model;
    if (m.failure.empty()) {
      out << fmt::format("; model fit chi2 = {:.1f} for {} degrees of freedom (p = {:.2g})", m.chi2,
                         m.dof, m.p_value);
    }
    out << '\n';
  }
  std::size_t masked = std::count(report.q_error_masked.begin(), report.q_error_masked.end(), true);
  if (masked > 0) {
    out << fmt::format(
        "{} point(s) left out of the error's analysis: |q| too small for a "
        "percentage (near q = 0)\n",
        masked);
  }
  const auto row = [&](const char* wall, const char* method, const std::string& distance,
                       const std::string& sd, const std::string& interval,
                       const std::string& lambdas, const std::string& note) {
    out << fmt::format("{:<5} {:<24} {:>12} {:>9} {:>18} {:>9}  {}\n", wall, method, distance, sd,
                       interval, lambdas, note);
  };
  row("wall", "method", "from wall, " + lengths.unit, "± (1 sd)", "95% interval", "l/lambda",
      "note");
  const WallLayers* walls[2] = {&report.cold, &report.hot};
  const char* names[2] = {"cold", "hot"};
  for (int w = 0; w < 2; ++w) {
    const auto& wall = *walls[w];
    const auto edge_rows = [&](const char* method, const char* decay, const Edge& edge,
                               const std::optional<double>& lambdas,
                               const std::optional<double>& decay_lambdas) {
      row(names[w], method, cell(edge.distance, f, s),
          sd_cell(bool(edge.distance), edge.uncertainty, f, s),
          edge.distance ? interval_cell(edge.interval, f, s) : "—", cell(lambdas, "{:.2f}"),
          edge.note + (edge.p_value ? fmt::format("{}p = {:.2g}", edge.note.empty() ? "" : "; ",
                                                  *edge.p_value)
                                    : ""));
      if (edge.decay_length || edge.decay_length_interval) {
        row(names[w], decay, cell(edge.decay_length, f, s),
            sd_cell(bool(edge.decay_length), edge.decay_length_uncertainty, f, s),
            interval_cell(edge.decay_length_interval, f, s), cell(decay_lambdas, "{:.2f}"), "");
      }
    };
    edge_rows("heat-flux error edge", "  error decay length", wall.error_edge,
              wall.error_edge_mean_free_paths, wall.error_decay_length_mean_free_paths);
    row(names[w], "(l/lambda)_wall = 2.5", cell(wall.rule_2_5, f, s), "—", "—",
        wall.rule_2_5 ? "2.50" : "—",
        wall.lambda_wall
            ? fmt::format("lambda_wall = {}{}", fmt::format(fmt::runtime(f), *wall.lambda_wall * s),
                          lengths.unit == "L" ? "" : " " + lengths.unit)
            : "beyond the profile");
    row(names[w], "(l/lambda)_wall = 5.0", cell(wall.rule_5_0, f, s), "—", "—",
        wall.rule_5_0 ? "5.00" : "—", wall.rule_5_0 ? "" : "beyond the profile");
    edge_rows("dT/dx edge", "  dT/dx decay length", wall.dTdx_edge, wall.dTdx_edge_mean_free_paths,
              wall.dTdx_decay_length_mean_free_paths);
  }
  if (report.layer_share) {
    out << fmt::format("the two layers cover {:.3f} of the domain (from the {})\n",
                       *report.layer_share,
                       report.layer_share_method == "error_edge" ? "heat-flux error edges"
                                                                 : "2.5 lambda_wall rule");
  }
}

}  // namespace knudsen::compare
