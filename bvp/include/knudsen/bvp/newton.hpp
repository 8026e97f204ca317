#pragma once
// Newton's method for F(u) = 0, with the linear solver the system brings (nonlinear_system.hpp; for
// the collocation equations a stage condensation and a band LU: no dense solve of the whole
// system).
//
// First SUNDIALS KINSOL with its residual-based line search, one fresh Jacobian per step. Its
// answer is accepted only after one more (simplified) Newton correction, with KINSOL's last
// factorisation, is below the tolerance: the error-based test that decides convergence everywhere
// here. When KINSOL fails or that test does, an affine-covariant error-based damped Newton
// (Deuflhard's NLEQ-ERR) takes over: the damping factor is predicted from the last step,
// corrected by a simplified Newton step, and a step is accepted only when the simplified
// correction shrinks (‖Δx̄‖ < (1 − λ/4) ‖Δx‖) — a test that, unlike a residual line search, is not
// fooled by badly scaled rows. A residual that cannot be evaluated (outside the problem's domain)
// shortens the step.

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "knudsen/bvp/nonlinear_system.hpp"

namespace knudsen::bvp {

struct NewtonOptions {
  // Converged when the next Newton correction Δu satisfies max_i |Δu_i| / (1 + |u_i|) ≤ tolerance
  // (the iterate's error is then about that correction).
  double tolerance = 1e-10;
  // When full Newton steps stop contracting (round-off level) with a correction at most this, the
  // iterate is accepted as converged; 0 never.
  double stagnation_tolerance = 0.0;
  int max_iterations = 40;
  // KINSOL's own budget, when smaller (0: max_iterations). Where KINSOL has not converged after
  // a few steps it is creeping along a residual line search, and the error-based damped Newton,
  // which takes over from KINSOL's iterate, gets there in fewer (conduction_solve.cpp's first
  // tries from the elastic profile).
  int kinsol_max_iterations = 0;
  bool use_kinsol = true;
  double min_damping = 1e-6;  // the damped Newton gives up when λ falls below this
};

struct NewtonReport {
  bool converged = false;
  int iterations = 0;       // Newton steps, KINSOL's and the damped Newton's
  int jacobians = 0;        // Jacobians assembled and factored
  double correction = 0.0;  // weighted max-norm of the last correction
  std::string method;       // which method converged: "kinsol" or "damped newton"
  std::string failure;      // why not, when not converged
};

class Newton {
 public:
  Newton();
  ~Newton();
  Newton(const Newton&) = delete;
  Newton& operator=(const Newton&) = delete;

  // Iterates u in place. On failure u is left at the initial guess.
  NewtonReport solve(NonlinearSystem& system, std::vector<double>& u, const NewtonOptions& options);

  // Solves J(u) x = rhs in place with a fresh factorisation of J(u). False when J cannot be
  // evaluated or is singular.
  bool solve_linear(NonlinearSystem& system, std::span<const double> u, std::span<double> rhs);

 private:
  struct Impl;  // a KINSOL instance for systems of one size
  struct Pool;  // instances kept for reuse (newton.cpp)
  static Pool& pool();
  Impl& instance(int size);
  std::unique_ptr<Impl> impl_;
};

}  // namespace knudsen::bvp
