#pragma once
// LU factorisation with partial pivoting of a band matrix, in LAPACK/SUNDIALS column storage (the
// layout of SUNBandMatrix and LAPACK's dgbtrf): element (i, j) at data[j * ld + smu + i − j], with
// smu = mu + ml stored superdiagonals (the ml extra ones receive the fill-in of row interchanges)
// and ld = smu + ml + 1. The algorithm is LINPACK's dgbfa/dgbsl, as in SUNDIALS' bandGBTRF. The
// caller owns the storage; nothing is allocated.
// Why not SUNDIALS' own SUNDlsMat_bandGBTRF/GBTRS (same algorithm, same storage)? Swapped in for
// band_factor/band_solve one for one (an experiment, not kept), whole solves took 10–15% longer
// (bench_bvp, Fig. 8 at orders 4 and 6, tol 1e-6 and 1e-9, medians of 5): it does not skip the
// zero multipliers and zero right-hand-side entries that the condensed system's block structure
// leaves in the band, and it needs an array of column pointers per call.
//
// Each step (a column of the elimination, a column of either substitution) is written once and
// called with the band's widths either as compile-time constants — for the shapes of the usual
// collocation systems, away from the matrix's edges, so that the short loops unroll — or as
// run-time values. Both do the same arithmetic in the same order: the results agree to the bit.

#include <algorithm>
#include <cmath>
#include <span>
#include <type_traits>
#include <utility>

