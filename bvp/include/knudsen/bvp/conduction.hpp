#pragma once
// The conduction problem of paper Section 3.2: inelastic hard spheres at rest between a cold wall
// (x = 0, T = T_C = 1) and a hot wall (x = L = 1, T = T_H), periodic in y and z, no gravity.
//
//   q = −K dT/dx − M dn/dx   (eq 7 Jenkins, eq 8 Garzó–Dufty; n = 6ν/(π d³))
//   dP/dx = 0                 (eq 17)
//   dq/dx = −γ                (eq 18)
//   dν̄_cum/dx = ν             (eq 24, L = 1)
//   T(0) = 1, T(1) = T_H/T_C, ν̄_cum(0) = 0, ν̄_cum(1) = ν̄   (eqs 25–28)
//
// Eq 17 gives dν/dx = −(P_T/P_ν) dT/dx, so the dn/dx term of eq 8 is carried into an effective
// conductivity, q = −K_eff dT/dx with K_eff = K − M (dn/dν) P_T/P_ν. The solver's variables are
//
//   θ = ln T   (a temperature ratio of 100 is a span of 4.6; T stays positive)
//   z with ν = ν_pole σ(z), σ the logistic function and ν_pole the pole of g0 (1 for
//     Carnahan–Starling, 0.64 for the dense branches): ν stays inside (0, ν_pole) for every
//     iterate, ≈ ln ν when dilute and ≈ −ln(1 − ν/ν_pole) when dense;
//   q and ν̄_cum as they are;
//
// so that the closure is defined at every Newton iterate. The Jacobian is exact (the closures
// carry exact partial derivatives).

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "knudsen/bvp/continuation.hpp"
#include "knudsen/bvp/problem.hpp"
#include "knudsen/bvp/solution.hpp"
#include "knudsen/bvp/solver.hpp"
#include "knudsen/theory/closure.hpp"

namespace knudsen::conduction {

struct Parameters {
  std::string theory = "jenkins";
  double nu_bar = 0.1;             // ν̄, the mean solids fraction (eq 23)
  double restitution = 1.0;        // e
  double temperature_ratio = 1.0;  // T_H / T_C
  double L_over_d = 35.0;
  std::string radial_distribution = "carnahan-starling";
};

// InputError naming the parameter: ν̄ outside (0, 0.64), e outside (0, 1], T_H/T_C ≤ 0,
// L/d ≤ 1, an unknown theory or g0.
void validate(const Parameters& parameters);

// "theory jenkins, nu-bar 0.1, e 0.9, ratio 2, L/d 35, g0 carnahan-starling"
std::string describe(const Parameters& parameters);

enum Variable : int { log_temperature = 0, packing = 1, heat_flux = 2, cumulative = 3 };

class ConductionProblem final : public bvp::Problem {
 public:
  explicit ConductionProblem(const Parameters& parameters);

  int components() const override { return 4; }
  double left_end() const override { return 0.0; }
  double right_end() const override { return 1.0; }
  int left_conditions() const override { return 2; }  // T(0), ν̄_cum(0)
  void rhs(double x, std::span<const double> y, std::span<double> f) const override;
  void rhs_jacobian(double x, std::span<const double> y, std::span<double> f,
                    std::span<double> dfdy) const override;
  void left_boundary(std::span<const double> ya, std::span<double> g) const override;
  void right_boundary(std::span<const double> yb, std::span<double> g) const override;
  void left_boundary_jacobian(std::span<const double> ya, std::span<double> dg) const override;
  void right_boundary_jacobian(std::span<const double> yb, std::span<double> dg) const override;

  const theory::Closure& closure() const { return *closure_; }
  const Parameters& parameters() const { return parameters_; }
  double pole() const { return pole_; }

  // The variable transforms and their inverses.
  double packing_fraction(double z) const;   // ν(z) = ν_pole σ(z)
  double packing_variable(double nu) const;  // z(ν)
  // The solver's variables at a physical state (T, ν, q, ν̄_cum), and back.
  std::array<double, 4> variables(double T, double nu, double q, double nu_cum) const;

 private:
  template <bool with_jacobian>
  void evaluate(std::span<const double> y, std::span<double> f, std::span<double> dfdy) const;

  Parameters parameters_;
  std::unique_ptr<theory::Closure> closure_;
  double pole_;
  double dn_dnu_;  // n = dn_dnu ν
  double log_ratio_;
};

// A physical state on the profile.
struct State {
  double x, T, nu, q, nu_cum;
};

// What the checks found in a solution (computed independently of the collocation equations, by
// 5-point Gauss quadrature of the interpolant on every mesh interval).
struct Checks {
  double mass_defect = 0.0;  // ∫ν dx − ν̄ (eq 23; L = 1)
  double energy_defect = 0.0;  // (∫γ dx − (q(0) − q(1))) / max(|q(0)|, |q(1)|, ∫γ dx)  (eq 18)
  double max_nu = 0.0;         // largest ν on the profile, and where
  double x_max_nu = 0.0;
  double min_T = 0.0;  // smallest T on the profile, and where
  double x_min_T = 0.0;
  // Where ν exceeds random close packing (0.64), [from, to], if anywhere.
  std::optional<std::pair<double, double>> beyond_close_packing;
};

struct Result {
  Parameters parameters;
  bvp::Solution solution;
  Checks checks;
  std::vector<std::string> warnings;  // e.g. ν beyond random close packing with Carnahan–Starling
  std::string strategy;               // how it was solved: direct, from a neighbour, continuation
};

// State at x from a solution of this problem.
State state_at(const ConductionProblem& problem, const bvp::Solution& solution, double x);
// The profile at the solution's mesh nodes, or at `points` uniform points from 0 to 1.
std::vector<State> profile(const Result& result, int points = 0);

// Solves the problem. With a neighbour (a solution at nearby parameters) it starts from it and,
// failing that, continues from it; without one it tries Newton from the elastic dilute profile
// (T^{3/2} linear, ν ∝ 1/T) and, failing that, continues from the exact uniform elastic state (e =
// 1, T_H/T_C = 1: T = 1, ν = ν̄, q = 0) in λ ∈ [0, 1]: 1 − e² and ln(T_H/T_C) grow linearly in λ.
// Throws SolverError naming the last parameters reached when it cannot; never returns an
// unconverged profile.
Result solve(const Parameters& parameters, const bvp::SolverOptions& options,
             const Result* neighbour = nullptr);

// The checks and warnings of a solution (solve() fills them in).
Checks check(const ConductionProblem& problem, const bvp::Solution& solution);

}  // namespace knudsen::conduction
