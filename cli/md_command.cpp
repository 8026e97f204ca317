// knudsen md: an event-driven MD run of a scene (paper Section 2), with checkpoints and resume.
// With --replicas K: K replicas of the scene (cli/replicas.hpp), spread over the MPI ranks when
// started by mpirun or srun (replica r on rank r mod ranks, in turn when there are more replicas
// than ranks), and combined on rank 0 as knudsen combine combines separate runs. Without a
// launcher the same code runs them all in this process, one after the other.

#include <cstring>
#include <filesystem>
#include <iostream>
#include <thread>

#include <fmt/format.h>

#include "command.hpp"
#include "knudsen/common/atomic_file.hpp"
#include "knudsen/common/error.hpp"
#include "knudsen/md/output.hpp"
#include "knudsen/md/scene.hpp"
#include "knudsen/parallel/communicator.hpp"
#include "ranks.hpp"
#include "replicas.hpp"
#include "run_driver.hpp"

namespace knudsen::cli {

namespace {

struct MdOptions {
  std::string scene;
  std::string output;
  std::string csv;
  std::string summary;
  std::string series;
  std::string checkpoint_file;
  double checkpoint_seconds = 120.0;
  bool resume = false;
  std::size_t replicas = 1;
  bool progress = false;
};

struct Plan {
  md::Scene scene;
  std::string output;
  std::vector<md::Scene> replicas;
  std::vector<std::string> checkpoints;
};

Plan make_plan(const MdOptions& options, int ranks) {
  Plan plan;
  plan.scene = md::read_scene(options.scene);
  plan.output = options.output.empty()
                    ? std::filesystem::path(options.scene).stem().string() + ".h5"
                    : options.output;
  if (!(options.checkpoint_seconds >= 0.0)) {
    throw InputError(fmt::format("--checkpoint must be >= 0 seconds (0: none), got {}",
                                 options.checkpoint_seconds));
  }
  const std::size_t K = options.replicas;
  if (K < 1) throw InputError("--replicas must be at least 1");
  if (ranks > 1 && K < static_cast<std::size_t>(ranks)) {
    throw InputError(fmt::format(
        "--replicas {} on {} MPI ranks: {} of the ranks would have no replica to run; give "
        "--replicas K with K at least the number of ranks (replica r runs on rank r mod ranks)",
        K, ranks, static_cast<std::size_t>(ranks) - K));
  }
  const std::string checkpoint =
      options.checkpoint_file.empty() ? plan.output + ".checkpoint" : options.checkpoint_file;
  for (std::size_t r = 0; r < K; ++r) {
    plan.replicas.push_back(replica_scene(plan.scene, r, K));
    plan.checkpoints.push_back(K == 1 ? checkpoint : fmt::format("{}.{:03}", checkpoint, r));
  }
  return plan;
}

// Rank 0's bar over every rank's replicas: the collisions done in all, the rates summed, and the
// ETA of the rank that will finish last. The other ranks send their state twice a second.
class SharedProgress {
 public:
  SharedProgress(parallel::Communicator& comm, const Plan& plan, bool shown)
      : comm_(comm), bar_("knudsen md", shown), state_(static_cast<std::size_t>(comm.size())) {
    for (std::size_t r = 0; r < plan.replicas.size(); ++r) {
      state_[r % state_.size()].total += planned_pair_collisions(plan.replicas[r]);
    }
    for (const auto& s : state_) total_ += s.total;
    N_ = static_cast<double>(plan.scene.N);
    label_ = plan.replicas.size() == 1
                 ? std::string()
                 : fmt::format(" ({} replicas, {})", plan.replicas.size(), comm.description());
  }

  // This rank's replica at `pairs` pair collisions (those before it: `finished`), at `rate`.
  void update(double finished, double pairs, double rate, bool force = false) {
    State& mine = state_[static_cast<std::size_t>(comm_.rank())];
    mine.done = finished + pairs;
    mine.rate = rate;
    if (comm_.rank() != 0) {
      if (!force && seconds_since(last_sent_) < 0.5) return;
      last_sent_ = Clock::now();
      double message[2] = {mine.done, mine.rate};
      std::string bytes(sizeof message, '\0');
      std::memcpy(bytes.data(), message, sizeof message);
      comm_.send(0, tag_progress, std::move(bytes));
      return;
    }
    serve(force);
  }

  // Rank 0: takes in the other ranks' reports and redraws.
  void serve(bool force = false) {
    if (comm_.rank() != 0) return;
    while (auto m = comm_.poll(tag_progress)) {
      double message[2];
      std::memcpy(message, m->bytes.data(), sizeof message);
      state_[static_cast<std::size_t>(m->source)].done = message[0];
      state_[static_cast<std::size_t>(m->source)].rate = message[1];
    }
    double done = 0, rate = 0, eta = 0;
    for (const State& s : state_) {
      done += s.done;
      const double left = s.total - s.done;
      if (left <= 0) continue;
      rate += s.rate;
      eta = std::max(eta, s.rate > 0 ? left / s.rate : -1.0);
      if (s.rate <= 0) eta = 1e300;
    }
    bar_.draw(
        done / total_,
        fmt::format("{:.0f}/{:.0f} collisions/particle{}", 2 * done / N_, 2 * total_ / N_, label_),
        rate, eta, force);
  }

