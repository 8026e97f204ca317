// knudsen bvp: the conduction problem of paper Section 3.2 (T, ν, q, ν̄_cum between two thermal
// walls), one case or a parameter sweep with each point started from the points before it.

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <iostream>
#include <optional>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "command.hpp"
#include "knudsen/bvp/conduction.hpp"
#include "knudsen/bvp/conduction_sweep.hpp"
#include "knudsen/bvp/shooting.hpp"
#include "knudsen/common/atomic_file.hpp"
#include "knudsen/common/csv.hpp"
#include "knudsen/common/error.hpp"
#include "knudsen/common/range.hpp"

namespace knudsen::cli {

namespace {

struct BvpOptions {
  std::string theory;
  std::optional<double> nu_bar, e, ratio, L_over_d;
  std::string g0 = "carnahan-starling";
  std::string wall = "no-slip";
  std::optional<double> jump_coefficient;
  double tol = 1e-6;
  int order = 6;
  int points = 0;
  bool verify = false;
  std::string output;
  std::string sweep;
  std::string command_line;
};

// --sweep NAME=FROM:TO:COUNT
struct Sweep {
  std::string name;
  std::vector<double> values;
};

Sweep parse_sweep(const std::string& spec) {
  const auto equals = spec.find('=');
  const auto first_colon = spec.find(':', equals == std::string::npos ? 0 : equals);
  const auto second_colon =
      first_colon == std::string::npos ? first_colon : spec.find(':', first_colon + 1);
  if (equals == std::string::npos || first_colon == std::string::npos ||
      second_colon == std::string::npos) {
    throw InputError(fmt::format("--sweep must read NAME=FROM:TO:COUNT, got '{}'", spec));
  }
  Sweep sweep;
  sweep.name = spec.substr(0, equals);
  std::vector<std::string> numeric;
  for (const auto& entry : conduction::named_parameters()) {
    if (entry.numeric()) numeric.push_back(entry.name);
  }
  if (std::find(numeric.begin(), numeric.end(), sweep.name) == numeric.end()) {
    throw InputError(fmt::format("--sweep: unknown parameter '{}'; valid names: {}", sweep.name,
                                 fmt::join(numeric, ", ")));
  }
  sweep.values = parse_range(std::string_view(spec).substr(equals + 1), "--sweep");
  return sweep;
}

conduction::Parameters base_parameters(const BvpOptions& options, const std::string& swept) {
  const auto require = [&](const std::optional<double>& value, const std::string& name) {
    if (value) return *value;
    if (name == swept) return 0.0;  // set per point
    throw InputError(fmt::format("--{} is required (unless it is the --sweep parameter)", name));
  };
  conduction::Parameters p;
  p.theory = options.theory;
  p.nu_bar = require(options.nu_bar, "nu-bar");
  p.restitution = require(options.e, "e");
  p.temperature_ratio = require(options.ratio, "ratio");
  p.L_over_d = require(options.L_over_d, "L-over-d");
  p.radial_distribution = options.g0;
  p.wall = options.wall;
  p.jump_coefficient = options.jump_coefficient;
  return p;
}

// "temperature jump at x = 0: T - T_C = -0.0123 against C l dT/dn = -0.0123 (C = 1.5, l = 0.19)"
std::string describe_jump(const conduction::WallJump& jump, bool hot) {
  return fmt::format(
      "temperature jump at x = {}: T - {} = {:.6e} against C l dT/dn = {:.6e} (C = {:.6g}, "
      "l = d/(6 nu) = {:.6g} L)",
      hot ? "L" : "0", hot ? "T_H" : "T_C", jump.jump, jump.predicted, jump.coefficient,
      jump.mean_free_path);
}

bvp::SolverOptions solver_options(const BvpOptions& options) {
  bvp::SolverOptions solver = conduction::solver_options(options.tol, options.order);
  if (options.points != 0 && options.points < 2) {
    throw InputError(fmt::format("--points must be at least 2, got {}", options.points));
  }
  return solver;
}

Table profile_table(const conduction::Result& result, const BvpOptions& options) {
  const auto& s = result.solution.statistics;
  Table table({"x", "T", "nu", "q", "nu_cum"}, options.output.empty() ? "stdout" : options.output);
  table.comments = {
      options.command_line,
      fmt::format("{}; Lobatto IIIA order {}, tol {}", conduction::describe(result.parameters),
                  options.order, options.tol),
      fmt::format("converged ({}): {} mesh nodes, error estimate {:.2e}, residual {:.2e}",
                  result.strategy, result.solution.mesh().size(), s.error_estimate,
                  s.residual_estimate),
      "units: m = 1, x in units of L, T in units of T_C; q is the heat flux (eqs 7/8), nu_cum the "
      "cumulative mean solids fraction (eq 24)",
      options.points >= 2
          ? fmt::format("{} uniform points from the collocation polynomial", options.points)
          : std::string("at the solver's mesh nodes"),
  };
  if (result.checks.cold_jump) {
    table.comments.push_back(describe_jump(*result.checks.cold_jump, false));
    table.comments.push_back(describe_jump(*result.checks.hot_jump, true));
  }
  for (const auto& warning : result.warnings) table.comments.push_back(warning);
  for (const auto& state : conduction::profile(result, options.points)) {
    table.add_row({state.x, state.T, state.nu, state.q, state.nu_cum});
  }
  return table;
}

void write_table(const Table& table, const std::string& path) {
  if (path.empty()) {
    write_csv(std::cout, table);
    std::cout.flush();
    return;
  }
  AtomicFile file(path);
  write_csv(file.stream(), table);
  file.commit();
}

void print_summary(const conduction::Result& result) {
  const auto& s = result.solution.statistics;
  const auto left = conduction::profile(result, 2).front(),
             right = conduction::profile(result, 2).back();
  std::cerr << fmt::format(
      "knudsen bvp: converged ({})\n"
      "  {}\n"
      "  mesh nodes         {}\n"
      "  error estimate     {:.2e}  (nodal values of ln T, z, q, nu_cum: max |dy|/(1 + |y|))\n"
      "  residual estimate  {:.2e}\n"
      "  Newton iterations  {} ({} Jacobians, {} continuation steps)\n"
      "  wall time          {:.3f} ms\n"
      "  q(0) = {:.10g}, q(L) = {:.10g}\n"
      "  int nu dx / L - nu-bar = {:.2e};  energy balance (int gamma dx - (q(0) - q(L))) / "
      "scale = {:.2e}\n"
      "  max nu {:.10g} at x = {:.4f};  min T {:.4g} at x = {:.4f}\n",
      result.strategy, conduction::describe(result.parameters), result.solution.mesh().size(),
      s.error_estimate, s.residual_estimate, s.newton_iterations, s.jacobian_evaluations,
      s.continuation_steps, 1e3 * s.seconds, left.q, right.q, result.checks.mass_defect,
      result.checks.energy_defect, result.checks.max_nu, result.checks.x_max_nu,
      result.checks.min_T, result.checks.x_min_T);
  if (result.checks.cold_jump) {
    std::cerr << "  " << describe_jump(*result.checks.cold_jump, false) << "\n  "
              << describe_jump(*result.checks.hot_jump, true) << '\n';
  }
}

void run_single(const BvpOptions& options) {
  const conduction::Parameters parameters = base_parameters(options, "");
  const bvp::SolverOptions solver = solver_options(options);
  conduction::validate(parameters);
  const conduction::Result result = conduction::solve(parameters, solver);
  const Table table = profile_table(result, options);
  write_table(table, options.output);
  print_summary(result);
  if (options.verify) {
    const bvp::ShootingCheck shooting =
        bvp::shooting_check(conduction::ConductionProblem(parameters), result.solution);
    std::cerr << fmt::format(
        "  shooting check (CVODES from every mesh node to the next): summed mismatch {:.2e}, "
        "largest {:.2e} at x = {:.4f}{}\n",
        shooting.sum_mismatch, shooting.max_mismatch, shooting.worst_x,
        shooting.failed_intervals
            ? fmt::format(", CVODES failed on {} intervals", shooting.failed_intervals)
            : "");
  }
  for (const auto& warning : result.warnings) std::cerr << "knudsen bvp: " << warning << '\n';
}

void run_sweep(const BvpOptions& options) {
  const Sweep sweep = parse_sweep(options.sweep);
  const conduction::Parameters base = base_parameters(options, sweep.name);
  const bvp::SolverOptions solver = solver_options(options);
  // every point checked before any solve: bad input writes nothing
  const std::vector<conduction::Parameters> points =
      conduction::sweep_points(base, sweep.name, sweep.values);
  const std::filesystem::path directory = options.output;
  if (!options.output.empty()) {
    std::error_code error;
    std::filesystem::create_directories(directory, error);
    if (error || !std::filesystem::is_directory(directory)) {
      throw InputError(fmt::format("-o {}: cannot create the directory ({})", options.output,
                                   error ? error.message() : "a file of that name exists"));
    }
  }
  std::vector<std::string> columns = {
      "nu_bar",         "e",   "ratio",  "L_over_d",    "converged", "nodes",
      "error_estimate", "T_0", "T_half", "T_1",         "nu_0",      "nu_half",
      "nu_1",           "q_0", "q_1",    "mass_defect", "seconds"};
  const bool jump = base.temperature_jump();
  // with temperature-jump walls, the coefficient at both walls (C_0, C_1: kinetic theory's
  // depends on the wall's nu) after the parameters
  if (jump) columns.insert(columns.begin() + 4, {"C_0", "C_1"});
  Table summary(columns, "summary");
  summary.comments = {options.command_line,
                      fmt::format("sweep of {} over {} points, each started from the points "
                                  "before it; Lobatto IIIA order {}, tol {}",
                                  sweep.name, points.size(), options.order, options.tol),
                      "T_half, nu_half at x = L/2; q_0, q_1 at the walls; a point that did not "
                      "converge has converged = 0 and no profile"};
  int failures = 0;
  std::string first_failure;
  conduction::sweep(
      points, solver,
      [&](std::size_t k, const conduction::Parameters& p, const conduction::Result* result,
          const SolverError* error) {
        if (error) {
          ++failures;
          if (first_failure.empty()) {
            first_failure = fmt::format("point {} ({} = {}): {}", k, sweep.name, sweep.values[k],
                                        error->what());
          }
          std::cerr << fmt::format("knudsen bvp: point {} ({} = {}) did not converge: {}\n", k,
                                   sweep.name, sweep.values[k], error->what());
          std::vector<double> row(columns.size(), NAN);
          const double parameters[] = {p.nu_bar, p.restitution, p.temperature_ratio, p.L_over_d};
          std::copy(std::begin(parameters), std::end(parameters), row.begin());
          row[jump ? 6 : 4] = 0.0;  // converged
          summary.add_row(row);
          return;
        }
        const conduction::Summary s = conduction::summarize(*result);
        std::vector<double> row = {p.nu_bar,
                                   p.restitution,
                                   p.temperature_ratio,
                                   p.L_over_d,
                                   1.0,
                                   static_cast<double>(s.nodes),
                                   s.error_estimate,
                                   s.T_0,
                                   s.T_half,
                                   s.T_1,
                                   s.nu_0,
                                   s.nu_half,
                                   s.nu_1,
                                   s.q_0,
                                   s.q_1,
                                   s.mass_defect,
                                   s.seconds};
        if (jump) row.insert(row.begin() + 4, {*s.C_0, *s.C_1});
        summary.add_row(row);
        for (const auto& warning : result->warnings) {
          std::cerr << fmt::format("knudsen bvp: point {} ({} = {}): {}\n", k, sweep.name,
                                   sweep.values[k], warning);
        }
        if (!options.output.empty()) {
          BvpOptions single = options;
          single.output = (directory / fmt::format("profile-{:04d}.csv", k)).string();
          write_table(profile_table(*result, single), single.output);
        }
      });
  write_table(summary, "");
  if (!options.output.empty()) write_table(summary, (directory / "summary.csv").string());
  double total = 0.0;
  for (double seconds : summary.column("seconds")) total += std::isnan(seconds) ? 0.0 : seconds;
  std::cerr << fmt::format("knudsen bvp: sweep of {} points: {} converged, {} failed, {:.1f} ms\n",
                           points.size(), points.size() - failures, failures, 1e3 * total);
  if (failures > 0) {
    throw SolverError(fmt::format("{} of {} sweep points did not converge; the first: {}", failures,
                                  points.size(), first_failure));
  }
}

const bool registered = register_command(
    {"bvp",
     "Solve the conduction problem of Section 3.2 (T, nu, q, nu_cum between thermal walls), "
     "one case or a --sweep",
     [](CLI::App& app) -> std::function<void()> {
       auto options = std::make_shared<BvpOptions>();
       app.add_option("--theory", options->theory, "Closure: jenkins or garzo-dufty")->required();
       app.add_option("--nu-bar", options->nu_bar, "Mean solids fraction, in (0, 0.64)");
       app.add_option("--e", options->e, "Coefficient of restitution, in (0, 1]");
       app.add_option("--ratio", options->ratio, "Wall temperature ratio T_H/T_C, > 0");
       app.add_option("--L-over-d", options->L_over_d, "Domain width over particle diameter, > 1");
       app.add_option("--tol", options->tol,
                      "Tolerance on the collocation residual and on the error estimate")
           ->capture_default_str();
       app.add_option("--order", options->order,
                      "Order of the Lobatto IIIA scheme: 4 (as bvp4c), 6, 8 or 10")
           ->capture_default_str();
       app.add_option("--points", options->points,
                      "Write N uniform points from x = 0 to 1 (the collocation polynomial) "
                      "instead of the mesh nodes");
       app.add_flag("--verify", options->verify,
                    "Also check the profile by shooting: CVODES from every mesh node to the next "
                    "(printed with the summary)");
       app.add_option("--g0", options->g0,
                      "Radial distribution at contact: carnahan-starling, lun-savage, torquato")
           ->capture_default_str();
       app.add_option("--wall", options->wall,
                      "Wall condition: no-slip (T = T_C, T_H at the walls, eqs 25-26) or "
                      "temperature-jump (T - T_wall = C l dT/dn, l = d/(6 nu) at the wall)")
           ->capture_default_str();
       app.add_option("--jump-coefficient", options->jump_coefficient,
                      "C of the temperature jump at both walls (default: kinetic theory's, "
                      "Sone's d1 = 2.4001 with the Enskog mean free path: 1.50404/g0(nu_wall))");
       app.add_option("--sweep", options->sweep,
                      "NAME=FROM:TO:COUNT with NAME one of nu-bar, e, ratio, L-over-d, "
                      "jump-coefficient: a parameter study, each point from the solutions before "
                      "it");
       app.add_option("-o,--output", options->output,
                      "Output CSV (default stdout); with --sweep, a directory for the profiles");
       return [options, &app] {
         options->command_line = "knudsen bvp";
         for (const auto* option : app.get_options()) {
           if (option->count() == 0 || option->get_name() == "--help") continue;
           options->command_line += " " + option->get_name();
           for (const auto& value : option->results()) options->command_line += " " + value;
         }
         if (options->sweep.empty()) {
           run_single(*options);
         } else {
           run_sweep(*options);
         }
       };
     }});

}  // namespace

}  // namespace knudsen::cli
