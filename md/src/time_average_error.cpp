#include "knudsen/md/time_average_error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_min.h>
#include <gsl/gsl_statistics_double.h>

namespace knudsen::md {

namespace {

// The Haar levels of one set of series. At level j the run is cut into pairs of adjacent groups
// of t = 2^j blocks; each pair gives the coefficient h = S_left − S_right (S the sum over a
// group), and the level's observation is the mean square w_j = Σ h² / m_j over its m_j pairs.
// For a stationary process E[h²] = 2F(t) − 2 Cov(S_left, S_right) = 4F(t) − F(2t). Unlike the
// nested blocking levels (each a re-averaging of the one below), the Haar coefficients of
// different levels are orthogonal — independent for white noise, nearly so for correlation
// times short against the run — so the product of the levels' χ² densities is a likelihood, and
// a likelihood-ratio test on it has its nominal size (measured in the tests). The levels use
// the first 2 t m_j blocks; together they hold n − 1 degrees of freedom when n is a power of 2.
struct Levels {
  std::vector<double> length;                 // t per level, in blocks
  std::vector<double> dof;                    // m_j per level
  std::vector<std::vector<double>> observed;  // [level][series]: w_j
};

Levels haar_levels(const std::vector<std::vector<double>>& series, std::size_t finest) {
  Levels levels;
  const std::size_t n = series.front().size();
  std::vector<std::vector<double>> prefix(series.size(), std::vector<double>(n + 1, 0.0));
  for (std::size_t s = 0; s < series.size(); ++s) {
    // centred first: the sums of long groups then carry no large common offset
    double mean = 0.0;
    for (double v : series[s]) mean += v;
    mean /= static_cast<double>(n);
    for (std::size_t b = 0; b < n; ++b) prefix[s][b + 1] = prefix[s][b] + (series[s][b] - mean);
  }
  for (std::size_t t = finest; 2 * t <= n; t *= 2) {
    const std::size_t m = n / (2 * t);
    std::vector<double> w(series.size());
    for (std::size_t s = 0; s < series.size(); ++s) {
      const std::vector<double>& P = prefix[s];
      double sum = 0.0;
      for (std::size_t k = 0; k < m; ++k) {
        const std::size_t a = 2 * k * t;
        const double h = (P[a + t] - P[a]) - (P[a + 2 * t] - P[a + t]);
        sum += h * h;
      }
      w[s] = sum / static_cast<double>(m);
    }
    levels.length.push_back(static_cast<double>(t));
    levels.dof.push_back(static_cast<double>(m));
    levels.observed.push_back(std::move(w));
  }
  return levels;
}

// φ(t) = 2τ² (t/τ − 1 + e^{−t/τ}), the variance of a sum over t of a unit exponentially
// correlated process; written with expm1 so that it stays accurate for t ≪ τ.
double phi(double t, double tau) {
  const double u = t / tau;
  return 2.0 * tau * tau * (u + std::expm1(-u));
}

// The model's expectation of o_g for unit c (white) and unit a (correlated).
struct Design {
  std::vector<double> white, correlated;
};

// E[h²] = 4F(t) − F(2t): 2t for unit white noise, 4φ(t) − φ(2t) for unit correlated part.
Design design(const Levels& levels, double tau) {
  Design d;
  for (double t : levels.length) {
    d.white.push_back(2.0 * t);
    d.correlated.push_back(4.0 * phi(t, tau) - phi(2.0 * t, tau));
  }
  return d;
}

struct SeriesFit {
  std::vector<double> coefficient;  // one per design column
  double negative_log_likelihood = 0.0;
};

// The coefficients of the design columns (E = Σ_k coefficient_k column_k) for one series:
// maximum likelihood with the levels' χ² densities, i.e. weighted least squares with the
// variances 2E²/m_j, reweighted with the model's own E (four passes change the result by far
// less than its sampling error). One or two columns: a 2×2 solve at most.
SeriesFit fit_columns(const Levels& levels, std::size_t s,
                      const std::vector<const std::vector<double>*>& columns) {
  const std::size_t L = levels.length.size(), K = columns.size();
  std::vector<double> expected(L);
  for (std::size_t l = 0; l < L; ++l) expected[l] = levels.observed[l][s];
  SeriesFit fit;
  fit.coefficient.assign(K, 0.0);
  for (int pass = 0; pass < 4; ++pass) {
    double A[2][2] = {{0, 0}, {0, 0}}, rhs[2] = {0, 0};
    for (std::size_t l = 0; l < L; ++l) {
      const double e = expected[l];
      if (!(e > 0.0)) continue;
      const double w = levels.dof[l] / (2.0 * e * e);
      for (std::size_t i = 0; i < K; ++i) {
        rhs[i] += w * (*columns[i])[l] * levels.observed[l][s];
        for (std::size_t k = 0; k < K; ++k) A[i][k] += w * (*columns[i])[l] * (*columns[k])[l];
      }
    }
    const double det = K == 2 ? A[0][0] * A[1][1] - A[0][1] * A[1][0] : 0.0;
    if (K == 1 || !(std::abs(det) > 1e-14 * A[0][0] * A[1][1])) {
      // one column, or two that the levels cannot tell apart (τ so short that φ is white too)
      fit.coefficient.assign(K, 0.0);
      fit.coefficient[0] = A[0][0] > 0 ? rhs[0] / A[0][0] : 0.0;
    } else {
      fit.coefficient[0] = (A[1][1] * rhs[0] - A[0][1] * rhs[1]) / det;
      fit.coefficient[1] = (A[0][0] * rhs[1] - A[1][0] * rhs[0]) / det;
    }
    for (std::size_t l = 0; l < L; ++l) {
      double e = 0.0;
      for (std::size_t k = 0; k < K; ++k) e += fit.coefficient[k] * (*columns[k])[l];
      // a model that predicts no variance at some level is not a valid χ² there: keep the
      // observation's own value as its expectation (no contribution to the fit's preference)
      expected[l] = e > 0.0 ? e : levels.observed[l][s];
    }
  }
  // The likelihood of the model itself: where it predicts no variance (or less than a millionth
  // of what is observed) it is all but impossible, and scored so — never with the observation
  // standing in for it, which would let a model that fails at some scale look better than one
  // that fits them all (it made the correlated model win on white noise).
  for (std::size_t l = 0; l < L; ++l) {
    const double o = levels.observed[l][s];
    if (!(o > 0.0)) continue;
    double e = 0.0;
    for (std::size_t k = 0; k < K; ++k) e += fit.coefficient[k] * (*columns[k])[l];
    e = std::max(e, 1e-6 * o);
    fit.negative_log_likelihood += 0.5 * levels.dof[l] * (o / e + std::log(e));
  }
  return fit;
}

// c and a (white and correlated parts) at fixed τ, by maximum likelihood over the models that
// can be true: F's long-time rate c + 2aτ not negative, and every scale's E[h²] positive. When
// the free fit breaks either, the best of the boundary c + 2aτ = 0 (a bounded integral alone:
// F(t) = −2aτ²(1 − e^{−t/τ})) and white noise (a = 0) is taken — for a short run of a heat flux,
// whose long-time rate is small against its short-time variance and poorly determined, the
// boundary is where the likelihood's maximum lies.
SeriesFit fit_series(const Levels& levels, std::size_t s, const Design& d, double tau) {
  SeriesFit free = fit_columns(levels, s, {&d.white, &d.correlated});
  const double c = free.coefficient[0], a = free.coefficient[1];
  bool valid = c + 2.0 * a * tau >= 0.0;
  for (std::size_t l = 0; valid && l < d.white.size(); ++l)
    valid = c * d.white[l] + a * d.correlated[l] > 0.0;
  if (valid) return free;
  std::vector<double> bounded(d.white.size());
  for (std::size_t l = 0; l < bounded.size(); ++l)
    bounded[l] = d.correlated[l] - 2.0 * tau * d.white[l];
  SeriesFit edge = fit_columns(levels, s, {&bounded});
  const double b = edge.coefficient[0];
  edge.coefficient = {-2.0 * tau * b, b};
  SeriesFit white = fit_columns(levels, s, {&d.white});
  white.coefficient.push_back(0.0);
  if (b < 0.0 && edge.negative_log_likelihood < white.negative_log_likelihood) return edge;
  return white;
}

// c alone (a = 0: white noise)
SeriesFit fit_white(const Levels& levels, std::size_t s, const Design& d) {
  return fit_columns(levels, s, {&d.white});
}

struct Problem {
  const Levels* levels;
  double n;
  std::vector<std::size_t> active;  // series with variance
};

double total_negative_log_likelihood(double log_tau, void* params) {
  const auto& p = *static_cast<const Problem*>(params);
  const Design d = design(*p.levels, std::exp(log_tau));
  double sum = 0.0;
  for (std::size_t s : p.active)
    sum += fit_series(*p.levels, s, d, std::exp(log_tau)).negative_log_likelihood;
  return sum;
}

// The τ that maximises the likelihood in [lo, hi] (in ln τ): a scan on a grid, then Brent's
// method (GSL) in the bracket around the grid's best point. The scan guards against a second,
// lower minimum that a local search from one start would miss.
double best_log_tau(Problem& problem, double lo, double hi, bool& at_bound) {
  constexpr int grid = 24;
  std::vector<double> x(grid + 1), f(grid + 1);
  int best = 0;
  for (int k = 0; k <= grid; ++k) {
    x[k] = lo + (hi - lo) * k / grid;
    f[k] = total_negative_log_likelihood(x[k], &problem);
    if (f[k] < f[best]) best = k;
  }
  at_bound = best == grid;
  if (best == 0 || best == grid) return x[best];
  gsl_function function{&total_negative_log_likelihood, &problem};
  gsl_min_fminimizer* minimizer = gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent);
  gsl_error_handler_t* previous = gsl_set_error_handler_off();
  double result = x[best];
  if (gsl_min_fminimizer_set_with_values(minimizer, &function, x[best], f[best], x[best - 1],
                                         f[best - 1], x[best + 1], f[best + 1]) == GSL_SUCCESS) {
    for (int iteration = 0; iteration < 50; ++iteration) {
      if (gsl_min_fminimizer_iterate(minimizer) != GSL_SUCCESS) break;
      result = gsl_min_fminimizer_x_minimum(minimizer);
      // ln τ to 0.01: the reported errors change by far less than their sampling error
      if (gsl_min_test_interval(gsl_min_fminimizer_x_lower(minimizer),
                                gsl_min_fminimizer_x_upper(minimizer), 0.01, 0.0) == GSL_SUCCESS)
        break;
    }
  }
  gsl_set_error_handler(previous);
  gsl_min_fminimizer_free(minimizer);
  return result;
}

}  // namespace

