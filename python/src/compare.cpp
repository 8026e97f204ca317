// knudsen.heat_flux and knudsen.layer: the theory's heat flux from a measured profile and the
// Knudsen layers at its walls, the same results as `knudsen flux` and `knudsen layer --json`:
// the profile read by the one reader (compare/profile_source.hpp) with the commands' input
// options as keywords, then the functions those commands call (compare/flux_report.hpp,
// compare/layer_report.hpp), in the same order.

#include <cmath>
#include <optional>

#include <fmt/format.h>

#include "convert.hpp"
#include "knudsen/common/error.hpp"
#include "knudsen/compare/flux_report.hpp"
#include "knudsen/compare/layer_report.hpp"
#include "knudsen/compare/profile_source.hpp"

namespace knudsen::python {

namespace {

void warn(const std::string& message) {
  py::module_::import("warnings")
      .attr("warn")(message, py::module_::import("builtins").attr("UserWarning"), 2);
}

// The input options (compare::InputOptions) from keywords named as the commands' options without
// the dashes: format, x_unit, L, x_origin, diameter, mass, T_cold, kB, map (a list of
// "QUANTITY=COLUMN" or a dict {quantity: column}), blocks, wall_bins, output_units.
compare::InputOptions input_options(const py::kwargs& given, const char* function) {
  compare::InputOptions o;
  const auto text = [](const py::handle& v) { return py::str(v).cast<std::string>(); };
  for (const auto& [key, value] : given) {
    const std::string k = text(key);
    if (value.is_none()) continue;
    if (k == "format") {
      o.format = text(value);
    } else if (k == "x_unit") {
      o.x_unit = text(value);
    } else if (k == "L") {
      o.L = value.cast<double>();
    } else if (k == "x_origin") {
      o.x_origin = value.cast<double>();
    } else if (k == "diameter") {
      o.diameter = value.cast<double>();
    } else if (k == "mass") {
      o.mass = value.cast<double>();
    } else if (k == "T_cold") {
      o.T_cold = value.cast<double>();
    } else if (k == "kB") {
      o.boltzmann = value.cast<double>();
    } else if (k == "map") {
      if (py::isinstance<py::dict>(value)) {
        for (const auto& [quantity, column] : value.cast<py::dict>()) {
          o.map.push_back(text(quantity) + "=" + text(column));
        }
      } else if (py::isinstance<py::str>(value)) {
        o.map.push_back(text(value));
      } else {
        for (const auto& entry : value) o.map.push_back(text(entry));
      }
    } else if (k == "blocks") {
      o.blocks = text(value);
    } else if (k == "wall_bins") {
      o.wall_bins = text(value);
    } else if (k == "output_units") {
      o.output_units = text(value);
    } else {
      throw_unknown_name(std::string(function) + " keyword", k,
                         {"format", "x_unit", "L", "x_origin", "diameter", "mass", "T_cold", "kB",
                          "map", "blocks", "wall_bins", "output_units"});
    }
  }
  return o;
}

// The profile as the one reader gives it: a file by its path, or a table in memory; `input` is
// what the reports call it (the path, or "profile").
compare::ProfileFile read(const py::object& profile, const compare::ReadOptions& options,
                          std::string& input, const char* function) {
  compare::ProfileFile file;
  if (is_path(profile)) {
    input = path_of(profile);
    file = compare::read_profile_file(input, options);
  } else {
    input = "profile";
    file = compare::read_profile(profile_table(profile), options);
  }
  for (const auto& w : file.warnings) warn(fmt::format("knudsen.{}: {}", function, w));
  return file;
}

const char* input_keywords =
    R"(Input keywords, as the commands' input options (docs/input-formats.md): format ('auto',
'knudsen', 'csv', 'lammps-chunk'), x_unit ('L', 'd', 'length', 'length=VALUE'), L, x_origin,
diameter, mass, T_cold, kB (Boltzmann's constant in the input's units), map (a dict {quantity: column} or a list of 'QUANTITY=COLUMN', '-COLUMN'
negated), blocks ('last', 'mean'), wall_bins ('drop', 'keep'), output_units ('paper', 'input').)";

}  // namespace

