#include "knudsen/bvp/collocation.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include <fmt/format.h>

#include "band_lu.hpp"
#include "condensation.hpp"
#include "knudsen/common/error.hpp"
#include "sizes.hpp"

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

detail::Tableau tableau_of(const Scheme& scheme) {
  detail::Tableau t;
  t.s = scheme.stages();
  t.explicit_stages = scheme.explicit_stages();
  for (int j = 0; j < t.s; ++j) {
    t.c[j] = scheme.c(j);
    t.b[j] = scheme.b(j);
    for (int k = 0; k < t.s; ++k) t.a_tilde[j * t.s + k] = scheme.a_tilde(j, k);
  }
  return t;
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
  const std::pair<detail::Buffer<double>*, std::size_t> doubles[] = {
      {&node_f_, (N + 1) * n},
      {&node_J_, (N + 1) * n * n},
      {&stage_f_, N * block},
      {&stage_J_, N * block * n},
      {&stage_lu_, N * block * block},
      {&sensitivity_, N * block * 2 * n},
      {&stage_bJ_, N * block * n},
      {&interval_work_, 2 * n * n},
      {&band_, static_cast<std::size_t>(band_shape(n_, k_, N_).storage())},
      {&boundary_jacobian_, static_cast<std::size_t>(std::max(1, std::max(k_, n_ - k_) * n_))},
      {&work_, static_cast<std::size_t>(size())}};
  std::size_t total = 0;
  for (const auto& [buffer, count] : doubles) total += count;
  doubles_.reset(new double[total]);
  double* next = doubles_.get();
  for (const auto& [buffer, count] : doubles) buffer->carve(next, count);
  ints_.reset(new int[N * block + 1]);
  int* next_int = ints_.get();
  stage_pivots_.carve(next_int, N * block);
  longs_.reset(new long[(N + 1) * n]);
  long* next_long = longs_.get();
  band_pivots_.carve(next_long, (N + 1) * n);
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
  const int n = n_;
  problem_->left_boundary(u.first(n), F.first(k_));
  const detail::Tableau tableau = tableau_of(*scheme_);
  detail::dispatch(n, m_, [&](auto size) {
    for (int i = 0; i < N_; ++i) {
      const std::size_t at = i;
      detail::interval_residual(size, tableau, mesh_[i + 1] - mesh_[i], u.data() + i * n,
                                node_f_.data() + i * n, stage_f_.data() + at * size.m * n,
                                u.data() + nodal_size() + at * size.m * n, F.data() + k_ + i * n,
                                F.data() + nodal_size() + at * size.m * n);
    }
  });
  problem_->right_boundary(u.subspan(N_ * n, n), F.subspan(k_ + N_ * n, n - k_));
  if (!all_finite(F)) return false;
  last_u_.assign(u.begin(), u.end());
  last_F_.assign(F.begin(), F.end());
  last_valid_ = true;
  return true;
}

bool Collocation::factor(std::span<const double> u) {
  if (!same_as_last(u) && !residual(u, work_)) return false;
  const int n = n_, m = m_, block = m * n;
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
  const detail::Tableau tableau = tableau_of(*scheme_);
  double* Da = interval_work_.data();
  double* Db = Da + n * n;
  bool regular = true;
  detail::dispatch(n, m, [&](auto size) {
    detail::Scratch<decltype(size)> scratch(size);
    for (int i = 0; i < N_ && regular; ++i) {
      const std::size_t at = i;
      regular = detail::factor_interval(
          size, scratch, tableau, mesh_[i + 1] - mesh_[i], node_J_.data() + i * n * n,
          node_J_.data() + (i + 1) * n * n, stage_J_.data() + at * block * n,
          stage_lu_.data() + at * block * block, stage_pivots_.data() + at * block,
          sensitivity_.data() + at * block * 2 * n, stage_bJ_.data() + at * block * n, Da, Db);
      // the interval's rows of the band: its columns are consecutive there (column storage)
      const int w = size.n;  // n, at compile time for the common sizes
      const long row0 = k_ + i * w;
      for (int q = 0; q < w; ++q) {
        double* a = &J(row0, i * w + q);
        double* b = &J(row0, (i + 1) * w + q);
        for (int p = 0; p < w; ++p) {
          a[p] = Da[p * w + q];
          b[p] = Db[p * w + q];
        }
      }
    }
  });
  if (!regular) return false;
  if (n - k_ > 0) {
    problem_->right_boundary_jacobian(u.subspan(N_ * n, n), boundary_jacobian_);
    for (int r = 0; r < n - k_; ++r) {
      for (int q = 0; q < n; ++q) J(k_ + N_ * n + r, N_ * n + q) = boundary_jacobian_[r * n + q];
    }
  }
  return detail::band_factor(shape, band_, band_pivots_);
}

