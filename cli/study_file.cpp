#include "study_file.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <toml++/toml.h>

#include "knudsen/common/error.hpp"
#include "knudsen/common/range.hpp"
#include "knudsen/common/toml_input.hpp"
#include "knudsen/theory/closure.hpp"
#include "knudsen/theory/radial_distribution.hpp"
#include "replicas.hpp"

namespace knudsen::cli {

namespace {

using toml_input::check_keys;
using toml_input::where;

// A list of names, each one of `valid`, none twice.
std::vector<std::string> names(const toml::node& node, const std::string& key,
                               const std::string& source, const std::vector<std::string>& valid) {
  const toml::array* list = node.as_array();
  if (!list) throw InputError(fmt::format("{}: must be a list of names", where(source, node, key)));
  if (list->empty()) throw InputError(fmt::format("{}: an empty list", where(source, node, key)));
  std::vector<std::string> out;
  for (const toml::node& item : *list) {
    const auto name = item.value<std::string>();
    if (!name)
      throw InputError(fmt::format("{}: must be a list of names", where(source, item, key)));
    if (std::find(valid.begin(), valid.end(), *name) == valid.end()) {
      try {
        throw_unknown_name(key, *name, valid);
      } catch (const InputError& error) {
        throw InputError(fmt::format("{}: {}", where(source, item, key), error.what()));
      }
    }
    if (std::find(out.begin(), out.end(), *name) != out.end()) {
      throw InputError(fmt::format("{}: '{}' is listed twice", where(source, item, key), *name));
    }
    out.push_back(*name);
  }
  return out;
}

double positive_number(const toml::table& table, const std::string& key, const std::string& source,
                       double fallback) {
  const toml::node* node = table.get(key);
  if (!node) return fallback;
  const auto value = node->value<double>();
  if (!node->is_number() || !value || !(*value > 0.0) || !std::isfinite(*value)) {
    throw InputError(
        fmt::format("{}: must be a positive number", where(source, *node, "study." + key)));
  }
  return *value;
}

std::vector<double> axis_values(const toml::node& node, const std::string& key,
                                const std::string& source) {
  std::vector<double> values;
  if (const auto text = node.value<std::string>()) {
    values = parse_range(*text, where(source, node, key));
  } else if (const toml::array* list = node.as_array()) {
    if (list->empty()) throw InputError(fmt::format("{}: an empty list", where(source, node, key)));
    for (const toml::node& item : *list) {
      const auto value = item.value<double>();
      if (!item.is_number() || !value || !std::isfinite(*value)) {
        throw InputError(fmt::format("{}: every value must be a number", where(source, item, key)));
      }
      values.push_back(*value);
    }
  } else {
    throw InputError(fmt::format("{}: must be a list of numbers or a string \"FROM:TO:COUNT\"",
                                 where(source, node, key)));
  }
  std::set<double> seen;
  for (double v : values) {
    if (!seen.insert(v).second) {
      throw InputError(fmt::format("{}: the value {} appears twice", where(source, node, key), v));
    }
  }
  return values;
}

std::string read_text(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("cannot open {} '{}'", what, path));
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

bool Study::wants(const std::string& analysis) const {
  return std::find(analyses.begin(), analyses.end(), analysis) != analyses.end();
}

std::vector<std::string> Study::layer_arguments() const {
  std::vector<std::string> arguments;
  if (edge_method) arguments.insert(arguments.end(), {"--edge-method", *edge_method});
  if (threshold) arguments.insert(arguments.end(), {"--threshold", fmt::format("{}", *threshold)});
  return arguments;
}

Study parse_study(const std::string& text, const std::string& source) {
  toml::table root = toml_input::parse(text, source);
  Study study;
  study.source = source;
  study.text = text;
  check_keys(root, "", source, {"study", "axes"});
  const toml::table* table = root["study"].as_table();
  if (!table)
    throw InputError(fmt::format("{}: missing table [study] (scene, replicas, analyses)", source));
  check_keys(*table, "study.", source,
             {"scene", "replicas", "analyses", "theories", "g0", "edge_method", "threshold",
              "bvp_tolerance", "equilibrate", "collect"});

  // the base scene, relative to the study file
  const toml::node* scene = table->get("scene");
  if (!scene || !scene->is_string()) {
    throw InputError(fmt::format("{}: study.scene: missing, or not a file name", source));
  }
  std::filesystem::path scene_path = scene->value<std::string>().value();
  if (scene_path.is_relative())
    scene_path = std::filesystem::path(source).parent_path() / scene_path;
  try {
    study.base = md::parse_scene(read_text(scene_path.string(), "scene"), scene_path.string());
  } catch (const InputError& error) {
    throw InputError(fmt::format("{}: {}", where(source, *scene, "study.scene"), error.what()));
  }

  if (const toml::node* node = table->get("replicas")) {
    const auto value = node->value<std::int64_t>();
    if (!node->is_integer() || !value || *value < 1 || *value > 100000) {
      throw InputError(fmt::format("{}: a whole number from 1 to 100000",
                                   where(source, *node, "study.replicas")));
    }
    study.replicas = static_cast<std::size_t>(*value);
  }
  study.analyses = study_analysis_names;
  if (const toml::node* node = table->get("analyses"))
    study.analyses = names(*node, "study.analyses", source, study_analysis_names);
  study.theories = theory::closure_names();
  if (const toml::node* node = table->get("theories"))
    study.theories = names(*node, "study.theories", source, theory::closure_names());
  if (const toml::node* node = table->get("g0")) {
    const auto name = node->value<std::string>();
    const auto valid = theory::radial_distribution_names();
    if (!name || std::find(valid.begin(), valid.end(), *name) == valid.end()) {
      throw InputError(
          fmt::format("{}: one of {}", where(source, *node, "study.g0"), fmt::join(valid, ", ")));
    }
    study.g0 = *name;
  }
  // the run lengths, if the study sets them instead of the scene
  std::vector<md::SceneOverride> lengths;
  for (const char* key : {"equilibrate", "collect"}) {
    if (const toml::node* node = table->get(key)) {
      const auto value = node->value<double>();
      const bool collect = std::string(key) == "collect";
      if (!node->is_number() || !value || !std::isfinite(*value) || *value < 0.0 ||
          (collect && *value == 0.0)) {
        throw InputError(fmt::format("{}: collisions per particle, {}",
                                     where(source, *node, std::string("study.") + key),
                                     collect ? "positive" : ">= 0"));
      }
      lengths.push_back({std::string("run.") + key, *value});
    }
  }
  if (const toml::node* node = table->get("edge_method")) {
    const auto name = node->value<std::string>();
    if (!name || (*name != "change-point" && *name != "threshold")) {
      throw InputError(
          fmt::format("{}: change-point or threshold", where(source, *node, "study.edge_method")));
    }
    study.edge_method = *name;
  }
  if (table->get("threshold")) {
    study.threshold = positive_number(*table, "threshold", source, 0.0);
    if (study.edge_method == "change-point") {
      throw InputError(fmt::format(
          "{}: belongs to edge_method = \"threshold\"; the change-point method has no threshold",
          where(source, *table->get("threshold"), "study.threshold")));
    }
  }
  study.bvp_tolerance = positive_number(*table, "bvp_tolerance", source, study.bvp_tolerance);

  // the axes, in a fixed order
  std::vector<std::string> axis_where;
  if (const toml::node* node = root.get("axes")) {
    const toml::table* axes = node->as_table();
    if (!axes) throw InputError(fmt::format("{}: must be a table", where(source, *node, "axes")));
    check_keys(*axes, "axes.", source, study_axis_names);
    for (const std::string& name : study_axis_names) {
      const toml::node* values = axes->get(name);
      if (!values) continue;
      study.axes.push_back({name, axis_values(*values, "axes." + name, source)});
      axis_where.push_back(where(source, *values, "axes." + name));
    }
  }
  const bool thermal =
      study.base.walls && study.base.x_low.type == "thermal" && study.base.x_high.type == "thermal";
  std::size_t count = 1;
  for (std::size_t a = 0; a < study.axes.size(); ++a) {
    if (study.axes[a].name == "ratio" && !thermal) {
      throw InputError(fmt::format("{}: T_H/T_C needs thermal walls at both ends; {} has none",
                                   axis_where[a], study.base.source));
    }
    count *= study.axes[a].values.size();
    if (count > 100000) throw InputError(fmt::format("{}: more than 100000 points", source));
  }

  // every point's scene, checked now
  for (std::size_t index = 0; index < count; ++index) {
    StudyPoint point;
    point.index = index;
    point.name = fmt::format("p{:03}", index);
    std::vector<md::SceneOverride> overrides = lengths;
    std::vector<std::string> described;
    std::size_t rest = index;
    std::vector<std::size_t> picks(study.axes.size());
    for (std::size_t a = study.axes.size(); a-- > 0;) {  // the last axis varies fastest
      picks[a] = rest % study.axes[a].values.size();
      rest /= study.axes[a].values.size();
    }
    for (std::size_t a = 0; a < study.axes.size(); ++a) {
      const std::string& name = study.axes[a].name;
      const double value = study.axes[a].values[picks[a]];
      point.values.push_back(value);
      point.name += fmt::format("_{}{}", name, value);
      described.push_back(fmt::format("{} = {}", name, value));
      if (name == "nu_bar") overrides.push_back({"system.nu_bar", value});
      if (name == "e") overrides.push_back({"system.e", value});
      if (name == "L_over_d") overrides.push_back({"system.L_over_d[0]", value});
      if (name == "ratio") {
        overrides.push_back(
            {"walls.x_high.T", value * study.base.wall_temperature(study.base.x_low)});
      }
    }
    const std::string label = fmt::format("{}, point {}", fmt::join(described, ", "), index);
    try {
      const std::string point_text =
          md::override_scene_text(study.base.text, overrides,
                                  fmt::format("knudsen study {}: point {} ({})",
                                              std::filesystem::path(source).filename().string(),
                                              index, fmt::join(described, ", ")));
      point.scene =
          md::parse_scene(point_text, fmt::format("{} (point {})", study.base.source, index));
      for (std::size_t r = 0; r < study.replicas; ++r)
        point.replicas.push_back(replica_scene(point.scene, r, study.replicas));
    } catch (const InputError& error) {
      // name the axis whose value the scene refuses (the first axis, if the message names none)
      std::size_t culprit = 0;
      for (std::size_t a = 0; a < study.axes.size(); ++a) {
        const std::string key = study.axes[a].name == "ratio"      ? "walls.x_high.T"
                                : study.axes[a].name == "L_over_d" ? "system.L_over_d"
                                                                   : "system." + study.axes[a].name;
        if (std::string(error.what()).find(key) != std::string::npos) culprit = a;
      }
      throw InputError(fmt::format("{} ({}): not a valid scene: {}",
                                   study.axes.empty() ? source : axis_where[culprit], label,
                                   error.what()));
    }
    point.knudsen_number = 1.0 / (6.0 * point.scene.nu_bar * point.scene.box.x);
    study.points.push_back(std::move(point));
  }
  return study;
}

Study read_study(const std::string& path) {
  return parse_study(read_text(path, "study file"), path);
}

}  // namespace knudsen::cli
