#pragma once
// Profiles from a file: a CSV (as written by `knudsen md --csv`, or the user's own measurements).

#include <string>

#include "knudsen/compare/profile_flux.hpp"

namespace knudsen::compare {

// InputError naming the file (and line and column) when it cannot be read or fails the checks of
// profile_from_table.
Profile read_profile(const std::string& path);

}  // namespace knudsen::compare