  void finish() { bar_.finish(); }

 private:
  struct State {
    double total = 0, done = 0, rate = 0;
  };
  parallel::Communicator& comm_;
  ProgressBar bar_;
  std::vector<State> state_;
  double total_ = 0, N_ = 1;
  std::string label_;
  Clock::time_point last_sent_{};
};

void write_single(const MdOptions& options, const Plan& plan, const DecodedRun& run) {
  const md::Scene& scene = plan.scene;
  const md::RunResults& results = run.results;
  md::write_run_hdf5(plan.output, scene, results, run.measurements.get());
  if (!options.csv.empty()) md::write_profiles_csv(options.csv, scene, results);
  if (!options.summary.empty()) md::write_summary_json(options.summary, scene, results);
  if (!options.series.empty()) md::write_series_csv(options.series, results);
  for (const auto& warning : results.warnings)
    std::cerr << "knudsen md: warning: " << warning << '\n';
  std::string figures;
  if (results.T_mean) figures += fmt::format(", T_mean = {:.6g}", results.T_mean->value);
  if (results.Z)
    figures += fmt::format(", Z = {:.6g} ± {:.2g}", results.Z->value, results.Z->error);
  std::cerr << fmt::format(
      "knudsen md: {}: N = {}, {:.6g} collisions per particle ({} pair collisions) in "
      "{:.1f} s, {:.3g} M collisions/s{}; wrote {}\n",
      scene.source, results.N, results.collisions_per_particle, results.collisions,
      results.wall_seconds, results.collisions_per_second * 1e-6, figures, plan.output);
}

void write_text_file(const std::string& path, const std::string& text) {
  AtomicFile file(path);
  file.stream() << text << '\n';
  file.commit();
}

void write_table(const std::string& path, const Table& table) {
  AtomicFile file(path);
  write_csv(file.stream(), table);
  file.commit();
}

void write_replicated(const MdOptions& options, const Plan& plan,
                      const std::vector<DecodedRun>& runs, int ranks) {
  const CombinedReplicas combined = combine_replicas(plan.scene, plan.replicas, runs, ranks);
  std::vector<md::ReplicaRun> parts;
  for (std::size_t r = 0; r < runs.size(); ++r)
    parts.push_back({&plan.replicas[r], &runs[r].results, runs[r].measurements.get()});
  md::write_replicated_run_hdf5(plan.output, plan.scene, combined.profiles, combined.summary,
                                combined.warnings, combined.wall_seconds, parts);
  if (!options.csv.empty()) write_table(options.csv, combined.profiles);
  if (!options.summary.empty()) write_text_file(options.summary, combined.summary);
  if (!options.series.empty()) write_table(options.series, combined.series);
  for (const auto& warning : combined.warnings)
    std::cerr << "knudsen md: warning: " << warning << '\n';
  std::cerr << fmt::format(
      "knudsen md: {}: {} replicas (seeds {} to {}) on {} rank{}: N = {}, {:.6g} collisions per "
      "particle each ({} pair collisions in all) in {:.1f} s, {:.3g} M collisions/s in all; "
      "wrote {}\n",
      plan.scene.source, runs.size(), plan.replicas.front().seed, plan.replicas.back().seed, ranks,
      ranks == 1 ? "" : "s", plan.scene.N, runs.front().results.collisions_per_particle,
      combined.collisions, combined.wall_seconds,
      combined.wall_seconds > 0 ? double(combined.collisions) / combined.wall_seconds * 1e-6 : 0.0,
      plan.output);
}

void run_md(const MdOptions& options) {
  parallel::Communicator& comm = parallel::world();
  const int ranks = comm.size(), me = comm.rank();
  const Plan plan = same_on_every_rank(comm, [&] { return make_plan(options, ranks); });
  const std::size_t K = plan.replicas.size();
  if (me == 0 && !options.csv.empty() && !plan.scene.quantities.strips()) {
    std::cerr << fmt::format(
        "knudsen md: warning: --csv: {} asks for no strip quantity (measure.quantities); "
        "the profiles file will hold only x\n",
        plan.scene.source);
  }
  std::vector<std::size_t> mine;
  for (std::size_t r = static_cast<std::size_t>(me); r < K; r += static_cast<std::size_t>(ranks))
    mine.push_back(r);
  if (options.resume && K > 1) {
    // A replica without a checkpoint starts from the beginning (it had not written one yet), but
    // none at all is a mistake (another -o, or a finished run).
    std::size_t found = 0;
    for (std::size_t r : mine) found += std::filesystem::exists(plan.checkpoints[r]) ? 1 : 0;
    std::size_t total = 0;
    for (const auto& count : parallel::gather(comm, tag_check, std::to_string(found)))
      total += std::stoul(count);
    total = std::stoul(parallel::broadcast(comm, tag_check, std::to_string(total)));
    same_on_every_rank(comm, [&] {
      if (total == 0) {
        throw InputError(fmt::format(
            "--resume: none of the {} replicas has a checkpoint ('{}' to '{}'; they are written "
            "every --checkpoint seconds while a run goes on)",
            K, plan.checkpoints.front(), plan.checkpoints.back()));
      }
      return 0;
    });
  }

  SharedProgress progress(comm, plan, progress_wanted(options.progress, me));
  double finished = 0;  // pair collisions of this rank's finished replicas
  for (std::size_t r : mine) {
    DriveOptions drive;
    drive.checkpoint = plan.checkpoints[r];
    drive.checkpoint_seconds = options.checkpoint_seconds;
    drive.resume = options.resume;
    drive.resume_required = options.resume && K == 1;
    drive.final_checkpoint = K > 1;  // a resume then finds it done
    drive.on_stop = [&] { progress.finish(); };
    if (ranks > 1) drive.command = fmt::format("knudsen md (rank {} of {})", me, ranks);
    double wall = 0;
    std::string outcome = drive_run(
        plan.replicas[r], drive,
        [&](const md::Run& run, double rate) {
          progress.update(finished, static_cast<double>(run.pair_collisions()), rate);
        },
        wall);
    finished += planned_pair_collisions(plan.replicas[r]);
    progress.update(finished, 0, 0, true);
    comm.send(0, tag_outcome, std::to_string(r) + '\n' + outcome);
  }

  if (me == 0) {
    std::vector<std::string> outcomes(K);
    for (std::size_t received = 0; received < K;) {
      if (auto m = comm.poll(tag_outcome)) {
        const auto newline = m->bytes.find('\n');
        outcomes[std::stoul(m->bytes.substr(0, newline))] = m->bytes.substr(newline + 1);
        ++received;
      } else {
        progress.serve();
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
      }
    }
    progress.serve(true);
    progress.finish();
    const auto writing = Clock::now();
    std::vector<DecodedRun> runs;
    for (std::size_t r = 0; r < K; ++r)
      runs.push_back(decode_outcome(plan.replicas[r], outcomes[r]));
    if (K == 1) {
      write_single(options, plan, runs.front());
    } else {
      write_replicated(options, plan, runs, ranks);
      std::size_t bytes = 0;
      for (const auto& outcome : outcomes) bytes += outcome.size();
      std::cerr << fmt::format(
          "knudsen md: rank 0 received {:.3g} MB from the replicas, and combined and wrote them "
          "in {:.2f} s\n",
          double(bytes) * 1e-6, seconds_since(writing));
    }
  }
  // The files are written: only now may the checkpoints go.
  parallel::broadcast(comm, tag_written, "written");
  std::error_code ignored;
  for (std::size_t r : mine) std::filesystem::remove(plan.checkpoints[r], ignored);
}

const bool registered = register_command(
    {"md", "Event-driven MD of a scene (TOML): strip profiles, heat flux, pressure (Section 2)",
     [](CLI::App& app) -> std::function<void()> {
       auto options = std::make_shared<MdOptions>();
       app.add_option("scene", options->scene,
                      "Scene file (TOML): [system], [walls], [run], [measure]")
           ->required();
       app.add_option(
           "-o,--output", options->output,
           "HDF5 run file: profiles with errors, raw strips and blocks, series, scene, metadata "
           "(default: <scene>.h5)");
       app.add_option(
           "--csv", options->csv,
           "Profiles CSV: x, nu, T, q, q_kin, q_coll, gamma and *_se (read by knudsen flux)");
       app.add_option("--summary", options->summary,
                      "Summary JSON (N, collisions, Z, collision rate, warnings, ...)");
       app.add_option("--series", options->series,
                      "Time series CSV: collisions_per_particle, time, T, Z, x_cm, energy_lost");
       app.add_flag("--resume", options->resume,
                    "Continue from the checkpoint of an interrupted run");
       app.add_option("--checkpoint", options->checkpoint_seconds,
                      "Seconds of wall time between checkpoints (0: none)")
           ->capture_default_str();
       app.add_option("--checkpoint-file", options->checkpoint_file,
                      "Checkpoint path (default: <output>.checkpoint; with --replicas K, one per "
                      "replica: <path>.000, <path>.001, ...)");
       app.add_option("--replicas", options->replicas,
                      "Run K replicas (seeds seed, seed + 1, ...), each collecting 1/K of the "
                      "scene's collisions, and combine them as knudsen combine does; under "
                      "mpirun -n P they run on the P ranks (K >= P), alone one after the other")
           ->capture_default_str();
       app.add_flag("--progress", options->progress,
                    "Draw the progress bar even when stderr is not a terminal");
       return [options] { run_md(*options); };
     }});

}  // namespace

}  // namespace knudsen::cli
