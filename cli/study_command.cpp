// knudsen study: a grid of scenes (cli/study_file.hpp) run and analysed. Each point's replicas are
// tasks handed out over the MPI ranks as they become free, longest expected first
// (parallel/scheduler.hpp; alone, the same tasks in turn); once a point's replicas are finished,
// its analysis is a task too: the replicas combined as knudsen combine combines them, and the
// combined profile analysed by knudsen compare (or knudsen layer), run as those commands run.
// Everything a task makes is in DIR, written whole or not at all, so that a finished task is never
// redone and an interrupted one continues from its checkpoint when the command is run again.
//
// DIR/study.toml, DIR/scene.toml          the study as last run, and its base scene
// DIR/study.lock                          held while a study command runs there
// DIR/points/<point>/scene.toml           the point's scene (a rerun must make the same)
//   replica-NNN.h5, replica-NNN.json      each replica's run file and summary (NNN.h5.checkpoint
//                                         while it runs)
//   profiles.csv                          the replicas combined (knudsen combine replica-*.h5)
//   report/                               knudsen compare's report of profiles.csv
//   analysis.json, analysis.log           the point's numbers; what the analysis commands said
// DIR/study.csv, DIR/study.json           one row per point
// DIR/layer-map.png, layer-edges.png, interior-error-map.png, interior-error.png, bvp-mismatch.png

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numeric>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "knudsen/common/atomic_file.hpp"
#include "knudsen/common/csv.hpp"
#include "knudsen/common/error.hpp"
#include "knudsen/compare/combine.hpp"
#include "knudsen/compare/knudsen_layer.hpp"
#include "knudsen/compare/profile_flux.hpp"
#include "knudsen/compare/profile_source.hpp"
#include "knudsen/md/output.hpp"
#include "knudsen/parallel/communicator.hpp"
#include "knudsen/parallel/scheduler.hpp"
#include "knudsen/theory/closure.hpp"
#include "plot_study.hpp"
#include "ranks.hpp"
#include "run_driver.hpp"
#include "study_file.hpp"

namespace knudsen::cli {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;  // the keys in the order they are set: the columns' order

struct StudyOptions {
  std::string file;
  std::string output;
  bool figures = true;
  double checkpoint_seconds = 120.0;
  bool progress = false;
};

// Where everything goes in DIR.
struct Paths {
  fs::path dir;
  fs::path point(const StudyPoint& p) const { return dir / "points" / p.name; }
  fs::path replica(const StudyPoint& p, std::size_t r) const {
    return point(p) / fmt::format("replica-{:03}.h5", r);
  }
  fs::path replica_summary(const StudyPoint& p, std::size_t r) const {
    return point(p) / fmt::format("replica-{:03}.json", r);
  }
  fs::path checkpoint(const StudyPoint& p, std::size_t r) const {
    return fs::path(replica(p, r).string() + ".checkpoint");
  }
  fs::path profiles(const StudyPoint& p) const { return point(p) / "profiles.csv"; }
  fs::path report(const StudyPoint& p) const { return point(p) / "report"; }
  fs::path analysis(const StudyPoint& p) const { return point(p) / "analysis.json"; }
  fs::path log(const StudyPoint& p) const { return point(p) / "analysis.log"; }
};

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("cannot read '{}'", path.string()));
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void write_file(const fs::path& path, const std::string& text) {
  AtomicFile file(path);
  file.stream() << text;
  file.commit();
}

// A file that says what DIR holds: written the first time, and on a rerun the same, or DIR
// belongs to another study.
void keep_or_write(const fs::path& path, const std::string& text, const Paths& paths) {
  if (fs::exists(path)) {
    if (read_file(path) != text) {
      throw InputError(fmt::format(
          "{}: {} holds the results of another study (this file is not what the study makes "
          "now: the study file or its scene has changed); give another -o DIR, or remove {}",
          path.string(), paths.dir.string(), paths.dir.string()));
    }
    return;
  }
  write_file(path, text);
}

