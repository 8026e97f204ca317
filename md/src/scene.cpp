#include "knudsen/md/scene.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <variant>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "knudsen/common/error.hpp"
#include "knudsen/common/toml_input.hpp"
#include "knudsen/md/wall_law.hpp"

namespace knudsen::md {

namespace {

using toml_input::check_keys;
using toml_input::where;

constexpr double sphere_volume = std::numbers::pi / 6.0;  // d = 1

class Reader {
 public:
  Reader(const toml::table& root, std::string source) : root_(root), source_(std::move(source)) {}

  const toml::table* table(const std::string& name) const {
    const toml::node* node = root_.get(name);
    if (!node) return nullptr;
    if (!node->is_table()) {
      throw InputError(fmt::format("{}: must be a table", where(source_, *node, name)));
    }
    return node->as_table();
  }

  std::optional<double> number(const toml::table* table, const std::string& prefix,
                               const std::string& key) const {
    if (!table) return std::nullopt;
    const toml::node* node = table->get(key);
    if (!node) return std::nullopt;
    if (!node->is_number()) {
      throw InputError(fmt::format("{}: must be a number", where(source_, *node, prefix + key)));
    }
    const double value = node->value<double>().value();
    if (!std::isfinite(value)) {
      throw InputError(
          fmt::format("{}: must be finite, got {}", where(source_, *node, prefix + key), value));
    }
    return value;
  }

  std::optional<std::int64_t> integer(const toml::table* table, const std::string& prefix,
                                      const std::string& key) const {
    if (!table) return std::nullopt;
    const toml::node* node = table->get(key);
    if (!node) return std::nullopt;
    if (!node->is_integer()) {
      throw InputError(fmt::format("{}: must be an integer", where(source_, *node, prefix + key)));
    }
    return node->value<std::int64_t>().value();
  }

  std::string at(const toml::table* table, const std::string& prefix,
                 const std::string& key) const {
    const toml::node* node = table ? table->get(key) : nullptr;
    return node ? where(source_, *node, prefix + key)
                : fmt::format("{}: {}", source_, prefix + key);
  }

  const std::string& source() const { return source_; }

