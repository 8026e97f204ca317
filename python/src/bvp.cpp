// knudsen.solve_bvp, knudsen.sweep, knudsen.solve_grid: the conduction problem of Section 3.2
// (bvp/conduction.hpp, conduction_sweep.hpp), the solver running without the GIL.

#include <chrono>
#include <cmath>
#include <memory>
#include <optional>

#include <fmt/format.h>

#include "convert.hpp"
#include "knudsen/bvp/conduction.hpp"
#include "knudsen/bvp/conduction_sweep.hpp"
#include "knudsen/bvp/shooting.hpp"
#include "knudsen/common/error.hpp"

namespace knudsen::python {

namespace {

using conduction::Parameters;
using conduction::Result;

// The Python keyword of a parameter: the CLI's name with '_' for '-'.
std::string keyword(const char* name) {
  std::string k(name);
  std::replace(k.begin(), k.end(), '-', '_');
  return k;
}

bool is_solver_keyword(const std::string& key) {
  return key == "tol" || key == "order" || key == "verify" || key == "errors" || key == "solutions";
}

// Parameters from keywords, by conduction::named_parameters (an unknown keyword is an InputError
// listing the valid ones); None leaves a parameter at its default.
void set_from(Parameters& p, const py::dict& given) {
  for (const auto& [key, value] : given) {
    const std::string name = py::str(key).cast<std::string>();
    if (is_solver_keyword(name) || value.is_none()) continue;
    if (py::isinstance<py::str>(value)) {
      conduction::set_parameter(p, name, value.cast<std::string>());
    } else if (py::isinstance<py::bool_>(value)) {
      throw InputError(fmt::format("{} must be a number or a name, got a bool", name));
    } else {
      double number = 0.0;
      try {
        number = value.cast<double>();
      } catch (const py::cast_error&) {
        throw InputError(
            fmt::format("{} must be a number or a name, got {}", name,
                        py::str(py::type::of(value).attr("__name__")).cast<std::string>()));
      }
      conduction::set_parameter(p, name, number);
    }
  }
}

// The parameters a case must give: theory, nu_bar, e, ratio, L_over_d (but the swept ones).
void require(const py::dict& given, const std::vector<std::string>& swept) {
  for (const char* name : {"theory", "nu-bar", "e", "ratio", "L-over-d"}) {
    const std::string k = keyword(name);
    if (std::find(swept.begin(), swept.end(), k) != swept.end()) continue;
    if (!given.contains(k) || given[py::str(k)].is_none()) {
      throw InputError(fmt::format("{} is required (unless it is the swept parameter)", k));
    }
  }
}

py::dict parameters_dict(const Parameters& p) {
  py::dict d;
  for (const auto& entry : conduction::named_parameters()) {
    const std::string k = keyword(entry.name);
    if (entry.text) d[py::str(k)] = p.*entry.text;
    if (entry.number) d[py::str(k)] = p.*entry.number;
    if (entry.optional) {
      d[py::str(k)] = (p.*entry.optional) ? py::object(py::float_(*(p.*entry.optional)))
                                          : py::object(py::none());
    }
  }
  return d;
}

py::object state_type() {
  static py::object type =
      py::module_::import("collections")
          .attr("namedtuple")("State", py::make_tuple("x", "T", "nu", "q", "nu_cum"));
  return type;
}

py::object optional(const std::optional<double>& value) {
  return value ? py::object(py::float_(*value)) : py::object(py::none());
}

py::dict summary_dict(const conduction::Summary& s) {
  py::dict d;
  d["nodes"] = s.nodes;
  d["error_estimate"] = s.error_estimate;
  d["T_0"] = s.T_0;
  d["T_half"] = s.T_half;
  d["T_1"] = s.T_1;
  d["nu_0"] = s.nu_0;
  d["nu_half"] = s.nu_half;
  d["nu_1"] = s.nu_1;
  d["q_0"] = s.q_0;
  d["q_1"] = s.q_1;
  d["mass_defect"] = s.mass_defect;
  d["seconds"] = s.seconds;
  d["C_0"] = optional(s.C_0);
  d["C_1"] = optional(s.C_1);
  return d;
}

py::object wall_jump(const std::optional<conduction::WallJump>& jump) {
  if (!jump) return py::none();
  py::dict d;
  d["coefficient"] = jump->coefficient;
  d["mean_free_path"] = jump->mean_free_path;
  d["jump"] = jump->jump;
  d["predicted"] = jump->predicted;
  return d;
}

// x, T, nu, q, nu_cum of a profile as a dict of numpy arrays.
py::dict states_dict(const std::vector<conduction::State>& states) {
  std::vector<double> x, T, nu, q, cum;
  for (const auto& state : states) {
    x.push_back(state.x);
    T.push_back(state.T);
    nu.push_back(state.nu);
    q.push_back(state.q);
    cum.push_back(state.nu_cum);
  }
  py::dict d;
  d["x"] = array(x);
  d["T"] = array(T);
  d["nu"] = array(nu);
  d["q"] = array(q);
  d["nu_cum"] = array(cum);
  return d;
}

struct Solution {
  std::shared_ptr<const Result> result;
  std::optional<bvp::ShootingCheck> shooting;
  mutable std::shared_ptr<const conduction::ConductionProblem> problem;  // made when needed
  mutable py::object nodes_cache;