// What a point's analysis depends on besides its replicas: a rerun with other settings redoes
// the analyses (and only them).
std::string analysis_settings(const Study& study) {
  return fmt::format("analyses {}; theories {}; g0 {}; layer options [{}]; bvp_tolerance {}",
                     fmt::join(study.analyses, ", "), fmt::join(study.theories, ", "), study.g0,
                     fmt::join(study.layer_arguments(), " "), study.bvp_tolerance);
}

// Only one study command at a time in DIR: the others would run the same tasks.
class DirectoryLock {
 public:
  explicit DirectoryLock(const fs::path& dir) {
    const fs::path path = dir / "study.lock";
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT, 0644);
    if (fd_ < 0 || ::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      throw InputError(
          fmt::format("{}: another knudsen study is running in {} (one at a time per directory)",
                      path.string(), dir.string()));
    }
  }
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;
  ~DirectoryLock() {
    if (fd_ >= 0) ::close(fd_);
  }

 private:
  int fd_ = -1;
};

// DIR for the study: the points' scenes (what the MD runs) must be those it holds already, if
// any; the study file is kept as last run. Leftovers of a process killed while writing (temporary
// files and report directories) go.
void prepare(const Paths& paths, const Study& study) {
  fs::create_directories(paths.dir / "points");
  write_file(paths.dir / "study.toml", study.text);
  keep_or_write(paths.dir / "scene.toml", study.base.text, paths);
  for (const StudyPoint& p : study.points) {
    fs::create_directories(paths.point(p));
    keep_or_write(paths.point(p) / "scene.toml", p.scene.text, paths);
    for (const auto& entry : fs::directory_iterator(paths.point(p))) {
      if (entry.path().filename().string().find(".tmp.") != std::string::npos)
        fs::remove_all(entry.path());
    }
  }
}

bool analysed(const Paths& paths, const StudyPoint& point, const Study& study) {
  if (!fs::exists(paths.analysis(point))) return false;
  const json a = json::parse(read_file(paths.analysis(point)));
  return a.value("settings", std::string()) == analysis_settings(study);
}

// Tasks: for each point its replicas, then its analysis.
struct TaskId {
  std::size_t point;
  std::size_t replica;  // == replicas: the analysis
};

// Rank 0's progress bar over the whole study; the other ranks send their task's state.
class StudyProgress {
 public:
  StudyProgress(parallel::Communicator& comm, std::vector<double> costs, std::size_t points,
                bool shown)
      : comm_(comm),
        bar_("knudsen study", shown),
        costs_(std::move(costs)),
        current_(static_cast<std::size_t>(comm.size()), 0.0),
        rates_(static_cast<std::size_t>(comm.size()), 0.0),
        points_(points) {}

  void finished_before(const std::vector<bool>& done) {
    for (std::size_t t = 0; t < done.size(); ++t) {
      if (done[t]) finished(t);
    }
  }
  void finished(std::size_t task) {
    left_cost_ -= costs_[task];
    ++tasks_done_;
  }
  void set_total() {
    for (double c : costs_) left_cost_ += c;
  }
  void analysed() { ++points_done_; }

  // This rank's task at `pairs` pair collisions, going at `rate`.
  void update(double pairs, double rate, bool force = false) {
    if (comm_.rank() != 0) {
      if (!force && seconds_since(last_sent_) < 0.5) return;
      last_sent_ = Clock::now();
      double message[2] = {pairs, rate};
      std::string bytes(sizeof message, '\0');
      std::memcpy(bytes.data(), message, sizeof message);
      comm_.send(0, tag_progress, std::move(bytes));
      return;
    }
    current_[0] = pairs;
    rates_[0] = rate;
    serve(force);
  }

  void serve(bool force = false) {
    if (comm_.rank() != 0) return;
    while (auto m = comm_.poll(tag_progress)) {
      double message[2];
      std::memcpy(message, m->bytes.data(), sizeof message);
      current_[static_cast<std::size_t>(m->source)] = message[0];
      rates_[static_cast<std::size_t>(m->source)] = message[1];
    }
    double running = 0, rate = 0;
    for (std::size_t r = 0; r < current_.size(); ++r) {
      running += current_[r];
      rate += rates_[r];
    }
    const double left = std::max(0.0, left_cost_ - running);
    const double total = std::accumulate(costs_.begin(), costs_.end(), 0.0);
    bar_.draw(total > 0 ? 1.0 - left / total : 1.0,
              fmt::format("{}/{} tasks, {}/{} points analysed", tasks_done_, costs_.size(),
                          points_done_, points_),
              rate, rate > 0 ? left / rate : -1.0, force);
  }
  void finish() { bar_.finish(); }

