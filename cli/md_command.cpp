// knudsen md: an event-driven MD run of a scene (paper Section 2), with checkpoints and resume.

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <fmt/format.h>

#include "command.hpp"
#include "knudsen/common/atomic_file.hpp"
#include "knudsen/common/error.hpp"
#include "knudsen/md/output.hpp"
#include "knudsen/md/run.hpp"
#include "knudsen/md/scene.hpp"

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
};

std::atomic<int> stop_signal{0};
extern "C" void request_stop(int signal) {
  stop_signal = signal;
}

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string clock_text(double seconds) {
  if (!(seconds >= 0.0) || seconds > 1e7) return "--:--";
  const auto s = static_cast<long long>(seconds + 0.5);
  if (s >= 3600) return fmt::format("{}:{:02}:{:02}", s / 3600, (s / 60) % 60, s % 60);
  return fmt::format("{}:{:02}", s / 60, s % 60);
}

// The progress bar on a terminal: collisions per particle done, rate, ETA.
class Progress {
 public:
  explicit Progress(bool terminal) : terminal_(terminal) {}
  void update(const md::Run& run, double rate, bool force = false) {
    if (!terminal_ || (!force && seconds_since(last_) < 0.25)) return;
    last_ = Clock::now();
    const double done = run.collisions_per_particle(), total = run.total_collisions_per_particle();
    const double fraction = total > 0.0 ? std::min(1.0, done / total) : 1.0;
    constexpr int width = 30;
    const int filled = static_cast<int>(fraction * width);
    const double remaining =
        rate > 0.0 ? (total - done) * static_cast<double>(run.scene().N) / 2.0 / rate : -1.0;
    std::cerr
        << fmt::format(
               "\rknudsen md: [{}{}] {:.0f}/{:.0f} collisions/particle  {:.2f} M/s  ETA {}   ",
               std::string(static_cast<std::size_t>(filled), '#'),
               std::string(static_cast<std::size_t>(width - filled), '.'), done, total, rate * 1e-6,
               clock_text(remaining))
        << std::flush;
  }
  void finish() {
    if (terminal_) std::cerr << '\n';
  }

 private:
  bool terminal_;
  Clock::time_point last_{};
};

void write_checkpoint(const md::Run& run, const std::string& path, double wall_seconds) {
  AtomicFile file(path, std::ios::out | std::ios::trunc | std::ios::binary);
  run.save(file.stream(), wall_seconds);
  file.commit();
}

void run_md(const MdOptions& options) {
  const md::Scene scene = md::read_scene(options.scene);
  const std::string output = options.output.empty()
                                 ? std::filesystem::path(options.scene).stem().string() + ".h5"
                                 : options.output;
  const std::string checkpoint =
      options.checkpoint_file.empty() ? output + ".checkpoint" : options.checkpoint_file;
  if (!options.csv.empty() && !scene.quantities.strips()) {
    std::cerr << fmt::format(
        "knudsen md: warning: --csv: {} asks for no strip quantity (measure.quantities); "
        "the profiles file will hold only x\n",
        scene.source);
  }
  if (!(options.checkpoint_seconds >= 0.0)) {
    throw InputError(fmt::format("--checkpoint must be >= 0 seconds (0: none), got {}",
                                 options.checkpoint_seconds));
  }

  double wall_before = 0.0;
  std::unique_ptr<md::Run> run;
  if (options.resume) {
    std::ifstream in(checkpoint, std::ios::binary);
    if (!in) {
      throw InputError(
          fmt::format("--resume: no checkpoint '{}' to resume from (it is written every "
                      "--checkpoint seconds while a run goes on)",
                      checkpoint));
    }
    run = md::Run::resume(scene, in, checkpoint, wall_before);
  } else {
    run = std::make_unique<md::Run>(scene);
  }

  stop_signal = 0;
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);
  const auto start = Clock::now();
  auto last_checkpoint = start;
  Progress progress(::isatty(STDERR_FILENO) != 0);
  const std::uint64_t collisions_at_start = run->pair_collisions();
  // Chunks of about a tenth of a second: progress and checkpoints between them; where a chunk
  // ends never changes the trajectory.
  constexpr std::uint64_t chunk = 1 << 19;
  while (!run->finished()) {
    run->advance(chunk);
    const double elapsed = seconds_since(start);
    progress.update(*run,
                    static_cast<double>(run->pair_collisions() - collisions_at_start) / elapsed);
    if (stop_signal != 0) {
      write_checkpoint(*run, checkpoint, wall_before + elapsed);
      progress.finish();
      std::signal(SIGINT, SIG_DFL);
      std::signal(SIGTERM, SIG_DFL);
      std::cerr << fmt::format(
          "knudsen md: stopped by signal {} after {:.6g} collisions per particle; "
          "checkpoint written to '{}': continue with --resume\n",
          stop_signal.load(), run->collisions_per_particle(), checkpoint);
      std::exit(128 + stop_signal.load());  // the shell's convention for a run ended by a signal
    }
    if (options.checkpoint_seconds > 0.0 &&
        seconds_since(last_checkpoint) >= options.checkpoint_seconds && !run->finished()) {
      write_checkpoint(*run, checkpoint, wall_before + elapsed);
      last_checkpoint = Clock::now();
    }
  }
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  progress.update(
      *run,
      static_cast<double>(run->pair_collisions() - collisions_at_start) / seconds_since(start),
      true);
  progress.finish();
  const double wall = wall_before + seconds_since(start);
  const md::RunResults results = run->results(wall);

  md::write_run_hdf5(output, scene, results, run->engine().measurements());
  if (!options.csv.empty()) md::write_profiles_csv(options.csv, scene, results);
  if (!options.summary.empty()) md::write_summary_json(options.summary, scene, results);
  if (!options.series.empty()) md::write_series_csv(options.series, results);
  std::error_code ignored;
  std::filesystem::remove(checkpoint, ignored);

  for (const auto& warning : results.warnings)
    std::cerr << "knudsen md: warning: " << warning << '\n';
  std::string figures;
  if (results.T_mean) figures += fmt::format(", T_mean = {:.6g}", results.T_mean->value);
  if (results.Z)
    figures += fmt::format(", Z = {:.6g} ± {:.2g}", results.Z->value, results.Z->error);
  std::cerr << fmt::format(
      "knudsen md: {}: N = {}, {:.6g} collisions per particle ({} pair collisions) in "
      "{:.1f} s, {:.3g} M collisions/s{}; wrote {}\n",
      scene.source, results.N, results.collisions_per_particle, results.collisions, wall,
      results.collisions_per_second * 1e-6, figures, output);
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
                      "Checkpoint path (default: <output>.checkpoint)");
       return [options] { run_md(*options); };
     }});

}  // namespace

}  // namespace knudsen::cli
