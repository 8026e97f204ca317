// Jenkins (1998): the Enskog hard-sphere transport coefficients with a first-order dissipation.
// An expansion about the elastic state; its heat flux has no dn/dx term.

#include <numbers>

#include "knudsen/theory/closure.hpp"

namespace knudsen::theory {

namespace {

constexpr double pi = std::numbers::pi;
constexpr double sqrt_pi = 1.7724538509055160273;  // √π

class Jenkins final : public Closure {
 public:
  using Closure::Closure;
  std::string_view name() const override { return "jenkins"; }

 protected:
  Reduced reduced(const Jet& nu) const override {
    const Jet g0 = radial_distribution().g0(nu);
    const double e = restitution();
    const Jet n = (6.0 / pi) * nu;  // n d³
    Reduced r;
    // eq 7: K = (75/64) m/(d²√π) √T [1/g0 + (24/5)ν + (144/25)(1 + 32/(9π)) ν² g0]
    r.conductivity =
        (75.0 / (64.0 * sqrt_pi)) *
        (1.0 / g0 + (24.0 / 5.0) * nu + (144.0 / 25.0) * (1.0 + 32.0 / (9.0 * pi)) * nu * nu * g0);
    r.dn_coefficient = Jet(0.0);
    // eq 19: P = 6ν/(π d³) m T [1 + 4ν g0]
    r.pressure = n * (1.0 + 4.0 * nu * g0);
    // eq 20: γ = 24ν g0/(d√π) (1 − e) m n T^{3/2}
    r.dissipation = (24.0 / sqrt_pi) * (1.0 - e) * nu * g0 * n;
    return r;
  }
};

const bool registered = closure_registry().add(
    "jenkins", [](const ClosureSettings& s) { return std::make_unique<Jenkins>(s); });

}  // namespace

}  // namespace knudsen::theory