 private:
  parallel::Communicator& comm_;
  ProgressBar bar_;
  std::vector<double> costs_;  // pair collisions per task (0 for an analysis)
  std::vector<double> current_, rates_;
  std::size_t points_, points_done_ = 0, tasks_done_ = 0;
  double left_cost_ = 0;
  Clock::time_point last_sent_{};
};

void run_replica(const Study& study, const Paths& paths, const StudyPoint& point, std::size_t r,
                 const std::function<void()>& serve, StudyProgress& progress,
                 const StudyOptions& options, parallel::Communicator& comm) {
  const md::Scene& scene = point.replicas[r];
  DriveOptions drive;
  drive.checkpoint = paths.checkpoint(point, r).string();
  drive.checkpoint_seconds = options.checkpoint_seconds;
  drive.resume = true;  // an interrupted task continues where it was
  drive.command = comm.size() > 1
                      ? fmt::format("knudsen study (rank {} of {})", comm.rank(), comm.size())
                      : "knudsen study";
  drive.stop_hint = fmt::format(
      "run the same knudsen study command again to continue ({} of {} points' replicas kept)",
      point.name, study.points.size());
  drive.on_stop = [&] { progress.finish(); };
  double wall = 0;
  const std::string outcome = drive_run(
      scene, drive,
      [&](const md::Run& run, double rate) {
        serve();
        progress.update(static_cast<double>(run.pair_collisions()), rate);
      },
      wall);
  const DecodedRun decoded = decode_outcome(scene, outcome);
  md::write_summary_json(paths.replica_summary(point, r).string(), scene, decoded.results);
  // the run file last: it marks the task finished
  md::write_run_hdf5(paths.replica(point, r).string(), scene, decoded.results,
                     decoded.measurements.get());
  std::error_code ignored;
  fs::remove(paths.checkpoint(point, r), ignored);
  progress.update(0, 0, true);
}

json number_or_null(const json& j, const std::string& key) {
  return j.contains(key) && j[key].is_number() ? j[key] : json(nullptr);
}

// The table's numbers of one point from its analysis: the layer edges at both walls in units of
// L and of λ_wall with their uncertainties, the interior heat-flux error of each theory, the
// MD-vs-BVP mismatch.
json table_row(const Study& study, const StudyPoint& point, const compare::Profile& profile,
               const json& layers, const json& bvp) {
  json row;
  const double diameter = 1.0 / point.scene.box.x;
  if (study.wants("layer")) {
    for (const std::string& t : study.theories) {
      if (!layers.contains(t)) continue;
      for (const char* wall : {"cold", "hot"}) {
        const json& w = layers[t]["walls"][wall];
        const std::string suffix = fmt::format("{}_{}", wall, t);
        row["layer_edge_" + suffix] = number_or_null(w, "error_edge");
        row["layer_edge_" + suffix + "_se"] = number_or_null(w, "error_edge_uncertainty");
        row["layer_edge_lambda_" + suffix] = number_or_null(w, "error_edge_lambda");
        row["layer_edge_lambda_" + suffix + "_se"] = nullptr;
        row["layer_p_" + suffix] = number_or_null(w, "error_edge_p_value");
        row["layer_decay_lambda_" + suffix] = number_or_null(w, "error_decay_length_lambda");
        if (w["error_edge"].is_number() && w["error_edge_uncertainty"].is_number()) {
          // ℓ/λ_wall at the edge ± its uncertainty: (6/d) ∫ν over the layer, as the report's
          const double d = w["error_edge"], u = w["error_edge_uncertainty"];
          const auto side = std::string(wall) == "cold" ? compare::Wall::cold : compare::Wall::hot;
          row["layer_edge_lambda_" + suffix + "_se"] =
              0.5 * (compare::mean_free_paths(profile.x, profile.nu, diameter, side, d + u) -
                     compare::mean_free_paths(profile.x, profile.nu, diameter, side,
                                              std::max(0.0, d - u)));
        }
      }
      row["layer_share_" + t] = number_or_null(layers[t], "layer_share");
    }
    const json& first = layers[study.theories.front()];
    for (const char* wall : {"cold", "hot"}) {
      row[fmt::format("dTdx_edge_lambda_{}", wall)] =
          number_or_null(first["walls"][wall], "dTdx_edge_lambda");
      row[fmt::format("rule_2_5_{}", wall)] = number_or_null(first["walls"][wall], "rule_2_5");
    }
  }
  if (study.wants("compare")) {
    for (const std::string& t : study.theories) {
      row["interior_error_percent_" + t] =
          layers.contains(t) ? number_or_null(layers[t], "interior_error_percent") : json(nullptr);
      row["interior_error_percent_" + t + "_se"] =
          layers.contains(t) ? number_or_null(layers[t], "interior_error_uncertainty")
                             : json(nullptr);
    }
  }
  if (study.wants("bvp")) {
    for (const std::string& t : study.theories) {
      for (const char* key : {"nu_max_error_percent", "nu_rms_error_percent", "T_max_error_percent",
                              "T_rms_error_percent"}) {
        row[fmt::format("bvp_{}_{}", key, t)] =
            bvp.contains(t) ? number_or_null(bvp[t], key) : json(nullptr);
      }
    }
  }
  return row;
}

