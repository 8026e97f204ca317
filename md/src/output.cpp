#include "knudsen/md/output.hpp"

#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "knudsen/common/atomic_file.hpp"

namespace knudsen::md {

namespace {
// "thermal (T = 1)", "sawtooth (U = 0.5)", "specular": a wall as the scene gives it.
std::string describe(const WallSpec& wall) {
  std::vector<std::string> parameters;
  for (const auto& [name, value] : wall.parameters)
    parameters.push_back(fmt::format("{} = {}", name, value));
  if (parameters.empty()) return wall.type;
  return fmt::format("{} ({})", wall.type, fmt::join(parameters, ", "));
}
}  // namespace

std::vector<std::string> profile_comments(const Scene& scene) {
  std::string boundaries = scene.walls ? fmt::format(", walls: x = 0 {}, x = L_x {}",
                                                     describe(scene.x_low), describe(scene.x_high))
                                       : ", periodic in x";
  if (scene.gravity != 0.0) {
    boundaries += fmt::format(", gravity = {} T_unit/(m d) along x", scene.gravity);
  }
  return {
      fmt::format("knudsen md {}: N = {}, nu_bar = {:.6g}, e = {}, L/d = [{}, {}, {}], seed = {}{}",
                  scene.source, scene.N, scene.nu_bar, scene.restitution, scene.box.x, scene.box.y,
                  scene.box.z, scene.seed, boundaries),
      fmt::format(
          "units: m = 1, lengths in L_x (x from 0 to 1, d = {:.8g}), temperatures in T_unit = {} "
          "(the x = 0 wall's T if it has one, otherwise the initial T)",
          1.0 / scene.box.x, scene.temperature_unit),
      "q = q_kin (eq 4) + q_coll (eqs 5-6, k from particle 1 to 2: (dE2 - dE1) D k_x / (2 V dt)); "
      "*_se: standard errors of the time averages (modelled from the blocks' jackknife "
      "pseudo-values: docs/md.md, Standard errors)",
  };
}

// "independent strips of 28 (...): nu = 19.7, T = 9.21, q = 1.24, ...": what the reported strips
// of each profile are worth together (ProfileColumn::independent_strips), which knudsen combine
// reads to count its scatter check's degrees of freedom.
std::string independent_strips_line(const StripProfiles& strips, std::size_t reported) {
  std::vector<std::string> parts;
  for (const char* name : profile_quantities) {
    const ProfileColumn* c = strips.find(name);
    if (c && std::isfinite(c->independent_strips))
      parts.push_back(fmt::format("{} = {:.3g}", name, c->independent_strips));
  }
  if (parts.empty()) return {};
  return fmt::format(
      "{} {} (the strips' errors are correlated, a slow mode moving many at once; "
      "tr(C)^2/tr(C^2) of their correlation C, from 16 groups of blocks): {}",
      independent_strips_prefix, reported, fmt::join(parts, ", "));
}

Table profiles_table(const Scene& scene, const RunResults& results) {
  const StripProfiles& strips = results.strips;
  const std::vector<std::size_t> rows = strips.reported();
  Table table(std::vector<std::string>{}, "profiles");
  table.comments = profile_comments(scene);
  table.comments.push_back(
      scene.walls
          ? "the two wall-adjacent strips are measured but not reported here (see the HDF5 file)"
          : "periodic in x: every strip is reported");
  auto pick = [&](const std::vector<double>& values) {
    std::vector<double> out;
    for (std::size_t s : rows) out.push_back(values[s]);
    return out;
  };
  if (const std::string line = independent_strips_line(strips, rows.size()); !line.empty())
    table.comments.push_back(line);
  table.add_column("x", pick(strips.x));
  for (const char* name : profile_quantities) {
    if (const ProfileColumn* c = strips.find(name)) table.add_column(name, pick(c->value));
  }
  for (const char* name : profile_quantities) {
    if (const ProfileColumn* c = strips.find(name))
      table.add_column(std::string(name) + "_se", pick(c->error));
  }
  return table;
}

void write_profiles_csv(const std::string& path, const Scene& scene, const RunResults& results) {
  AtomicFile file(path);
  write_csv(file.stream(), profiles_table(scene, results));
  file.commit();
}

Table series_table(const RunResults& results) {
  Table table(
      std::vector<std::string>{"collisions_per_particle", "time", "T", "Z", "x_cm", "energy_lost"},
      "series");
  table.comments = {
      "time in L_x / sqrt(T_unit/m), T in T_unit, Z over the interval since the previous row, "
      "x_cm in L_x, energy_lost: cumulative energy lost to inelasticity per particle, in T_unit"};
  for (const SeriesRow& row : results.series) {
    table.add_row({row.collisions_per_particle, row.time, row.T, row.Z, row.x_cm, row.energy_lost});
  }
  return table;
}

void write_series_csv(const std::string& path, const RunResults& results) {
  AtomicFile file(path);
  write_csv(file.stream(), series_table(results));
  file.commit();
}

std::string summary_json(const Scene& scene, const RunResults& r) {
  using nlohmann::json;
  json j;
  auto put = [&](const std::string& key, const std::optional<Estimate>& e) {
    j[key] = e ? json(e->value) : json(nullptr);
    j[key + "_se"] = e && std::isfinite(e->error) ? json(e->error) : json(nullptr);
  };
  auto optional = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
  j["scene"] = scene.source;
  j["N"] = r.N;
  j["nu_bar"] = scene.nu_bar;
  j["e"] = scene.restitution;
  j["L_over_d"] = {scene.box.x, scene.box.y, scene.box.z};
  j["seed"] = scene.seed;
  j["collisions"] = r.collisions;
  j["collisions_per_particle"] = r.collisions_per_particle;
  j["collect_collisions"] = r.collect_collisions;
  j["wall_seconds"] = r.wall_seconds;
  j["collisions_per_second"] =
      std::isfinite(r.collisions_per_second) ? json(r.collisions_per_second) : json(nullptr);
  j["blocks"] = r.blocks;
  put("T_mean", r.T_mean);
  put("Z", r.Z);
  put("collision_rate", r.collision_rate);
  put("pressure", r.pressure);
  put("collision_rate_identity_residual", r.collision_rate_identity_residual);
  put("x_cm", r.x_cm);
  put("heat_flux_wall_low", r.heat_flux_wall_low);
  put("heat_flux_wall_high", r.heat_flux_wall_high);
  put("dissipation_rate", r.dissipation_rate);
  j["energy_drift_rel"] = optional(r.energy_drift_rel);
  j["T_drift_rel"] = optional(r.T_drift_rel);
  j["x_cm_drift_rel"] = optional(r.x_cm_drift_rel);
  j["energy_balance_residual_max"] = optional(r.energy_balance_residual_max);
  j["energy_balance_residual_max_over_se"] = optional(r.energy_balance_residual_max_se);
  j["energy_balance_residual_rms_over_se"] = optional(r.energy_balance_residual_rms_se);
  j["energy_balance_residual_interior_max_over_se"] =
      optional(r.energy_balance_residual_interior_max_se);
  j["energy_balance_residual_interior_rms_over_se"] =
      optional(r.energy_balance_residual_interior_rms_se);
  j["tc_elastic_fraction"] = r.tc_elastic_fraction;
  j["events"] = r.events;
  j["cell_crossings"] = r.crossings;
  j["wall_hits"] = r.wall_hits;
  j["stale_predictions"] = r.stale;
  j["memory_bytes_per_particle"] = static_cast<double>(r.memory_bytes) / static_cast<double>(r.N);
  j["units"] = fmt::format(
      "m = 1, lengths in L_x (d = {:.8g}), temperatures in T_unit = {}, times in "
      "L_x/sqrt(T_unit/m); collision_rate per particle per unit time",
      1.0 / scene.box.x, scene.temperature_unit);
  j["warnings"] = r.warnings;
  return j.dump(2);
}

void write_summary_json(const std::string& path, const Scene& scene, const RunResults& results) {
  AtomicFile file(path);
  file.stream() << summary_json(scene, results) << '\n';
  file.commit();
}

}  // namespace knudsen::md
