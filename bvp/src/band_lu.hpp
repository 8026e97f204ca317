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

#include <algorithm>
#include <cmath>
#include <span>
#include <utility>

namespace knudsen::bvp::detail {

struct BandShape {
  long size = 0, lower = 0, upper = 0;
  long stored_upper() const { return upper + lower; }
  long leading_dimension() const { return stored_upper() + lower + 1; }
  long storage() const { return size * leading_dimension(); }
};

// Factors in place; pivots[k] is the row interchanged with row k. False when a pivot is zero or
// not finite (singular to working precision).
inline bool band_factor(const BandShape& shape, std::span<double> a, std::span<long> pivots) {
  const long n = shape.size, ml = shape.lower, smu = shape.stored_upper();
  const long ld = shape.leading_dimension();
  const auto at = [&](long i, long j) -> double& { return a[j * ld + smu + i - j]; };
  for (long k = 0; k < n; ++k) {
    const long last_row = std::min(k + ml, n - 1);
    long pivot = k;
    double largest = std::abs(at(k, k));
    for (long i = k + 1; i <= last_row; ++i) {
      const double v = std::abs(at(i, k));
      if (v > largest) {
        largest = v;
        pivot = i;
      }
    }
    pivots[k] = pivot;
    if (!(largest > 0.0) || !std::isfinite(largest)) return false;
    const long last_column = std::min(k + smu, n - 1);
    if (pivot != k) {
      for (long j = k; j <= last_column; ++j) std::swap(at(k, j), at(pivot, j));
    }
    const double inverse = 1.0 / at(k, k);
    double* column_k = &at(k + 1, k);  // the multipliers, contiguous
    const long below = last_row - k;
    for (long r = 0; r < below; ++r) column_k[r] *= inverse;
    for (long j = k + 1; j <= last_column; ++j) {
      const double t = at(k, j);
      if (t == 0.0) continue;
      double* column_j = &at(k + 1, j);
      for (long r = 0; r < below; ++r) column_j[r] -= column_k[r] * t;
    }
  }
  return true;
}

// Solves LU x = b in place with the factors of band_factor.
inline void band_solve(const BandShape& shape, std::span<const double> a,
                       std::span<const long> pivots, std::span<double> b) {
  const long n = shape.size, ml = shape.lower, smu = shape.stored_upper();
  const long ld = shape.leading_dimension();
  const auto at = [&](long i, long j) { return a[j * ld + smu + i - j]; };
  for (long k = 0; k < n; ++k) {  // forward: L has a unit diagonal
    if (pivots[k] != k) std::swap(b[k], b[pivots[k]]);
    const double t = b[k];
    if (t == 0.0) continue;
    const long last_row = std::min(k + ml, n - 1);
    for (long i = k + 1; i <= last_row; ++i) b[i] -= at(i, k) * t;
  }
  for (long k = n - 1; k >= 0; --k) {  // backward
    b[k] /= at(k, k);
    const double t = b[k];
    if (t == 0.0) continue;
    for (long i = std::max(0L, k - smu); i < k; ++i) b[i] -= at(i, k) * t;
  }
}

}  // namespace knudsen::bvp::detail