void analyse_point(const Study& study, const Paths& paths, const StudyPoint& point) {
  const std::size_t R = study.replicas;
  std::vector<Table> tables;
  json summaries = json::array();
  std::uint64_t collisions = 0;
  double wall = 0;
  for (std::size_t r = 0; r < R; ++r) {
    tables.push_back(compare::read_profile_table(paths.replica(point, r).string()));
    summaries.push_back(json::parse(read_file(paths.replica_summary(point, r))));
    collisions += summaries.back()["collisions"].get<std::uint64_t>();
    wall += summaries.back()["wall_seconds"].get<double>();
  }
  std::vector<std::string> warnings;
  const Table combined = R == 1 ? tables.front() : compare::combine_runs(tables, warnings);
  {
    AtomicFile file(paths.profiles(point));
    write_csv(file.stream(), combined);
    file.commit();
  }
  const compare::Profile profile = compare::profile_from_table(combined);

  // the analysis commands on the combined profile, as a user would run them
  const std::vector<std::string> all = theory::closure_names();
  const std::string theory = study.theories.size() == all.size() ? "both" : study.theories.front();
  std::vector<std::string> common{"--input",    paths.profiles(point).string(),
                                  "--theory",   theory,
                                  "--e",        fmt::format("{}", point.scene.restitution),
                                  "--L-over-d", fmt::format("{}", point.scene.box.x),
                                  "--g0",       study.g0};
  const std::vector<std::string> layer_options = study.layer_arguments();
  common.insert(common.end(), layer_options.begin(), layer_options.end());
  json layers = json::object(), bvp = json::object(), notes = json::array();
  std::string log;
  if (study.wants("compare") || study.wants("bvp")) {
    std::vector<std::string> arguments = common;
    arguments.insert(arguments.end(), {"-o", paths.report(point).string(), "--no-figures", "--tol",
                                       fmt::format("{}", study.bvp_tolerance)});
    std::string out, err;
    try {
      run_command("compare", arguments, out, err);
      const json summary = json::parse(read_file(paths.report(point) / "summary.json"));
      for (const auto& [name, results] : summary["results"].items()) {
        layers[name] = results["layers"];
        bvp[name] = results["bvp"];
      }
    } catch (const SolverError& error) {
      notes.push_back(fmt::format("knudsen compare: the BVP gave up: {}", error.what()));
    }
    log += fmt::format("$ knudsen compare {}\n{}{}", fmt::join(arguments, " "), out, err);
  }
  if (layers.empty() && (study.wants("layer") || study.wants("compare"))) {
    std::vector<std::string> arguments = common;
    arguments.push_back("--json");
    std::string out, err;
    run_command("layer", arguments, out, err);
    log += fmt::format("$ knudsen layer {}\n{}", fmt::join(arguments, " "), err);
    const json report = json::parse(out);
    if (report.contains("theories")) {
      for (const auto& [name, one] : report["theories"].items()) layers[name] = one;
    } else {
      layers[report["theory"].get<std::string>()] = report;
    }
  }

  json a;
  a["settings"] = analysis_settings(study);
  a["point"] = point.name;
  a["index"] = point.index;
  for (std::size_t k = 0; k < study.axes.size(); ++k) a[study.axes[k].name] = point.values[k];
  a["Kn"] = point.knudsen_number;
  a["N"] = point.scene.N;
  a["nu_bar_scene"] = point.scene.nu_bar;
  a["e_scene"] = point.scene.restitution;
  a["L_over_d_scene"] = point.scene.box.x;
  a["replicas"] = R;
  a["collisions"] = collisions;
  a["wall_seconds"] = wall;
  a["row"] = table_row(study, point, profile, layers, bvp);
  a["layers"] = layers;
  a["bvp"] = bvp;
  a["combine_warnings"] = warnings;
  a["notes"] = notes;
  a["replica_summaries"] = summaries;
  write_file(paths.log(point), log);
  write_file(paths.analysis(point), a.dump(2) + "\n");  // last: marks the task finished
}

