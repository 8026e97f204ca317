// The standard errors knudsen md reports, for runs of several lengths cut from long ones.
//
//   md_error_calibration [--blocks B] [--merge-strips K] [--csv DIR] LENGTH[,LENGTH...] RUN.h5 ...
//
// --merge-strips K sums each K adjacent strips into one (every strip sum is additive), so that a
// run with 30 strips also gives the profiles of 15, 10, 6, ... strips of the same collisions;
// --csv DIR writes each stretch's profiles as `knudsen md --csv` does (DIR/<run>-L<length>-
// s<stretch>-k<K>.csv), for `knudsen layer` (bench/layer_cost.py).
//
// A run file of C collisions per particle holds C/L consecutive stretches of L collisions per
// particle; the first is exactly a run of length L (same equilibration, and with B blocks of the
// same collision counts, up to the rounding of a boundary, when the file has a multiple of B
// blocks in it), the others are runs of that length started later. For each stretch this prints
// one JSON line with every value and standard error compute_results gives (the engine's own
// estimator, not a copy of it): bench/calibrate_errors.py compares them with the scatter of
// independent seeds.

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gsl/gsl_statistics_double.h>
#include <nlohmann/json.hpp>

#include "knudsen/md/output.hpp"
#include "knudsen/md/results.hpp"

using namespace knudsen::md;

