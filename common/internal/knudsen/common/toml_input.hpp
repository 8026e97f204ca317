#pragma once
// Reading TOML input files (md's scenes, cli's studies) with errors that name the file, the line
// and the key: "scene.toml:12: system.e: ...". Header-only and not installed: only md and cli
// read TOML, and the installed headers do not expose toml++ (common/CMakeLists.txt).

#include <algorithm>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "knudsen/common/error.hpp"

namespace knudsen::toml_input {

// "scene.toml:12: system.e" — where a key's value was written (the file alone when toml++ kept
// no line, e.g. for a table built in code).
inline std::string where(const std::string& source, const toml::node& node,
                         const std::string& key) {
  const auto line = node.source().begin.line;
  return line == 0 ? fmt::format("{}: {}", source, key)
                   : fmt::format("{}:{}: {}", source, line, key);
}

// Refuses a key of `table` not in `allowed`: "FILE:LINE: prefix.key: unknown key 'key'; valid
// names: ... (did you mean '...'?)". `prefix` is the table's dotted path with its final dot.
inline void check_keys(const toml::table& table, const std::string& prefix,
                       const std::string& source, const std::vector<std::string>& allowed) {
  for (auto&& [key, node] : table) {
    const std::string name(key.str());
    if (std::find(allowed.begin(), allowed.end(), name) != allowed.end()) continue;
    try {
      throw_unknown_name("key", name, allowed);
    } catch (const InputError& error) {
      throw InputError(fmt::format("{}: {}", where(source, node, prefix + name), error.what()));
    }
  }
}

// The document `text` read from `source`; a syntax error becomes "FILE:LINE: what is wrong".
inline toml::table parse(const std::string& text, const std::string& source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& error) {
    throw InputError(fmt::format("{}:{}: {}", source, error.source().begin.line,
                                 std::string(error.description())));
  }
}

}  // namespace knudsen::toml_input
