#pragma once
// User-facing errors. An InputError is the user's to fix (a bad parameter, a bad line in a file);
// its message names the parameter or the file and line. The CLI prints it and exits non-zero.

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace knudsen {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A numerical method that gave up; the message says why (residual, mesh, last parameter reached).
class SolverError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "unknown theory 'jenkns'; valid names: garzo-dufty, jenkins (did you mean 'jenkins'?)"
[[noreturn]] void throw_unknown_name(std::string_view what, std::string_view name,
                                     const std::vector<std::string>& valid);

// Levenshtein distance, for "did you mean" hints.
std::size_t edit_distance(std::string_view a, std::string_view b);

}  // namespace knudsen
