// Garzó & Dufty (1999): Navier–Stokes transport of a dense granular gas from a Chapman–Enskog
// expansion about the homogeneous cooling state, valid at any e. Its heat flux has a dn/dx term.
// Equations 8, 21 and 22 of the paper, with the reduced quantities of eqs 9–15 in garzo_dufty.hpp.
// Every coefficient was checked against the elastic limit: at e = 1, c* = ζ* = μ_k* = 0 and
// K = κ0 [(1 + 12νg0/5)²/g0 + 512ν²g0/(25π)], κ0 = (75/64)√(T/π)/d², the Enskog value (= Jenkins).

#include <array>
#include <cmath>
#include <numbers>

#include "knudsen/theory/closure.hpp"
#include "knudsen/theory/garzo_dufty.hpp"

namespace knudsen::theory {

namespace {

constexpr double pi = std::numbers::pi;
constexpr double sqrt_pi = 1.7724538509055160273;  // √π

class GarzoDufty final : public Closure {
 public:
  using Closure::Closure;
  std::string_view name() const override { return "garzo-dufty"; }

 protected:
  Reduced reduced(const Jet& nu) const override {
    const Jet g0 = radial_distribution().g0(nu);
    const Jet dg0 = radial_distribution().dg0(nu);
    const auto t = transport(nu, g0, dg0);
    return {t[0], t[1], pressure(nu, g0), t[2]};
  }

  Reduced reduced_to_first_order(double v) const override {
    const auto [g0, dg0] = radial_distribution().g0_and_dg0(v);
    const auto t = transport(Jet1::variable(v), g0, dg0);
    const Jet nu = Jet::variable(v);
    return {t[0].widened(), t[1].widened(), pressure(nu, radial_distribution().g0(nu)),
            t[2].widened()};
  }

  Reduced reduced_values(double v) const override {
    const auto g = radial_distribution().derivatives(v);
    const auto t = transport(v, g[0], g[1]);
    const Jet1 nu = Jet1::variable(v), g0{g[0], g[1]};
    return {values_only(t[0]), values_only(t[1]), pressure(nu, g0).widened(), values_only(t[2])};
  }

 private:
  static Jet values_only(double v) { return {v, NAN, NAN}; }

  // eq 21: P = 6ν/(π d³) m T [1 + 2ν(1 + e) g0] = n T p*, on jets of either order
  template <class S>
  S pressure(const S& nu, const S& g0) const {
    return (6.0 / pi) * nu * garzo_dufty::p_star(restitution(), nu, g0);
  }

  // K, M and γ (reduced) on doubles or jets of either order.
  template <class S>
  std::array<S, 3> transport(const S& nu, const S& g0, const S& dg0) const {
    using namespace garzo_dufty;
    const double e = restitution();
    const double c = c_star(e);
    const S n = (6.0 / pi) * nu;                                    // n d³
    const S collisional = 1.0 + (6.0 / 5.0) * (1.0 + e) * nu * g0;  // 1 + (6/5)ν g0 (1 + e)
    const S kappa_k = kappa_k_star(e, nu, g0);                      // eq 9, in K and in μ_k*
    // eq 8, dT/dx term: K = (75/64) m/(d²√π) √T [κ_k* (1 + (6/5)ν g0(1+e))
    //                                            + (256ν²/(25π)) g0 (1+e)(1 + (7/32)c*)]
    const S conductivity = (75.0 / (64.0 * sqrt_pi)) *
                           (kappa_k * collisional + (256.0 / (25.0 * pi)) * (1.0 + e) *
                                                        (1.0 + 7.0 / 32.0 * c) * nu * nu * g0);
    // eq 8, dn/dx term: M = (25/128) m d √π T^{3/2}/ν [μ_k* (1 + (6/5)ν g0(1+e))]
    const S dn_coefficient =
        (25.0 * sqrt_pi / 128.0) * mu_k_star(e, nu, g0, dg0, kappa_k) * collisional / nu;
    // eq 22: γ = 12ν g0/(d√π) (1 − e²)(1 + (3/32)c*) m n T^{3/2}
    const S dissipation = (12.0 / sqrt_pi) * (1.0 - e * e) * (1.0 + 3.0 / 32.0 * c) * nu * g0 * n;
    return {conductivity, dn_coefficient, dissipation};
  }
};

const bool registered = closure_registry().add(
    "garzo-dufty", [](const ClosureSettings& s) { return std::make_unique<GarzoDufty>(s); });

}  // namespace

}  // namespace knudsen::theory
