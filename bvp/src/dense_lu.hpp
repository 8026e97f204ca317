#pragma once
// LU factorisation with partial pivoting of a small dense row-major matrix, in place: the interior
// stage blocks of one mesh interval (at most 3n × 3n). No allocation; the caller owns the storage.

#include <cmath>
#include <span>
#include <utility>

namespace knudsen::bvp::detail {

// Factors A (size × size, row-major) in place; pivots[i] is the row swapped with row i. Returns
// false when a pivot is zero or not finite (the matrix is singular to working precision).
inline bool lu_factor(std::span<double> A, int size, std::span<int> pivots) {
  for (int col = 0; col < size; ++col) {
    int pivot = col;
    double largest = std::abs(A[col * size + col]);
    for (int r = col + 1; r < size; ++r) {
      const double v = std::abs(A[r * size + col]);
      if (v > largest) {
        largest = v;
        pivot = r;
      }
    }
    if (!(largest > 0.0) || !std::isfinite(largest)) return false;
    pivots[col] = pivot;
    if (pivot != col) {
      for (int k = 0; k < size; ++k) std::swap(A[col * size + k], A[pivot * size + k]);
    }
    const double inverse = 1.0 / A[col * size + col];
    for (int r = col + 1; r < size; ++r) {
      const double factor = A[r * size + col] * inverse;
      A[r * size + col] = factor;
      if (factor == 0.0) continue;
      for (int k = col + 1; k < size; ++k) A[r * size + k] -= factor * A[col * size + k];
    }
  }
  return true;
}

// Solves LU x = b for `columns` right-hand sides stored row-major in B (size × columns), in place.
inline void lu_solve(std::span<const double> LU, int size, std::span<const int> pivots,
                     std::span<double> B, int columns) {
  for (int r = 0; r < size; ++r) {
    if (pivots[r] != r) {
      for (int c = 0; c < columns; ++c) std::swap(B[r * columns + c], B[pivots[r] * columns + c]);
    }
  }
  for (int r = 1; r < size; ++r) {  // forward: L has a unit diagonal
    for (int k = 0; k < r; ++k) {
      const double factor = LU[r * size + k];
      if (factor == 0.0) continue;
      for (int c = 0; c < columns; ++c) B[r * columns + c] -= factor * B[k * columns + c];
    }
  }
  for (int r = size - 1; r >= 0; --r) {  // backward
    for (int k = r + 1; k < size; ++k) {
      const double factor = LU[r * size + k];
      if (factor == 0.0) continue;
      for (int c = 0; c < columns; ++c) B[r * columns + c] -= factor * B[k * columns + c];
    }
    const double inverse = 1.0 / LU[r * size + r];
    for (int c = 0; c < columns; ++c) B[r * columns + c] *= inverse;
  }
}

}  // namespace knudsen::bvp::detail