TimeAverageErrors time_average_errors(const std::vector<std::vector<double>>& series,
                                      std::size_t finest_scale) {
  TimeAverageErrors out;
  out.standard_error.assign(series.size(), 0.0);
  if (series.empty()) return out;
  const std::size_t n = series.front().size();
  if (n < 4) {
    out.standard_error.assign(series.size(), std::numeric_limits<double>::quiet_NaN());
    return out;
  }
  // the finest scale a power of 2, and coarse enough to leave at least four scales
  std::size_t finest = 1;
  while (2 * finest <= finest_scale && 32 * finest <= n) finest *= 2;
  const Levels levels = haar_levels(series, finest);
  Problem problem{&levels, static_cast<double>(n), {}};
  for (std::size_t s = 0; s < series.size(); ++s) {
    if (levels.observed.front()[s] > 0.0) problem.active.push_back(s);
  }
  if (problem.active.empty()) return out;
  const double lo = std::log(0.5 * static_cast<double>(finest));
  const double hi = std::log(static_cast<double>(n) / 8.0);
  const double log_tau = hi > lo ? best_log_tau(problem, lo, hi, out.at_bound) : lo;
  out.correlation_time = std::exp(log_tau);
  const Design d = design(levels, out.correlation_time);
  const double N = problem.n;
  // The correlated model has one more parameter per series (a) and a shared one (τ): it is used
  // only when it fits significantly better than white noise alone (likelihood ratio beyond the
  // 95% point of χ² with that many degrees of freedom); otherwise the extra freedom would chase
  // the noise of the levels with few groups and scatter the errors of a white series widely.
  double nll_white = 0.0, nll_correlated = 0.0;
  for (std::size_t s : problem.active) {
    nll_white += fit_white(levels, s, d).negative_log_likelihood;
    nll_correlated += fit_series(levels, s, d, out.correlation_time).negative_log_likelihood;
  }
  const double extra = static_cast<double>(problem.active.size()) + 1.0;
  out.likelihood_ratio = 2.0 * (nll_white - nll_correlated);
  out.correlated = out.likelihood_ratio > gsl_cdf_chisq_Qinv(0.05, extra);
  if (!out.correlated) out.at_bound = false;
  for (std::size_t s : problem.active) {
    double variance;
    if (out.correlated) {
      const SeriesFit fit = fit_series(levels, s, d, out.correlation_time);
      variance =
          (fit.coefficient[0] * N + fit.coefficient[1] * phi(N, out.correlation_time)) / (N * N);
    } else {
      variance = fit_white(levels, s, d).coefficient[0] / N;
    }
    // A fit that leaves no variance for the whole run (possible only when the levels contradict
    // the model) falls back on the white-noise fit.
    if (!(variance > 0.0)) variance = fit_white(levels, s, d).coefficient[0] / N;
    out.standard_error[s] = std::sqrt(variance);
  }
  return out;
}

