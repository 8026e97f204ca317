#include "knudsen/bvp/scheme.hpp"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "knudsen/common/error.hpp"

namespace knudsen::bvp {

namespace {

using Real = long double;

// Legendre P_n(ξ) and P_n'(ξ) by the three-term recurrence.
void legendre(int n, Real xi, Real& p, Real& dp) {
  Real p0 = 1, p1 = xi;
  if (n == 0) {
    p = 1;
    dp = 0;
    return;
  }
  for (int k = 2; k <= n; ++k) {
    const Real p2 = ((2 * k - 1) * xi * p1 - (k - 1) * p0) / k;
    p0 = p1;
    p1 = p2;
  }
  p = p1;
  dp = n * (p0 - xi * p1) / (1 - xi * xi);  // (1 − ξ²) P_n' = n (P_{n−1} − ξ P_n)
}

// The s Lobatto points on [0, 1]: the ends and the roots of P'_{s−1}(2t − 1).
std::vector<Real> lobatto_points(int s) {
  const int n = s - 1;
  std::vector<Real> t(s);
  t[0] = 0;
  t[s - 1] = 1;
  for (int k = 1; k < n; ++k) {
    Real xi = -std::cos(std::numbers::pi_v<Real> * k / n);
    for (int iteration = 0; iteration < 100; ++iteration) {
      Real p, dp;
      legendre(n, xi, p, dp);
      // Newton on P_n': P_n'' from Legendre's equation (1 − ξ²) P'' = 2ξ P' − n(n+1) P.
      const Real d2p = (2 * xi * dp - n * (n + 1) * p) / (1 - xi * xi);
      const Real step = dp / d2p;
      xi -= step;
      if (std::abs(step) < 1e-19L) break;
    }
    t[k] = (xi + 1) / 2;
  }
  return t;
}

// Gauss–Legendre points and weights on [0, 1].
void gauss_points(int m, std::vector<double>& t, std::vector<double>& w) {
  t.resize(m);
  w.resize(m);
  for (int k = 0; k < m; ++k) {
    Real xi = -std::cos(std::numbers::pi_v<Real> * (k + 0.75L) / (m + 0.5L));
    Real p = 0, dp = 1;
    for (int iteration = 0; iteration < 100; ++iteration) {
      legendre(m, xi, p, dp);
      const Real step = p / dp;
      xi -= step;
      if (std::abs(step) < 1e-19L) break;
    }
    legendre(m, xi, p, dp);
    t[k] = static_cast<double>((xi + 1) / 2);
    w[k] = static_cast<double>(1 / ((1 - xi * xi) * dp * dp));  // 2/((1−ξ²)P'²), halved for [0,1]
  }
}

// Solves V x = rhs in place (Gaussian elimination with partial pivoting, small and dense).
void solve_dense(std::vector<Real> V, std::vector<Real>& rhs, int n) {
  for (int col = 0; col < n; ++col) {
    int pivot = col;
    for (int r = col + 1; r < n; ++r) {
      if (std::abs(V[r * n + col]) > std::abs(V[pivot * n + col])) pivot = r;
    }
    for (int k = 0; k < n; ++k) std::swap(V[col * n + k], V[pivot * n + k]);
    std::swap(rhs[col], rhs[pivot]);
    for (int r = col + 1; r < n; ++r) {
      const Real factor = V[r * n + col] / V[col * n + col];
      for (int k = col; k < n; ++k) V[r * n + k] -= factor * V[col * n + k];
      rhs[r] -= factor * rhs[col];
    }
  }
  for (int r = n - 1; r >= 0; --r) {
    for (int k = r + 1; k < n; ++k) rhs[r] -= V[r * n + k] * rhs[k];
    rhs[r] /= V[r * n + r];
  }
}

}  // namespace

Scheme::Scheme(int stages) : stages_(stages) {
  const int s = stages;
  const std::vector<Real> t = lobatto_points(s);
  // Lagrange polynomials in monomial form: Σ_m L_jm c_k^m = δ_jk, one solve per j.
  std::vector<Real> vandermonde(s * s);
  for (int k = 0; k < s; ++k) {
    Real power = 1;
    for (int m = 0; m < s; ++m, power *= t[k]) vandermonde[k * s + m] = power;
  }
  std::vector<Real> lagrange(s * s);
  for (int j = 0; j < s; ++j) {
    std::vector<Real> rhs(s, 0);
    rhs[j] = 1;
    solve_dense(vandermonde, rhs, s);
    for (int m = 0; m < s; ++m) lagrange[j * s + m] = rhs[m];
  }
  const auto integral = [&](int j, Real upper) {  // ∫_0^upper ℓ_j
    Real sum = 0, power = upper;
    for (int m = 0; m < s; ++m, power *= upper) sum += lagrange[j * s + m] * power / (m + 1);
    return sum;
  };
  c_.resize(s);
  b_.resize(s);
  a_.resize(s * s);
  a_tilde_.resize(s * s);
  lagrange_.resize(s * s);
  for (int j = 0; j < s; ++j) {
    c_[j] = static_cast<double>(t[j]);
    b_[j] = static_cast<double>(integral(j, 1));
    for (int m = 0; m < s; ++m) lagrange_[j * s + m] = static_cast<double>(lagrange[j * s + m]);
  }
  explicit_stages_ = true;
  for (int k = 0; k < s; ++k) {
    for (int j = 0; j < s; ++j) {
      const Real akj = integral(j, t[k]);
      a_[k * s + j] = static_cast<double>(akj);
      const Real tilde = akj - t[k] * integral(j, 1);
      a_tilde_[k * s + j] = std::abs(tilde) < 1e-17L ? 0.0 : static_cast<double>(tilde);
      const bool interior = k > 0 && k < s - 1 && j > 0 && j < s - 1;
      if (interior && a_tilde_[k * s + j] != 0.0) explicit_stages_ = false;
    }
  }
  gauss_points(s + 1, sample_t_, sample_w_);
  integrated_lagrange_.resize(s * s);
  for (int j = 0; j < s; ++j) {
    for (int m = 0; m < s; ++m) {
      integrated_lagrange_[j * s + m] = static_cast<double>(lagrange[j * s + m] / (m + 1));
    }
  }
  // the bases at the sample points, computed once (in long double, as the tableau)
  sample_integrated_.resize((s + 1) * s);
  sample_basis_.resize((s + 1) * s);
  for (int q = 0; q <= s; ++q) {
    const Real tq = static_cast<Real>(sample_t_[q]);
    for (int j = 0; j < s; ++j) {
      sample_integrated_[q * s + j] = static_cast<double>(integral(j, tq));
      Real value = 0;
      for (int m = s - 1; m >= 0; --m) value = value * tq + lagrange[j * s + m];
      sample_basis_[q * s + j] = static_cast<double>(value);
    }
  }
}

const Scheme& Scheme::of_order(int order) {
  static const Scheme order4(3), order6(4), order8(5), order10(6);  // s stages: order 2s − 2
  switch (order) {
    case 4:
      return order4;
    case 6:
      return order6;
    case 8:
      return order8;
    case 10:
      return order10;
    default:
      throw InputError(
          fmt::format("order must be 4, 6, 8 or 10 (Lobatto IIIA with 3, 4, 5 or 6 stages), "
                      "got {}",
                      order));
  }
}

void Scheme::integrated_basis(double t, std::span<double> w) const {
  const int s = stages_;
  for (int j = 0; j < s; ++j) {  // t · Σ_m (L_jm / (m + 1)) t^m by Horner
    const double* C = integrated_lagrange_.data() + j * s;
    double sum = C[s - 1];
    for (int m = s - 2; m >= 0; --m) sum = sum * t + C[m];
    w[j] = sum * t;
  }
}

void Scheme::basis(double t, std::span<double> l) const {
  const int s = stages_;
  for (int j = 0; j < s; ++j) {
    double sum = 0.0;
    for (int m = s - 1; m >= 0; --m) sum = sum * t + lagrange_[j * s + m];
    l[j] = sum;
  }
}

}  // namespace knudsen::bvp
