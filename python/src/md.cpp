// knudsen.md.run and knudsen.md.load: event-driven MD runs of a scene (md/), the run driven
// without the GIL (md/drive.hpp, as `knudsen md` drives it), Ctrl-C ending it with a checkpoint.

#include <filesystem>
#include <optional>
#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>
#include <nlohmann/json.hpp>

#include "convert.hpp"
#include "knudsen/common/error.hpp"
#include "knudsen/md/drive.hpp"
#include "knudsen/md/output.hpp"
#include "knudsen/md/run.hpp"
#include "knudsen/md/scene.hpp"

namespace knudsen::python {

namespace {

// A dict of the scene's keys as a TOML table, key for key (nested dicts are tables, lists arrays).
toml::table toml_table(const py::dict& dict, const std::string& where);

void append(toml::array& array, const py::handle& value, const std::string& where);

template <class Insert>
void convert(const py::handle& value, const std::string& where, Insert&& insert) {
  if (py::isinstance<py::bool_>(value)) {
    insert(value.cast<bool>());
  } else if (py::isinstance<py::int_>(value)) {
    insert(value.cast<std::int64_t>());
  } else if (py::isinstance<py::float_>(value)) {
    insert(value.cast<double>());
  } else if (py::isinstance<py::str>(value)) {
    insert(value.cast<std::string>());
  } else if (py::isinstance<py::dict>(value)) {
    insert(toml_table(value.cast<py::dict>(), where));
  } else if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value) ||
             py::isinstance<py::array>(value)) {
    toml::array array;
    for (const auto& item : value) append(array, item, where);
    insert(std::move(array));
  } else if (py::hasattr(value, "item")) {  // a numpy scalar
    convert(value.attr("item")(), where, insert);
  } else {
    throw InputError(
        fmt::format("scene: {}: {} is not a TOML value (a number, string, bool, list "
                    "or dict)",
                    where, py::str(py::type::of(value).attr("__name__")).cast<std::string>()));
  }
}

void append(toml::array& array, const py::handle& value, const std::string& where) {
  convert(value, where, [&](auto&& v) { array.push_back(std::forward<decltype(v)>(v)); });
}

toml::table toml_table(const py::dict& dict, const std::string& where) {
  toml::table table;
  for (const auto& [key, value] : dict) {
    const std::string name = py::str(key).cast<std::string>();
    const std::string here = where.empty() ? name : where + "." + name;
    convert(value, here, [&](auto&& v) { table.insert(name, std::forward<decltype(v)>(v)); });
  }
  return table;
}

struct SceneSource {
  md::Scene scene;
  std::string path;  // the scene file, if it came from one
};

// A path (str or os.PathLike), TOML text (a str with a newline or an '='), or a dict of the keys.
SceneSource scene_of(const py::object& scene) {
  SceneSource source;
  if (py::isinstance<py::dict>(scene)) {
    std::ostringstream text;
    text << toml_table(scene.cast<py::dict>(), "");
    source.scene = md::parse_scene(text.str(), "scene (dict)");
    return source;
  }
  if (py::isinstance<py::str>(scene)) {
    const std::string text = scene.cast<std::string>();
    if (text.find('\n') != std::string::npos || text.find('=') != std::string::npos) {
      source.scene = md::parse_scene(text, "scene (TOML text)");
      return source;
    }
  }
  if (is_path(scene)) {
    source.path = path_of(scene);
    source.scene = md::read_scene(source.path);
    return source;
  }
  throw InputError(fmt::format(
      "scene: expected a path to a TOML file, TOML text or a dict of the scene's keys, got {}",
      py::str(py::type::of(scene).attr("__name__")).cast<std::string>()));
}

struct RunResult {
  std::string scene;
  py::dict profiles, series, summary;
  py::list warnings;
  std::string path;  // the run file read (md.load) or written (output=)
};

RunResult result_of(const md::Scene& scene, const md::RunResults& results) {
  RunResult r;
  r.scene = scene.text;
  r.profiles = columns(md::profiles_table(scene, results));
  r.series = columns(md::series_table(results));
  r.summary = from_json(nlohmann::json::parse(md::summary_json(scene, results)));
  for (const auto& w : results.warnings) r.warnings.append(w);
  return r;
}

