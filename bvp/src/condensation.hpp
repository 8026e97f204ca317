#pragma once
// Static condensation of one mesh interval of the Lobatto IIIA collocation equations: the linear
// algebra that eliminates the interior stages from a Newton step (collocation.hpp). Written once
// over a size type that is either compile-time (Fixed<n, m>: the loops unroll and vectorise; the
// solver dispatches the common sizes to it) or run-time (Dynamic), so that there is one version of
// the arithmetic for both.
//
// Per interval, with h its length, J_a, J_b the slopes' Jacobians at its ends and J_k at its
// interior stages (row-major n × n), a = hÃ and block = m n:
//
//   M = I − [a_kl J_l]_{kl}                         (∂G/∂Z, block × block)
//   B = [(1 − c_k) I + a_k0 J_a | c_k I + a_k,s−1 J_b]   (−∂G/∂(y_i, y_{i+1}), block × 2n)
//   S = M⁻¹ B                                       (how the stages follow the nodal values)
//   D_a = −I/h − b_0 J_a − Σ_k b_k J_k S_k,a,   D_b = I/h − b_{s−1} J_b − Σ_k b_k J_k S_k,b
//
// factor_interval stores the LU of M (with its pivots), S and b_k J_k; condense_interval turns
// stage right-hand sides into their contribution to the interval's nodal rows; expand_interval
// recovers the stage corrections from the nodal ones.

#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

namespace knudsen::bvp::detail {

template <int N, int M>
struct Fixed {
  static constexpr int n = N, m = M;
};
struct Dynamic {
  int n, m;
};

// The scheme's coefficients as plain arrays (s ≤ 8).
struct Tableau {
  int s = 0;
  bool explicit_stages = false;
  double c[8] = {}, b[8] = {}, a_tilde[64] = {};
  double at(int k, int j) const { return a_tilde[k * s + j]; }
};

// Scratch space of one interval: for compile-time sizes the augmented matrix lives in this object
// (on the caller's stack); otherwise on the heap.
template <class Size>
struct Scratch;
template <int N, int M>
struct Scratch<Fixed<N, M>> {
  explicit Scratch(Fixed<N, M>) {}
  double augmented[M * N * (M * N + 2 * N)];  // [M | B], row-major
};
template <>
struct Scratch<Dynamic> {
  explicit Scratch(Dynamic size)
      : storage(static_cast<std::size_t>(size.m * size.n) * (size.m * size.n + 2 * size.n)),
        augmented(storage.data()) {}
  std::vector<double> storage;
  double* augmented;
};

// A row of at most `Capacity` values: a local array for compile-time sizes (which the compiler
// keeps in registers once the fixed-length loops over it are unrolled), a vector otherwise.
template <class Size, int Capacity>
class Row {
 public:
  explicit Row(int) {}
  double* data() { return values_; }

 private:
  double values_[Capacity];
};
template <int Capacity>
class Row<Dynamic, Capacity> {
 public:
  explicit Row(int size) : values_(size) {}
  double* data() { return values_.data(); }