  const conduction::ConductionProblem& conduction_problem() const {
    if (!problem) problem = std::make_shared<conduction::ConductionProblem>(result->parameters);
    return *problem;
  }
  const py::dict& at_nodes() const {
    if (!nodes_cache) nodes_cache = states_dict(conduction::profile(*result));
    return reinterpret_cast<const py::dict&>(nodes_cache);
  }
  py::object node_array(const char* name) const { return at_nodes()[name]; }

  // The collocation polynomial at x (a number or an array): State(x, T, nu, q, nu_cum).
  py::object call(const py::object& x) const {
    const auto& equations = conduction_problem();
    const auto positions = py::array_t<double, py::array::forcecast>::ensure(x);
    if (!positions) throw InputError("x must be a number or an array of numbers");
    const auto& solution = result->solution;
    const auto evaluate = [&](double at, int which) {
      if (!(at >= 0.0 && at <= 1.0)) {
        throw InputError(fmt::format("x = {} is outside the domain [0, 1] (x in units of L)", at));
      }
      const conduction::State s = conduction::state_at(equations, solution, at);
      switch (which) {
        case 0:
          return s.T;
        case 1:
          return s.nu;
        case 2:
          return s.q;
        default:
          return s.nu_cum;
      }
    };
    py::list fields;
    fields.append(x);
    for (int which = 0; which < 4; ++which) {
      fields.append(py::vectorize([&](double at) { return evaluate(at, which); })(positions));
    }
    return state_type()(*fields);
  }

  py::dict checks() const {
    const conduction::Checks& c = result->checks;
    py::dict d;
    d["mass_defect"] = c.mass_defect;
    d["energy_defect"] = c.energy_defect;
    d["max_nu"] = c.max_nu;
    d["x_max_nu"] = c.x_max_nu;
    d["min_T"] = c.min_T;
    d["x_min_T"] = c.x_min_T;
    d["beyond_close_packing"] = c.beyond_close_packing
                                    ? py::object(py::make_tuple(c.beyond_close_packing->first,
                                                                c.beyond_close_packing->second))
                                    : py::object(py::none());
    d["cold_jump"] = wall_jump(c.cold_jump);
    d["hot_jump"] = wall_jump(c.hot_jump);
    if (shooting) {
      py::dict s;
      s["sum_mismatch"] = shooting->sum_mismatch;
      s["max_mismatch"] = shooting->max_mismatch;
      s["worst_x"] = shooting->worst_x;
      s["failed_intervals"] = shooting->failed_intervals;
      d["shooting"] = s;
    } else {
      d["shooting"] = py::none();
    }
    return d;
  }
};

Solution wrap(Result&& result, bool verify) {
  Solution s;
  s.result = std::make_shared<const Result>(std::move(result));
  if (verify) {
    s.shooting = bvp::shooting_check(s.conduction_problem(), s.result->solution);
  }
  return s;
}

// Checks for Ctrl-C every tenth of a second from inside a long sweep, whose solves run without
// the GIL: KeyboardInterrupt ends the sweep.
class Interruptible {
 public:
  void check() {
    const auto now = std::chrono::steady_clock::now();
    if (now < next_) return;
    next_ = now + std::chrono::milliseconds(100);
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  }