// The progress line on sys.stderr (a notebook shows it too), redrawn at most four times a second.
class Progress {
 public:
  explicit Progress(py::object how) : how_(std::move(how)) {}
  // With the GIL held.
  void update(const md::Run& run, double rate, bool force = false) {
    if (how_.is_none() || (py::isinstance<py::bool_>(how_) && !how_.cast<bool>())) return;
    const auto now = std::chrono::steady_clock::now();
    if (!force && now - last_ < std::chrono::milliseconds(250)) return;
    last_ = now;
    if (py::isinstance<py::bool_>(how_)) {
      py::object err = py::module_::import("sys").attr("stderr");
      err.attr("write")("\rknudsen.md: " + md::progress_text(run, rate) + "   ");
      err.attr("flush")();
      drawn_ = true;
    } else {
      how_(run.collisions_per_particle(), run.total_collisions_per_particle(), rate);
    }
  }
  void finish() {
    if (drawn_) py::module_::import("sys").attr("stderr").attr("write")("\n");
    drawn_ = false;
  }

 private:
  py::object how_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace

void add_md(py::module_& md) {
  py::class_<RunResult>(
      md, "RunResult",
      R"(An MD run's results (knudsen.md.run, knudsen.md.load), in the paper's units: m = 1, x in units
of L_x (0 to 1), d = 1/(L_x/d), T in units of the scene's temperature unit (T_C with thermal
walls), times in L_x / sqrt(T_C/m).

profiles: the reported strips (the wall-adjacent ones left out), a dict of numpy arrays x, nu, T,
q, q_kin, q_coll, gamma (those measured) and their standard errors *_se, exactly the columns of
`knudsen md --csv` (what knudsen.heat_flux and knudsen.layer read: pass result.profiles).
summary: the summary `knudsen md --summary` writes (N, collisions, Z, collision rate, heat
fluxes at the walls, energy balance, warnings, ...), a dict. series: collisions_per_particle,
time, T, Z, x_cm, energy_lost, a dict of arrays. scene: the scene's TOML text. warnings: a list.
path: the run file read or written, if any.)")
      .def_readonly("profiles", &RunResult::profiles,
                    "The reported strips as a dict of numpy arrays: x (units of L), nu, T (units "
                    "of the scene's T_C), q, q_kin, q_coll (T_C^(3/2)/L^3, m = 1), gamma "
                    "(T_C^(3/2)/L^4), ... and their standard errors *_se (the columns of "
                    "`knudsen md --csv`).")
      .def_readonly("summary", &RunResult::summary,
                    "The run's summary as `knudsen md --summary` writes it (a dict).")
      .def_readonly("series", &RunResult::series,
                    "The time series (collisions_per_particle, time in L/sqrt(T_C/m), T, Z, x_cm, "
                    "energy_lost), a dict of numpy arrays.")
      .def_readonly("scene", &RunResult::scene, "The scene's TOML text.")
      .def_readonly("warnings", &RunResult::warnings, "The run's warnings, a list of str.")
      .def_readonly("path", &RunResult::path,
                    "The run file read (md.load) or written (output=), or ''.")
      .def("__repr__", [](const RunResult& r) {
        return fmt::format("<knudsen.md.RunResult: {} strips, {} series rows{}>",
                           r.profiles.contains("x") ? py::len(r.profiles["x"]) : 0,
                           r.series.contains("time") ? py::len(r.series["time"]) : 0,
                           r.path.empty() ? "" : ", " + r.path);
      });

