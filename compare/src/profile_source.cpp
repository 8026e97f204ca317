#include "knudsen/compare/profile_source.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <regex>

#include <fmt/format.h>

#include "knudsen/common/csv.hpp"
#include "knudsen/common/error.hpp"
#include "knudsen/md/output.hpp"

namespace knudsen::compare {

namespace {

std::optional<double> number_after(const std::string& text, const std::regex& pattern) {
  std::smatch match;
  if (!std::regex_search(text, match, pattern)) return std::nullopt;
  double value = 0.0;
  const std::string digits = match[1].str();
  const auto [ptr, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (error != std::errc() || !std::isfinite(value)) return std::nullopt;
  return value;
}

// HDF5 files begin with the signature \x89HDF\r\n\x1a\n.
bool is_hdf5(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char signature[8] = {};
  in.read(signature, 8);
  return in.gcount() == 8 && std::string(signature, 8) == std::string("\x89HDF\r\n\x1a\n", 8);
}

}  // namespace

Table read_profile_table(const std::string& path) {
  // A knudsen md run file gives the same table, with the same comment lines, as its CSV.
  return is_hdf5(path) ? md::read_run_profiles(path) : read_csv(path);
}

ProfileFile read_profile_file(const std::string& path) {
  const Table table = read_profile_table(path);
  ProfileFile file;
  file.profile = profile_from_table(table);
  file.description = path;
  // "knudsen md <scene>: N = 4094, nu_bar = 0.05, e = 1, L/d = [35, 35, 35], seed = 1"
  static const std::regex e_pattern(R"(\be = ([-+0-9.eE]+))");
  static const std::regex L_pattern(R"(L/d = \[([-+0-9.eE]+))");
  for (const std::string& comment : table.comments) {
    if (comment.rfind("knudsen md", 0) != 0) continue;
    file.restitution = number_after(comment, e_pattern);
    file.L_over_d = number_after(comment, L_pattern);
    file.description = comment;
    break;
  }
  return file;
}

Profile read_profile(const std::string& path) {
  return read_profile_file(path).profile;
}

double resolve_parameter(const std::optional<double>& from_command_line,
                         const std::optional<double>& from_file, const std::string& option,
                         const std::string& path, std::string& warning) {
  if (from_command_line) {
    if (from_file && std::abs(*from_file - *from_command_line) >
                         1e-9 * std::max(std::abs(*from_file), std::abs(*from_command_line))) {
      warning = fmt::format("{} {} differs from the {} that {} was made with", option,
                            *from_command_line, *from_file, path);
    }
    return *from_command_line;
  }
  if (from_file) return *from_file;
  throw InputError(
      fmt::format("{} is needed: {} does not say it (a knudsen md CSV does)", option, path));
}

}  // namespace knudsen::compare
