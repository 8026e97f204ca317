#pragma once
// What Newton's method sees: F(u) = 0 for u ∈ ℝᴺ with a banded Jacobian. The collocation
// equations are one such system; Newton's machinery (newton.hpp) knows nothing of meshes.

#include <span>

namespace knudsen::bvp {

// A banded matrix in LAPACK/SUNDIALS column storage: element (i, j), |i − j| within the bands, at
// data[j * leading_dimension + stored_upper + i − j].
struct BandView {
  double* data = nullptr;
  long leading_dimension = 0;
  long stored_upper = 0;
  double& operator()(long row, long column) const {
    return data[column * leading_dimension + stored_upper + row - column];
  }
};

class NonlinearSystem {
 public:
  virtual ~NonlinearSystem() = default;
  virtual int size() const = 0;
  virtual int lower_bandwidth() const = 0;
  virtual int upper_bandwidth() const = 0;
  // F(u); false when F cannot be evaluated at u (Newton then shortens its step).
  virtual bool residual(std::span<const double> u, std::span<double> F) = 0;
  // ∂F/∂u into a zeroed band matrix; false when it cannot be evaluated.
  virtual bool jacobian(std::span<const double> u, const BandView& J) = 0;
  // Row weights for the residual norm (units of F → dimensionless), at u.
  virtual void residual_weights(std::span<const double> u, std::span<double> weights) = 0;
};

}  // namespace knudsen::bvp
