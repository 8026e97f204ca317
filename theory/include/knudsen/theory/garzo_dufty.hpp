#pragma once
// The reduced quantities of Garzó & Dufty (1999), Phys. Rev. E 59, 5895 — eqs 9–15 of the paper —
// as named functions of their own, templated so that they evaluate on doubles and on jets (for the
// exact ν-derivatives). Arguments: e the coefficient of restitution, ν the solids fraction, g0 and
// dg0 = dg0/dν the radial distribution at contact and its derivative.
//
// Notation (paper → here): ς^(0)* in eq 11 is ζ*; n ∂/∂n = ν ∂/∂ν; 6ν/10 = 3ν/5; 12ν/15 = 4ν/5.

namespace knudsen::theory::garzo_dufty {

// eq 13: c* = 32 (1 − e)(1 − 2e²) / [81 − 17e + 30e²(1 − e)]. c* = 2 a₂, a₂ being the fourth
// cumulant (Sonine coefficient) of the homogeneous cooling state; it changes sign at e = 1/√2.
constexpr double c_star(double e) {
  return 32.0 * (1.0 - e) * (1.0 - 2.0 * e * e) / (81.0 - 17.0 * e + 30.0 * e * e * (1.0 - e));
}

// eq 11: ζ* = (5/12) g0 (1 − e²)(1 + (3/32) c*), the reduced cooling rate.
template <class S>
S zeta_star(double e, const S& g0) {
  return (5.0 / 12.0) * (1.0 - e * e) * (1.0 + 3.0 / 32.0 * c_star(e)) * g0;
}

// eq 10: ν_κ* = (1/3)(1 + e) g0 [1 + (33/16)(1 − e) + (19 − 3e)/1024 c*], the reduced collision
// frequency of the heat flux (GD's ν_κ* = ν_μ*).
template <class S>
S nu_kappa_star(double e, const S& g0) {
  return (1.0 / 3.0) * (1.0 + e) *
         (1.0 + 33.0 / 16.0 * (1.0 - e) + (19.0 - 3.0 * e) / 1024.0 * c_star(e)) * g0;
}

// eq 12: p* = 1 + 2ν(1 + e) g0, the reduced pressure P/(nT).
template <class S>
S p_star(double e, const S& nu, const S& g0) {
  return 1.0 + 2.0 * (1.0 + e) * nu * g0;
}

// eq 12 differentiated: dp*/dν = 2(1 + e)(g0 + ν dg0/dν).
template <class S>
S dp_star_dnu(double e, const S& nu, const S& g0, const S& dg0) {
  return 2.0 * (1.0 + e) * (g0 + nu * dg0);
}

// eq 9: κ_k* = (2/3)(ν_κ* − 2ζ*)⁻¹ [1 + (1/2)(1 + p*) c* + (3/5) ν g0 (1 + e)²
//                 × {2e − 1 + ((1 + e)/2 − 5/(3(1 + e))) c*}], the kinetic part of the
// reduced thermal conductivity.
template <class S>
S kappa_k_star(double e, const S& nu, const S& g0) {
  const double c = c_star(e);
  const S bracket = 1.0 + 0.5 * (1.0 + p_star(e, nu, g0)) * c +
                    (3.0 / 5.0) * (1.0 + e) * (1.0 + e) *
                        (2.0 * e - 1.0 + (0.5 * (1.0 + e) - 5.0 / (3.0 * (1.0 + e))) * c) * nu * g0;
  return (2.0 / 3.0) * bracket / (nu_kappa_star(e, g0) - 2.0 * zeta_star(e, g0));
}

// eqs 14–15: μ_k* = 2(2ν_κ* − 3ζ*)⁻¹ {(1 + n ∂ln g0/∂n) ζ* κ_k* + (p*/3)(1 + n ∂ln p*/∂n) c*
//                 − (4/5) ν g0 (1 + (1/2) n ∂ln g0/∂n)(1 + e)[e(1 − e) + (1/4)(4/3 + e(1 − e))
//                 c*]},
// the kinetic part of the reduced dn/dx coefficient. n ∂ln g0/∂n = ν g0′/g0 (with the 1/g0: an
// implementation that drops it inflates μ* by 20–26% at ν = 0.15) and n ∂ln p*/∂n = ν p*′/p*.
// kappa_k is κ_k* = kappa_k_star(e, nu, g0), for a caller that has it already.
template <class S>
S mu_k_star(double e, const S& nu, const S& g0, const S& dg0, const S& kappa_k) {
  const double c = c_star(e);
  const S zeta = zeta_star(e, g0);
  const S p = p_star(e, nu, g0);
  const S n_dln_g0 = nu * dg0 / g0;
  const S n_dln_p = nu * dp_star_dnu(e, nu, g0, dg0) / p;
  const S bracket = (1.0 + n_dln_g0) * zeta * kappa_k + (1.0 / 3.0) * c * p * (1.0 + n_dln_p) -
                    (4.0 / 5.0) * (1.0 + e) *
                        (e * (1.0 - e) + 0.25 * (4.0 / 3.0 + e * (1.0 - e)) * c) * nu * g0 *
                        (1.0 + 0.5 * n_dln_g0);
  return 2.0 * bracket / (2.0 * nu_kappa_star(e, g0) - 3.0 * zeta);
}
template <class S>
S mu_k_star(double e, const S& nu, const S& g0, const S& dg0) {
  return mu_k_star(e, nu, g0, dg0, kappa_k_star(e, nu, g0));
}

}  // namespace knudsen::theory::garzo_dufty
