#pragma once
// What Newton's method sees: F(u) = 0 for u ∈ ℝᴺ, and a linear solver for its Jacobian. The
// collocation equations are one such system, with a solver that exploits their structure
// (collocation.hpp: interior stages condensed interval by interval, then a band LU); Newton's
// machinery (newton.hpp) knows nothing of meshes or bands.

#include <span>

namespace knudsen::bvp {

class NonlinearSystem {
 public:
  virtual ~NonlinearSystem() = default;
  virtual int size() const = 0;
  // F(u); false when F cannot be evaluated at u (Newton then shortens its step).
  virtual bool residual(std::span<const double> u, std::span<double> F) = 0;
  // Linearises at u and factors J(u); false when J cannot be evaluated or is singular.
  virtual bool factor(std::span<const double> u) = 0;
  // x = J⁻¹ b with the last factorisation (b and x may not overlap).
  virtual void solve(std::span<const double> b, std::span<double> x) = 0;
  // Row weights for the residual norm (units of F → dimensionless), at u.
  virtual void residual_weights(std::span<const double> u, std::span<double> weights) = 0;
};

}  // namespace knudsen::bvp
