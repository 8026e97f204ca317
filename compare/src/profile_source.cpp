#include "knudsen/compare/profile_source.hpp"

#include <fmt/format.h>

#include "knudsen/common/csv.hpp"
#include "knudsen/common/error.hpp"

namespace knudsen::compare {

Profile read_profile(const std::string& path) {
  if (path.size() > 3 && path.substr(path.size() - 3) == ".h5") {
    throw InputError(
        fmt::format("{}: reading MD run files is not available in this build; pass "
                    "the profiles CSV instead",
                    path));
  }
  return profile_from_table(read_csv(path));
}

}  // namespace knudsen::compare
