#pragma once
// Scenes for the md tests, written as TOML text the way a script would write them.

#include <string>

#include <fmt/format.h>

#include "knudsen/md/scene.hpp"

namespace knudsen::md::testing {

struct SceneText {
  double Lx = 20.0, Ly = 20.0, Lz = 20.0;
  double nu_bar = 0.1;
  long N = 0;  // if > 0, N instead of nu_bar
  double e = 1.0;
  long seed = 1;
  double gravity = 0.0;  // [system] gravity, written if non-zero
  bool walls = false;
  double T_low = 1.0, T_high = 2.0;
  std::string x_low, x_high;  // other wall entries (e.g. a vibrating plate); empty: thermal
  double equilibrate = 0.0, collect = 10.0;
  int strips = 0;  // 0: the default
  std::string quantities = R"(["nu", "T", "q", "gamma", "Z"])";
  double series_every = 0.0;
  int blocks = 64;
  std::string extra;  // appended verbatim (e.g. an [engine] table)

  std::string str() const {
    std::string text = fmt::format("[system]\nL_over_d = [{}, {}, {}]\n", Lx, Ly, Lz);
    text += N > 0 ? fmt::format("N = {}\n", N) : fmt::format("nu_bar = {}\n", nu_bar);
    text += fmt::format("e = {}\nseed = {}\n", e, seed);
    if (gravity != 0.0) text += fmt::format("gravity = {}\n", gravity);
    if (walls) {
      const std::string low =
          x_low.empty() ? fmt::format("{{ type = \"thermal\", T = {} }}", T_low) : x_low;
      const std::string high =
          x_high.empty() ? fmt::format("{{ type = \"thermal\", T = {} }}", T_high) : x_high;
      text += fmt::format("[walls]\nx_low = {}\nx_high = {}\n", low, high);
    }
    text += fmt::format("[run]\nequilibrate = {}\ncollect = {}\n", equilibrate, collect);
    text += fmt::format("[measure]\nquantities = {}\nseries_every = {}\nblocks = {}\n", quantities,
                        series_every, blocks);
    if (strips > 0) text += fmt::format("strips = {}\n", strips);
    return text + extra;
  }
  Scene scene() const { return parse_scene(str(), "test.toml"); }
};

// A small box between thermal walls with dissipation and every measurement, which exercises all
// kinds of event and state in a fraction of a second: N = 382 (20 × 10 × 10 d, ν̄ = 0.1),
// e = 0.9 (so the TC model's per-particle clocks exist), 20 + 60 collisions per particle.
inline SceneText small_walled_scene() {
  SceneText text;
  text.Lx = 20.0;
  text.Ly = text.Lz = 10.0;
  text.nu_bar = 0.1;
  text.walls = true;
  text.e = 0.9;
  text.equilibrate = 20.0;
  text.collect = 60.0;
  text.series_every = 5.0;
  text.blocks = 8;
  return text;
}

}  // namespace knudsen::md::testing
