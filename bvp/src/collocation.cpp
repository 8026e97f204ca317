#include "knudsen/bvp/collocation.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include <fmt/format.h>

#include "band_lu.hpp"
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

// The condensed nodal system: left conditions first and right ones last make it banded.
detail::BandShape band_shape(int n, int k, int N) {
  return {static_cast<long>(n) * (N + 1), k + n - 1, 2 * n - 1 - k};
}

// The Jacobian of the interior stage equations, M = I − h (Ã_interior ⊗ J), J the slopes'
// Jacobians at the interior stages (row-major, (s − 2)n square).
void stage_matrix(const Scheme& scheme, int n, double h, const double* JZ, double* M) {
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
  const std::size_t N = N_, n = n_, block = std::size_t(m_) * n_;
  node_f_.resize((N + 1) * n);
  node_J_.resize((N + 1) * n * n);
  stage_f_.resize(N * block);
  stage_J_.resize(N * block * n);
  factor_stage_J_.resize(stage_J_.size());
  stage_lu_.resize(N * block * block);
  stage_pivots_.resize(N * block);
  sensitivity_.resize(N * block * 2 * n);
  band_.resize(band_shape(n_, k_, N_).storage());
  band_pivots_.resize((N + 1) * n);
  boundary_jacobian_.resize(std::max(1, std::max(k_, n_ - k_) * n_));
  work_.resize(size());
}

bool Collocation::same_as_last(std::span<const double> u) const {
  return last_valid_ && std::memcmp(u.data(), last_u_.data(), u.size() * sizeof(double)) == 0;
}

bool Collocation::evaluate(std::span<const double> u) {
  const int n = n_;
  for (int i = 0; i <= N_; ++i) {
    std::span<double> f(node_f_.data() + i * n, n);
    problem_->rhs_jacobian(mesh_[i], u.subspan(i * n, n), f,
                           std::span<double>(node_J_.data() + i * n * n, n * n));
    if (!all_finite(f)) return false;
  }
  const double* Z = u.data() + nodal_size();
  for (int i = 0; i < N_; ++i) {
    const double h = mesh_[i + 1] - mesh_[i];
    for (int kk = 0; kk < m_; ++kk) {
      const std::size_t at = std::size_t(i) * m_ + kk;
      std::span<double> f(stage_f_.data() + at * n, n);
      problem_->rhs_jacobian(mesh_[i] + scheme_->c(kk + 1) * h,
                             std::span<const double>(Z + at * n, n), f,
                             std::span<double>(stage_J_.data() + at * n * n, n * n));
      if (!all_finite(f)) return false;
    }
  }
  return true;
}

bool Collocation::residual(std::span<const double> u, std::span<double> F) {
  if (same_as_last(u)) {  // Newton often asks again at the point it just evaluated
    std::copy(last_F_.begin(), last_F_.end(), F.begin());
    return true;
  }
  last_valid_ = false;
  if (!all_finite(u) || !evaluate(u)) return false;
  const int n = n_, s = s_, m = m_;
  problem_->left_boundary(u.first(n), F.first(k_));
  const double* Z = u.data() + nodal_size();
  double* G = F.data() + nodal_size();
  for (int i = 0; i < N_; ++i) {
    const double h = mesh_[i + 1] - mesh_[i];
    const double* ya = u.data() + i * n;
    const double* yb = ya + n;
    const double* fa = node_f_.data() + i * n;
    const double* fb = fa + n;
    const double* FZ = stage_f_.data() + std::size_t(i) * m * n;
    for (int c = 0; c < n; ++c) {
      double sum = scheme_->b(0) * fa[c] + scheme_->b(s - 1) * fb[c];
      for (int kk = 0; kk < m; ++kk) sum += scheme_->b(kk + 1) * FZ[kk * n + c];
      F[k_ + i * n + c] = (yb[c] - ya[c]) / h - sum;
    }
    const double* Zi = Z + std::size_t(i) * m * n;
    double* Gi = G + std::size_t(i) * m * n;
    for (int kk = 0; kk < m; ++kk) {
      const int j = kk + 1;
      const double cj = scheme_->c(j);
      for (int c = 0; c < n; ++c) {
        double sum = scheme_->a_tilde(j, 0) * fa[c] + scheme_->a_tilde(j, s - 1) * fb[c];
        for (int ll = 0; ll < m; ++ll) sum += scheme_->a_tilde(j, ll + 1) * FZ[ll * n + c];
        Gi[kk * n + c] = Zi[kk * n + c] - (1 - cj) * ya[c] - cj * yb[c] - h * sum;
      }
    }
  }
  problem_->right_boundary(u.subspan(N_ * n, n), F.subspan(k_ + N_ * n, n - k_));
  if (!all_finite(F)) return false;
  last_u_.assign(u.begin(), u.end());
  last_F_.assign(F.begin(), F.end());
  last_valid_ = true;
  return true;
}

