// knudsen layer: the Knudsen-layer thickness at each wall from measured profiles (paper Section 4):
// the heat-flux error edge, the (ℓ/λ)_wall = 2.5 and 5.0 rules, and the dT/dx edge.

#include <cmath>
#include <iostream>
#include <optional>

#include <fmt/format.h>

#include "command.hpp"
#include "knudsen/common/csv.hpp"
#include "knudsen/common/error.hpp"
#include "knudsen/compare/layer_report.hpp"
#include "knudsen/compare/profile_source.hpp"
#include "layer_options.hpp"
#include "profile_options.hpp"

namespace knudsen::cli {

namespace {

struct LayerOptions {
  std::string input;
  std::string theory = "both";
  double e = std::nan("");  // NaN: from the profile file
  double L_over_d = std::nan("");
  std::string g0 = "carnahan-starling";
  bool json = false;
  compare::LayerSettings settings;
  InputOptions input_options;
};

void run_layer(const LayerOptions& options) {
  const compare::ProfileFile file = compare::read_profile_file(
      options.input, read_options(options.input_options, options.L_over_d));
  print_warnings(file, "layer");
  const auto given = [](double v) { return std::isnan(v) ? std::nullopt : std::optional(v); };
  const compare::LayerAnalysis analysis = compare::analyse_layer_file(
      file, options.input, given(options.e), given(options.L_over_d), options.theory, options.g0,
      options.settings, output_in_input_units(options.input_options));
  for (const auto& w : analysis.warnings) std::cerr << "knudsen: warning: " << w << '\n';
  if (options.json) {
    std::cout << compare::layer_json(analysis).dump(2) << '\n';
    return;
  }
  if (!file.units.identity()) std::cout << analysis.units << "\n\n";
  for (std::size_t i = 0; i < analysis.reports.size(); ++i) {
    if (i) std::cout << '\n';
    compare::print_layer_table(std::cout, analysis.reports[i], analysis.restitution,
                               analysis.L_over_d, options.g0, options.settings, analysis.lengths);
  }
}

const bool registered = register_command(
    {"layer",
     "Knudsen-layer thickness at each wall: heat-flux error edge, 2.5/5.0 lambda_wall rules, "
     "dT/dx edge (Section 4)",
     [](CLI::App& app) -> std::function<void()> {
       auto o = std::make_shared<LayerOptions>();
       app.add_option("--input,-i", o->input,
                      "Profiles: a table with x, nu (or a density), T (optional q and *_se), a "
                      "knudsen md run file or LAMMPS fix ave/chunk output (docs/input-formats.md)")
           ->required();
       app.add_option("--theory", o->theory, "jenkins, garzo-dufty or both")->capture_default_str();
       app.add_option("--e", o->e,
                      "Coefficient of restitution, in (0, 1] (default: from a knudsen md profile)");
       app.add_option("--L-over-d", o->L_over_d,
                      "Domain width over particle diameter, L/d (default: from a knudsen md "
                      "profile)");
       app.add_option("--g0", o->g0, "Radial distribution at contact")->capture_default_str();
       const auto layer_options = add_layer_options(app);
       app.add_flag("--json", o->json, "Write the report as JSON on stdout");
       add_input_options(app, o->input_options);
       return [o, layer_options] {
         o->settings = layer_settings(*layer_options);
         run_layer(*o);
       };
     }});

}  // namespace

}  // namespace knudsen::cli
