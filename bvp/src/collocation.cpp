#include "knudsen/bvp/collocation.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <fmt/format.h>

#include "dense_lu.hpp"
#include "knudsen/common/error.hpp"

namespace knudsen::bvp {

namespace {

bool all_finite(std::span<const double> v) {
  for (double x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

// Inner Newton iteration on the stage equations: converged when the scaled stage residual is at
// round-off level, or when the last correction was so small that the next would be below it; when
// its quadratic convergence stalls above round-off (slopes with rounding noise, as a closure next
// to a pole), accepted at the noise tolerance, and the outer Newton judges the consequence.
constexpr double stage_residual_tolerance = 1e-13;
constexpr double stage_correction_tolerance = 1e-10;
constexpr double stage_noise_tolerance = 1e-6;
constexpr int max_stage_iterations = 12;

// The Jacobian of the interior stage equations, M = I − h (Ã_interior ⊗ J), J the slopes'
// Jacobians at the interior stages (row-major, (s − 2)n square).
void stage_matrix(const Scheme& scheme, int n, double h, const double* JZ, std::span<double> M) {
  const int m = scheme.interior_stages(), size = m * n;
  for (int kk = 0; kk < m; ++kk) {
    for (int ll = 0; ll < m; ++ll) {
      const double coefficient = -h * scheme.a_tilde(kk + 1, ll + 1);
      for (int p = 0; p < n; ++p) {
        for (int q = 0; q < n; ++q) {
          M[(kk * n + p) * size + ll * n + q] =
              coefficient * JZ[(ll * n + p) * n + q] + (kk == ll && p == q ? 1.0 : 0.0);
        }
      }
    }
  }
}

}  // namespace

Collocation::Collocation(const Problem& problem, const Scheme& scheme, std::vector<double> mesh)
    : problem_(&problem),
      scheme_(&scheme),
      mesh_(std::move(mesh)),
      n_(problem.components()),
      k_(problem.left_conditions()),
      s_(scheme.stages()),
      m_(scheme.interior_stages()),
      N_(static_cast<int>(mesh_.size()) - 1) {
  if (N_ < 1) throw InputError("a mesh needs at least two nodes");
  for (int i = 0; i < N_; ++i) {
    if (!(mesh_[i + 1] > mesh_[i])) {
      throw InputError(fmt::format("mesh nodes must increase strictly (node {}: {} after {})",
                                   i + 1, mesh_[i + 1], mesh_[i]));
    }
  }
  node_f_.resize((N_ + 1) * n_);
  node_J_.resize((N_ + 1) * n_ * n_);
  stage_y_.resize(N_ * m_ * n_);
  stage_f_.resize(N_ * m_ * n_);
  stage_J_.resize(N_ * m_ * n_ * n_);
  sensitivity_.resize(std::size_t(N_) * m_ * n_ * 2 * n_);
  const int block = m_ * n_;
  work_matrix_.resize(std::max(1, block * block));
  work_vector_.resize(std::max(1, block));
  work_rhs_.resize(std::max(1, block * 2 * n_));
  work_pivots_.resize(std::max(1, block));
}

bool Collocation::same_as_last(std::span<const double> u) const {
  return last_valid_ && std::memcmp(u.data(), last_u_.data(), u.size() * sizeof(double)) == 0;
}

bool Collocation::evaluate_nodes(std::span<const double> u) {
  for (int i = 0; i <= N_; ++i) {
    std::span<double> f(node_f_.data() + i * n_, n_);
    problem_->rhs_jacobian(mesh_[i], u.subspan(i * n_, n_), f,
                           std::span<double>(node_J_.data() + i * n_ * n_, n_ * n_));
    if (!all_finite(f)) return false;
  }
  return true;
}

void Collocation::predict_stages(int i, std::span<const double> u, Predictor predictor) {
  const int n = n_;
  const double* ya = u.data() + i * n;
  const double* yb = ya + n;
  double* Z = stage_y_.data() + std::size_t(i) * m_ * n;
  switch (predictor) {
    case Predictor::sensitivity: {  // first order in the change of the nodal values
      const double* S = sensitivity_.data() + std::size_t(i) * m_ * n * 2 * n;
      const double* Z0 = sensitivity_stages_.data() + std::size_t(i) * m_ * n;
      const double* ya0 = sensitivity_u_.data() + i * n;
      const double* yb0 = ya0 + n;
      for (int r = 0; r < m_ * n; ++r) {
        double z = Z0[r];
        for (int q = 0; q < n; ++q) {
          z += S[r * 2 * n + q] * (ya[q] - ya0[q]) + S[r * 2 * n + n + q] * (yb[q] - yb0[q]);
        }
        Z[r] = z;
      }
      return;
    }
    case Predictor::previous:  // the stage values of the last evaluation (or of sample())
      return;
    case Predictor::hermite: {  // cubic Hermite interpolation of the nodal values and slopes
      const double h = mesh_[i + 1] - mesh_[i];
      const double* fa = node_f_.data() + i * n;
      const double* fb = fa + n;
      for (int kk = 0; kk < m_; ++kk) {
        const double t = scheme_->c(kk + 1);
        const double h00 = (1 + 2 * t) * (1 - t) * (1 - t), h10 = t * (1 - t) * (1 - t);
        const double h01 = t * t * (3 - 2 * t), h11 = t * t * (t - 1);
        for (int c = 0; c < n; ++c) {
          Z[kk * n + c] = h00 * ya[c] + h01 * yb[c] + h * (h10 * fa[c] + h11 * fb[c]);
        }
      }
      return;
    }
    case Predictor::linear:  // straight line between the nodal values
      for (int kk = 0; kk < m_; ++kk) {
        const double t = scheme_->c(kk + 1);
        for (int c = 0; c < n; ++c) Z[kk * n + c] = (1 - t) * ya[c] + t * yb[c];
      }
      return;
  }
}

bool Collocation::solve_stages(int i, std::span<const double> u) {
  const int n = n_, m = m_, s = s_;
  const double x = mesh_[i], h = mesh_[i + 1] - mesh_[i];
  const double* ya = u.data() + i * n;
  const double* yb = ya + n;
  const double* fa = node_f_.data() + i * n;
  const double* fb = fa + n;
  double* Z = stage_y_.data() + std::size_t(i) * m * n;
  double* FZ = stage_f_.data() + std::size_t(i) * m * n;
  double* JZ = stage_J_.data() + std::size_t(i) * m * n * n;

  // The part of the stage equations that does not depend on interior slopes.
  const auto fixed_part = [&](int kk, int c) {
    const int j = kk + 1;
    return (1 - scheme_->c(j)) * ya[c] + scheme_->c(j) * yb[c] +
           h * (scheme_->a_tilde(j, 0) * fa[c] + scheme_->a_tilde(j, s - 1) * fb[c]);
  };
  const auto evaluate = [&]() {
    for (int kk = 0; kk < m; ++kk) {
      std::span<double> f(FZ + kk * n, n);
      problem_->rhs_jacobian(x + scheme_->c(kk + 1) * h, std::span<const double>(Z + kk * n, n), f,
                             std::span<double>(JZ + kk * n * n, n * n));
      if (!all_finite(f)) return false;
    }
    return true;
  };

  if (scheme_->explicit_stages()) {
    for (int kk = 0; kk < m; ++kk) {
      for (int c = 0; c < n; ++c) Z[kk * n + c] = fixed_part(kk, c);
    }
    return evaluate();
  }

  const int size = m * n;
  std::span<double> M(work_matrix_.data(), size * size);
  std::span<double> G(work_vector_.data(), size);
  std::span<int> pivots(work_pivots_.data(), size);
  std::vector<double>& saved = work_stage_;
  saved.resize(size);
  // Scaled stage residual G(Z) into G; its max-norm.
  const auto stage_residual = [&]() {
    double worst = 0.0;
    for (int kk = 0; kk < m; ++kk) {
      const int j = kk + 1;
      for (int c = 0; c < n; ++c) {
        double sum = 0.0, magnitude = 0.0;
        for (int ll = 0; ll < m; ++ll) {
          const double term = scheme_->a_tilde(j, ll + 1) * FZ[ll * n + c];
          sum += term;
          magnitude += std::abs(term);
        }
        const double g = Z[kk * n + c] - fixed_part(kk, c) - h * sum;
        G[kk * n + c] = g;
        worst = std::max(worst, std::abs(g) / (1.0 + std::abs(Z[kk * n + c]) + h * magnitude));
      }
    }
    return worst;
  };
  // Newton on the stage equations from the current Z, halving a step that does not reduce the
  // stage residual (or leaves the problem's domain).
  const auto iterate = [&]() {
    if (!evaluate()) return false;
    double worst = stage_residual(), previous = INFINITY;
    for (int iteration = 0; iteration < max_stage_iterations; ++iteration) {
      if (worst <= stage_residual_tolerance) return true;
      stage_matrix(*scheme_, n, h, JZ, M);
      if (!detail::lu_factor(M, size, pivots)) return false;
      detail::lu_solve(M, size, pivots, G, 1);
      std::copy(Z, Z + size, saved.begin());
      double correction = 0.0;
      for (int r = 0; r < size; ++r) {
        correction = std::max(correction, std::abs(G[r]) / (1.0 + std::abs(Z[r])));
      }
      std::vector<double> step(G.begin(), G.end());
      bool accepted = false;
      for (double damping = 1.0; damping > 1e-3; damping *= 0.5) {
        for (int r = 0; r < size; ++r) Z[r] = saved[r] - damping * step[r];
        if (!evaluate()) continue;
        const double next = stage_residual();
        if (next < worst || (damping == 1.0 && correction <= stage_correction_tolerance)) {
          worst = next;
          accepted = true;
          break;
        }
      }
      if (!accepted) return worst <= stage_noise_tolerance;
      if (correction <= stage_correction_tolerance && iteration > 0) return true;
      // Quadratic convergence stopped above round-off: the slopes carry noise (a closure
      // evaluated near a pole in double precision). Accept at that level; the outer Newton's
      // stagnation test then decides whether the tolerance can be met.
      if (iteration > 1 && worst > 0.5 * previous && worst <= stage_noise_tolerance) return true;
      previous = worst;
    }
    return worst <= stage_noise_tolerance;
  };

  // First the cheapest good predictor, then more robust ones.
  Predictor first = sensitivity_valid_    ? Predictor::sensitivity
                    : stages_initialised_ ? Predictor::previous
                                          : Predictor::hermite;
  for (Predictor predictor : {first, Predictor::hermite, Predictor::linear}) {
    predict_stages(i, u, predictor);
    if (iterate()) return true;
    if (predictor == Predictor::linear) break;
  }
  return false;
}

bool Collocation::residual(std::span<const double> u, std::span<double> F) {
  if (same_as_last(u)) {  // Newton often asks again at the point it just evaluated
    std::copy(last_F_.begin(), last_F_.end(), F.begin());
    return true;
  }
  last_valid_ = false;
  if (!all_finite(u) || !evaluate_nodes(u)) return false;
  for (int i = 0; i < N_; ++i) {
    if (!solve_stages(i, u)) return false;
  }
  stages_initialised_ = true;
  const int n = n_, s = s_, m = m_;
  problem_->left_boundary(u.first(n), F.first(k_));
  for (int i = 0; i < N_; ++i) {
    const double h = mesh_[i + 1] - mesh_[i];
    const double* ya = u.data() + i * n;
    const double* fa = node_f_.data() + i * n;
    const double* FZ = stage_f_.data() + std::size_t(i) * m * n;
    for (int c = 0; c < n; ++c) {
      double sum = scheme_->b(0) * fa[c] + scheme_->b(s - 1) * fa[n + c];
      for (int kk = 0; kk < m; ++kk) sum += scheme_->b(kk + 1) * FZ[kk * n + c];
      F[k_ + i * n + c] = (ya[n + c] - ya[c]) / h - sum;
    }
  }
  problem_->right_boundary(u.subspan(N_ * n, n), F.subspan(k_ + N_ * n, n - k_));
  if (!all_finite(F)) return false;
  last_u_.assign(u.begin(), u.end());
  last_F_.assign(F.begin(), F.end());
  last_valid_ = true;
  return true;
}

bool Collocation::jacobian(std::span<const double> u, const BandView& J) {
  if (!same_as_last(u)) {
    std::vector<double> scratch(size());
    if (!residual(u, scratch)) return false;
  }
  const int n = n_, s = s_, m = m_, size = m * n;
  // left boundary rows
  {
    std::vector<double> dg(std::max(1, k_ * n));
    problem_->left_boundary_jacobian(u.first(n), dg);
    for (int r = 0; r < k_; ++r) {
      for (int q = 0; q < n; ++q) J(r, q) = dg[r * n + q];
    }
  }
  std::span<double> M(work_matrix_.data(), size * size);
  std::span<double> B(work_rhs_.data(), size * 2 * n);
  std::span<int> pivots(work_pivots_.data(), size);
  std::vector<double> Da(n * n), Db(n * n);
  for (int i = 0; i < N_; ++i) {
    const double h = mesh_[i + 1] - mesh_[i];
    const double* Ja = node_J_.data() + i * n * n;
    const double* Jb = Ja + n * n;
    const double* JZ = stage_J_.data() + std::size_t(i) * m * n * n;
    double* S = sensitivity_.data() + std::size_t(i) * m * n * 2 * n;
    if (m > 0) {
      // B = −∂G/∂(y_a, y_b);  S = M⁻¹ B = dZ/d(y_a, y_b)
      for (int kk = 0; kk < m; ++kk) {
        const int j = kk + 1;
        const double ca = 1 - scheme_->c(j), cb = scheme_->c(j);
        const double ta = h * scheme_->a_tilde(j, 0), tb = h * scheme_->a_tilde(j, s - 1);
        for (int p = 0; p < n; ++p) {
          for (int q = 0; q < n; ++q) {
            const double identity = p == q ? 1.0 : 0.0;
            B[(kk * n + p) * 2 * n + q] = ca * identity + ta * Ja[p * n + q];
            B[(kk * n + p) * 2 * n + n + q] = cb * identity + tb * Jb[p * n + q];
          }
        }
      }
      if (!scheme_->explicit_stages()) {
        stage_matrix(*scheme_, n, h, JZ, M);
        if (!detail::lu_factor(M, size, pivots)) return false;
        detail::lu_solve(M, size, pivots, B, 2 * n);
      }
      std::copy(B.begin(), B.end(), S);
    }
    // D_a = −I/h − b_0 J_a − Σ_k b_k J_k S_k,a ;  D_b = I/h − b_{s−1} J_b − Σ_k b_k J_k S_k,b
    for (int p = 0; p < n; ++p) {
      for (int q = 0; q < n; ++q) {
        const double identity = p == q ? 1.0 / h : 0.0;
        double da = -identity - scheme_->b(0) * Ja[p * n + q];
        double db = identity - scheme_->b(s - 1) * Jb[p * n + q];
        for (int kk = 0; kk < m; ++kk) {
          const double bk = scheme_->b(kk + 1);
          const double* Jk = JZ + kk * n * n;
          double sa = 0.0, sb = 0.0;
          for (int r = 0; r < n; ++r) {
            sa += Jk[p * n + r] * S[(kk * n + r) * 2 * n + q];
            sb += Jk[p * n + r] * S[(kk * n + r) * 2 * n + n + q];
          }
          da -= bk * sa;
          db -= bk * sb;
        }
        Da[p * n + q] = da;
        Db[p * n + q] = db;
      }
    }
    const long row0 = k_ + i * n;
    for (int p = 0; p < n; ++p) {
      for (int q = 0; q < n; ++q) {
        J(row0 + p, i * n + q) = Da[p * n + q];
        J(row0 + p, (i + 1) * n + q) = Db[p * n + q];
      }
    }
  }
  // right boundary rows
  {
    const int rows = n - k_;
    std::vector<double> dg(std::max(1, rows * n));
    problem_->right_boundary_jacobian(u.subspan(N_ * n, n), dg);
    for (int r = 0; r < rows; ++r) {
      for (int q = 0; q < n; ++q) J(k_ + N_ * n + r, N_ * n + q) = dg[r * n + q];
    }
  }
  sensitivity_u_.assign(u.begin(), u.end());
  sensitivity_stages_ = stage_y_;
  sensitivity_valid_ = m > 0;
  return true;
}

void Collocation::residual_weights(std::span<const double> u, std::span<double> weights) {
  if (!same_as_last(u)) {  // the slopes at the nodes are all it takes
    last_valid_ = false;
    if (!all_finite(u) || !evaluate_nodes(u)) {
      std::fill(weights.begin(), weights.end(), 1.0);
      return;
    }
  }
  const int n = n_;
  std::fill(weights.begin(), weights.end(), 1.0);
  for (int i = 0; i < N_; ++i) {
    for (int c = 0; c < n; ++c) {
      const double f = std::max(std::abs(node_f_[i * n + c]), std::abs(node_f_[(i + 1) * n + c]));
      weights[k_ + i * n + c] = 1.0 / (1.0 + f);
    }
  }
}

std::vector<double> Collocation::sample(
    const std::function<void(double, std::span<double>)>& guess) {
  std::vector<double> u(size());
  for (int i = 0; i <= N_; ++i) guess(mesh_[i], std::span<double>(u.data() + i * n_, n_));
  for (int i = 0; i < N_; ++i) {
    const double h = mesh_[i + 1] - mesh_[i];
    for (int kk = 0; kk < m_; ++kk) {
      guess(mesh_[i] + scheme_->c(kk + 1) * h,
            std::span<double>(stage_y_.data() + (std::size_t(i) * m_ + kk) * n_, n_));
    }
  }
  stages_initialised_ = m_ > 0;
  sensitivity_valid_ = false;
  last_valid_ = false;
  return u;
}

void Collocation::copy_stages(const Collocation& other) {
  if (other.mesh_ != mesh_ || other.s_ != s_) return;
  stage_y_ = other.stage_y_;
  stages_initialised_ = other.stages_initialised_;
  sensitivity_valid_ = false;
  last_valid_ = false;
}

Solution Collocation::solution(std::span<const double> u) {
  if (!same_as_last(u)) {
    std::vector<double> scratch(size());
    if (!residual(u, scratch)) {
      throw SolverError("the collocation equations cannot be evaluated at the final iterate");
    }
  }
  const int n = n_, s = s_, m = m_;
  std::vector<double> slopes(std::size_t(N_) * s * n);
  for (int i = 0; i < N_; ++i) {
    double* out = slopes.data() + std::size_t(i) * s * n;
    std::copy_n(node_f_.data() + i * n, n, out);
    std::copy_n(stage_f_.data() + std::size_t(i) * m * n, m * n, out + n);
    std::copy_n(node_f_.data() + (i + 1) * n, n, out + (s - 1) * n);
  }
  return Solution(*scheme_, n, mesh_, std::vector<double>(u.begin(), u.end()), std::move(slopes));
}

std::vector<double> residual_indicator(const Problem& problem, const Solution& solution) {
  const int n = solution.components(), N = solution.intervals();
  const Scheme& scheme = solution.scheme();
  const auto& t = scheme.sample_points();
  const auto& w = scheme.sample_weights();
  const auto& mesh = solution.mesh();
  std::vector<double> indicator(N), y(n), dy(n), f(n), sum(n);
  for (int i = 0; i < N; ++i) {
    const double h = mesh[i + 1] - mesh[i];
    std::fill(sum.begin(), sum.end(), 0.0);
    for (std::size_t q = 0; q < t.size(); ++q) {
      const double x = mesh[i] + t[q] * h;
      solution.evaluate(x, y);
      solution.derivative(x, dy);
      problem.rhs(x, y, f);
      for (int c = 0; c < n; ++c) {
        const double r = (dy[c] - f[c]) / (1.0 + std::abs(f[c]));
        sum[c] += w[q] * r * r;
      }
    }
    double worst = 0.0;
    for (int c = 0; c < n; ++c) worst = std::max(worst, std::sqrt(sum[c]));
    indicator[i] = std::isfinite(worst) ? worst : std::numeric_limits<double>::infinity();
  }
  return indicator;
}

}  // namespace knudsen::bvp