 private:
  const toml::table& root_;
  std::string source_;
};

WallSpec read_wall(const Reader& reader, const toml::table& walls, const std::string& side) {
  const std::string key = "walls." + side;
  const toml::node* node = walls.get(side);
  WallSpec spec;
  spec.where = fmt::format("{}: {}", reader.source(), key);
  if (!node) {
    throw InputError(
        fmt::format("{}: missing (give both x_low and x_high, or leave out [walls] "
                    "for a periodic box)",
                    spec.where));
  }
  if (!node->is_table()) {
    throw InputError(fmt::format("{}: must be a table such as {{ type = \"thermal\", T = 1.0 }}",
                                 where(reader.source(), *node, key)));
  }
  spec.where = where(reader.source(), *node, key);
  const toml::table& table = *node->as_table();
  const toml::node* type = table.get("type");
  if (!type || !type->is_string()) {
    throw InputError(fmt::format("{}.type: missing or not a string; valid types: periodic, {}",
                                 spec.where, fmt::join(wall_law_registry().names(), ", ")));
  }
  spec.type = type->value<std::string>().value();
  for (auto&& [name, value] : table) {
    if (name.str() == "type") continue;
    if (!value.is_number()) {
      throw InputError(
          fmt::format("{}: must be a number",
                      where(reader.source(), value, key + "." + std::string(name.str()))));
    }
    spec.parameters[std::string(name.str())] = value.value<double>().value();
  }
  return spec;
}

// "system.L_over_d[0]" -> {"system", "L_over_d"} and index 0; "walls.x_high.T" -> no index.
struct OverridePath {
  std::vector<std::string> tables;
  std::string key;
  std::optional<std::size_t> index;
};

std::optional<OverridePath> parse_override_path(const std::string& text) {
  OverridePath path;
  std::string rest = text;
  const auto bracket = rest.find('[');
  if (bracket != std::string::npos) {
    if (rest.back() != ']' || bracket + 2 > rest.size() - 1) return std::nullopt;
    const std::string digits = rest.substr(bracket + 1, rest.size() - bracket - 2);
    if (digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 6)
      return std::nullopt;
    path.index = std::stoul(digits);
    rest = rest.substr(0, bracket);
  }
  std::size_t start = 0;
  for (;;) {
    const auto dot = rest.find('.', start);
    const std::string part = rest.substr(start, dot == std::string::npos ? dot : dot - start);
    if (part.empty()) return std::nullopt;
    if (dot == std::string::npos) {
      path.key = part;
      break;
    }
    path.tables.push_back(part);
    start = dot + 1;
  }
  if (path.tables.empty()) return std::nullopt;
  return path;
}

// Applies the [[overrides]] tables to the tables above them, in order, and removes them. Each
// value is moved to its new place with the line it was written on, so that a message about it
// names the override's line.
void apply_overrides(toml::table& root, const std::string& source) {
  toml::node* node = root.get("overrides");
  if (!node) return;
  toml::array* list = node->as_array();
  if (!list || !list->is_array_of_tables()) {
    throw InputError(fmt::format(
        "{}: must be an array of tables ([[overrides]] with \"table.key\" = value lines)",
        where(source, *node, "overrides")));
  }
  for (toml::node& entry : *list) {
    for (auto&& [name, value] : *entry.as_table()) {
      const std::string text(name.str());
      const std::string key = fmt::format("overrides.\"{}\"", text);
      const auto path = parse_override_path(text);
      if (!path) {
        throw InputError(
            fmt::format("{}: not a key of the scene such as \"system.seed\", \"walls.x_high.T\" or "
                        "\"system.L_over_d[0]\"",
                        where(source, value, key)));
      }
      toml::table* table = &root;
      std::string prefix;
      for (const std::string& part : path->tables) {
        prefix += (prefix.empty() ? "" : ".") + part;
        toml::node* inner = table->get(part);
        if (!inner || !inner->is_table()) {
          throw InputError(fmt::format("{}: the scene has no table {} to override",
                                       where(source, value, key), prefix));
        }
        table = inner->as_table();
      }
      if (path->index) {
        toml::node* target = table->get(path->key);
        toml::array* array = target ? target->as_array() : nullptr;
        if (!array || *path->index >= array->size()) {
          throw InputError(fmt::format("{}: the scene has no {}.{} with an element {}",
                                       where(source, value, key), prefix, path->key, *path->index));
        }
        value.visit([&](auto&& v) {
          array->replace(array->cbegin() + static_cast<std::ptrdiff_t>(*path->index), std::move(v));
        });
        continue;
      }
      // N and nu_bar are two ways of giving one number: setting one replaces the other
      if (prefix == "system" && path->key == "nu_bar") table->erase("N");
      if (prefix == "system" && path->key == "N") table->erase("nu_bar");
      value.visit([&](auto&& v) { table->insert_or_assign(path->key, std::move(v)); });
    }
  }
  root.erase("overrides");
}

// A number as TOML reads it back exactly: the shortest form that round-trips, with a decimal
// point so that it stays a float.
std::string toml_number(double value) {
  std::string text = fmt::format("{}", value);
  if (text.find_first_of(".eEn") == std::string::npos) text += ".0";
  return text;
}

}  // namespace

std::string override_scene_text(const std::string& text,
                                const std::vector<SceneOverride>& overrides,
                                const std::string& comment) {
  std::string out = text;
  if (!out.empty() && out.back() != '\n') out += '\n';
  out += fmt::format("\n# {}\n[[overrides]]\n", comment);
  for (const SceneOverride& o : overrides) {
    out += fmt::format("\"{}\" = {}\n", o.key,
                       std::holds_alternative<std::int64_t>(o.value)
                           ? fmt::format("{}", std::get<std::int64_t>(o.value))
                           : toml_number(std::get<double>(o.value)));
  }
  return out;
}

double Scene::wall_temperature(const WallSpec& wall) const {
  const auto found = wall.parameters.find("T");
  return found == wall.parameters.end() ? initial_temperature : found->second;
}

std::array<int, 3> plan_lattice(const Vec3& box, bool walls, std::size_t N, const std::string& key,
                                double wall_reach) {
  // Usable length per axis: with walls the centres stay d/2 from each wall (and beyond the reach
  // of moving ones). Sites sit at the centres of n equal cells, so the spacing is usable/n and
  // must exceed d.
  std::array<double, 3> usable{walls ? box.x - 1.0 - wall_reach : box.x, box.y, box.z};
  std::array<int, 3> most{};
  double capacity = 1.0;
  for (int a = 0; a < 3; ++a) {
    most[a] = std::max(0, static_cast<int>(std::ceil(usable[a])) - 1);
    if (walls && a == 0 && usable[a] > 0.0) most[a] = std::max(most[a], 1);
    capacity *= most[a];
  }
  if (capacity < static_cast<double>(N)) {
    const double volume = box.x * box.y * box.z;
    throw InputError(fmt::format(
        "{}: {} particles do not fit: a cubic lattice with spacing above d holds at most {} in "
        "this box (nu_bar up to {:.4f})",
        key, N, static_cast<long long>(capacity), capacity * sphere_volume / volume));
  }
  const double spacing = std::cbrt(usable[0] * usable[1] * usable[2] / static_cast<double>(N));
  std::array<int, 3> n{};
  for (int a = 0; a < 3; ++a) {
    n[a] = std::clamp(static_cast<int>(std::floor(usable[a] / spacing)), 1, most[a]);
  }
  while (static_cast<double>(n[0]) * n[1] * n[2] < static_cast<double>(N)) {
    int widest = -1;  // the axis with the widest spacing that can still take another site
    for (int a = 0; a < 3; ++a) {
      if (n[a] < most[a] && (widest < 0 || usable[a] / n[a] > usable[widest] / n[widest]))
        widest = a;
    }
    ++n[widest];
  }
  return n;
}

Scene parse_scene(const std::string& text, const std::string& source) {
  toml::table root = toml_input::parse(text, source);
  check_keys(root, "", source, {"system", "walls", "run", "measure", "engine", "overrides"});
  apply_overrides(root, source);
  Scene scene;
  scene.source = source;
  scene.text = text;
  const Reader reader(root, source);

  // ---- [system]
  const toml::table* system = reader.table("system");
  if (!system) throw InputError(fmt::format("{}: missing table [system]", source));
  check_keys(*system, "system.", source, {"L_over_d", "nu_bar", "N", "e", "seed", "T", "gravity"});
  {
    const toml::node* node = system->get("L_over_d");
    if (!node)
      throw InputError(fmt::format("{}: system.L_over_d: missing ([Lx, Ly, Lz] in d)", source));
    const toml::array* lengths = node->as_array();
    if (!lengths || lengths->size() != 3) {
      throw InputError(fmt::format("{}: must be an array of three lengths [Lx, Ly, Lz] in d",
                                   where(source, *node, "system.L_over_d")));
    }
    for (int a = 0; a < 3; ++a) {
      const toml::node& length = *lengths->get(static_cast<std::size_t>(a));
      const std::string key = fmt::format("system.L_over_d[{}]", a);
      if (!length.is_number())
        throw InputError(fmt::format("{}: must be a number", where(source, *node, key)));
      const double value = length.value<double>().value();
      if (!(value >= 2.0) || !std::isfinite(value)) {
        throw InputError(fmt::format("{}: the box must be at least 2 d long, got {}",
                                     where(source, *node, key), value));
      }
      if (value > 30000.0) {  // cell coordinates are 16-bit
        throw InputError(
            fmt::format("{}: at most 30000 d long, got {}", where(source, *node, key), value));
      }
      scene.box[a] = value;
    }
  }
  const auto nu_bar = reader.number(system, "system.", "nu_bar");
  const auto N = reader.integer(system, "system.", "N");
  const double volume = scene.box.x * scene.box.y * scene.box.z;
  if (nu_bar && N) {
    throw InputError(
        fmt::format("{}: give nu_bar or N, not both", reader.at(system, "system.", "N")));
  }
  if (nu_bar) {
    if (!(*nu_bar > 0.0 && *nu_bar < 1.0)) {
      throw InputError(fmt::format("{}: must be in (0, 1), got {}",
                                   reader.at(system, "system.", "nu_bar"), *nu_bar));
    }
    scene.N = static_cast<std::size_t>(std::llround(*nu_bar * volume / sphere_volume));
  } else if (N) {
    if (*N < 2)
      throw InputError(
          fmt::format("{}: at least 2 particles, got {}", reader.at(system, "system.", "N"), *N));
    scene.N = static_cast<std::size_t>(*N);
  } else {
    throw InputError(fmt::format("{}: system: give nu_bar (mean solids fraction) or N", source));
  }
  if (scene.N < 2) {
    throw InputError(fmt::format("{}: nu_bar = {} gives {} particles in this box; at least 2",
                                 reader.at(system, "system.", "nu_bar"), *nu_bar, scene.N));
  }
  if (scene.N > 2000000000) {  // particle indices are 32-bit
    throw InputError(fmt::format("{}: {} particles; at most 2e9",
                                 reader.at(system, "system.", nu_bar ? "nu_bar" : "N"), scene.N));
  }
  scene.nu_bar = static_cast<double>(scene.N) * sphere_volume / volume;
  scene.restitution = reader.number(system, "system.", "e").value_or(1.0);
  if (!(scene.restitution > 0.0 && scene.restitution <= 1.0)) {
    throw InputError(fmt::format("{}: e (coefficient of restitution) must be in (0, 1], got {}",
                                 reader.at(system, "system.", "e"), scene.restitution));
  }
  const auto seed = reader.integer(system, "system.", "seed").value_or(1);
  if (seed < 0)
    throw InputError(
        fmt::format("{}: must be a non-negative integer", reader.at(system, "system.", "seed")));
  scene.seed = static_cast<std::uint64_t>(seed);
  scene.initial_temperature = reader.number(system, "system.", "T").value_or(1.0);
  if (!(scene.initial_temperature > 0.0)) {
    throw InputError(fmt::format("{}: temperature must be positive, got {}",
                                 reader.at(system, "system.", "T"), scene.initial_temperature));
  }

  // ---- [walls]
  if (const toml::table* walls = reader.table("walls")) {
    check_keys(*walls, "walls.", source, {"x_low", "x_high"});
    scene.x_low = read_wall(reader, *walls, "x_low");
    scene.x_high = read_wall(reader, *walls, "x_high");
    const bool low_periodic = scene.x_low.type == "periodic";
    const bool high_periodic = scene.x_high.type == "periodic";
    if (low_periodic != high_periodic) {
      throw InputError(
          fmt::format("{}.type: periodic on one side only; make both periodic or "
                      "neither",
                      low_periodic ? scene.x_low.where : scene.x_high.where));
    }
    scene.walls = !low_periodic;
    if (scene.walls) {
      for (int side = 0; side < 2; ++side) {
        // Constructing the law checks its type and its parameters (names and ranges).
        const WallSpec& wall = side == 0 ? scene.x_low : scene.x_high;
        scene.wall_reach[static_cast<std::size_t>(side)] = make_wall_law(wall, 1.0)->reach();
      }
      const double reach = scene.wall_reach[0] + scene.wall_reach[1];
      // the cell list needs three cells of width d between the sweeps of moving walls
      if (reach > 0.0 && scene.box.x < reach + 5.0) {
        throw InputError(fmt::format(
            "{}: the moving walls sweep {} d of the box (2 A for a vibrating plate), which leaves "
            "too little room: system.L_over_d[0] must be at least that plus 5 d, got {}",
            scene.wall_reach[0] > 0.0 ? scene.x_low.where : scene.x_high.where, reach,
            scene.box.x));
      }
    }
  }
  scene.temperature_unit =
      scene.walls ? scene.wall_temperature(scene.x_low) : scene.initial_temperature;
  if (!(scene.temperature_unit > 0.0)) scene.temperature_unit = 1.0;

  // Uniform gravity along x. It needs walls to stand on: in a box periodic in x the particles
  // would fall for ever.
  scene.gravity = reader.number(system, "system.", "gravity").value_or(0.0);
  if (!std::isfinite(scene.gravity)) {
    throw InputError(fmt::format("{}: must be a finite number, got {}",
                                 reader.at(system, "system.", "gravity"), scene.gravity));
  }
  if (scene.gravity != 0.0 && !scene.walls) {
    throw InputError(fmt::format(
        "{}: gravity along x needs walls at x = 0 and x = L_x (a [walls] table); the box is "
        "periodic in x",
        reader.at(system, "system.", "gravity")));
  }

  // ---- [run]
  const toml::table* run = reader.table("run");
  if (!run) throw InputError(fmt::format("{}: missing table [run] (equilibrate, collect)", source));
  check_keys(*run, "run.", source, {"equilibrate", "collect"});
  scene.equilibrate = reader.number(run, "run.", "equilibrate").value_or(0.0);
  if (!(scene.equilibrate >= 0.0)) {
    throw InputError(fmt::format("{}: collisions per particle must be >= 0, got {}",
                                 reader.at(run, "run.", "equilibrate"), scene.equilibrate));
  }
  const auto collect = reader.number(run, "run.", "collect");
  if (!collect)
    throw InputError(fmt::format("{}: run.collect: missing (collisions per particle)", source));
  scene.collect = *collect;
  if (!(scene.collect > 0.0)) {
    throw InputError(fmt::format("{}: collisions per particle must be positive, got {}",
                                 reader.at(run, "run.", "collect"), scene.collect));
  }

  // ---- [measure]
  const toml::table* measure = reader.table("measure");
  if (measure)
    check_keys(*measure, "measure.", source, {"strips", "quantities", "series_every", "blocks"});
  const int most_strips = static_cast<int>(std::floor(scene.box.x + 1e-9));
  scene.strips = static_cast<int>(
      reader.integer(measure, "measure.", "strips").value_or(std::min(30, most_strips)));
  if (scene.strips < 1 || scene.strips > most_strips) {
    throw InputError(fmt::format(
        "{}: {} strips; between 1 and {} (a strip must be at least d wide, so that a sphere "
        "overlaps at most three strips)",
        reader.at(measure, "measure.", "strips"), scene.strips, most_strips));
  }
  if (scene.walls && scene.strips < 3) {
    throw InputError(
        fmt::format("{}: at least 3 strips between walls (the two wall-adjacent "
                    "strips are not reported)",
                    reader.at(measure, "measure.", "strips")));
  }
  const toml::node* quantities = measure ? measure->get("quantities") : nullptr;
  if (!quantities) {
    scene.quantities = {true, true, true, true, true};
  } else {
    const toml::array* list = quantities->as_array();
    if (!list)
      throw InputError(fmt::format("{}: must be an array of names",
                                   where(source, *quantities, "measure.quantities")));
    const std::vector<std::string> valid{"nu", "T", "q", "gamma", "Z"};
    for (const toml::node& item : *list) {
      const auto name = item.value<std::string>();
      if (!name)
        throw InputError(fmt::format("{}: must be an array of names",
                                     where(source, item, "measure.quantities")));
      if (*name == "nu")
        scene.quantities.nu = true;
      else if (*name == "T")
        scene.quantities.T = true;
      else if (*name == "q")
        scene.quantities.q = true;
      else if (*name == "gamma")
        scene.quantities.gamma = true;
      else if (*name == "Z")
        scene.quantities.Z = true;
      else {
        try {
          throw_unknown_name("quantity", *name, valid);
        } catch (const InputError& error) {
          throw InputError(
              fmt::format("{}: {}", where(source, item, "measure.quantities"), error.what()));
        }
      }
    }
  }
  scene.series_every = reader.number(measure, "measure.", "series_every").value_or(0.0);
  if (!(scene.series_every >= 0.0)) {
    throw InputError(fmt::format("{}: must be >= 0 (0 = no time series), got {}",
                                 reader.at(measure, "measure.", "series_every"),
                                 scene.series_every));
  }
  if (scene.series_every > 0.0 && (scene.equilibrate + scene.collect) / scene.series_every > 1e7) {
    throw InputError(
        fmt::format("{}: {} collisions per particle between samples would make {:.3g} rows of "
                    "time series; at most 1e7",
                    reader.at(measure, "measure.", "series_every"), scene.series_every,
                    (scene.equilibrate + scene.collect) / scene.series_every));
  }
  scene.blocks = static_cast<int>(reader.integer(measure, "measure.", "blocks").value_or(1024));
  if (scene.blocks < 2 || scene.blocks > 100000) {
    throw InputError(fmt::format("{}: between 2 and 100000 blocks, got {}",
                                 reader.at(measure, "measure.", "blocks"), scene.blocks));
  }

  // ---- [engine]
  const toml::table* engine = reader.table("engine");
  if (engine) check_keys(*engine, "engine.", source, {"cell_size", "collapse_time"});
  scene.cell_size = reader.number(engine, "engine.", "cell_size").value_or(0.0);
  if (scene.cell_size != 0.0 && !(scene.cell_size > 1.0)) {
    throw InputError(fmt::format("{}: cells must be wider than d, got {}",
                                 reader.at(engine, "engine.", "cell_size"), scene.cell_size));
  }
  scene.collapse_time = reader.number(engine, "engine.", "collapse_time").value_or(1e-6);
  if (!(scene.collapse_time >= 0.0)) {
    throw InputError(fmt::format("{}: must be >= 0, got {}",
                                 reader.at(engine, "engine.", "collapse_time"),
                                 scene.collapse_time));
  }
  for (int a = 0; a < 3; ++a) {
    const bool periodic = a > 0 || !scene.walls;
    if (periodic && scene.box[a] < 3.0) {
      throw InputError(fmt::format(
          "{}: system.L_over_d[{}]: a periodic side must be at least 3 d long (the cell list needs "
          "three cells of width d), got {}",
          source, a, scene.box[a]));
    }
  }
  (void)plan_lattice(
      scene.box, scene.walls, scene.N,
      nu_bar ? reader.at(system, "system.", "nu_bar") : reader.at(system, "system.", "N"),
      scene.wall_reach[0] + scene.wall_reach[1]);
  return scene;
}

Scene read_scene(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("cannot open scene '{}'", path));
  std::ostringstream text;
  text << in.rdbuf();
  return parse_scene(text.str(), path);
}

}  // namespace knudsen::md