// The columns of study.csv: the point, its axes, Kn, N, ..., then the analyses' numbers in the
// order the first point's row gives them.
std::vector<std::string> columns(const Study& study, const json& first_row) {
  std::vector<std::string> names{"point"};
  for (const auto& axis : study.axes) names.push_back(axis.name);
  for (const char* name : {"Kn", "N", "replicas", "collisions", "wall_seconds"})
    names.emplace_back(name);
  for (const auto& [key, value] : first_row.items()) names.push_back(key);
  return names;
}

std::string cell(const json& value) {
  if (value.is_null()) return "";
  if (value.is_string()) return value.get<std::string>();
  if (value.is_number_integer()) return fmt::format("{}", value.get<long long>());
  if (value.is_number_unsigned()) return fmt::format("{}", value.get<unsigned long long>());
  return fmt::format("{}", value.get<double>());  // the shortest form that reads back exactly
}

void write_tables(const Study& study, const Paths& paths, int ranks) {
  std::vector<json> analyses;
  for (const StudyPoint& p : study.points)
    analyses.push_back(json::parse(read_file(paths.analysis(p))));
  const std::vector<std::string> names = columns(study, analyses.front()["row"]);
  std::ostringstream csv;
  csv << fmt::format(
             "# knudsen study {}: {} points of {} ({} replicas each, seeds seed + 0 .. {}; each "
             "collects 1/{} of the scene's collisions), analyses {}, theories {}, g0 {}\n",
             study.source, study.points.size(), study.base.source, study.replicas,
             study.replicas - 1, study.replicas, fmt::join(study.analyses, ", "),
             fmt::join(study.theories, ", "), study.g0)
      << "# Kn = 1/(6 nu_bar L/d) with the scene's nu_bar and L_x/d (the paper's convention); "
         "collisions: pair collisions of all replicas; wall_seconds: the replicas' wall times "
         "summed (timing: differs from run to run)\n"
      << "# layer_edge_<wall>_<theory>: where the theory's heat-flux error leaves its interior "
         "plateau (knudsen layer), distance from the wall in units of L; layer_edge_lambda_*: the "
         "same in units of lambda_wall = d/(6 nu_wall); dTdx_edge_lambda_<wall>: the dT/dx edge; "
         "layer_p_*: the change-point test's p-value against no layer (a layer where p < 0.01); "
         "layer_decay_lambda_*: the decay length of the departure in lambda_wall (change-point "
         "method); rule_2_5_<wall>: where l/lambda_wall = 2.5, in L; layer_share_<theory>: the "
         "share of L both layers cover\n"
      << "# interior_error_percent_<theory>: the interior plateau of 100 (q_theory - q)/q; "
         "bvp_*_<theory>: 100 (BVP - MD)/MD on the reduced domain (knudsen compare); *_se: one "
         "standard deviation; empty: not determined (see study.json)\n";
  csv << fmt::format("{}\n", fmt::join(names, ","));
  json points = json::array();
  for (const json& a : analyses) {
    std::vector<std::string> cells;
    json flat;
    for (const std::string& name : names) {
      const json& value = a.contains(name) ? a[name] : a["row"].value(name, json(nullptr));
      cells.push_back(cell(value));
      flat[name] = value;
    }
    csv << fmt::format("{}\n", fmt::join(cells, ","));
    json entry = a;
    entry["row"] = flat;
    points.push_back(entry);
  }
  json j;
  j["study"] = study.source;
  j["scene"] = study.base.source;
  j["replicas"] = study.replicas;
  j["ranks"] = ranks;
  j["analyses"] = study.analyses;
  j["theories"] = study.theories;
  j["g0"] = study.g0;
  j["edge_method"] = study.edge_method ? json(*study.edge_method) : json(nullptr);
  j["threshold_percent"] = study.threshold ? json(*study.threshold) : json(nullptr);
  j["convention"] = compare::mean_free_path_convention;
  j["axes"] = json::object();
  for (const auto& axis : study.axes) j["axes"][axis.name] = axis.values;
  j["columns"] = names;
  j["timing_columns"] = {"wall_seconds"};
  j["points"] = points;
  write_file(paths.dir / "study.csv", csv.str());
  write_file(paths.dir / "study.json", j.dump(2) + "\n");
}