bool Collocation::factor(std::span<const double> u) {
  if (!same_as_last(u) && !residual(u, work_)) return false;
  const int n = n_, s = s_, m = m_, block = m * n;
  const detail::BandShape shape = band_shape(n_, k_, N_);
  const long ld = shape.leading_dimension(), smu = shape.stored_upper();
  const auto J = [&](long row, long column) -> double& {
    return band_[column * ld + smu + row - column];
  };
  std::fill(band_.begin(), band_.end(), 0.0);
  if (k_ > 0) {
    problem_->left_boundary_jacobian(u.first(n), boundary_jacobian_);
    for (int r = 0; r < k_; ++r) {
      for (int q = 0; q < n; ++q) J(r, q) = boundary_jacobian_[r * n + q];
    }
  }
  const bool explicit_stages = scheme_->explicit_stages();
  for (int i = 0; i < N_; ++i) {
    const double h = mesh_[i + 1] - mesh_[i];
    const double* Ja = node_J_.data() + i * n * n;
    const double* Jb = Ja + n * n;
    const double* JZ = stage_J_.data() + std::size_t(i) * block * n;
    double* S = sensitivity_.data() + std::size_t(i) * block * 2 * n;
    // S = M⁻¹ B with B = −∂G/∂(y_i, y_{i+1}): how the stages follow the nodal values
    for (int kk = 0; kk < m; ++kk) {
      const int j = kk + 1;
      const double ca = 1 - scheme_->c(j), cb = scheme_->c(j);
      const double ta = h * scheme_->a_tilde(j, 0), tb = h * scheme_->a_tilde(j, s - 1);
      for (int p = 0; p < n; ++p) {
        for (int q = 0; q < n; ++q) {
          const double identity = p == q ? 1.0 : 0.0;
          S[(kk * n + p) * 2 * n + q] = ca * identity + ta * Ja[p * n + q];
          S[(kk * n + p) * 2 * n + n + q] = cb * identity + tb * Jb[p * n + q];
        }
      }
    }
    if (m > 0 && !explicit_stages) {  // for s = 3, M = I
      double* M = stage_lu_.data() + std::size_t(i) * block * block;
      std::span<int> pivots(stage_pivots_.data() + std::size_t(i) * block, block);
      stage_matrix(*scheme_, n, h, JZ, M);
      if (!detail::lu_factor(std::span<double>(M, block * block), block, pivots)) return false;
      detail::lu_solve(std::span<const double>(M, block * block), block, pivots,
                       std::span<double>(S, block * 2 * n), 2 * n);
    }
    // D_a = −I/h − b_0 J_a − Σ_k b_k J_k S_k,a ;  D_b = I/h − b_{s−1} J_b − Σ_k b_k J_k S_k,b
    const long row0 = k_ + i * n;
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
        J(row0 + p, i * n + q) = da;
        J(row0 + p, (i + 1) * n + q) = db;
      }
    }
  }
  if (n - k_ > 0) {
    problem_->right_boundary_jacobian(u.subspan(N_ * n, n), boundary_jacobian_);
    for (int r = 0; r < n - k_; ++r) {
      for (int q = 0; q < n; ++q) J(k_ + N_ * n + r, N_ * n + q) = boundary_jacobian_[r * n + q];
    }
  }
  std::copy(stage_J_.begin(), stage_J_.end(), factor_stage_J_.begin());
  return detail::band_factor(shape, band_, band_pivots_);
}

