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

}  // namespace knudsen::md::testing