void Collocation::solve(std::span<const double> b, std::span<double> x) {
  const int n = n_, m = m_, block = m * n, nodal = nodal_size();
  const bool explicit_stages = scheme_->explicit_stages();
  std::copy(b.begin(), b.begin() + nodal, x.begin());
  const double* bG = b.data() + nodal;
  double* w = x.data() + nodal;  // first M⁻¹ b_G, then the stage corrections
  detail::dispatch(n, m, [&](auto size) {
    for (int i = 0; i < N_; ++i) {
      const std::size_t at = i;
      detail::condense_interval(size, explicit_stages, stage_lu_.data() + at * block * block,
                                stage_pivots_.data() + at * block,
                                stage_bJ_.data() + at * block * n, bG + at * block, w + at * block,
                                x.data() + k_ + i * n);
    }
  });
  detail::band_solve(band_shape(n_, k_, N_), band_, band_pivots_, x.first(nodal));
  detail::dispatch(n, m, [&](auto size) {
    for (int i = 0; i < N_; ++i) {  // δZ = M⁻¹ b_G + S (δy_i, δy_{i+1})
      const std::size_t at = i;
      detail::expand_interval(size, sensitivity_.data() + at * block * 2 * n, x.data() + i * n,
                              w + at * block);
    }
  });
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

namespace {

// interval_residual for n components and s stages, compile-time constants or run-time values.
template <class Components, class Stages>
double interval_residual_sized(Components n, Stages s, const Problem& problem,
                               const Solution& solution, int i, double* work) {
  const Scheme& scheme = solution.scheme();
  const auto& t = scheme.sample_points();
  const auto& w = scheme.sample_weights();
  const auto& mesh = solution.mesh();
  const std::span<double> y(work, n), dy(work + n, n), f(work + 2 * n, n), sum(work + 3 * n, n);
  const double h = mesh[i + 1] - mesh[i];
  const double* node = solution.node(i).data();
  const double* slopes = solution.slopes(i);
  for (int c = 0; c < n; ++c) sum[c] = 0.0;
  for (std::size_t q = 0; q < t.size(); ++q) {
    const double x = mesh[i] + t[q] * h;
    // u and u' from the collocation polynomial, with the bases at the sample points precomputed
    const double* W = scheme.sample_integrated_basis(static_cast<int>(q));
    const double* L = scheme.sample_basis(static_cast<int>(q));
    for (int c = 0; c < n; ++c) {
      double value = 0.0, slope = 0.0;
      for (int j = 0; j < s; ++j) {
        value += W[j] * slopes[j * n + c];
        slope += L[j] * slopes[j * n + c];
      }
      y[c] = node[c] + h * value;
      dy[c] = slope;
    }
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

}  // namespace

double interval_residual(const Problem& problem, const Solution& solution, int i) {
  const int n = solution.components(), s = solution.scheme().stages();
  constexpr int most = 16;  // components on the stack; larger systems allocate
  double small[4 * most];
  std::vector<double> large;
  double* work = small;
  if (n > most) {
    large.resize(4 * static_cast<std::size_t>(n));
    work = large.data();
  }
  return detail::with_sizes(n, s, [&](auto components, auto stages) {
    return interval_residual_sized(components, stages, problem, solution, i, work);
  });
}

std::vector<double> residual_indicator(const Problem& problem, const Solution& solution) {
  std::vector<double> indicator(solution.intervals());
  for (int i = 0; i < solution.intervals(); ++i) {
    indicator[i] = interval_residual(problem, solution, i);
  }
  return indicator;
}

}  // namespace knudsen::bvp
