#pragma once
// Profiles from a file: a knudsen md run file (HDF5), a CSV as `knudsen md --csv` writes it, or
// the user's own measurements as CSV.

#include <optional>
#include <string>

#include "knudsen/common/csv.hpp"
#include "knudsen/compare/profile_flux.hpp"

namespace knudsen::compare {

struct ProfileFile {
  Profile profile;
  // What the file says of its system, where it says it (a `knudsen md` CSV names them in its
  // first comment line): the coefficient of restitution and L_x/d.
  std::optional<double> restitution;
  std::optional<double> L_over_d;
  std::string description;  // that comment line, or the file name
};

// InputError naming the file (and line and column) when it cannot be read or fails the checks of
// profile_from_table.
ProfileFile read_profile_file(const std::string& path);
// The file's table as read (a run file's profiles, or the CSV), before the profile checks.
Table read_profile_table(const std::string& path);
Profile read_profile(const std::string& path);

// The value to use for a parameter that both the command line and the file may give: the command
// line's when given, else the file's; InputError naming `option` when neither gives it. When both
// give it and they differ, `warning` is set.
double resolve_parameter(const std::optional<double>& from_command_line,
                         const std::optional<double>& from_file, const std::string& option,
                         const std::string& path, std::string& warning);

}  // namespace knudsen::compare