// The map figures (plot_study.py) and each point's report figures (knudsen compare again, with
// figures), after MPI has ended: a process that forks python under MPI is not safe everywhere.
void draw_figures(const Study& study, const Paths& paths) {
  const char* from_environment = std::getenv("KNUDSEN_PYTHON");
  const std::string python = from_environment ? from_environment : "/usr/bin/python3";
  const fs::path script = paths.dir / "plot_study.py";
  write_file(script, plot_study_script);
  const fs::path log = paths.dir / "plot.log";
  const std::string command = fmt::format("'{}' '{}' '{}' 2> '{}'", python, script.string(),
                                          paths.dir.string(), log.string());
  const int status = std::system(command.c_str());
  const std::string said = fs::exists(log) ? read_file(log) : "";
  fs::remove(script);
  fs::remove(log);
  if (status != 0) {
    throw InputError(
        fmt::format("drawing the study's figures failed ({} with matplotlib is needed; install "
                    "python3-matplotlib, or pass --no-figures): {}",
                    python, said.substr(0, 2000)));
  }
  if (!study.wants("compare")) return;
  for (const StudyPoint& p : study.points) {
    if (!fs::exists(paths.report(p) / "summary.json") || fs::exists(paths.report(p) / "bvp.png"))
      continue;
    std::vector<std::string> arguments{"--input",    paths.profiles(p).string(),
                                       "--e",        fmt::format("{}", p.scene.restitution),
                                       "--L-over-d", fmt::format("{}", p.scene.box.x),
                                       "--g0",       study.g0,
                                       "--tol",      fmt::format("{}", study.bvp_tolerance),
                                       "-o",         paths.report(p).string()};
    const std::vector<std::string> layer_options = study.layer_arguments();
    arguments.insert(arguments.end(), layer_options.begin(), layer_options.end());
    if (study.theories.size() == 1)
      arguments.insert(arguments.end(), {"--theory", study.theories[0]});
    std::string out, err;
    run_command("compare", arguments, out, err);
  }
}

