// knudsen compare: MD (or measured) profiles against the theory — the heat-flux error and the
// Knudsen layers (Section 4), and the Navier–Stokes BVP with no-slip walls on the paper's reduced
// domain (Section 3.2, Figure 8) — with the paper's figures.

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "knudsen/common/atomic_file.hpp"
#include "knudsen/common/csv.hpp"
#include "knudsen/common/error.hpp"
#include "knudsen/compare/jump_fit.hpp"
#include "knudsen/compare/knudsen_layer.hpp"
#include "knudsen/compare/layer_report.hpp"
#include "knudsen/compare/md_vs_bvp.hpp"
#include "knudsen/compare/plot_report.hpp"
#include "knudsen/compare/profile_source.hpp"
#include "knudsen/compare/reduced_domain.hpp"
#include "knudsen/theory/closure.hpp"
#include "layer_options.hpp"
#include "profile_options.hpp"
#include "profile_parameters.hpp"

namespace knudsen::cli {

namespace {

namespace fs = std::filesystem;

struct CompareOptions {
  std::string input;
  std::string theory = "both";
  double e = std::nan("");
  double L_over_d = std::nan("");
  std::string g0 = "carnahan-starling";
  std::string output;  // report directory; none: table on stdout only
  double tolerance = 1e-6;
  bool figures = true;
  std::string title;  // of the figures; empty: from e, L/d and the input's description
  compare::LayerSettings layer;
  InputOptions input_options;
  bool fit_jump = false;
  double interior = 2.5;  // the interior: farther than this many lambda_wall from both walls
};

struct TheoryResults {
  compare::LayerReport layers;
  compare::TheoryFlux flux;
  compare::BvpComparison bvp;  // reduced domain, no-slip walls (the paper's)
  // full domain, temperature-jump walls: kinetic theory's C, and the fitted one
  std::optional<compare::BvpComparison> jump_kinetic, jump_fitted;
  std::optional<compare::JumpFit> fit;
  std::string fit_note;  // why the fit failed
  // The shared C fitted in other interiors (1 and 2.5 lambda_wall, beside --interior's): how much
  // the fit depends on where the layer is taken to end.
  struct InteriorFit {
    compare::Interior interior;
    std::optional<compare::JumpFit> fit;
    std::optional<compare::BvpComparison> bvp;
    std::string note;
  };
  std::vector<InteriorFit> by_interior;
};

// The multiples of lambda_wall at which the shared C is also fitted.
constexpr double fit_interiors[] = {1.0, 2.5};

// The full domain's BVP where the profile's header gives the scene's walls and N.
struct FullDomain {
  std::optional<compare::ReducedDomain> domain;
  std::string note;  // why there is none
};

void write_table(const fs::path& path, const Table& table) {
  AtomicFile file(path);
  write_csv(file.stream(), table);
  file.commit();
}

Table profiles_table(const compare::ProfileFile& file, const std::vector<std::string>& theories,
                     const std::vector<TheoryResults>& results, const compare::Interior& interior) {
  const compare::Profile& p = file.profile;
  Table t(std::vector<std::string>{}, "profiles");
  t.comments = {
      "knudsen compare of " + file.description,
      "errors in percent; *_bvp_<theory>: the BVP on the reduced domain at the measured x; "
      "*_jump_<theory>, *_jump_fitted_<theory>: the full-domain BVP with temperature-jump "
      "walls, kinetic theory's and the fitted C; interior: 1 outside the Knudsen layers"};
  for (const auto& note : file.notes) t.comments.push_back(note);
  t.add_column("x", p.x);
  t.add_column("nu", p.nu);
  if (p.nu_se) t.add_column("nu_se", *p.nu_se);
  t.add_column("T", p.T);
  if (p.T_se) t.add_column("T_se", *p.T_se);
  t.add_column("dTdx", results.front().flux.dT_dx);
  if (p.T_se) t.add_column("dTdx_se", compare::derivative_standard_error(p.x, *p.T_se));
  if (p.q) t.add_column("q", *p.q);
  if (p.q_se) t.add_column("q_se", *p.q_se);
  t.add_column("interior", std::vector<double>(interior.inside.begin(), interior.inside.end()));
  for (std::size_t k = 0; k < theories.size(); ++k) {
    const std::string& name = theories[k];
    const TheoryResults& r = results[k];
    t.add_column("q_theory_" + name, r.flux.q_theory);
    if (!r.layers.q_error_percent.empty()) {
      t.add_column("q_error_percent_" + name, r.layers.q_error_percent);
    }
    if (!r.layers.q_error_se.empty()) t.add_column("q_error_se_" + name, r.layers.q_error_se);
    t.add_column("nu_bvp_" + name, r.bvp.nu_bvp);
    t.add_column("T_bvp_" + name, r.bvp.T_bvp);
    t.add_column("nu_error_percent_" + name, r.bvp.nu_error_percent);
    t.add_column("T_error_percent_" + name, r.bvp.T_error_percent);
    for (const auto& [jump, suffix] :
         {std::pair{&r.jump_kinetic, "jump_"}, std::pair{&r.jump_fitted, "jump_fitted_"}}) {
      if (!*jump) continue;
      t.add_column("nu_bvp_" + (suffix + name), (*jump)->nu_bvp);
      t.add_column("T_bvp_" + (suffix + name), (*jump)->T_bvp);
      t.add_column("nu_error_percent_" + (suffix + name), (*jump)->nu_error_percent);
      t.add_column("T_error_percent_" + (suffix + name), (*jump)->T_error_percent);
    }
  }
  return t;
}

// The BVP on 201 points of its domain, in the full domain's x and the measured T's unit.
Table curve_table(const compare::BvpComparison& c, const std::string& what) {
  Table curve(std::vector<std::string>{}, "bvp");
  curve.comments = {
      fmt::format("BVP ({}), mapped to the full domain's x and the measured T's unit; {}", what,
                  conduction::describe(c.parameters))};
  curve.add_column("x", c.curve_x);
  curve.add_column("nu", c.curve_nu);
  curve.add_column("T", c.curve_T);
  return curve;
}

// Runs the embedded figure script on `directory`. InputError when python3 with matplotlib is
// missing or the script fails.
void draw_figures(const fs::path& directory) {
  const char* from_environment = std::getenv("KNUDSEN_PYTHON");
  const std::string python = from_environment ? from_environment : "/usr/bin/python3";
  const fs::path script = directory / "plot_report.py";
  {
    std::ofstream out(script);
    out << compare::plot_report_script;
  }
  const std::string command = fmt::format("'{}' '{}' '{}' 2> '{}'", python, script.string(),
                                          directory.string(), (directory / "plot.log").string());
  const int status = std::system(command.c_str());
  std::string log;
  {
    std::ifstream in(directory / "plot.log");
    log.assign(std::istreambuf_iterator<char>(in), {});
  }
  fs::remove(script);
  fs::remove(directory / "plot.log");
  if (status != 0) {
    throw InputError(fmt::format(
        "drawing the figures failed ({} with matplotlib is needed; install python3-matplotlib, "
        "or pass --no-figures): {}",
        python, log.substr(0, 2000)));
  }
}

// Fills a fresh directory beside `target`, then puts it in place of `target`: the report appears
// whole or not at all, and an old report is replaced only once the new one is complete.
template <class Fill>
void write_directory(const fs::path& target, Fill fill) {
  const fs::path temporary = temporary_path_for(target);
  fs::create_directories(temporary);
  try {
    fill(temporary);
    if (fs::exists(target)) {
      const fs::path old = temporary_path_for(target);
      fs::rename(target, old);
      fs::rename(temporary, target);
      fs::remove_all(old);
    } else {
      fs::rename(temporary, target);
    }
  } catch (...) {
    std::error_code ignored;
    fs::remove_all(temporary, ignored);
    throw;
  }
}

void print_summary(std::ostream& out, const CompareOptions& o, const compare::ReducedDomain& d,
                   const std::vector<std::string>& theories,
                   const std::vector<TheoryResults>& results) {
  out << fmt::format(
      "reduced domain (Section 3.2): x from {:.4f} to {:.4f} of L, L'/d = {:.4g}, T_H/T_C = "
      "{:.5g}, nu_bar = {:.5g}, T_C' = {:.5g}\n",
      d.x_begin, d.x_end, d.L_over_d, d.temperature_ratio, d.nu_bar, d.T_cold);
  out << fmt::format("{:<12} {:>13} {:>12} {:>12} {:>11} {:>11} {:>9}\n", "theory",
                     "interior q err", "nu max err", "nu rms err", "T max err", "T rms err",
                     "layers");
  for (std::size_t k = 0; k < theories.size(); ++k) {
    const TheoryResults& r = results[k];
    out << fmt::format(
        "{:<12} {:>13} {:>11.2f}% {:>11.2f}% {:>10.2f}% {:>10.2f}% {:>9}\n", theories[k],
        r.layers.interior_error_percent ? fmt::format("{:+.2f}%", *r.layers.interior_error_percent)
                                        : std::string("—"),
        r.bvp.nu_max_error_percent, r.bvp.nu_rms_error_percent, r.bvp.T_max_error_percent,
        r.bvp.T_rms_error_percent,
        r.layers.layer_share ? fmt::format("{:.0f}%", 100 * *r.layers.layer_share) : "—");
    for (const auto& w : r.bvp.result.warnings) out << "  warning (BVP): " << w << '\n';
  }
  out << "(BVP errors: 100 (BVP - MD)/MD at the measured points; layers: the share of the "
         "domain the two Knudsen layers cover)\n\n";
  for (std::size_t k = 0; k < theories.size(); ++k) {
    compare::print_layer_table(out, results[k].layers, o.e, o.L_over_d, o.g0, o.layer);
    out << '\n';
  }
}

// The three BVPs in the interior: the reduced-domain no-slip one, and the full-domain one with
// temperature-jump walls (kinetic theory's C, the fitted C), with the fit.
void print_jump_summary(std::ostream& out, const FullDomain& full,
                        const compare::Interior& interior, const std::vector<std::string>& theories,
                        const std::vector<TheoryResults>& results) {
  if (!full.domain) {
    out << "full-domain BVP with temperature-jump walls: not solved (" << full.note << ")\n\n";
    return;
  }
  const compare::ReducedDomain& d = *full.domain;
  out << fmt::format(
      "full domain (the centres' [d/2, L - d/2]), temperature-jump walls: T_C = {:.5g}, T_H = "
      "{:.5g}, nu_bar' = {:.6g}, L'/d = {:.4g}; interior (outside {} lambda_wall): x from {:.3f} "
      "to {:.3f}, {} points\n",
      d.T_cold, d.T_cold * d.temperature_ratio, d.nu_bar, d.L_over_d, interior.multiple,
      interior.from, interior.to, interior.points);
  out << fmt::format("{:<12} {:<28} {:>10} {:>13} {:>9} {:>13} {:>9} {:>13} {:>9}\n", "theory",
                     "BVP", "C", "T int max/rng", "rms/se", "nu int max/rng", "rms/se",
                     "T all max/rng", "rms/se");
  const auto cells = [](const compare::Mismatch& m) {
    if (m.points == 0) return fmt::format("{:>13} {:>9}", "—", "—");
    return fmt::format("{:>12.1f}% {:>9}", 100 * m.max_over_range,
                       m.rms_in_se ? fmt::format("{:.2f}", *m.rms_in_se) : "—");
  };
  for (std::size_t k = 0; k < theories.size(); ++k) {
    const TheoryResults& r = results[k];
    const auto row = [&](const char* what, const compare::BvpComparison& c, const std::string& C) {
      out << fmt::format("{:<12} {:<28} {:>10} {} {} {}\n", theories[k], what, C,
                         cells(c.T_interior), cells(c.nu_interior), cells(c.T_all));
    };
    row("reduced domain, no-slip", r.bvp, "—");
    if (r.jump_kinetic) {
      const auto& w = *r.jump_kinetic->result.checks.cold_jump;
      row("full domain, kinetic C", *r.jump_kinetic, fmt::format("{:.4g}", w.coefficient));
    }
    if (r.jump_fitted && r.fit) {
      row("full domain, fitted C", *r.jump_fitted, fmt::format("{:.4g}", r.fit->shared.value));
      const compare::JumpFit& f = *r.fit;
      out << fmt::format("  jump fit ({}): C = {:.4g} +- {:.2g} on {} points, chi2/dof {}",
                         theories[k], f.shared.value, f.shared.standard_error, f.points,
                         f.chi2_per_dof ? fmt::format("{:.3g}", *f.chi2_per_dof) : "—");
      if (f.cold) {
        out << fmt::format("; per wall C_cold = {:.4g} +- {:.2g}, C_hot = {:.4g} +- {:.2g}",
                           f.cold->value, f.cold->standard_error, f.hot->value,
                           f.hot->standard_error);
      }
      out << '\n';
      if (!f.per_wall_note.empty()) out << "  no fit per wall: " << f.per_wall_note << '\n';
    }
    if (!r.fit_note.empty()) out << "  jump fit (" << theories[k] << "): " << r.fit_note << '\n';
  }
  out << "(max/rng: the largest |BVP - MD| as a share of MD's range over the whole profile; "
         "rms/se: RMS of (BVP - MD)/standard error; kinetic C: 1.50404/g0 at the cold wall's "
         "nu)\n\n";
}

void run_compare(CompareOptions o) {
  const compare::ProfileFile file =
      compare::read_profile_file(o.input, read_options(o.input_options, o.L_over_d));
  print_warnings(file, "compare");
  const bool input_units = output_in_input_units(o.input_options);
  o.e = resolve_from_file(o.e, file.restitution, "--e", o.input);
  o.L_over_d = resolve_from_file(o.L_over_d, file.L_over_d, "--L-over-d", o.input);
  if (!(o.L_over_d > 1.0)) {
    throw InputError(fmt::format("--L-over-d must be greater than 1, got {}", o.L_over_d));
  }
  if (!(o.tolerance > 0.0)) throw InputError("--tol must be positive");
  const std::vector<std::string> theories =
      o.theory == "both" ? theory::closure_names() : std::vector<std::string>{o.theory};
  if (!(o.interior > 0.0) || !std::isfinite(o.interior)) {
    throw InputError(fmt::format("--interior must be positive, got {}", o.interior));
  }
  const compare::ReducedDomain domain = compare::reduced_domain(file.profile, o.L_over_d);
  const compare::Interior interior = compare::interior_of(file.profile, o.L_over_d, o.interior);
  FullDomain full;
  if (file.T_wall_x0 && file.T_wall_xL && file.nu_bar) {
    full.domain = compare::full_domain(o.L_over_d, *file.nu_bar, *file.T_wall_x0, *file.T_wall_xL);
  } else {
    full.note = fmt::format(
        "{} does not say that both walls are thermal, their temperatures and N (a knudsen md "
        "CSV of thermal walls does)",
        o.input);
  }
  if (o.fit_jump && !full.domain) throw InputError("--fit-jump: " + full.note);

  bvp::SolverOptions solver;
  solver.tolerance = o.tolerance;
  std::vector<TheoryResults> results;
  for (const std::string& name : theories) {
    const auto closure = theory::make_closure(
        name, {.restitution = o.e, .diameter = 1.0 / o.L_over_d, .radial_distribution = o.g0});
    TheoryResults r;
    r.layers = compare::analyse_knudsen_layers(*closure, file.profile, o.layer);
    r.flux = compare::theory_heat_flux(*closure, file.profile);
    conduction::Parameters model;
    model.theory = name;
    model.restitution = o.e;
    model.radial_distribution = o.g0;
    r.bvp = compare::compare_with_bvp(file.profile, domain, model, interior, solver);
    if (full.domain) {
      model.wall = "temperature-jump";
      r.jump_kinetic =
          compare::compare_with_bvp(file.profile, *full.domain, model, interior, solver);
      if (o.fit_jump) {
        try {
          r.fit = compare::fit_jump(file.profile, *full.domain, model, interior);
          model.jump_coefficient = r.fit->shared.value;
          r.jump_fitted = compare::compare_with_bvp(file.profile, *full.domain, model, interior,
                                                    solver, 201, &r.jump_kinetic->result);
        } catch (const SolverError& error) {
          r.fit.reset();
          r.fit_note = error.what();
        }
        for (double multiple : fit_interiors) {
          TheoryResults::InteriorFit f;
          f.interior = compare::interior_of(file.profile, o.L_over_d, multiple);
          if (multiple == o.interior && r.fit) {  // the fit above
            f.fit = r.fit;
            f.bvp = r.jump_fitted;
            r.by_interior.push_back(std::move(f));
            continue;
          }
          try {
            f.fit = compare::fit_jump(file.profile, *full.domain, model, f.interior,
                                      {.per_wall = false});
            conduction::Parameters fitted = model;
            fitted.jump_coefficient = f.fit->shared.value;
            f.bvp = compare::compare_with_bvp(file.profile, *full.domain, fitted, f.interior,
                                              solver, 2, &r.jump_kinetic->result);
          } catch (const std::runtime_error& error) {  // SolverError, or no interior point
            f.note = error.what();
          }
          r.by_interior.push_back(std::move(f));
        }
      }
    }
    results.push_back(std::move(r));
  }
  if (!file.units.identity()) std::cout << file.units.describe_reading() << "\n\n";
  print_summary(std::cout, o, domain, theories, results);
  print_jump_summary(std::cout, full, interior, theories, results);
  if (o.output.empty()) return;

  // The tables, in the paper's units for the figures, then (--output-units input) in the input's.
  const Table profiles = profiles_table(file, theories, results, interior);
  std::vector<std::pair<std::string, Table>> curves;  // file name, table
  for (std::size_t k = 0; k < theories.size(); ++k) {
    const TheoryResults& r = results[k];
    curves.emplace_back("bvp_" + theories[k] + ".csv",
                        curve_table(r.bvp, theories[k] + " on the reduced domain, no-slip walls"));
    if (r.jump_kinetic) {
      curves.emplace_back(
          "bvp_jump_" + theories[k] + ".csv",
          curve_table(*r.jump_kinetic,
                      theories[k] + " on the full domain, temperature-jump walls, kinetic C"));
    }
    if (r.jump_fitted) {
      curves.emplace_back(
          "bvp_jump_fitted_" + theories[k] + ".csv",
          curve_table(*r.jump_fitted,
                      theories[k] + " on the full domain, temperature-jump walls, fitted C"));
    }
  }
  const auto write_tables = [&](const fs::path& directory, bool in_input_units) {
    const auto write = [&](const fs::path& path, Table table) {
      table.comments.push_back(file.units.describe_writing(in_input_units));
      write_table(path, in_input_units ? file.units.to_input(table) : table);
    };
    write(directory / "profiles.csv", profiles);
    for (const auto& [name, curve] : curves) write(directory / name, curve);
  };

  write_directory(o.output, [&](const fs::path& directory) {
    write_tables(directory, false);
    nlohmann::json summary;
    summary["input"] = o.input;
    summary["description"] = file.description;
    summary["title"] =
        !o.title.empty() ? o.title
                         : fmt::format("e = {}, L/d = {} ({})", o.e, o.L_over_d, file.description);
    summary["e"] = o.e;
    summary["L_over_d"] = o.L_over_d;
    summary["theories"] = theories;
    summary["convention"] = compare::mean_free_path_convention;
    summary["reduced_domain"] = {
        {"x_begin", domain.x_begin},   {"x_end", domain.x_end},
        {"L_over_d", domain.L_over_d}, {"temperature_ratio", domain.temperature_ratio},
        {"T_cold", domain.T_cold},     {"nu_bar", domain.nu_bar}};
    const compare::LayerReport& first = results.front().layers;
    const auto rules = [](const compare::WallLayers& w) {
      nlohmann::json j;
      j["rule_2_5"] = w.rule_2_5 ? nlohmann::json(*w.rule_2_5) : nullptr;
      j["rule_5_0"] = w.rule_5_0 ? nlohmann::json(*w.rule_5_0) : nullptr;
      return j;
    };
    summary["walls"] = {{"cold", rules(first.cold)}, {"hot", rules(first.hot)}};
    summary["layer_share"] = first.layer_share ? nlohmann::json(*first.layer_share) : nullptr;
    summary["interior"] = {{"multiple", interior.multiple},
                           {"from", interior.from},
                           {"to", interior.to},
                           {"points", interior.points}};
    if (full.domain) {
      summary["full_domain"] = {{"x_begin", full.domain->x_begin},
                                {"x_end", full.domain->x_end},
                                {"L_over_d", full.domain->L_over_d},
                                {"nu_bar", full.domain->nu_bar},
                                {"T_cold", full.domain->T_cold},
                                {"T_hot", full.domain->T_cold * full.domain->temperature_ratio}};
    } else {
      summary["full_domain"] = nullptr;
      summary["full_domain_note"] = full.note;
    }
    for (std::size_t k = 0; k < theories.size(); ++k) {
      const TheoryResults& r = results[k];
      nlohmann::json& out = summary["results"][theories[k]];
      out["layers"] = compare::layer_report_json(r.layers);
      out["bvp"] = compare::bvp_comparison_json(r.bvp);
      if (r.jump_kinetic) {
        out["bvp_jump"]["kinetic"] = compare::bvp_comparison_json(*r.jump_kinetic);
      }
      if (!r.fit_note.empty()) {
        out["jump_fit"] = nullptr;
        out["jump_fit_note"] = r.fit_note;
      }
      for (const auto& f : r.by_interior) {
        nlohmann::json j = {
            {"multiple", f.interior.multiple}, {"from", f.interior.from}, {"to", f.interior.to}};
        if (f.fit) {
          j["jump_fit"] = compare::jump_fit_json(*f.fit);
          j["nu"] = compare::mismatch_json(f.bvp->nu_interior);
          j["T"] = compare::mismatch_json(f.bvp->T_interior);
        } else {
          j["note"] = f.note;
        }
        out["jump_fit_by_interior"].push_back(j);
      }
      if (r.jump_fitted) {
        out["bvp_jump"]["fitted"] = compare::bvp_comparison_json(*r.jump_fitted);
        out["jump_fit"] = compare::jump_fit_json(*r.fit);
      }
    }

    summary["units"] = file.units.describe_reading();
    summary["tables_units"] = file.units.describe_writing(input_units);
    {
      AtomicFile out(directory / "summary.json");
      out.stream() << summary.dump(2) << '\n';
      out.commit();
    }
    if (o.figures) draw_figures(directory);  // from the tables in the paper's units
    if (input_units) write_tables(directory, true);
  });
  std::cerr << fmt::format("knudsen compare: wrote {}/ (profiles.csv, bvp_*.csv, summary.json{})\n",
                           o.output, o.figures ? ", profiles.png, bvp.png" : "");
}

const bool registered = register_command(
    {"compare",
     "MD profiles against the theory: heat-flux error, Knudsen layers, and the BVP on the "
     "paper's reduced domain, with figures (Sections 3.2, 4)",
     [](CLI::App& app) -> std::function<void()> {
       auto o = std::make_shared<CompareOptions>();
       app.add_option("--input,-i", o->input,
                      "Profiles: a table with x, nu (or a density), T (optional q and *_se), a "
                      "knudsen md run file or LAMMPS fix ave/chunk output (docs/input-formats.md)")
           ->required();
       app.add_option("--theory", o->theory, "jenkins, garzo-dufty or both")->capture_default_str();
       app.add_option("--e", o->e, "Coefficient of restitution (default: from the profile file)");
       app.add_option("--L-over-d", o->L_over_d, "L/d of the full domain (default: from the file)");
       app.add_option("--g0", o->g0, "Radial distribution at contact")->capture_default_str();
       app.add_option("-o,--output", o->output,
                      "Report directory: profiles.csv, bvp_<theory>.csv, summary.json and the "
                      "figures profiles.png, bvp.png");
       app.add_option("--tol", o->tolerance, "BVP tolerance")->capture_default_str();
       app.add_flag("!--no-figures", o->figures, "Skip the PNG figures");
       app.add_option("--title", o->title,
                      "The figures' title, naming the figure and its parameters, e.g. \"Fig. 5: "
                      "nu_bar = 0.05, e = 0.99, T_H/T_C = 2, L/d = 35\" (default: e and L/d with "
                      "the input's description)");
       const auto layer_options = add_layer_options(app);
       add_input_options(app, o->input_options);
       app.add_flag("--fit-jump", o->fit_jump,
                    "Fit the temperature-jump coefficient C (one for both walls, and one per wall) "
                    "to the measured T in the interior: summary.json's jump_fit");
       app.add_option("--interior", o->interior,
                      "The interior, where mismatches are measured and C is fitted: farther than "
                      "this many lambda_wall from both walls")
           ->capture_default_str();
       return [o, layer_options] {
         o->layer = layer_settings(*layer_options);
         run_compare(*o);
       };
     }});

}  // namespace

}  // namespace knudsen::cli