 private:
  std::chrono::steady_clock::time_point next_ = std::chrono::steady_clock::now();
};

// SolverError with the CLI's message for a sweep with failed points, carrying what was solved.
[[noreturn]] void raise_sweep_failure(const std::string& message, py::object partial) {
  py::object type = py::module_::import("knudsen._knudsen").attr("SolverError");
  py::object error = type(message);
  error.attr("partial") = std::move(partial);
  PyErr_SetObject(type.ptr(), error.ptr());
  throw py::error_already_set();
}

void check_errors_option(const std::string& errors) {
  if (errors != "raise" && errors != "keep") {
    throw InputError(fmt::format("errors must be 'raise' or 'keep', got '{}'", errors));
  }
}

std::vector<double> values_of(const py::object& values, const std::string& name) {
  const auto a = py::array_t<double, py::array::forcecast>::ensure(values);
  if (!a || a.ndim() != 1 || a.size() == 0) {
    throw InputError(fmt::format("the values of {} must be a non-empty sequence of numbers", name));
  }
  return std::vector<double>(a.data(), a.data() + a.size());
}

struct Grid {
  std::string row_name, column_name;
  py::object rows, columns;
  py::object converged, nodes, error_estimate, T_0, T_half, T_1, nu_0, nu_half, nu_1, q_0, q_1,
      mass_defect, seconds, C_0, C_1;
  py::list failures;
  py::object solutions = py::none();
};

}  // namespace

void add_bvp(py::module_& m) {
  py::class_<Solution>(m, "Solution",
                       R"(A converged solution of the conduction problem (paper Section 3.2).

Units: m = 1, x in units of L (0 at the cold wall, 1 at the hot one), T in units of T_C, q the
heat flux (eqs 7, 8) in units of T_C^(3/2)/L^3 (m = 1), nu_cum the cumulative mean solids
fraction (eq 24).

x, T, nu, q, nu_cum: numpy arrays at the solver's mesh nodes.
solution(x): the collocation polynomial at x (a number or an array), as
    State(x, T, nu, q, nu_cum) -- the same values `knudsen bvp --points` writes.
profile(points): the same at `points` uniform points from 0 to 1, as a dict of arrays.
converged, nodes, error_estimate, residual_estimate, newton_iterations, jacobian_evaluations,
continuation_steps, mesh_adaptations, seconds, strategy, warnings, checks, parameters: as the
summary of `knudsen bvp` reports them; checks has the mass and energy defects, max nu and min T,
the temperature jumps at the walls (temperature-jump walls) and, with verify=True, the
shooting check.)")
      .def_property_readonly(
          "x", [](const Solution& s) { return s.node_array("x"); },
          "The mesh nodes, in units of L.")
      .def_property_readonly(
          "T", [](const Solution& s) { return s.node_array("T"); },
          "T at the mesh nodes, in units of T_C.")
      .def_property_readonly(
          "nu", [](const Solution& s) { return s.node_array("nu"); },
          "The solids fraction at the mesh nodes.")
      .def_property_readonly(
          "q", [](const Solution& s) { return s.node_array("q"); },
          "The heat flux at the mesh nodes (eqs 7, 8), in units of T_C^(3/2)/L^3 (m = 1).")
      .def_property_readonly(
          "nu_cum", [](const Solution& s) { return s.node_array("nu_cum"); },
          "The cumulative mean solids fraction at the mesh nodes (eq 24).")
      .def("__call__", &Solution::call, py::arg("x"),
           "The solution at x in [0, 1] (a number or an array) from the collocation polynomial: "
           "State(x, T, nu, q, nu_cum).")
      .def(
          "profile",
          [](const Solution& s, int points) {
            if (points < 2) {
              throw InputError(fmt::format("--points must be at least 2, got {}", points));
            }
            return states_dict(conduction::profile(*s.result, points));
          },
          py::arg("points"),
          "x, T, nu, q, nu_cum at `points` uniform points from 0 to 1 (what `knudsen bvp --points "
          "N` writes), as a dict of numpy arrays.")
      .def_property_readonly(
          "converged", [](const Solution& s) { return s.result->solution.statistics.converged; },
          "Always True: a solver that gives up raises knudsen.SolverError.")
      .def_property_readonly(
          "nodes", [](const Solution& s) { return s.result->solution.mesh().size(); },
          "The number of mesh nodes.")
      .def_property_readonly(
          "error_estimate",
          [](const Solution& s) { return s.result->solution.statistics.error_estimate; },
          "The estimated bound on the error: max |dy|/(1 + |y|) over the nodes and collocation "
          "points, y = (ln T, z, q, nu_cum) with z the solver's variable for nu.")
      .def_property_readonly(
          "residual_estimate",
          [](const Solution& s) { return s.result->solution.statistics.residual_estimate; },
          "The largest RMS collocation residual |u' - f| / (1 + |f|) of an interval.")
      .def_property_readonly(
          "newton_iterations",
          [](const Solution& s) { return s.result->solution.statistics.newton_iterations; },
          "Newton iterations over every mesh and continuation step.")
      .def_property_readonly(
          "jacobian_evaluations",
          [](const Solution& s) { return s.result->solution.statistics.jacobian_evaluations; },
          "Collocation Jacobians assembled and factored.")
      .def_property_readonly(
          "continuation_steps",
          [](const Solution& s) { return s.result->solution.statistics.continuation_steps; },
          "Parameter steps, when a continuation produced the solution.")
      .def_property_readonly(
          "mesh_adaptations",
          [](const Solution& s) { return s.result->solution.statistics.mesh_adaptations; },
          "Meshes tried after the first.")
      .def_property_readonly(
          "seconds", [](const Solution& s) { return s.result->solution.statistics.seconds; },
          "The solve's wall time, in seconds.")
      .def_property_readonly(
          "strategy", [](const Solution& s) { return s.result->strategy; },
          "How it was solved: from the elastic profile, from its neighbours, "
          "by continuation.")
      .def_property_readonly(
          "warnings", [](const Solution& s) { return s.result->warnings; },
          "Warnings (nu beyond random close packing, precision near g0's pole).")
      .def_property_readonly("checks", &Solution::checks,
                             "The independent checks of the solution (a dict).")
      .def_property_readonly(
          "parameters", [](const Solution& s) { return parameters_dict(s.result->parameters); },
          "The problem's parameters (a dict of the keywords solve_bvp takes).")
      .def(
          "summary",
          [](const Solution& s) { return summary_dict(conduction::summarize(*s.result)); },
          "What a sweep reports for this point (`knudsen bvp --sweep`'s columns): the walls and "
          "the centre, q at the walls, nodes, error estimate, mass defect, seconds, C_0 and C_1.")
      .def("__repr__", [](const Solution& s) {
        return fmt::format("<knudsen.Solution: {}; {} nodes, error estimate {:.2e}, {}>",
                           conduction::describe(s.result->parameters),
                           s.result->solution.mesh().size(),
                           s.result->solution.statistics.error_estimate, s.result->strategy);
      });

  m.def(
      "solve_bvp",
      [](const std::string& theory, double nu_bar, double e, double ratio, double L_over_d,
         double tol, int order, const std::string& g0, bool verify, const py::kwargs& more) {
        Parameters p;
        p.theory = theory;
        p.nu_bar = nu_bar;
        p.restitution = e;
        p.temperature_ratio = ratio;
        p.L_over_d = L_over_d;
        p.radial_distribution = g0;
        set_from(p, more);
        const bvp::SolverOptions options = conduction::solver_options(tol, order);
        conduction::validate(p);
        Result result;
        {
          py::gil_scoped_release release;
          result = conduction::solve(p, options);
        }
        return wrap(std::move(result), verify);
      },
      py::arg("theory"), py::arg("nu_bar"), py::arg("e"), py::arg("ratio"), py::arg("L_over_d"),
      py::kw_only(), py::arg("tol") = 1e-6, py::arg("order") = 6,
      py::arg("g0") = "carnahan-starling", py::arg("verify") = false,
      R"(Solves the conduction problem of paper Section 3.2, as `knudsen bvp` does.

theory: 'jenkins' (eq 7) or 'garzo-dufty' (eq 8); nu_bar: the mean solids fraction in (0, 0.64);
e: the coefficient of restitution in (0, 1]; ratio: T_H/T_C > 0; L_over_d > 1. Units: m = 1,
L = 1, T_C = 1. tol: on the collocation residual and on the error estimate; order: of the Lobatto
IIIA scheme, 4, 6, 8 or 10; g0: 'carnahan-starling', 'lun-savage' or 'torquato'; verify: also
check the profile by shooting (CVODES from every mesh node to the next; solution.checks
['shooting']). More keywords, as the CLI's options: wall ('no-slip' or 'temperature-jump'),
jump_coefficient (C; None: kinetic theory's).

Returns a knudsen.Solution. Raises ValueError (knudsen.InputError) for bad input, naming the
parameter, and knudsen.SolverError when the solver gives up (the message says why). The solve runs
without the GIL.

>>> s = knudsen.solve_bvp("garzo-dufty", nu_bar=0.15, e=0.99, ratio=1, L_over_d=35)
>>> s(0.5).T, s.error_estimate)");

  m.def(
      "sweep",
      [](const std::string& name, const py::object& values, double tol, int order,
         const std::string& errors, const py::kwargs& case_) {
        check_errors_option(errors);
        const std::vector<double> v = values_of(values, name);
        require(case_, {keyword(conduction::named_parameter(name).name)});
        Parameters base;
        set_from(base, case_);
        const bvp::SolverOptions options = conduction::solver_options(tol, order);
        const std::vector<Parameters> points = conduction::sweep_points(base, name, v);
        const std::string cli_name = conduction::named_parameter(name).name;  // as the CLI says
        std::vector<std::optional<Result>> results(points.size());
        int failures = 0;
        std::string first_failure;
        {
          py::gil_scoped_release release;
          Interruptible interrupt;
          conduction::sweep(points, options,
                            [&](std::size_t k, const Parameters&, const Result* result,
                                const SolverError* error) {
                              if (result) {
                                results[k] = *result;
                              } else if (failures++ == 0) {
                                first_failure = fmt::format("point {} ({} = {}): {}", k, cli_name,
                                                            v[k], error->what());
                              }
                              interrupt.check();
                            });
        }
        py::list out;
        for (auto& r : results) {
          if (r) {
            out.append(py::cast(wrap(std::move(*r), false)));
          } else {
            out.append(py::none());
          }
        }
        if (failures > 0 && errors == "raise") {
          raise_sweep_failure(fmt::format("{} of {} sweep points did not converge; the first: {}",
                                          failures, points.size(), first_failure),
                              out);
        }
        return out;
      },
      py::arg("name"), py::arg("values"), py::kw_only(), py::arg("tol") = 1e-6,
      py::arg("order") = 6, py::arg("errors") = "raise",
      R"(Solves the conduction problem along one parameter, each point from the points before it (their
solutions extrapolated to its parameters), as `knudsen bvp --sweep` does.

name: 'nu_bar', 'e', 'ratio', 'L_over_d' or 'jump_coefficient' (the CLI's spelling, 'nu-bar',
works too); values: the values, in order; the case: theory, nu_bar, e, ratio, L_over_d (but the
swept one), g0, wall, jump_coefficient as keywords, tol and order as for solve_bvp; units as
knudsen.solve_bvp's (m = 1, L = 1, T in units of T_C).

Returns a list of knudsen.Solution, one per value. Where the solver gives up on a point the sweep
goes on; at the end errors='raise' raises knudsen.SolverError with the CLI's message ("k of n
sweep points did not converge; the first: ...") and the list, None for the failed points, as its
attribute `partial`; errors='keep' returns that list. Ctrl-C stops the sweep (KeyboardInterrupt).

>>> knudsen.sweep("e", numpy.linspace(0.9, 1.0, 100), theory="garzo-dufty", nu_bar=0.05,
...               ratio=2, L_over_d=35))");

  py::class_<Grid>(m, "Grid",
                   R"(A map of the conduction problem over two parameters (knudsen.solve_grid).

row_name, rows: the first parameter and its values (one row each); column_name, columns: the
second. converged (bool), nodes, error_estimate, T_0, T_half, T_1, nu_0, nu_half, nu_1, q_0, q_1,
mass_defect, seconds, C_0, C_1: arrays of shape (len(rows), len(columns)), what `knudsen bvp
--sweep` reports per point (x = 0, 1/2, 1; q at the walls; C at the walls with temperature-jump
walls, else NaN); NaN where a point failed. failures: a list of dicts (row, column, message).
solutions: with solutions=True a list of rows of knudsen.Solution (None where failed), else None.
Units as knudsen.Solution's.)")
      .def_readonly("row_name", &Grid::row_name,
                    "The parameter that varies from row to row (solve_bvp's keyword).")
      .def_readonly("column_name", &Grid::column_name,
                    "The parameter that varies along a row (solve_bvp's keyword).")
      .def_readonly("rows", &Grid::rows, "The row parameter's values, a numpy array.")
      .def_readonly("columns", &Grid::columns, "The column parameter's values, a numpy array.")
      .def_readonly("converged", &Grid::converged,
                    "True where the point converged (a bool array of shape (rows, columns)).")
      .def_readonly("nodes", &Grid::nodes,
                    "The mesh nodes a point's solution has (NaN where it failed).")
      .def_readonly("error_estimate", &Grid::error_estimate,
                    "The solver's error estimate at each point (knudsen.Solution.error_estimate).")
      .def_readonly("T_0", &Grid::T_0,
                    "T at the cold wall, x = 0, in units of T_C (1 with no-slip walls).")
      .def_readonly("T_half", &Grid::T_half, "T at the centre, x = 1/2, in units of T_C.")
      .def_readonly("T_1", &Grid::T_1,
                    "T at the hot wall, x = 1, in units of T_C (T_H/T_C with no-slip walls).")
      .def_readonly("nu_0", &Grid::nu_0, "The solids fraction at the cold wall, x = 0.")
      .def_readonly("nu_half", &Grid::nu_half, "The solids fraction at the centre, x = 1/2.")
      .def_readonly("nu_1", &Grid::nu_1, "The solids fraction at the hot wall, x = 1.")
      .def_readonly("q_0", &Grid::q_0,
                    "The heat flux at the cold wall, in units of T_C^(3/2)/L^3 (m = 1).")
      .def_readonly("q_1", &Grid::q_1,
                    "The heat flux at the hot wall, in units of T_C^(3/2)/L^3 (m = 1).")
      .def_readonly(
          "mass_defect", &Grid::mass_defect,
          "The integral of nu over x minus nu_bar (eq 23): the mass constraint's residual.")
      .def_readonly("seconds", &Grid::seconds, "A point's solve time, in seconds of wall time.")
      .def_readonly("C_0", &Grid::C_0,
                    "The temperature-jump coefficient at the cold wall (NaN with no-slip walls).")
      .def_readonly("C_1", &Grid::C_1,
                    "The temperature-jump coefficient at the hot wall (NaN with no-slip walls).")
      .def_readonly("failures", &Grid::failures,
                    "The points the solver gave up on: a list of dicts (row, column, message).")
      .def_readonly(
          "solutions", &Grid::solutions,
          "With solutions=True, rows of knudsen.Solution (None where a point failed); else None.")
      .def("__repr__", [](const Grid& g) {
        return fmt::format("<knudsen.Grid: {} rows of {} by {} columns of {}, {} failed>",
                           py::len(g.rows), g.row_name, py::len(g.columns), g.column_name,
                           py::len(g.failures));
      });

  m.def(
      "solve_grid",
      [](const std::string& row_name, const py::object& row_values, const std::string& column_name,
         const py::object& column_values, bool solutions, double tol, int order,
         const std::string& errors, const py::kwargs& case_) {
        check_errors_option(errors);
        const std::vector<double> rows = values_of(row_values, row_name);
        const std::vector<double> cols = values_of(column_values, column_name);
        const std::string row_key = keyword(conduction::named_parameter(row_name).name);
        const std::string column_key = keyword(conduction::named_parameter(column_name).name);
        if (row_key == column_key) {
          throw InputError(fmt::format("the rows and the columns both vary {}", row_key));
        }
        require(case_, {row_key, column_key});
        Parameters base;
        set_from(base, case_);
        const bvp::SolverOptions options = conduction::solver_options(tol, order);
        std::vector<Parameters> points;
        for (double r : rows) {
          Parameters row = base;
          conduction::set_parameter(row, row_name, r);
          for (Parameters& p : conduction::sweep_points(row, column_name, cols)) {
            points.push_back(std::move(p));
          }
        }
        const std::size_t n = points.size();
        std::vector<std::optional<conduction::Summary>> summaries(n);
        std::vector<std::optional<Result>> kept(solutions ? n : 0);
        std::vector<std::pair<std::size_t, std::string>> failed;
        {
          py::gil_scoped_release release;
          Interruptible interrupt;
          conduction::sweep_grid(points, cols.size(), options,
                                 [&](std::size_t k, const Parameters&, const Result* result,
                                     const SolverError* error) {
                                   if (result) {
                                     summaries[k] = conduction::summarize(*result);
                                     if (solutions) kept[k] = *result;
                                   } else {
                                     failed.emplace_back(k, error->what());
                                   }
                                   interrupt.check();
                                 });
        }
        Grid g;
        g.row_name = row_key;
        g.column_name = column_key;
        g.rows = array(rows);
        g.columns = array(cols);
        const std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(rows.size()),
                                             static_cast<py::ssize_t>(cols.size())};
        const auto field = [&](auto member) {
          py::array_t<double> a(shape);
          double* out = a.mutable_data();
          for (std::size_t k = 0; k < n; ++k) {
            out[k] = summaries[k] ? member(*summaries[k]) : NAN;
          }
          return a;
        };
        py::array_t<bool> converged(shape);
        for (std::size_t k = 0; k < n; ++k) converged.mutable_data()[k] = summaries[k].has_value();
        g.converged = converged;
        using S = conduction::Summary;
        g.nodes = field([](const S& s) { return static_cast<double>(s.nodes); });
        g.error_estimate = field([](const S& s) { return s.error_estimate; });
        g.T_0 = field([](const S& s) { return s.T_0; });
        g.T_half = field([](const S& s) { return s.T_half; });
        g.T_1 = field([](const S& s) { return s.T_1; });
        g.nu_0 = field([](const S& s) { return s.nu_0; });
        g.nu_half = field([](const S& s) { return s.nu_half; });
        g.nu_1 = field([](const S& s) { return s.nu_1; });
        g.q_0 = field([](const S& s) { return s.q_0; });
        g.q_1 = field([](const S& s) { return s.q_1; });
        g.mass_defect = field([](const S& s) { return s.mass_defect; });
        g.seconds = field([](const S& s) { return s.seconds; });
        g.C_0 = field([](const S& s) { return s.C_0.value_or(NAN); });
        g.C_1 = field([](const S& s) { return s.C_1.value_or(NAN); });
        for (const auto& [k, message] : failed) {
          py::dict f;
          f["row"] = k / cols.size();
          f["column"] = k % cols.size();
          f["message"] = message;
          g.failures.append(f);
        }
        if (solutions) {
          py::list table;
          for (std::size_t r = 0; r < rows.size(); ++r) {
            py::list row;
            for (std::size_t c = 0; c < cols.size(); ++c) {
              auto& result = kept[r * cols.size() + c];
              row.append(result ? py::cast(wrap(std::move(*result), false))
                                : py::object(py::none()));
            }
            table.append(row);
          }
          g.solutions = table;
        }
        if (!failed.empty() && errors == "raise") {
          const std::size_t k = failed.front().first;
          raise_sweep_failure(
              fmt::format("{} of {} map points did not converge; the first: point ({}, {}) ({} = "
                          "{}, {} = {}): {}",
                          failed.size(), n, k / cols.size(), k % cols.size(), row_key,
                          rows[k / cols.size()], column_key, cols[k % cols.size()],
                          failed.front().second),
              py::cast(std::move(g)));
        }
        return g;
      },
      py::arg("row_name"), py::arg("row_values"), py::arg("column_name"), py::arg("column_values"),
      py::kw_only(), py::arg("solutions") = false, py::arg("tol") = 1e-6, py::arg("order") = 6,
      py::arg("errors") = "raise",
      R"(A map of the conduction problem over two parameters: one row per value of row_name, one column
per value of column_name (names as for knudsen.sweep). Each row is a sweep; a row's first point
starts from the first points of the rows before it. The other parameters as keywords, as for
knudsen.sweep.

Returns a knudsen.Grid of the per-point summaries (2-D arrays); solutions=True keeps every
knudsen.Solution too (about 10 kB each). errors='raise' raises knudsen.SolverError at the end when
a point failed (the Grid as its `partial`); errors='keep' returns the Grid with NaN there. Runs
without the GIL; Ctrl-C stops it (KeyboardInterrupt).

>>> g = knudsen.solve_grid("nu_bar", numpy.linspace(0.05, 0.15, 100), "e",
...                        numpy.linspace(0.9, 1.0, 100), theory="garzo-dufty", ratio=2,
...                        L_over_d=35)
>>> g.T_half.shape        # (100, 100))");
}

}  // namespace knudsen::python
