// knudsen layer: the Knudsen-layer thickness at each wall from measured profiles (paper Section 4):
// the heat-flux error edge, the (ℓ/λ)_wall = 2.5 and 5.0 rules, and the dT/dx edge.

#include <cmath>
#include <iostream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "knudsen/common/csv.hpp"
#include "knudsen/common/error.hpp"
#include "knudsen/compare/knudsen_layer.hpp"
#include "knudsen/compare/profile_source.hpp"
#include "knudsen/theory/closure.hpp"

namespace knudsen::cli {

namespace {

struct LayerOptions {
  std::string input;
  std::string theory = "both";
  double e = 0.0;
  double L_over_d = 0.0;
  std::string g0 = "carnahan-starling";
  bool json = false;
  compare::LayerSettings settings;
};

nlohmann::json optional_number(const std::optional<double>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

// "<name>", "<name>_uncertainty", "<name>_lambda", "<name>_note" for one detected edge.
void add_edge(nlohmann::json& j, const std::string& name, const compare::Edge& edge,
              const std::optional<double>& mean_free_paths) {
  j[name] = optional_number(edge.distance);
  j[name + "_uncertainty"] = edge.distance ? nlohmann::json(edge.uncertainty) : nullptr;
  j[name + "_lambda"] = optional_number(mean_free_paths);
  j[name + "_note"] = edge.note;
}

nlohmann::json wall_json(const compare::WallLayers& wall) {
  nlohmann::json j;
  add_edge(j, "error_edge", wall.error_edge, wall.error_edge_mean_free_paths);
  add_edge(j, "dTdx_edge", wall.dTdx_edge, wall.dTdx_edge_mean_free_paths);
  j["rule_2_5"] = optional_number(wall.rule_2_5);
  j["rule_5_0"] = optional_number(wall.rule_5_0);
  j["lambda_wall"] = optional_number(wall.lambda_wall);
  return j;
}

nlohmann::json report_json(const compare::LayerReport& report) {
  nlohmann::json j;
  j["convention"] = compare::mean_free_path_convention;
  j["theory"] = report.theory;
  j["walls"]["cold"] = wall_json(report.cold);
  j["walls"]["hot"] = wall_json(report.hot);
  j["layer_share"] = optional_number(report.layer_share);
  j["layer_share_method"] = report.layer_share_method;
  j["interior_error_percent"] = optional_number(report.interior_error_percent);
  if (!report.error_failure.empty()) j["error_edge_failure"] = report.error_failure;
  return j;
}

std::string cell(const std::optional<double>& value, const char* format = "{:.4f}") {
  return value ? fmt::format(fmt::runtime(format), *value) : std::string("—");
}

void print_table(std::ostream& out, const compare::LayerReport& report, const LayerOptions& o) {
  out << fmt::format("theory {}, e = {}, L/d = {}, g0 {}; {}\n", report.theory, o.e, o.L_over_d,
                     o.g0, compare::mean_free_path_convention);
  if (report.interior_error_percent) {
    out << fmt::format(
        "interior heat-flux error {:+.2f}%; the layer is where it departs by more than {} "
        "percentage points\n",
        *report.interior_error_percent, o.settings.error_threshold_percent);
  }
  out << fmt::format("{:<5} {:<24} {:>12} {:>9} {:>10}  {}\n", "wall", "method", "from wall, L",
                     "± (1 sd)", "l/lambda", "note");
  const compare::WallLayers* walls[2] = {&report.cold, &report.hot};
  const char* names[2] = {"cold", "hot"};
  for (int w = 0; w < 2; ++w) {
    const auto& wall = *walls[w];
    const auto edge_row = [&](const char* method, const compare::Edge& edge,
                              const std::optional<double>& lambdas) {
      out << fmt::format("{:<5} {:<24} {:>12} {:>9} {:>10}  {}\n", names[w], method,
                         cell(edge.distance),
                         edge.distance ? fmt::format("{:.4f}", edge.uncertainty) : "—",
                         cell(lambdas, "{:.2f}"), edge.note);
    };
    edge_row("heat-flux error edge", wall.error_edge, wall.error_edge_mean_free_paths);
    out << fmt::format("{:<5} {:<24} {:>12} {:>9} {:>10}  {}\n", names[w], "(l/lambda)_wall = 2.5",
                       cell(wall.rule_2_5), "—", wall.rule_2_5 ? "2.50" : "—",
                       wall.lambda_wall ? fmt::format("lambda_wall = {:.4f}", *wall.lambda_wall)
                                        : "beyond the profile");
    out << fmt::format("{:<5} {:<24} {:>12} {:>9} {:>10}  {}\n", names[w], "(l/lambda)_wall = 5.0",
                       cell(wall.rule_5_0), "—", wall.rule_5_0 ? "5.00" : "—",
                       wall.rule_5_0 ? "" : "beyond the profile");
    edge_row("dT/dx edge", wall.dTdx_edge, wall.dTdx_edge_mean_free_paths);
  }
  if (report.layer_share) {
    out << fmt::format("the two layers cover {:.3f} of the domain (from the {})\n",
                       *report.layer_share,
                       report.layer_share_method == "error_edge" ? "heat-flux error edges"
                                                                 : "2.5 lambda_wall rule");
  }
}

void run_layer(const LayerOptions& options) {
  if (!(options.L_over_d > 1.0)) {
    throw InputError(fmt::format("--L-over-d must be greater than 1, got {}", options.L_over_d));
  }
  std::vector<std::string> theories;
  if (options.theory == "both") {
    theories = theory::closure_names();
  } else {
    theories = {options.theory};
  }
  const compare::Profile profile = compare::read_profile(options.input);
  std::vector<compare::LayerReport> reports;
  for (const auto& name : theories) {
    const auto closure = theory::make_closure(name, {.restitution = options.e,
                                                     .diameter = 1.0 / options.L_over_d,
                                                     .radial_distribution = options.g0});
    reports.push_back(compare::analyse_knudsen_layers(*closure, profile, options.settings));
  }
  if (options.json) {
    nlohmann::json j;
    if (reports.size() == 1) {
      j = report_json(reports.front());
    } else {
      j["convention"] = compare::mean_free_path_convention;
      for (const auto& r : reports) j["theories"][r.theory] = report_json(r);
    }
    j["input"] = options.input;
    j["e"] = options.e;
    j["L_over_d"] = options.L_over_d;
    std::cout << j.dump(2) << '\n';
    return;
  }
  for (std::size_t i = 0; i < reports.size(); ++i) {
    if (i) std::cout << '\n';
    print_table(std::cout, reports[i], options);
  }
}

const bool registered = register_command(
    {"layer",
     "Knudsen-layer thickness at each wall: heat-flux error edge, 2.5/5.0 lambda_wall rules, "
     "dT/dx edge (Section 4)",
     [](CLI::App& app) -> std::function<void()> {
       auto o = std::make_shared<LayerOptions>();
       app.add_option("--input,-i", o->input,
                      "Profiles: CSV with x, nu, T (optional q and *_se columns), as written by "
                      "knudsen md")
           ->required();
       app.add_option("--theory", o->theory, "jenkins, garzo-dufty or both")->capture_default_str();
       app.add_option("--e", o->e, "Coefficient of restitution, in (0, 1]")->required();
       app.add_option("--L-over-d", o->L_over_d, "Domain width over particle diameter, L/d")
           ->required();
       app.add_option("--g0", o->g0, "Radial distribution at contact")->capture_default_str();
       app.add_option("--threshold", o->settings.error_threshold_percent,
                      "Departure of the heat-flux error from its interior plateau that marks the "
                      "layer, in percentage points")
           ->capture_default_str();
       app.add_option("--dTdx-threshold", o->settings.dTdx_threshold_relative,
                      "Departure of dT/dx from its interior trend that marks the layer, as a "
                      "fraction of the interior's largest |dT/dx|")
           ->capture_default_str();
       app.add_flag("--json", o->json, "Write the report as JSON on stdout");
       return [o] {
         if (!(o->settings.error_threshold_percent > 0.0)) {
           throw InputError("--threshold must be positive");
         }
         if (!(o->settings.dTdx_threshold_relative > 0.0)) {
           throw InputError("--dTdx-threshold must be positive");
         }
         run_layer(*o);
       };
     }});

}  // namespace

}  // namespace knudsen::cli
