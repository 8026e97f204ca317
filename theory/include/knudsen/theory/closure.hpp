#pragma once
// Navier–Stokes-order closures for the conduction problem of inelastic, frictionless hard spheres
// (paper Section 3). Every closure gives, at solids fraction ν and granular temperature T,
//
//   q_x = −K dT/dx − M dn/dx           heat flux (eq 7, Jenkins: M = 0; eq 8, Garzó–Dufty)
//   P(ν, T)                            pressure (eqs 19, 21)
//   γ(ν, T)                            dissipation rate of granular energy (eqs 20, 22)
//
// with their partial derivatives in ν and T, which the boundary-value solver's Jacobian needs.
// Units are the paper's: m = 1, lengths in units of L (so d = 1/(L/d)), n = 6ν/(π d³).
// Closures are selected by name at run time (make_closure); adding one means adding one file that
// registers itself (see jenkins.cpp).

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "knudsen/common/registry.hpp"
#include "knudsen/theory/jet.hpp"
#include "knudsen/theory/radial_distribution.hpp"

namespace knudsen::theory {

// A coefficient with its first partial derivatives.
struct Partials {
  double value = 0.0;
  double d_nu = 0.0;  // ∂/∂ν at constant T
  double d_T = 0.0;   // ∂/∂T at constant ν
};

// The pressure with its first and second partial derivatives (dP/dx = 0, eq 17, gives dν/dx from
// dT/dx through ∂P/∂ν and ∂P/∂T; the Jacobian of that relation needs the second derivatives).
struct PressurePartials {
  double value = 0.0;
  double d_nu = 0.0;
  double d_T = 0.0;
  double d_nu_nu = 0.0;
  double d_nu_T = 0.0;
  double d_T_T = 0.0;
};

struct Coefficients {
  Partials conductivity;      // K, the coefficient of dT/dx in −q_x
  Partials dn_coefficient;    // M, the coefficient of dn/dx in −q_x (zero for Jenkins)
  PressurePartials pressure;  // P
  Partials dissipation;       // γ
};

struct ClosureSettings {
  double restitution = 1.0;      // e, in (0, 1]
  double diameter = 1.0 / 35.0;  // d = 1/(L/d), in units of L
  std::string radial_distribution = "carnahan-starling";
};

class Closure {
 public:
  // InputError naming the parameter when e ∉ (0, 1] or d ≤ 0, or the g0 name is unknown.
  explicit Closure(const ClosureSettings& settings);
  virtual ~Closure() = default;

  virtual std::string_view name() const = 0;

  // K, M, P, γ and their partial derivatives at (ν, T). Defined for 0 < ν < g0 pole and T > 0; the
  // caller keeps iterates there (see in_range). The default implementation applies the
  // hard-sphere temperature scaling to reduced(): hard spheres have no energy scale, so the only
  // time scale is d/√T and K ∝ √T, M ∝ T^{3/2}, P ∝ T, γ ∝ T^{3/2} at fixed ν. A closure with
  // another temperature dependence (e.g. a velocity-dependent restitution) overrides this.
  virtual Coefficients evaluate(double nu, double T) const;
  // The values of K, M, P and γ and P's first partial derivatives (what a right-hand side needs:
  // dν/dx = −(P_T/P_ν) dT/dx), at less cost; the other derivatives are NaN.
  virtual Coefficients values(double nu, double T) const;

  // q_x = −K dT/dx − M dn/dx with n = 6ν/(π d³) (eqs 7, 8).
  double heat_flux(double nu, double T, double dnu_dx, double dT_dx) const;

  double number_density(double nu) const;  // n = 6ν/(π d³)
  double restitution() const { return restitution_; }
  double diameter() const { return diameter_; }
  const RadialDistribution& radial_distribution() const { return *g0_; }
  // Whether the closure is defined at ν: 0 < ν < the pole of g0.
  bool defined_at(double nu) const { return nu > 0.0 && nu < g0_->pole(); }

 protected:
  // The ν-dependence of K, M, P and γ at T = 1 and d = 1 (m = 1), as jets in ν:
  //   K = √T/d² · k(ν),  M = d T^{3/2} · μ(ν),  P = T/d³ · p(ν),  γ = T^{3/2}/d⁴ · Γ(ν).
  struct Reduced {
    Jet conductivity;
    Jet dn_coefficient;
    Jet pressure;
    Jet dissipation;
  };
  virtual Reduced reduced(const Jet& nu) const = 0;
  // What evaluate() uses: the same at the independent variable ν, but only K, M and γ's first
  // ν-derivatives need be computed (their second ones may be NaN): evaluate() returns no more, and
  // only the pressure's second derivatives enter a Jacobian. The default is reduced(); a closure
  // overrides it where first-order jets are cheaper.
  virtual Reduced reduced_to_first_order(double nu) const { return reduced(Jet::variable(nu)); }
  // What values() uses: K, M and γ need only their values, P its first ν-derivative (the rest may
  // be NaN). The default is reduced_to_first_order().
  virtual Reduced reduced_values(double nu) const { return reduced_to_first_order(nu); }

 private:
  // The hard-sphere temperature scaling applied to reduced coefficients.
  static Coefficients scaled(const Reduced& r, double d, double T);

  double restitution_;
  double diameter_;
  std::shared_ptr<const RadialDistribution> g0_;
};

using ClosureRegistry = Registry<Closure, const ClosureSettings&>;
ClosureRegistry& closure_registry();

// make_closure("garzo-dufty", {.restitution = 0.9, .diameter = 1.0 / 35}); an unknown name is an
// InputError that lists the valid ones.
std::unique_ptr<Closure> make_closure(std::string_view theory, const ClosureSettings& settings);
std::vector<std::string> closure_names();

}  // namespace knudsen::theory