double time_average_error(const std::vector<double>& series) {
  return time_average_errors({series}).standard_error.front();
}

double independent_count(const std::vector<std::vector<double>>& series, std::size_t groups) {
  const std::size_t count = series.size();
  if (count < 2 || groups < 3 || series.front().size() < 2 * groups) return double(count);
  const std::size_t n = series.front().size();
  std::vector<std::vector<double>> means;  // [series][group], of the series that vary
  for (const auto& s : series) {
    std::vector<double> m(groups, 0.0);
    for (std::size_t g = 0; g < groups; ++g) {
      const std::size_t begin = g * n / groups, end = (g + 1) * n / groups;
      for (std::size_t b = begin; b < end; ++b) m[g] += s[b];
      m[g] /= double(end - begin);
    }
    if (gsl_stats_variance(m.data(), 1, groups) > 0) means.push_back(std::move(m));
  }
  const std::size_t k = means.size();
  if (k < 2) return double(k);
  double off_diagonal = 0.0;  // Σ_{i≠j} C_ij², bias-corrected
  for (std::size_t i = 0; i < k; ++i) {
    for (std::size_t j = i + 1; j < k; ++j) {
      const double r = gsl_stats_correlation(means[i].data(), 1, means[j].data(), 1, groups);
      off_diagonal += 2.0 * (r * r - (1.0 - r * r) * (1.0 - r * r) / double(groups - 1));
    }
  }
  const double independent = double(k) * double(k) / (double(k) + std::max(0.0, off_diagonal));
  return std::clamp(independent, 1.0, double(k));
}

}  // namespace knudsen::md