void Collocation::solve(std::span<const double> b, std::span<double> x) {
  const int n = n_, m = m_, block = m * n, nodal = nodal_size();
  const bool explicit_stages = scheme_->explicit_stages();
  std::copy(b.begin(), b.end(), x.begin());
  double* w = x.data() + nodal;  // first M⁻¹ b_G, then the stage corrections
  for (int i = 0; i < N_; ++i) {
    double* wi = w + std::size_t(i) * block;
    if (m > 0 && !explicit_stages) {
      detail::lu_solve(
          std::span<const double>(stage_lu_.data() + std::size_t(i) * block * block, block * block),
          block, std::span<const int>(stage_pivots_.data() + std::size_t(i) * block, block),
          std::span<double>(wi, block), 1);
    }
    // the stage rows eliminated from the rows of F_i: b_F − ∂F/∂Z M⁻¹ b_G, ∂F/∂Z_k = −b_k J_k
    const double* JZ = factor_stage_J_.data() + std::size_t(i) * block * n;
    double* row = x.data() + k_ + i * n;
    for (int kk = 0; kk < m; ++kk) {
      const double bk = scheme_->b(kk + 1);
      const double* Jk = JZ + kk * n * n;
      for (int p = 0; p < n; ++p) {
        double sum = 0.0;
        for (int r = 0; r < n; ++r) sum += Jk[p * n + r] * wi[kk * n + r];
        row[p] += bk * sum;
      }
    }
  }
  detail::band_solve(band_shape(n_, k_, N_), band_, band_pivots_, x.first(nodal));
  for (int i = 0; i < N_; ++i) {  // δZ = M⁻¹ b_G + S (δy_i, δy_{i+1})
    const double* S = sensitivity_.data() + std::size_t(i) * block * 2 * n;
    const double* dy = x.data() + i * n;
    double* wi = w + std::size_t(i) * block;
    for (int r = 0; r < block; ++r) {
      double sum = 0.0;
      for (int q = 0; q < 2 * n; ++q) sum += S[r * 2 * n + q] * dy[q];
      wi[r] += sum;
    }
  }
}

void Collocation::residual_weights(std::span<const double> u, std::span<double> weights) {
  std::fill(weights.begin(), weights.end(), 1.0);
  if (!same_as_last(u) && !residual(u, work_)) return;
  const int n = n_, nodal = nodal_size();
  for (int i = 0; i < N_; ++i) {
    const double h = mesh_[i + 1] - mesh_[i];
    for (int c = 0; c < n; ++c) {
      const double f = std::max(std::abs(node_f_[i * n + c]), std::abs(node_f_[(i + 1) * n + c]));
      weights[k_ + i * n + c] = 1.0 / (1.0 + f);
    }
    for (int r = 0; r < m_ * n; ++r) {
      const std::size_t at = std::size_t(i) * m_ * n + r;
      weights[nodal + at] = 1.0 / (h * (1.0 + std::abs(stage_f_[at])));
    }
  }
}

std::vector<double> Collocation::sample(
    const std::function<void(double, std::span<double>)>& guess) const {
  std::vector<double> u(size());
  for (int i = 0; i <= N_; ++i) guess(mesh_[i], std::span<double>(u.data() + i * n_, n_));
  double* Z = u.data() + nodal_size();
  for (int i = 0; i < N_; ++i) {
    const double h = mesh_[i + 1] - mesh_[i];
    for (int kk = 0; kk < m_; ++kk) {
      guess(mesh_[i] + scheme_->c(kk + 1) * h,
            std::span<double>(Z + (std::size_t(i) * m_ + kk) * n_, n_));
    }
  }
  return u;
}

Solution Collocation::solution(std::span<const double> u) {
  if (!same_as_last(u) && !residual(u, work_)) {
    throw SolverError("the collocation equations cannot be evaluated at the final iterate");
  }
  const int n = n_, s = s_, m = m_;
  std::vector<double> slopes(std::size_t(N_) * s * n);
  for (int i = 0; i < N_; ++i) {
    double* out = slopes.data() + std::size_t(i) * s * n;
    std::copy_n(node_f_.data() + i * n, n, out);
    std::copy_n(stage_f_.data() + std::size_t(i) * m * n, m * n, out + n);
    std::copy_n(node_f_.data() + (i + 1) * n, n, out + (s - 1) * n);
  }
  return Solution(*scheme_, n, mesh_, std::vector<double>(u.begin(), u.begin() + nodal_size()),
                  std::move(slopes));
}

double interval_residual(const Problem& problem, const Solution& solution, int i) {
  const int n = solution.components();
  const Scheme& scheme = solution.scheme();
  const auto& t = scheme.sample_points();
  const auto& w = scheme.sample_weights();
  const auto& mesh = solution.mesh();
  constexpr int most = 16;  // components on the stack; larger systems allocate
  double small[4 * most];
  std::vector<double> large;
  double* work = small;
  if (n > most) {
    large.resize(4 * n);
    work = large.data();
  }
  const std::span<double> y(work, n), dy(work + n, n), f(work + 2 * n, n), sum(work + 3 * n, n);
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
  return std::isfinite(worst) ? worst : std::numeric_limits<double>::infinity();
}

std::vector<double> residual_indicator(const Problem& problem, const Solution& solution) {
  std::vector<double> indicator(solution.intervals());
  for (int i = 0; i < solution.intervals(); ++i) {
    indicator[i] = interval_residual(problem, solution, i);
  }
  return indicator;
}

}  // namespace knudsen::bvp