  md.def(
      "run",
      [](const py::object& scene_given, const py::object& progress, const py::object& checkpoint,
         double checkpoint_seconds, bool resume, const py::object& output) {
        const SceneSource source = scene_of(scene_given);
        const md::Scene& scene = source.scene;
        if (!(checkpoint_seconds >= 0.0)) {
          throw InputError(fmt::format("--checkpoint must be >= 0 seconds (0: none), got {}",
                                       checkpoint_seconds));
        }
        const auto path_of = [](const py::object& p) { return python::path_of(p); };
        const std::string out = output.is_none() ? std::string() : path_of(output);
        // The CLI's default: <output>.checkpoint, the output <scene stem>.h5
        std::string checkpoint_path;
        if (!checkpoint.is_none()) {
          checkpoint_path = path_of(checkpoint);
        } else if (!out.empty()) {
          checkpoint_path = out + ".checkpoint";
        } else if (!source.path.empty()) {
          checkpoint_path = std::filesystem::path(source.path).stem().string() + ".h5.checkpoint";
        } else {
          checkpoint_path = "knudsen-md.h5.checkpoint";
        }
        double wall_before = 0.0;
        const std::unique_ptr<md::Run> run =
            md::start_run(scene, checkpoint_path, resume, wall_before);
        Progress bar(progress);
        md::DriveOptions drive;
        drive.checkpoint = checkpoint_path;
        drive.checkpoint_seconds = checkpoint_seconds;
        drive.wall_seconds_before = wall_before;
        double last_rate = 0.0;
        // An exception in Python code between chunks (Ctrl-C lands in a progress callback when
        // one runs, or in the signal check): the run stops there with a checkpoint, then raises.
        std::optional<py::error_already_set> raised;
        drive.progress = [&](const md::Run& r, double rate) {
          last_rate = rate;
          py::gil_scoped_acquire gil;
          try {
            bar.update(r, rate);
          } catch (py::error_already_set& error) {
            raised = std::move(error);
          }
        };
        drive.stop = [&raised] {
          if (raised) return true;
          py::gil_scoped_acquire gil;
          if (PyErr_CheckSignals() == 0) return false;
          raised = py::error_already_set();
          return true;
        };
        md::DriveOutcome outcome;
        {
          py::gil_scoped_release release;
          outcome = md::drive(*run, drive);
        }
        if (outcome.stopped) {
          bar.finish();
          py::module_::import("sys").attr("stderr").attr("write")(fmt::format(
              "knudsen.md: stopped after {:.6g} collisions per particle; checkpoint written to "
              "'{}': continue with resume=True\n",
              run->collisions_per_particle(), checkpoint_path));
          throw std::move(*raised);  // the KeyboardInterrupt
        }
        bar.update(*run, last_rate, true);
        bar.finish();
        const md::RunResults results = run->results(outcome.wall_seconds);
        if (!out.empty()) md::write_run_hdf5(out, scene, results, run->engine().measurements());
        std::error_code ignored;
        std::filesystem::remove(checkpoint_path, ignored);
        RunResult r = result_of(scene, results);
        r.path = out;
        return r;
      },
      py::arg("scene"), py::kw_only(), py::arg("progress") = true,
      py::arg("checkpoint") = py::none(), py::arg("checkpoint_seconds") = 120.0,
      py::arg("resume") = false, py::arg("output") = py::none(),
      R"(Runs the event-driven MD of a scene (paper Section 2), as `knudsen md` does.

scene: a path to a TOML scene file (examples/paper/*.toml), TOML text, or a dict of the same keys
({"system": {"L_over_d": [35, 35, 35], "nu_bar": 0.05, "e": 0.9, "seed": 1}, "walls": {...},
"run": {...}, "measure": {...}}); the keys are checked as the CLI checks them.
progress: True draws a progress line on sys.stderr; a callable gets (collisions per particle done,
in all, pair collisions per second) four times a second; False: nothing.
checkpoint: where the checkpoint goes (default, as the CLI's: <output>.checkpoint, else <scene
stem>.h5.checkpoint, else knudsen-md.h5.checkpoint in the current directory); written every
checkpoint_seconds of wall time and when the run is interrupted, removed when it completes.
resume: continue from the checkpoint (bit for bit the run that was interrupted).
output: also write the HDF5 run file there (knudsen.md.load reads it back).

The run releases the GIL (other Python threads go on) and looks for Ctrl-C a few times a second:
then it writes the checkpoint, says where, and raises KeyboardInterrupt. Returns a
knudsen.md.RunResult. ValueError (knudsen.InputError) names a bad scene key (and the file and
line).)");

  md.def(
      "load",
      [](const py::object& path_given) {
        if (!is_path(path_given)) throw InputError("md.load: expected the path of a run file");
        const std::string path = path_of(path_given);
        const md::RunFile file = md::read_run_file(path);
        RunResult r;
        r.scene = file.scene;
        r.profiles = columns(file.profiles);
        r.series = columns(file.series);
        r.summary = from_json(nlohmann::json::parse(file.summary));
        if (r.summary.contains("warnings")) {
          for (const auto& w : r.summary["warnings"]) r.warnings.append(w);
        }
        r.path = path;
        return r;
      },
      py::arg("path"),
      "Reads a knudsen md run file (HDF5: `knudsen md -o`, or knudsen.md.run(output=...)) back "
      "as a knudsen.md.RunResult: the same profiles, summary, series and scene as the run "
      "returned.");
}

}  // namespace knudsen::python
