// Jenkins (1998): the Enskog hard-sphere transport coefficients with a first-order dissipation.
// An expansion about the elastic state; its heat flux has no dn/dx term.

#include <array>
#include <cmath>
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
    const auto t = transport(nu, g0);
    return {t[0], Jet(0.0), pressure(nu, g0), t[1]};
  }

  Reduced reduced_to_first_order(double v) const override {
    const Jet1 g0 = radial_distribution().g0_and_dg0(v)[0];
    const auto t = transport(Jet1::variable(v), g0);
    const Jet nu = Jet::variable(v);
    return {t[0].widened(), Jet(0.0), pressure(nu, radial_distribution().g0(nu)), t[1].widened()};
  }

  Reduced reduced_values(double v) const override {
    const auto g = radial_distribution().derivatives(v);
    const auto t = transport(v, g[0]);
    const Jet1 nu = Jet1::variable(v), g0{g[0], g[1]};
    return {values_only(t[0]), Jet(0.0), pressure(nu, g0).widened(), values_only(t[1])};
  }

 private:
  static Jet values_only(double v) { return {v, NAN, NAN}; }

  // eq 19: P = 6ν/(π d³) m T [1 + 4ν g0], on jets of either order
  template <class S>
  static S pressure(const S& nu, const S& g0) {
    return (6.0 / pi) * nu * (1.0 + 4.0 * nu * g0);
  }

  // K and γ (reduced) on doubles or jets of either order.
  template <class S>
  std::array<S, 2> transport(const S& nu, const S& g0) const {
    const double e = restitution();
    const S n = (6.0 / pi) * nu;  // n d³
    // eq 7: K = (75/64) m/(d²√π) √T [1/g0 + (24/5)ν + (144/25)(1 + 32/(9π)) ν² g0]
    const S conductivity =
        (75.0 / (64.0 * sqrt_pi)) *
        (1.0 / g0 + (24.0 / 5.0) * nu + (144.0 / 25.0) * (1.0 + 32.0 / (9.0 * pi)) * nu * nu * g0);
    // eq 20: γ = 24ν g0/(d√π) (1 − e) m n T^{3/2}
    const S dissipation = (24.0 / sqrt_pi) * (1.0 - e) * nu * g0 * n;
    return {conductivity, dissipation};
  }
};

const bool registered = closure_registry().add(
    "jenkins", [](const ClosureSettings& s) { return std::make_unique<Jenkins>(s); });

}  // namespace

}  // namespace knudsen::theory