void add_compare(py::module_& m) {
  m.def(
      "heat_flux",
      [](const py::object& profile, const std::string& theory, double e, double L_over_d,
         const std::string& g0, const py::kwargs& input) {
        const compare::InputOptions o = input_options(input, "heat_flux");
        std::string name;
        const compare::ProfileFile file =
            read(profile, compare::read_options(o, L_over_d), name, "heat_flux");
        const compare::FluxReport report =
            compare::flux_report(file, theory, e, L_over_d, g0, compare::output_in_input_units(o));
        for (const auto& warning : report.warnings) warn("knudsen.heat_flux: " + warning);
        return columns(report.table);
      },
      py::arg("profile"), py::arg("theory"), py::arg("e"), py::arg("L_over_d"),
      py::arg("g0") = "carnahan-starling",
      (std::string(
           R"(The theory's heat flux evaluated with a measured profile (paper Section 3.1), as `knudsen flux`.

profile: a path (a table with x, nu, T, a knudsen md run file, LAMMPS fix ave/chunk output), a
dict of arrays, a numpy structured array or a pandas DataFrame, with columns x (in units of L), nu
and T (in units of T_C), optionally q and others (or other units and names: the input keywords
below). theory: 'jenkins' or 'garzo-dufty'; e, L_over_d, g0 as for knudsen.closure.

Returns a dict of numpy arrays with the columns `knudsen flux` writes, in its order: x, nu, T,
dTdx, dnudx (second-order differences on the possibly non-uniform grid, one-sided at the ends),
q_theory = -K dT/dx - M dn/dx (eqs 7, 8), the input's other columns, and q_error_percent =
100 (q_theory - q)/q where the input has q. Bad input is a ValueError naming the file (or
'profile'), row and column; the command's warnings are Python warnings.

)") + input_keywords)
          .c_str());

  m.def(
      "layer",
      [](const py::object& profile, const std::string& theory, std::optional<double> e,
         std::optional<double> L_over_d, const std::string& g0,
         const std::optional<std::string>& edge_method, std::optional<double> threshold,
         std::optional<double> dTdx_threshold, std::optional<double> onset_power,
         std::optional<double> onset_power_max, const py::kwargs& input_given) {
        const compare::InputOptions o = input_options(input_given, "layer");
        std::string input;
        const compare::ProfileFile file = read(
            profile, compare::read_options(o, L_over_d.value_or(std::nan(""))), input, "layer");
        const compare::LayerSettings settings = compare::layer_settings(
            edge_method, threshold, dTdx_threshold, onset_power, onset_power_max);
        compare::LayerAnalysis analysis;
        {
          py::gil_scoped_release release;
          analysis = compare::analyse_layer_file(file, input, e, L_over_d, theory, g0, settings,
                                                 compare::output_in_input_units(o));
        }
        for (const auto& w : analysis.warnings) warn("knudsen.layer: " + w);
        return from_json(compare::layer_json(analysis));
      },
      py::arg("profile"), py::arg("theory") = "both", py::arg("e") = py::none(),
      py::arg("L_over_d") = py::none(), py::arg("g0") = "carnahan-starling",
      py::arg("edge_method") = py::none(), py::arg("threshold") = py::none(),
      py::arg("dTdx_threshold") = py::none(), py::arg("onset_power") = py::none(),
      py::arg("onset_power_max") = py::none(),
      (std::string(
           R"(Where the Knudsen layer ends at each wall (paper Section 4), as `knudsen layer --json`.

profile: as for knudsen.heat_flux (with q and the *_se columns of a knudsen md profile, the
heat-flux error edge gets its uncertainty); theory: 'jenkins', 'garzo-dufty' or 'both'; e and
L_over_d: from a knudsen md CSV or run file when None (given ones take precedence, with a
warning if they differ); edge_method: 'change-point' (the default: a fit of plateau plus
departure with the profile's standard errors, a test for a layer at each wall, 95% intervals) or
'threshold' (the paper's by-eye style; selected also by giving a threshold alone); threshold:
the departure of the heat-flux error from its interior plateau that marks the layer, in
percentage points (default 5); dTdx_threshold: that of dT/dx from its interior trend, as a
fraction of the interior's largest |dT/dx| (default 0.2); onset_power: the change-point model's
power of the departure's onset (default 2); onset_power_max: that power free between
onset_power and this. As the command's options of the same names.

Returns the dict `knudsen layer --json` prints, key for key: for one theory {"convention",
"theory", "walls": {"cold": {...}, "hot": {...}}, "layer_share", "interior_error_percent", ...,
"input", "e", "L_over_d"}, for both {"convention", "theories": {name: report}, "input", "e",
"L_over_d"}. Distances are from the wall in units of L, with lambda_wall = d/(6 nu_wall). The
detector: docs/knudsen-layer.md.

)") + input_keywords)
          .c_str());
}

}  // namespace knudsen::python
