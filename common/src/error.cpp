#include "knudsen/common/error.hpp"

#include <algorithm>
#include <numeric>

namespace knudsen {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  std::iota(row.begin(), row.end(), std::size_t{0});
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

void throw_unknown_name(std::string_view what, std::string_view name,
                        const std::vector<std::string>& valid) {
  std::string message =
      "unknown " + std::string(what) + " '" + std::string(name) + "'; valid names:";
  std::string closest;
  std::size_t best = 3;  // suggest only near misses
  for (std::size_t i = 0; i < valid.size(); ++i) {
    message += (i == 0 ? " " : ", ") + valid[i];
    const std::size_t distance = edit_distance(name, valid[i]);
    if (distance < best) {
      best = distance;
      closest = valid[i];
    }
  }
  if (!closest.empty()) message += " (did you mean '" + closest + "'?)";
  throw InputError(message);
}

}  // namespace knudsen