namespace {

// blocks [from, from + count) merged into `groups` runs of consecutive blocks
std::vector<Block> regroup(const std::vector<Block>& blocks, std::size_t from, std::size_t count,
                           std::size_t groups, int strips) {
  std::vector<Block> out(groups);
  for (std::size_t g = 0; g < groups; ++g) {
    Block& merged = out[g];
    merged.strips.reset(strips);
    const std::size_t a = from + g * count / groups, b = from + (g + 1) * count / groups;
    merged.start = blocks[a].start;
    merged.end = blocks[b - 1].end;
    for (std::size_t k = a; k < b; ++k) {
      merged.global = merged.global + blocks[k].global;
      for (std::size_t i = 0; i < merged.strips.data.size(); ++i)
        merged.strips.data[i] += blocks[k].strips.data[i];
    }
  }
  return out;
}

// what compute_results needs to know of the run that `blocks` make up
RunFacts facts_of(const std::vector<Block>& blocks) {
  RunFacts facts;
  for (const Block& b : blocks)
    facts.collect_collisions += static_cast<std::uint64_t>(std::llround(b.global.pair_collisions));
  facts.collisions = facts.collect_collisions;
  return facts;
}

// the global quantities the calibration checks, by name
std::vector<std::pair<const char*, const std::optional<Estimate>*>> globals(const RunResults& r) {
  return {{"T_mean", &r.T_mean},
          {"Z", &r.Z},
          {"pressure", &r.pressure},
          {"collision_rate", &r.collision_rate},
          {"heat_flux_wall_low", &r.heat_flux_wall_low},
          {"heat_flux_wall_high", &r.heat_flux_wall_high},
          {"dissipation_rate", &r.dissipation_rate}};
}

nlohmann::json estimate(const std::optional<Estimate>& e) {
  if (!e) return nullptr;
  return {e->value, std::isfinite(e->error) ? nlohmann::json(e->error) : nlohmann::json(nullptr)};
}

// each K adjacent strips summed into one
Collection merge_strips(const Collection& c, int K) {
  if (K == 1) return c;
  Collection out = c;
  out.strips = c.strips / K;
  out.strip_width = c.strip_width * K;
  for (Block& b : out.blocks) {
    StripSums merged;
    merged.reset(out.strips);
    for (int f = 0; f < StripSums::field_count; ++f)
      for (int s = 0; s < out.strips * K; ++s) merged.field(f)[s / K] += b.strips.field(f)[s];
    b.strips = std::move(merged);
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t blocks_per_run = 1024;
  int merge = 1;
  std::string csv_dir;
  int arg = 1;
  while (arg + 1 < argc && std::string(argv[arg]).rfind("--", 0) == 0) {
    const std::string option = argv[arg];
    if (option == "--blocks")
      blocks_per_run = std::stoul(argv[arg + 1]);
    else if (option == "--merge-strips")
      merge = std::stoi(argv[arg + 1]);
    else if (option == "--csv")
      csv_dir = argv[arg + 1];
    else {
      std::cerr << "md_error_calibration: unknown option " << option << '\n';
      return 2;
    }
    arg += 2;
  }
  if (argc - arg < 2) {
    std::cerr << "usage: md_error_calibration [--blocks B] LENGTH[,LENGTH...] RUN.h5 ...\n";
    return 2;
  }
  std::vector<double> lengths;
  std::stringstream list(argv[arg++]);
  for (std::string item; std::getline(list, item, ',');) lengths.push_back(std::stod(item));
  try {
    for (; arg < argc; ++arg) {
      const std::string path = argv[arg];
      RunBlocks run = read_run_blocks(path);
      if (merge < 1 || run.collection.strips % merge != 0) {
        std::cerr << "md_error_calibration: --merge-strips " << merge << " does not divide the "
                  << run.collection.strips << " strips of " << path << '\n';
        return 2;
      }
      run.collection = merge_strips(run.collection, merge);
      run.scene.strips = run.collection.strips;
      const std::size_t B = run.collection.blocks.size();
      const double N = static_cast<double>(run.scene.N);
      const double total = 2.0 * static_cast<double>(run.facts.collect_collisions) / N;
      for (double length : lengths) {
        const auto per_stretch = static_cast<std::size_t>(std::llround(double(B) * length / total));
        if (per_stretch < 4 || per_stretch > B) continue;
        for (std::size_t k = 0; (k + 1) * per_stretch <= B; ++k) {
          Collection c = run.collection;
          c.blocks = regroup(run.collection.blocks, k * per_stretch, per_stretch,
                             std::min(per_stretch, blocks_per_run), c.strips);
          const RunResults r = compute_results(run.scene, c, facts_of(c.blocks));
          nlohmann::json j;
          if (!csv_dir.empty()) {
            const std::string stem = path.substr(path.find_last_of('/') + 1);
            const std::string csv = csv_dir + "/" + stem.substr(0, stem.rfind('.')) + "-L" +
                                    std::to_string(std::llround(length)) + "-s" +
                                    std::to_string(k) + "-k" + std::to_string(merge) + ".csv";
            write_profiles_csv(csv, run.scene, r);
            j["csv"] = csv;
          }
          j["file"] = path;
          j["strips_merged"] = merge;
          j["seed"] = run.scene.seed;
          j["length"] = length;
          j["stretch"] = k;
          j["blocks"] = c.blocks.size();
          j["wall_adjacent"] = r.strips.wall_adjacent;
          for (const auto& column : r.strips.columns) {
            j["strips"][column.name] = {column.value, column.error};
          }
          for (const auto& [name, e] : globals(r)) j["global"][name] = estimate(*e);
          // A model-free check of the global errors: classical batch means, the stretch cut into
          // 16 batches, se = sd(batch values)/4. Unbiased when the batches are longer than every
          // correlation (the calibration reads it at 16,000 and 32,000 collisions per particle,
          // batches of 1,000 and 2,000), so it tells the errors' model from the data.
          if (per_stretch >= 64) {
            constexpr std::size_t batches = 16;
            std::map<std::string, std::vector<double>> values;
            for (std::size_t g = 0; g < batches; ++g) {
              Collection piece = run.collection;
              const std::size_t from = k * per_stretch + g * per_stretch / batches;
              const std::size_t count = per_stretch / batches;
              piece.blocks = regroup(run.collection.blocks, from, count, 4, piece.strips);
              piece.series.clear();
              const RunResults pr = compute_results(run.scene, piece, facts_of(piece.blocks));
              for (const auto& [name, e] : globals(pr))
                if (*e) values[name].push_back((*e)->value);
            }
            for (const auto& [name, v] : values) {
              if (v.size() != batches) continue;
              j["batch_means"][name] =
                  gsl_stats_sd(v.data(), 1, batches) / std::sqrt(double(batches));
            }
          }
          j["warnings"] = r.warnings;
          std::cout << j.dump() << '\n';
        }
      }
    }
  } catch (const std::exception& e) {
    std::cerr << "md_error_calibration: " << e.what() << '\n';
    return 2;
  }
  return 0;
}
