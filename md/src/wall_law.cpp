#include "knudsen/md/wall_law.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "knudsen/common/error.hpp"

namespace knudsen::md {

double WallLaw::temperature() const {
  return std::numeric_limits<double>::quiet_NaN();
}

WallLawRegistry& wall_law_registry() {
  static WallLawRegistry registry("wall type");
  return registry;
}

std::unique_ptr<WallLaw> make_wall_law(const WallSpec& spec, double temperature_unit) {
  try {
    return wall_law_registry().create(spec.type, spec, temperature_unit);
  } catch (const InputError& error) {
    if (!wall_law_registry().contains(spec.type)) {
      throw InputError(fmt::format("{}.type: {} (or periodic)", spec.where, error.what()));
    }
    throw;
  }
}

double wall_parameter(const WallSpec& spec, const std::string& name) {
  const auto found = spec.parameters.find(name);
  if (found == spec.parameters.end()) {
    throw InputError(
        fmt::format("{}.{}: missing (a {} wall needs it)", spec.where, name, spec.type));
  }
  return found->second;
}

void check_wall_parameters(const WallSpec& spec, const std::vector<std::string>& allowed) {
  for (const auto& [name, value] : spec.parameters) {
    if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
      throw InputError(
          fmt::format("{}.{}: unknown parameter of a {} wall{}", spec.where, name, spec.type,
                      allowed.empty() ? std::string(" (it takes none)")
                                      : fmt::format(" (valid: {})", fmt::join(allowed, ", "))));
    }
  }
}

}  // namespace knudsen::md
