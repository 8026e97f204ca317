#pragma once
// The radial distribution function at contact, g0(ν), selectable by name:
//   carnahan-starling (default; eq 16, the paper's), lun-savage and torquato (dense branches that
//   diverge at random close packing ν = 0.64 instead of at ν = 1).

#include <array>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "knudsen/common/registry.hpp"
#include "knudsen/theory/jet.hpp"

namespace knudsen::theory {

// Random close packing of monodisperse spheres: where the dense-branch forms diverge, and where
// every closure here leaves its physical range.
inline constexpr double random_close_packing = 0.64;

class RadialDistribution {
 public:
  virtual ~RadialDistribution() = default;
  virtual std::string_view name() const = 0;

  // g0 and its first three derivatives in ν at 0 ≤ ν < pole(). (The closures' conductivities need
  // g0 and g0'; the Garzó–Dufty dn/dx coefficient needs g0' itself, so the Jacobian needs g0''.)
  virtual std::array<double, 4> derivatives(double nu) const = 0;

  // The solids fraction at which g0 diverges; the closure is undefined at and beyond it.
  virtual double pole() const = 0;

  double g0(double nu) const { return derivatives(nu)[0]; }
  double dg0(double nu) const { return derivatives(nu)[1]; }

  // g0(ν) and g0'(ν) as jets of ν, for the closures.
  Jet g0(const Jet& nu) const {
    const auto g = derivatives(nu.value);
    return compose(nu, g[0], g[1], g[2]);
  }
  Jet dg0(const Jet& nu) const {
    const auto g = derivatives(nu.value);
    return compose(nu, g[1], g[2], g[3]);
  }
  // g0 and g0' of the independent variable ν as first-order jets, from one evaluation.
  std::array<Jet1, 2> g0_and_dg0(double nu) const {
    const auto g = derivatives(nu);
    return {Jet1{g[0], g[1]}, Jet1{g[1], g[2]}};
  }
};

// Carnahan & Starling (1969), eq 16: g0 = (2 − ν) / (2 (1 − ν)³), with its first three derivatives.
// The one place this formula is written; the carnahan-starling and torquato models call it.
std::array<double, 4> carnahan_starling(double nu);

using RadialDistributionRegistry = Registry<RadialDistribution>;
RadialDistributionRegistry& radial_distribution_registry();

// InputError listing the valid names when `name` is not registered.
std::unique_ptr<RadialDistribution> make_radial_distribution(std::string_view name);
std::vector<std::string> radial_distribution_names();

}  // namespace knudsen::theory
