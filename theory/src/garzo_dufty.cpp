// Garzó & Dufty (1999): Navier–Stokes transport of a dense granular gas from a Chapman–Enskog
// expansion about the homogeneous cooling state, valid at any e. Its heat flux has a dn/dx term.
// Equations 8, 21 and 22 of the paper, with the reduced quantities of eqs 9–15 in garzo_dufty.hpp.
// Every coefficient was checked against the elastic limit: at e = 1, c* = ζ* = μ_k* = 0 and
// K = κ0 [(1 + 12νg0/5)²/g0 + 512ν²g0/(25π)], κ0 = (75/64)√(T/π)/d², the Enskog value (= Jenkins).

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
    using namespace garzo_dufty;
    const Jet g0 = radial_distribution().g0(nu);
    const Jet dg0 = radial_distribution().dg0(nu);
    const double e = restitution();
    const double c = c_star(e);
    const Jet n = (6.0 / pi) * nu;                                    // n d³
    const Jet collisional = 1.0 + (6.0 / 5.0) * (1.0 + e) * nu * g0;  // 1 + (6/5)ν g0 (1 + e)
    Reduced r;
    // eq 8, dT/dx term: K = (75/64) m/(d²√π) √T [κ_k* (1 + (6/5)ν g0(1+e))
    //                                            + (256ν²/(25π)) g0 (1+e)(1 + (7/32)c*)]
    r.conductivity = (75.0 / (64.0 * sqrt_pi)) *
                     (kappa_k_star(e, nu, g0) * collisional +
                      (256.0 / (25.0 * pi)) * (1.0 + e) * (1.0 + 7.0 / 32.0 * c) * nu * nu * g0);
    // eq 8, dn/dx term: M = (25/128) m d √π T^{3/2}/ν [μ_k* (1 + (6/5)ν g0(1+e))]
    r.dn_coefficient = (25.0 * sqrt_pi / 128.0) * mu_k_star(e, nu, g0, dg0) * collisional / nu;
    // eq 21: P = 6ν/(π d³) m T [1 + 2ν(1 + e) g0] = n T p*
    r.pressure = n * p_star(e, nu, g0);
    // eq 22: γ = 12ν g0/(d√π) (1 − e²)(1 + (3/32)c*) m n T^{3/2}
    r.dissipation = (12.0 / sqrt_pi) * (1.0 - e * e) * (1.0 + 3.0 / 32.0 * c) * nu * g0 * n;
    return r;
  }
};

const bool registered = closure_registry().add(
    "garzo-dufty", [](const ClosureSettings& s) { return std::make_unique<GarzoDufty>(s); });

}  // namespace

}  // namespace knudsen::theory
