// knudsen flux: the theory's heat flux from measured ν(x), T(x) profiles (paper Section 3.1).

#include <iostream>
#include <optional>

#include <fmt/format.h>

#include "command.hpp"
#include "knudsen/common/atomic_file.hpp"
#include "knudsen/common/csv.hpp"
#include "knudsen/common/error.hpp"
#include "knudsen/compare/profile_flux.hpp"
#include "knudsen/theory/closure.hpp"

namespace knudsen::cli {

namespace {

struct FluxOptions {
  std::string theory;
  double e = 0.0;
  double L_over_d = 0.0;
  std::string input;
  std::string output;
  std::string g0 = "carnahan-starling";
};

void run_flux(const FluxOptions& options) {
  if (!(options.L_over_d > 1.0)) {
    throw InputError(fmt::format("--L-over-d must be greater than 1, got {}", options.L_over_d));
  }
  theory::ClosureSettings settings;
  settings.restitution = options.e;
  settings.diameter = 1.0 / options.L_over_d;
  settings.radial_distribution = options.g0;
  const auto closure = theory::make_closure(options.theory, settings);

  const Table input = read_csv(options.input);
  const compare::Profile profile = compare::profile_from_table(input);
  const compare::TheoryFlux flux = compare::theory_heat_flux(*closure, profile);

  Table out(std::vector<std::string>{}, options.output.empty() ? "stdout" : options.output);
  out.comments = {
      fmt::format("knudsen flux --theory {} --e {} --L-over-d {} --g0 {} --input {}",
                  closure->name(), options.e, options.L_over_d, options.g0, options.input),
      "q_theory = -K dT/dx - M dn/dx (eq 7 jenkins, eq 8 garzo-dufty) with the measured nu and T",
      "units: m = 1, x in units of L, T in the input's unit; derivatives second-order "
      "(one-sided at the ends)",
  };
  out.add_column("x", profile.x);
  out.add_column("nu", profile.nu);
  out.add_column("T", profile.T);
  out.add_column("dTdx", flux.dT_dx);
  out.add_column("dnudx", flux.dnu_dx);
  out.add_column("q_theory", flux.q_theory);
  for (std::size_t c = 0; c < input.columns(); ++c) {  // keep the input's other columns
    const std::string& name = input.names()[c];
    if (name == "x" || name == "nu" || name == "T") continue;
    if (out.has(name) || name == "q_error_percent") {
      std::cerr << fmt::format(
          "knudsen flux: warning: input column '{}' is recomputed; the "
          "input's values are not copied\n",
          name);
      continue;
    }
    out.add_column(name, input.column(c));
  }
  if (flux.q_error_percent) {
    for (std::size_t i = 0; i < input.rows(); ++i) {
      if ((*profile.q)[i] == 0.0) {
        std::cerr << fmt::format(
            "knudsen flux: warning: {}: q = 0, q_error_percent is undefined "
            "there (written as nan)\n",
            input.where(i, "q"));
      }
    }
    out.add_column("q_error_percent", *flux.q_error_percent);
  }

  if (options.output.empty()) {
    write_csv(std::cout, out);
    std::cout.flush();
  } else {
    AtomicFile file(options.output);
    write_csv(file.stream(), out);
    file.commit();
  }
}

const bool registered = register_command(
    {"flux", "Heat flux of a closure evaluated with measured nu(x), T(x) profiles (Section 3.1)",
     [](CLI::App& app) -> std::function<void()> {
       auto options = std::make_shared<FluxOptions>();
       app.add_option("--theory", options->theory, "Closure: jenkins or garzo-dufty")->required();
       app.add_option("--e", options->e, "Coefficient of restitution, in (0, 1]")->required();
       app.add_option("--L-over-d", options->L_over_d, "Domain width over particle diameter, L/d")
           ->required();
       app.add_option("--input,-i", options->input,
                      "CSV with columns x, nu, T (any order; optional q; '#' comments allowed)")
           ->required();
       app.add_option("-o,--output", options->output, "Output CSV (default: stdout)");
       app.add_option("--g0", options->g0,
                      "Radial distribution at contact: carnahan-starling, lun-savage, torquato")
           ->capture_default_str();
       return [options] { run_flux(*options); };
     }});

}  // namespace

}  // namespace knudsen::cli
