#include "knudsen/theory/radial_distribution.hpp"

namespace knudsen::theory {

RadialDistributionRegistry& radial_distribution_registry() {
  static RadialDistributionRegistry registry("radial distribution function");
  return registry;
}

std::unique_ptr<RadialDistribution> make_radial_distribution(std::string_view name) {
  return radial_distribution_registry().create(name);
}

std::vector<std::string> radial_distribution_names() {
  return radial_distribution_registry().names();
}

}  // namespace knudsen::theory
