#pragma once
// Parameters that the command line or a profile file may give (e, L/d): the command line's when
// given (not NaN), else the file's; a warning on stderr when both give them and they differ.

#include <cmath>
#include <iostream>
#include <optional>
#include <string>

#include "knudsen/compare/profile_source.hpp"

namespace knudsen::cli {

inline double resolve_from_file(double option, const std::optional<double>& from_file,
                                const std::string& name, const std::string& path) {
  std::string warning;
  const double value = compare::resolve_parameter(
      std::isnan(option) ? std::nullopt : std::optional(option), from_file, name, path, warning);
  if (!warning.empty()) std::cerr << "knudsen: warning: " << warning << '\n';
  return value;
}

}  // namespace knudsen::cli