 private:
  std::vector<double> values_;
};
template <class Size>
constexpr int width_of = 1;  // block + 2n at compile time, for the rows above
template <int N, int M>
constexpr int width_of<Fixed<N, M>> = M* N + 2 * N;

// M's LU (block², row-major; unit lower triangle below the diagonal), pivots (block), S (block ×
// 2n), bJ (m × n × n) and D_a, D_b (n × n) for one interval. False if M is singular.
template <class Size>
bool factor_interval(Size size, Scratch<Size>& scratch, const Tableau& t, double h,
                     const double* __restrict Ja, const double* __restrict Jb,
                     const double* __restrict JZ, double* __restrict lu, int* __restrict pivots,
                     double* __restrict S, double* __restrict bJ, double* __restrict Da,
                     double* __restrict Db) {
  const int n = size.n, m = size.m, block = m * n, w = 2 * n, width = block + w;
  double* __restrict A = scratch.augmented;
  for (int kk = 0; kk < m; ++kk) {
    const int j = kk + 1;
    const double ca = 1 - t.c[j], cb = t.c[j];
    const double ta = h * t.at(j, 0), tb = h * t.at(j, t.s - 1);
    for (int p = 0; p < n; ++p) {
      const int r = kk * n + p;
      double* row = A + r * width;
      for (int ll = 0; ll < m; ++ll) {  // M = I − h (Ã_interior ⊗ J_Z)
        const double coefficient = t.explicit_stages ? 0.0 : -h * t.at(j, ll + 1);
        const double* Jl = JZ + ll * n * n + p * n;
        for (int q = 0; q < n; ++q) row[ll * n + q] = coefficient * Jl[q];
      }
      row[r] += 1.0;
      for (int q = 0; q < n; ++q) {  // B = −∂G/∂(y_i, y_{i+1})
        row[block + q] = ta * Ja[p * n + q];
        row[block + n + q] = tb * Jb[p * n + q];
      }
      row[block + p] += ca;
      row[block + n + p] += cb;
    }
  }
  Row<Size, width_of<Size>> copy(width);
  double* __restrict pivot_row = copy.data();
  if (t.explicit_stages) {  // for s = 3, M = I and S = B
    for (int r = 0; r < block; ++r) {
      for (int c = 0; c < w; ++c) S[r * w + c] = A[r * width + block + c];
    }
  } else {
    // Gaussian elimination with partial pivoting on [M | B], the multipliers kept in place. Each
    // update subtracts a copy of the pivot row, zero up to the pivot, over the whole row: no row
    // aliases another and the loops have a fixed length.
    for (int col = 0; col < block; ++col) {
      int pivot = col;
      double largest = std::abs(A[col * width + col]);
      for (int r = col + 1; r < block; ++r) {
        const double v = std::abs(A[r * width + col]);
        if (v > largest) {
          largest = v;
          pivot = r;
        }
      }
      if (!(largest > 0.0) || !std::isfinite(largest)) return false;
      pivots[col] = pivot;
      if (pivot != col) {
        for (int k = 0; k < width; ++k) std::swap(A[col * width + k], A[pivot * width + k]);
      }
      const double inverse = 1.0 / A[col * width + col];
      for (int k = 0; k < width; ++k) pivot_row[k] = k > col ? A[col * width + k] : 0.0;
      for (int r = col + 1; r < block; ++r) {
        double* target = A + r * width;
        const double factor = target[col] * inverse;
        for (int k = 0; k < width; ++k) target[k] -= factor * pivot_row[k];
        target[col] = factor;
      }
    }
    for (int r = block - 1; r >= 0; --r) {  // back substitution into S
      const double* Ur = A + r * width;
      for (int c = 0; c < w; ++c) pivot_row[c] = Ur[block + c];
      for (int k = r + 1; k < block; ++k) {
        const double factor = Ur[k];
        for (int c = 0; c < w; ++c) pivot_row[c] -= factor * S[k * w + c];
      }
      const double inverse = 1.0 / Ur[r];
      for (int c = 0; c < w; ++c) S[r * w + c] = pivot_row[c] * inverse;
    }
    for (int r = 0; r < block; ++r) {
      for (int c = 0; c < block; ++c) lu[r * block + c] = A[r * width + c];
    }
  }
  for (int kk = 0; kk < m; ++kk) {
    const double bk = t.b[kk + 1];
    for (int e = 0; e < n * n; ++e) bJ[kk * n * n + e] = bk * JZ[kk * n * n + e];
  }
  const double b0 = t.b[0], b1 = t.b[t.s - 1], inverse_h = 1.0 / h;
  double* __restrict P = pivot_row;  // row p of Σ_k b_k J_k S_k
  for (int p = 0; p < n; ++p) {
    for (int c = 0; c < w; ++c) P[c] = 0.0;
    for (int kk = 0; kk < m; ++kk) {
      for (int r = 0; r < n; ++r) {
        const double factor = bJ[kk * n * n + p * n + r];
        const double* Sr = S + (kk * n + r) * w;
        for (int c = 0; c < w; ++c) P[c] += factor * Sr[c];
      }
    }
    for (int q = 0; q < n; ++q) {
      Da[p * n + q] = -b0 * Ja[p * n + q] - P[q];
      Db[p * n + q] = -b1 * Jb[p * n + q] - P[n + q];
    }
    Da[p * n + p] -= inverse_h;
    Db[p * n + p] += inverse_h;
  }
  return true;
}

// The collocation equations of one interval (collocation.hpp): its nodal rows
//   F = (y_b − y_a)/h − Σ_j b_j f_j
// and its stage rows G_k = Z_k − (1 − c_k) y_a − c_k y_b − h Σ_j ã_kj f_j, from the slopes at its
// ends (fa, fb = fa + n) and at its interior stages (FZ).
template <class Size>
void interval_residual(Size size, const Tableau& t, double h, const double* __restrict ya,
                       const double* __restrict fa, const double* __restrict FZ,
                       const double* __restrict Z, double* __restrict F, double* __restrict G) {
  const int n = size.n, m = size.m, s = t.s;
  const double* yb = ya + n;
  const double* fb = fa + n;
  for (int c = 0; c < n; ++c) {
    double sum = t.b[0] * fa[c] + t.b[s - 1] * fb[c];
    for (int kk = 0; kk < m; ++kk) sum += t.b[kk + 1] * FZ[kk * n + c];
    F[c] = (yb[c] - ya[c]) / h - sum;
  }
  for (int kk = 0; kk < m; ++kk) {
    const int j = kk + 1;
    const double cj = t.c[j];
    for (int c = 0; c < n; ++c) {
      double sum = t.at(j, 0) * fa[c] + t.at(j, s - 1) * fb[c];
      for (int ll = 0; ll < m; ++ll) sum += t.at(j, ll + 1) * FZ[ll * n + c];
      G[kk * n + c] = Z[kk * n + c] - (1 - cj) * ya[c] - cj * yb[c] - h * sum;
    }
  }
}

// For stage right-hand sides g (block): w = M⁻¹ g into w, and Σ_k b_k J_k w_k added to row (n):
// the stage rows eliminated from the interval's rows of F.
template <class Size>
void condense_interval(Size size, bool explicit_stages, const double* __restrict lu,
                       const int* __restrict pivots, const double* __restrict bJ,
                       const double* __restrict g, double* __restrict w, double* __restrict row) {
  const int n = size.n, m = size.m, block = m * n;
  for (int r = 0; r < block; ++r) w[r] = g[r];
  if (!explicit_stages) {
    // The factorisation interchanged whole rows, multipliers included (as LAPACK's getrf): the
    // interchanges first, then the unit lower triangle.
    for (int r = 0; r < block; ++r) {
      if (pivots[r] != r) std::swap(w[r], w[pivots[r]]);
    }
    for (int r = 0; r < block; ++r) {
      const double v = w[r];
      for (int k = r + 1; k < block; ++k) w[k] -= lu[k * block + r] * v;
    }
    for (int r = block - 1; r >= 0; --r) {
      double v = w[r];
      for (int k = r + 1; k < block; ++k) v -= lu[r * block + k] * w[k];
      w[r] = v / lu[r * block + r];
    }
  }
  for (int p = 0; p < n; ++p) {
    double sum = 0.0;
    for (int kk = 0; kk < m; ++kk) {
      for (int r = 0; r < n; ++r) sum += bJ[kk * n * n + p * n + r] * w[kk * n + r];
    }
    row[p] += sum;
  }
}

// w += S (δy_i, δy_{i+1}): the stage corrections from the nodal ones.
template <class Size>
void expand_interval(Size size, const double* __restrict S, const double* __restrict dy,
                     double* __restrict w) {
  const int n = size.n, block = size.m * n, width = 2 * n;
  for (int r = 0; r < block; ++r) {
    double sum = 0.0;
    for (int q = 0; q < width; ++q) sum += S[r * width + q] * dy[q];
    w[r] += sum;
  }
}

// Calls f(Fixed<n, m>{}) for the common sizes (n ≤ 4 or 6 or 8 components, 1–4 interior stages)
// and f(Dynamic{n, m}) otherwise.
template <int N, class F>
bool with_stages(int m, F& f) {
  switch (m) {
    case 1:
      f(Fixed<N, 1>{});
      return true;
    case 2:
      f(Fixed<N, 2>{});
      return true;
    case 3:
      f(Fixed<N, 3>{});
      return true;
    case 4:
      f(Fixed<N, 4>{});
      return true;
    default:
      return false;
  }
}

template <class F>
void dispatch(int n, int m, F&& f) {
  bool done = false;
  switch (n) {
    case 1:
      done = with_stages<1>(m, f);
      break;
    case 2:
      done = with_stages<2>(m, f);
      break;
    case 3:
      done = with_stages<3>(m, f);
      break;
    case 4:
      done = with_stages<4>(m, f);
      break;
    case 6:
      done = with_stages<6>(m, f);
      break;
    case 8:
      done = with_stages<8>(m, f);
      break;
    default:
      break;
  }
  if (!done) f(Dynamic{n, m});
}

}  // namespace knudsen::bvp::detail