void run_study(const StudyOptions& options) {
  parallel::Communicator& comm = parallel::world();
  const int me = comm.rank();
  if (!(options.checkpoint_seconds >= 0.0)) {
    throw InputError(fmt::format("--checkpoint must be >= 0 seconds (0: none), got {}",
                                 options.checkpoint_seconds));
  }
  const Study study = same_on_every_rank(comm, [&] { return read_study(options.file); });
  Paths paths;
  paths.dir = options.output.empty() ? fs::path(options.file).stem() : fs::path(options.output);
  const std::size_t R = study.replicas;

  // DIR, and which tasks are finished already (rank 0 looks; the ranks share DIR)
  std::vector<parallel::Task> tasks;
  std::vector<double> costs;
  std::vector<TaskId> ids;
  for (std::size_t p = 0; p < study.points.size(); ++p) {
    std::vector<std::size_t> replicas;
    for (std::size_t r = 0; r < R; ++r) {
      const double cost = planned_pair_collisions(study.points[p].replicas[r]);
      replicas.push_back(tasks.size());
      tasks.push_back({cost, {}});  // longest expected first
      costs.push_back(cost);
      ids.push_back({p, r});
    }
    tasks.push_back({1e300, replicas});  // an analysis as soon as it can: it is short
    costs.push_back(0.0);
    ids.push_back({p, R});
  }
  std::unique_ptr<DirectoryLock> lock;  // rank 0's, while the study runs
  const std::string finished = same_on_every_rank(comm, [&] {
    std::string done(tasks.size(), '0');
    if (me != 0) return done;
    fs::create_directories(paths.dir);
    lock = std::make_unique<DirectoryLock>(paths.dir);
    prepare(paths, study);
    for (std::size_t t = 0; t < tasks.size(); ++t) {
      const StudyPoint& p = study.points[ids[t].point];
      const bool is_done = ids[t].replica < R ? fs::exists(paths.replica(p, ids[t].replica))
                                              : analysed(paths, p, study);
      done[t] = is_done ? '1' : '0';
    }
    return done;
  });
  const std::string decided = parallel::broadcast(comm, tag_check, finished);
  std::vector<bool> done;
  for (char c : decided) done.push_back(c == '1');
  const std::size_t done_before =
      static_cast<std::size_t>(std::count(done.begin(), done.end(), true));

  StudyProgress progress(comm, costs, study.points.size(), progress_wanted(options.progress, me));
  progress.set_total();
  progress.finished_before(done);
  for (std::size_t p = 0; p < study.points.size(); ++p) {
    if (done[p * (R + 1) + R]) progress.analysed();
  }
  if (me == 0) {
    std::cerr << fmt::format(
        "knudsen study: {}: {} points x {} replicas of {} on {}; {} of {} tasks finished before\n",
        study.source, study.points.size(), R, study.base.source, comm.description(), done_before,
        tasks.size());
  }
  parallel::run_tasks(
      comm, tasks, done,
      [&](std::size_t t, const std::function<void()>& serve) {
        const StudyPoint& point = study.points[ids[t].point];
        if (ids[t].replica < R) {
          run_replica(study, paths, point, ids[t].replica, serve, progress, options, comm);
        } else {
          analyse_point(study, paths, point);
        }
      },
      [&](std::size_t t) {
        progress.finished(t);
        if (ids[t].replica == R) progress.analysed();
        progress.serve(true);
      });
  progress.finish();

  if (me == 0) write_tables(study, paths, comm.size());
  parallel::broadcast(comm, tag_written, "written");
  parallel::finalize();
  if (me != 0) return;
  if (options.figures) draw_figures(study, paths);
  std::cerr << fmt::format("knudsen study: wrote {}/study.csv, study.json{}, points/\n",
                           paths.dir.string(), options.figures ? " and the map figures" : "");
}

const bool registered = register_command(
    {"study",
     "A grid of scenes over nu_bar, e, T_H/T_C and L/d, with replicas per point, run over the MPI "
     "ranks (or in turn) and analysed: layer edges, theories' errors, MD vs BVP",
     [](CLI::App& app) -> std::function<void()> {
       auto o = std::make_shared<StudyOptions>();
       app.add_option("study", o->file,
                      "Study file (TOML): [study] scene, replicas, analyses; [axes] nu_bar, e, "
                      "ratio, L_over_d")
           ->required();
       app.add_option("-o,--output", o->output,
                      "Directory for the results (default: the study file's name without .toml); "
                      "running again continues an interrupted study there");
       app.add_flag("!--no-figures", o->figures, "Skip the PNG figures");
       app.add_option("--checkpoint", o->checkpoint_seconds,
                      "Seconds of wall time between a replica's checkpoints (0: none)")
           ->capture_default_str();
       app.add_flag("--progress", o->progress,
                    "Draw the progress bar even when stderr is not a terminal");
       return [o] { run_study(*o); };
     }});

}  // namespace

}  // namespace knudsen::cli