namespace knudsen::bvp::detail {

struct BandShape {
  long size = 0, lower = 0, upper = 0;
  long stored_upper() const { return upper + lower; }
  long leading_dimension() const { return stored_upper() + lower + 1; }
  long storage() const { return size * leading_dimension(); }
};

template <long V>
using Width = std::integral_constant<long, V>;

// Column k of the elimination, `below` rows under the diagonal and `right` columns to its right
// in reach: the pivot search, the row interchange, the multipliers, the update. False when the
// pivot is zero or not finite (singular to working precision).
template <class Ld, class Smu, class Below, class Right>
inline bool eliminate_column(double* a, long* pivots, long k, Ld ld, Smu smu, Below below,
                             Right right) {
  const auto at = [&](long i, long j) -> double& { return a[j * ld + smu + i - j]; };
  long pivot = k;
  double largest = std::abs(at(k, k));
  for (long i = 1; i <= below; ++i) {
    const double v = std::abs(at(k + i, k));
    if (v > largest) {
      largest = v;
      pivot = k + i;
    }
  }
  pivots[k] = pivot;
  if (!(largest > 0.0) || !std::isfinite(largest)) return false;
  if (pivot != k) {
    for (long j = 0; j <= right; ++j) std::swap(at(k, k + j), at(pivot, k + j));
  }
  const double inverse = 1.0 / at(k, k);
  double* column_k = &at(k + 1, k);  // the multipliers, contiguous
  for (long r = 0; r < below; ++r) column_k[r] *= inverse;
  for (long j = 1; j <= right; ++j) {
    const double t = at(k, k + j);
    if (t == 0.0) continue;
    double* column_j = &at(k + 1, k + j);
    for (long r = 0; r < below; ++r) column_j[r] -= column_k[r] * t;
  }
  return true;
}

// Forward substitution through column k (L has a unit diagonal), `below` rows under it.
template <class Ld, class Smu, class Below>
inline void forward_column(const double* a, const long* pivots, double* b, long k, Ld ld, Smu smu,
                           Below below) {
  if (pivots[k] != k) std::swap(b[k], b[pivots[k]]);
  const double t = b[k];
  if (t == 0.0) return;
  const double* column = a + k * ld + smu + 1;  // (k + 1, k)
  for (long i = 0; i < below; ++i) b[k + 1 + i] -= column[i] * t;
}

// Backward substitution through column k, `above` rows over it.
template <class Ld, class Smu, class Above>
inline void backward_column(const double* a, double* b, long k, Ld ld, Smu smu, Above above) {
  b[k] /= a[k * ld + smu];
  const double t = b[k];
  if (t == 0.0) return;
  const double* column = a + k * ld + smu - above;  // (k − above, k)
  for (long i = 0; i < above; ++i) b[k - above + i] -= column[i] * t;
}

// smu + ml + 1, at compile time when both are.
template <class Lower, class Smu>
inline auto leading_dimension(Lower ml, Smu smu) {
  if constexpr (std::is_same_v<Lower, long>) {
    return smu + ml + 1;
  } else {
    return Width<Smu::value + Lower::value + 1>{};
  }
}

// The whole factorisation and solve, with compile-time widths where a step reaches them.
template <class Lower, class Smu>
inline bool band_factor_with(const BandShape& shape, double* a, long* pivots, Lower ml, Smu smu) {
  const long n = shape.size;
  const auto ld = leading_dimension(ml, smu);
  long k = 0;
  for (; k + smu < n; ++k) {  // full width: k + ml and k + smu both within the matrix
    if (!eliminate_column(a, pivots, k, ld, smu, ml, smu)) return false;
  }
  for (; k < n; ++k) {
    const long below = std::min<long>(ml, n - 1 - k), right = n - 1 - k;
    if (!eliminate_column(a, pivots, k, static_cast<long>(ld), static_cast<long>(smu), below,
                          right)) {
      return false;
    }
  }
  return true;
}

template <class Lower, class Smu>
inline void band_solve_with(const BandShape& shape, const double* a, const long* pivots, double* b,
                            Lower ml, Smu smu) {
  const long n = shape.size;
  const auto ld = leading_dimension(ml, smu);
  long k = 0;
  for (; k + ml < n; ++k) forward_column(a, pivots, b, k, ld, smu, ml);
  for (; k < n; ++k) {
    forward_column(a, pivots, b, k, static_cast<long>(ld), static_cast<long>(smu), n - 1 - k);
  }
  for (k = n - 1; k >= smu; --k) backward_column(a, b, k, ld, smu, smu);
  for (; k >= 0; --k) backward_column(a, b, k, static_cast<long>(ld), static_cast<long>(smu), k);
}

// Calls f(ml, smu) with compile-time widths for the shapes of an n-component collocation system
// with k left conditions (ml = k + n − 1, smu = ml + 2n − 1 − k) for n = 2 … 4 and 0 < k < n, and
// with run-time ones otherwise.
template <class F>
inline auto with_widths(const BandShape& shape, F&& f) {
  const long ml = shape.lower, smu = shape.stored_upper();
  if (ml == 2 && smu == 4) return f(Width<2>{}, Width<4>{});    // n = 2, k = 1
  if (ml == 3 && smu == 7) return f(Width<3>{}, Width<7>{});    // n = 3, k = 1
  if (ml == 4 && smu == 7) return f(Width<4>{}, Width<7>{});    // n = 3, k = 2
  if (ml == 4 && smu == 10) return f(Width<4>{}, Width<10>{});  // n = 4, k = 1
  if (ml == 5 && smu == 10) return f(Width<5>{}, Width<10>{});  // n = 4, k = 2: conduction
  if (ml == 6 && smu == 10) return f(Width<6>{}, Width<10>{});  // n = 4, k = 3
  return f(ml, smu);
}

// Factors in place; pivots[k] is the row interchanged with row k. False when a pivot is zero or
// not finite (singular to working precision).
inline bool band_factor(const BandShape& shape, std::span<double> a, std::span<long> pivots) {
  return with_widths(shape, [&](auto ml, auto smu) {
    return band_factor_with(shape, a.data(), pivots.data(), ml, smu);
  });
}

// Solves LU x = b in place with the factors of band_factor.
inline void band_solve(const BandShape& shape, std::span<const double> a,
                       std::span<const long> pivots, std::span<double> b) {
  with_widths(shape, [&](auto ml, auto smu) {
    band_solve_with(shape, a.data(), pivots.data(), b.data(), ml, smu);
  });
}

}  // namespace knudsen::bvp::detail
