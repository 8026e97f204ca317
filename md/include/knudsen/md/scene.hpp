#pragma once
// A scene: everything that defines a run — geometry, boundaries, restitution, size, seed, run
// lengths and the measurements wanted — read from a TOML file whose keys scripts can write:
//
//   [system]   L_over_d = [Lx, Ly, Lz] (in d), nu_bar = ν̄ or N = count, e = restitution, seed,
//              T = initial temperature (used without thermal walls; default 1),
//              gravity = acceleration along x in T_unit / (m d) (default 0; negative pulls towards
//              x = 0; needs walls)
//   [walls]    x_low = { type = "thermal", T = T_C }, x_high = { type = "thermal", T = T_H }
//              (no [walls] table: periodic in x as well); other types: "specular",
//              "sawtooth" (U), "vibrating" (A, omega, phase)
//   [run]      equilibrate, collect: collisions per particle (2 × pair collisions / N)
//   [measure]  strips (default 30), quantities = ["nu", "T", "q", "gamma", "Z"], series_every,
//              blocks (for the standard errors)
//   [engine]   cell_size (target cell width in d), collapse_time (TC model's t_c)
//   [[overrides]]  "table.key" = value lines that replace values of the tables above, applied in
//              order: "system.seed" = 4, "walls.x_high.T" = 3.0, "system.L_over_d[0]" = 50.0
//              (setting system.nu_bar drops system.N and the other way round). knudsen md
//              --replicas and knudsen study derive their scenes so (override_scene_text), which
//              keeps the scene as written above them.
//
// Every key is checked: an unknown key, a value out of range or a box that cannot hold the
// particles is an InputError naming the key and the file and line.

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <variant>
#include <vector>

#include "knudsen/md/vec3.hpp"

namespace knudsen::md {

// A boundary at x = 0 or x = L_x: a wall law's name and its numeric parameters, as written.
struct WallSpec {
  std::string type;                          // "thermal", "specular", ...
  std::map<std::string, double> parameters;  // e.g. T
  std::string where;                         // "scene.toml: walls.x_low" for messages
};

// Which measurements a scene asks for; what is not asked for is not computed.
struct Quantities {
  bool nu = false;     // strip volume fraction (sphere–slab intersections)
  bool T = false;      // strip granular temperature
  bool q = false;      // strip heat flux: kinetic (eq 4) and collisional (eqs 5–6)
  bool gamma = false;  // strip dissipation rate
  bool Z = false;      // global pressure from the collisional virial, and the collision rate

  bool strips() const { return nu || T || q || gamma; }
  bool segments() const { return nu || T || q; }  // need each particle's path between events
  bool any() const { return strips() || Z; }
};

struct Scene {
  std::string source = "scene";  // file name, for messages
  std::string text;              // the TOML text as read (kept in outputs and checkpoints)

  Vec3 box{35.0, 35.0, 35.0};  // L_x, L_y, L_z in particle diameters
  std::size_t N = 0;           // number of particles (from N or from ν̄)
  double nu_bar = 0.0;         // N (π/6) / (L_x L_y L_z), always filled in
  double restitution = 1.0;    // e
  std::uint64_t seed = 1;
  double initial_temperature = 1.0;  // [system] T, in the scene's temperature unit
  // [system] gravity: acceleration along x in units of T_unit / (m d), i.e. g d m / T_unit, the
  // potential energy a particle loses falling one diameter in units of the temperature unit.
  double gravity = 0.0;

  bool walls = false;  // thermal (or other) walls at x = 0 and x = L_x; else periodic in x
  WallSpec x_low;
  WallSpec x_high;
  // How far each wall's surface can move into the box (d): 0 for fixed walls, 2A for a vibrating
  // plate of amplitude A. The particles start beyond it.
  std::array<double, 2> wall_reach{0.0, 0.0};

  double equilibrate = 0.0;  // collisions per particle before data collection
  double collect = 0.0;      // collisions per particle of data collection

  int strips = 30;
  Quantities quantities;
  double series_every = 0.0;  // collisions per particle between time-series samples; 0 = none
  int blocks = 1024;          // blocks of the collection for the standard errors (time_average_error.hpp)

  double cell_size = 0.0;         // target cell width in d; 0 = automatic
  double collapse_time = 1.0e-6;  // TC model t_c in units of d / sqrt(T_unit / m)

  // The temperature unit of every output: T_C (the x = 0 wall's T) with thermal walls, the
  // initial temperature without. Inside the engine temperatures are divided by it.
  double temperature_unit = 1.0;
  // Wall temperatures in the scene's unit, if the wall law has one (for the initial profile).
  double wall_temperature(const WallSpec& wall) const;
};

// One value an [[overrides]] table sets: an integer (system.seed, system.N) or a number.
struct SceneOverride {
  std::string key;  // "system.seed", "walls.x_high.T", "system.L_over_d[0]"
  std::variant<std::int64_t, double> value;
};
// `text` with an [[overrides]] table of `overrides` appended under the comment line `comment`;
// numbers are written so that they read back exactly.
std::string override_scene_text(const std::string& text,
                                const std::vector<SceneOverride>& overrides,
                                const std::string& comment);

// Parses and checks a scene. `source` names the file in messages.
Scene parse_scene(const std::string& text, const std::string& source);
Scene read_scene(const std::string& path);

// Number of lattice sites per axis for N particles, with spacing ≥ d (and room for the random
// displacement), centres at least d/2 from walls. Throws InputError naming `key` if they cannot
// fit.
// `wall_reach`: the room in x taken by moving walls (the sum of Scene::wall_reach).
std::array<int, 3> plan_lattice(const Vec3& box, bool walls, std::size_t N, const std::string& key,
                                double wall_reach = 0.0);

}  // namespace knudsen::md
