#include "knudsen/common/range.hpp"

#include <charconv>
#include <cmath>

#include <fmt/format.h>

#include "knudsen/common/error.hpp"

namespace knudsen {

namespace {
double parse_number(std::string_view text, std::string_view what, std::string_view part) {
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || text.empty() ||
      !std::isfinite(value)) {
    throw InputError(fmt::format("{}: {} '{}' is not a number", what, part, text));
  }
  return value;
}
}  // namespace

std::vector<double> parse_range(std::string_view spec, std::string_view what) {
  const auto first = spec.find(':');
  const auto second = first == std::string_view::npos ? first : spec.find(':', first + 1);
  if (first == std::string_view::npos || second == std::string_view::npos ||
      spec.find(':', second + 1) != std::string_view::npos) {
    throw InputError(fmt::format("{}: '{}' does not read FROM:TO:COUNT", what, spec));
  }
  const double from = parse_number(spec.substr(0, first), what, "FROM");
  const double to = parse_number(spec.substr(first + 1, second - first - 1), what, "TO");
  const double count = parse_number(spec.substr(second + 1), what, "COUNT");
  if (!(count >= 1) || count != std::floor(count) || count > 100000) {
    throw InputError(fmt::format("{}: COUNT must be a whole number from 1 to 100000, got {}", what,
                                 spec.substr(second + 1)));
  }
  const int n = static_cast<int>(count);
  std::vector<double> values;
  for (int k = 0; k < n; ++k) values.push_back(n == 1 ? from : from + (to - from) * k / (n - 1));
  return values;
}

}  // namespace knudsen
