// The change-point model of a layer signal (change_point.hpp; defined in docs/knudsen-layer.md).
//
// For fixed edges ℓ and shapes m (or decay lengths δ) the models are linear in the plateau's
// coefficients and the amplitudes, so these are projected out (variable projection): with the
// whitened data ỹ = L⁻¹y (Σ = LLᵀ), the whitened fixed columns spanned by an orthonormal Q, and a
// whitened departure column g̃, χ² = |r|² − (vᵀr)²/(vᵀv) with r = ỹ − QQᵀỹ, v = g̃ − QQᵀg̃. The
// nonlinear parameters are searched on grids (χ² has kinks in ℓ where ℓ crosses a point, so a
// gradient method does not serve) and refined with GSL's Brent minimiser; χ² quantiles and
// tail probabilities are GSL's.

#include "knudsen/compare/change_point.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_min.h>
#include <gsl/gsl_statistics_double.h>
#include <Eigen/Dense>

namespace knudsen::compare {

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr double infinity = std::numeric_limits<double>::infinity();

// One departure column: a hinge (A ((ℓ − s)/(ℓ − s₀))^m for s < ℓ) or an exponential excess
// (B e^{−(s − s₀)/δ}), at one wall.
struct Column {
  enum class Kind { hinge, tail };
  Kind kind = Kind::hinge;
  int wall = 0;
  double edge = 0.0;   // ℓ (hinge)
  double shape = 1.0;  // m (hinge) or δ (tail)
};

std::vector<double> linear_grid(double low, double high, int count) {
  if (count == 1) return {low};
  std::vector<double> v;
  for (int j = 0; j < count; ++j) v.push_back(low + (high - low) * j / (count - 1));
  return v;
}

std::vector<double> log_grid(double low, double high, int count) {
  std::vector<double> v;
  for (int j = 0; j < count; ++j) v.push_back(low * std::pow(high / low, double(j) / (count - 1)));
  return v;
}

// Minimises f from a bracket a < m < b with f(m) below both ends (GSL's Brent); returns m and
// f(m) unchanged when the three points do not bracket a minimum.
std::pair<double, double> brent(const std::function<double(double)>& f, double a, double m,
                                double b, double fm) {
  const double fa = f(a), fb = f(b);
  if (!(fm < fa && fm < fb)) return {m, fm};
  gsl_function function;
  function.function = [](double t, void* p) {
    return (*static_cast<const std::function<double(double)>*>(p))(t);
  };
  function.params = const_cast<std::function<double(double)>*>(&f);
  gsl_min_fminimizer* minimizer = gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent);
  gsl_min_fminimizer_set_with_values(minimizer, &function, m, fm, a, fa, b, fb);
  for (int iteration = 0; iteration < 40; ++iteration) {
    if (gsl_min_fminimizer_iterate(minimizer) != 0) break;
    const double low = gsl_min_fminimizer_x_lower(minimizer);
    const double high = gsl_min_fminimizer_x_upper(minimizer);
    if (gsl_min_test_interval(low, high, 1e-7 * (b - a), 0.0) == 0) break;
  }
  const std::pair<double, double> best{gsl_min_fminimizer_x_minimum(minimizer),
                                       gsl_min_fminimizer_f_minimum(minimizer)};
  gsl_min_fminimizer_free(minimizer);
  return best.second < fm ? best : std::pair{m, fm};
}

class Problem {
 public:
  Problem(const std::vector<double>& x, const std::vector<double>& y, const MatrixXd& covariance,
          const ChangePointSettings& settings)
      : n_(int(x.size())) {
    for (int w = 0; w < 2; ++w) {
      s_[w].resize(n_);
      for (int i = 0; i < n_; ++i) s_[w][i] = w == 0 ? x[i] : 1.0 - x[i];
      nearest_[w] = s_[w].minCoeff(&nearest_index_[w]);
    }
    std::vector<double> gaps;
    for (int i = 1; i < n_; ++i) gaps.push_back(x[i] - x[i - 1]);
    std::nth_element(gaps.begin(), gaps.begin() + long(gaps.size() / 2), gaps.end());
    spacing_ = gaps[gaps.size() / 2];
    // Whitening: W = Λ^{−1/2} Vᵀ over the eigenvectors V of Σ with eigenvalues Λ. Σ may be
    // singular: dT/dx from n temperatures has n − 1 degrees of freedom (centred differences do
    // not see an alternating pattern), and the heat-flux error nearly so when q is far more
    // precise than dT/dx. Directions below 10⁻¹⁰ of the largest eigenvalue are dropped (the fit
    // lives in Σ's range: χ² = (y − f)ᵀ Σ⁺ (y − f), one residual per direction kept), and the
    // variance of the others is at least 10⁻³ of the largest: in a direction where the
    // linearised noise (nearly) vanishes, what remains is of second order in the inputs' errors,
    // which Σ does not hold. Measured (tests/compare/test_change_point.cpp's systems with the
    // noise of q and ν divided by 1000): without the floor the 95% intervals covered the edge in
    // 52% of 400 draws, with it in 95%; at the MD's noise it changes nothing (94% either way).
    const Eigen::SelfAdjointEigenSolver<MatrixXd> eigen(covariance);
    if (eigen.info() != Eigen::Success || !(eigen.eigenvalues().maxCoeff() > 0.0)) {
      throw std::domain_error("the covariance of the signal is not positive semi-definite");
    }
    const double largest = eigen.eigenvalues().maxCoeff();
    if (eigen.eigenvalues().minCoeff() < -1e-8 * largest) {
      throw std::domain_error("the covariance of the signal is not positive semi-definite");
    }
    std::vector<Eigen::Index> kept;
    for (Eigen::Index k = 0; k < n_; ++k)
      if (eigen.eigenvalues()[k] > 1e-10 * largest) kept.push_back(k);
    whitening_.resize(Eigen::Index(kept.size()), n_);
    for (std::size_t r = 0; r < kept.size(); ++r) {
      whitening_.row(Eigen::Index(r)) =
          eigen.eigenvectors().col(kept[r]).transpose() /
          std::sqrt(std::max(eigen.eigenvalues()[kept[r]], 1e-3 * largest));
    }
    y_ = white(Eigen::Map<const VectorXd>(y.data(), n_));
    baseline_raw_.resize(n_, settings.baseline_degree + 1);
    for (int i = 0; i < n_; ++i) {
      for (int k = 0; k <= settings.baseline_degree; ++k) {
        baseline_raw_(i, k) = std::pow(x[i] - 0.5, k);
      }
    }
    baseline_ = whitening_ * baseline_raw_;
  }

  int size() const { return n_; }
  double spacing() const { return spacing_; }
  double nearest(int w) const { return nearest_[w]; }
  Eigen::Index nearest_index(int w) const { return nearest_index_[w]; }
  const VectorXd& whitened_data() const { return y_; }
  const MatrixXd& whitened_baseline() const { return baseline_; }
  const MatrixXd& baseline() const { return baseline_raw_; }

  VectorXd white(const VectorXd& v) const { return whitening_ * v; }
  int residuals() const { return int(whitening_.rows()); }  // the rank of Σ

  // The column at every point, 1 at the nearest point (the amplitude is the departure there).
  VectorXd column(const Column& c) const {
    VectorXd g(n_);
    const VectorXd& s = s_[c.wall];
    if (c.kind == Column::Kind::hinge) {
      const double depth = c.edge - nearest_[c.wall];
      for (int i = 0; i < n_; ++i) g[i] = std::pow(std::max(0.0, c.edge - s[i]) / depth, c.shape);
    } else {
      for (int i = 0; i < n_; ++i) g[i] = std::exp(-(s[i] - nearest_[c.wall]) / c.shape);
    }
    return g;
  }

  // The fixed columns of a fit: the baseline and the given departures.
  struct Base {
    MatrixXd Q;  // orthonormal basis of their whitened span
    VectorXd r;  // whitened data minus its projection
    double rss = 0.0;
  };
  Base base(const std::vector<Column>& fixed) const {
    MatrixXd X(whitening_.rows(), baseline_.cols() + Eigen::Index(fixed.size()));
    X.leftCols(baseline_.cols()) = baseline_;
    for (std::size_t c = 0; c < fixed.size(); ++c) {
      X.col(baseline_.cols() + Eigen::Index(c)) = white(column(fixed[c]));
    }
    const Eigen::ColPivHouseholderQR<MatrixXd> qr(X);
    Base b;
    b.Q = MatrixXd(qr.householderQ()).leftCols(qr.rank());
    b.r = y_ - b.Q * (b.Q.transpose() * y_);
    b.rss = b.r.squaredNorm();
    return b;
  }

  // The part of the whitened column orthogonal to the base's span.
  VectorXd orthogonal(const Base& b, const Column& c) const {
    const VectorXd g = white(column(c));
    return g - b.Q * (b.Q.transpose() * g);
  }

 private:
  int n_;
  VectorXd s_[2];
  double nearest_[2];
  Eigen::Index nearest_index_[2];
  double spacing_ = 0.0;
  MatrixXd whitening_;  // rank × n
  VectorXd y_;
  MatrixXd baseline_raw_, baseline_;
};

// The hinges tried at one wall: every edge of the grid with every shape.
std::vector<Column> hinges(int w, const std::vector<double>& edges,
                           const std::vector<double>& powers) {
  std::vector<Column> columns;
  for (double edge : edges)
    for (double m : powers) columns.push_back({Column::Kind::hinge, w, edge, m});
  return columns;
}

// The likelihood-ratio test of one more departure over the base: Λ = rss − min χ² over the
// candidates, with its null distribution simulated. Under "no layer" the whitened residual is
// P⊥z, z ~ N(0, I), and Λ = max over the candidates of (uᵀz)², u the unit vector of P⊥g̃.
std::pair<double, double> likelihood_ratio_test(
    const Problem& problem, const Problem::Base& base, const std::vector<Column>& candidates,
    const std::function<const MatrixXd&()>& null_draws) {
  MatrixXd U(Eigen::Index(candidates.size()), problem.residuals());
  Eigen::Index rows = 0;
  for (const Column& c : candidates) {
    const VectorXd v = problem.orthogonal(base, c);
    const double norm = v.norm();
    if (norm > 1e-12) U.row(rows++) = v.transpose() / norm;
  }
  if (rows == 0) return {0.0, 1.0};
  U.conservativeResize(rows, Eigen::NoChange);
  const double observed = (U * base.r).array().square().maxCoeff();
  // Λ ≤ |P⊥z|², a χ² with n − k degrees of freedom: a bound on p that spares the simulation when
  // the layer is far beyond the noise.
  const double bound = gsl_cdf_chisq_Q(observed, double(problem.residuals() - base.Q.cols()));
  if (bound < 1e-6) return {observed, bound};
  const MatrixXd& normals = null_draws();
  Eigen::Index exceed = 0;
  constexpr Eigen::Index block = 64;  // draws at a time: small temporaries
  for (Eigen::Index c = 0; c < normals.cols(); c += block) {
    const Eigen::Index width = std::min(block, normals.cols() - c);
    const Eigen::RowVectorXd null =
        (U * normals.middleCols(c, width)).array().square().colwise().maxCoeff();
    exceed += (null.array() >= observed).count();
  }
  return {observed, (1.0 + double(exceed)) / (1.0 + double(normals.cols()))};
}

// {v: f(v) ≤ level} as its hull [low, high]: the grid values f_grid = f(v) find the crossings,
// bisection on f refines them; an end of the grid inside the set is left open (nullopt).
Interval level_set(const std::vector<double>& v, const std::vector<double>& f_grid, double level,
                   const std::function<double(double)>& f) {
  Interval interval;
  std::size_t first = v.size(), last = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (f_grid[i] <= level) {
      first = std::min(first, i);
      last = i;
    }
  }
  if (first == v.size()) return interval;
  const auto crossing = [&](double outside, double inside) {
    for (int iteration = 0; iteration < 24; ++iteration) {  // to 10⁻⁷ of a grid step
      const double middle = 0.5 * (outside + inside);
      (f(middle) <= level ? inside : outside) = middle;
    }
    return 0.5 * (outside + inside);
  };
  if (first > 0) interval.low = crossing(v[first - 1], v[first]);
  if (last + 1 < v.size()) interval.high = crossing(v[last + 1], v[last]);
  return interval;
}

double half_width(const Interval& i) {
  return i.low && i.high ? 0.5 * (*i.high - *i.low) : nan;
}

// The departures tried at one wall, projected on the complement of the plateau: for the pair
// (one at each wall) χ² = rss − bᵀG⁻¹b, G the 2×2 Gram matrix of the projected columns and b their
// products with the plateau fit's residual; for one alone χ² = rss − b²/G.
struct Candidates {
  std::vector<Column> columns;
  MatrixXd V;   // projected whitened columns, one per candidate
  VectorXd vr;  // Vᵀr
  VectorXd vv;  // squared norms
};

Candidates candidates(const Problem& problem, const Problem::Base& plateau,
                      std::vector<Column> columns) {
  Candidates c;
  c.V.resize(problem.residuals(), Eigen::Index(columns.size()));
  for (std::size_t k = 0; k < columns.size(); ++k) {
    c.V.col(Eigen::Index(k)) = problem.orthogonal(plateau, columns[k]);
  }
  c.vr = c.V.transpose() * plateau.r;
  c.vv = c.V.colwise().squaredNorm().transpose();
  c.columns = std::move(columns);
  return c;
}

double single_chi2(const Problem::Base& plateau, const Candidates& c, Eigen::Index i) {
  return c.vv[i] > 1e-24 ? plateau.rss - c.vr[i] * c.vr[i] / c.vv[i] : plateau.rss;
}

double pair_chi2(const Problem::Base& plateau, double a, double aa, double b, double bb,
                 double ab) {
  const double det = aa * bb - ab * ab;
  if (!(det > 1e-12 * aa * bb)) {  // the two columns (nearly) the same direction
    return plateau.rss - std::max(aa > 1e-24 ? a * a / aa : 0.0, bb > 1e-24 ? b * b / bb : 0.0);
  }
  return plateau.rss - (bb * a * a - 2.0 * ab * a * b + aa * b * b) / det;
}

// Where a cold edge ℓ_c and a hot edge ℓ_h leave enough points beyond both layers.
class Room {
 public:
  Room(const std::vector<double>& x, int needed) : x_(x), needed_(needed) {}
  bool operator()(double cold_edge, double hot_edge) const {
    const auto begin = std::lower_bound(x_.begin(), x_.end(), cold_edge - 1e-12);
    const auto end = std::upper_bound(x_.begin(), x_.end(), 1.0 - hot_edge + 1e-12);
    return end - begin >= needed_;
  }

 private:
  const std::vector<double>& x_;
  int needed_;
};

// The edge a column stands for (a tail reaches everywhere: 0 for the room).
double reach(const Column& c) {
  return c.kind == Column::Kind::hinge ? c.edge : 0.0;
}

// The best pair (or single column, when the other wall has none) and the profile of one wall:
// for each of its candidates, the least χ² over the other wall's candidates that leave room.
struct Joint {
  std::array<std::optional<Eigen::Index>, 2> best;
  double chi2 = infinity;
};

Joint best_fit(const Problem::Base& plateau, const std::array<const Candidates*, 2>& walls,
               const Room& room) {
  Joint j;
  if (walls[0] && walls[1]) {
    const MatrixXd cross = walls[0]->V.transpose() * walls[1]->V;
    for (Eigen::Index a = 0; a < cross.rows(); ++a) {
      for (Eigen::Index b = 0; b < cross.cols(); ++b) {
        if (!room(reach(walls[0]->columns[std::size_t(a)]),
                  reach(walls[1]->columns[std::size_t(b)])))
          continue;
        const double c = pair_chi2(plateau, walls[0]->vr[a], walls[0]->vv[a], walls[1]->vr[b],
                                   walls[1]->vv[b], cross(a, b));
        if (c < j.chi2) {
          j.chi2 = c;
          j.best = {a, b};
        }
      }
    }
    return j;
  }
  for (int w = 0; w < 2; ++w) {
    if (!walls[std::size_t(w)]) continue;
    const Candidates& c = *walls[std::size_t(w)];
    for (Eigen::Index a = 0; a < c.V.cols(); ++a) {
      const double e = reach(c.columns[std::size_t(a)]);
      if (!(w == 0 ? room(e, 0.0) : room(0.0, e))) continue;
      const double value = single_chi2(plateau, c, a);
      if (value < j.chi2) {
        j.chi2 = value;
        j.best = {};
        j.best[std::size_t(w)] = a;
      }
    }
  }
  return j;
}

// χ² of wall w's column `column` together with the best of the other wall's candidates (or
// alone), over the plateau.
double profile_chi2(const Problem& problem, const Problem::Base& plateau, int w,
                    const Column& column, const Candidates* other, const Room& room) {
  const VectorXd v = problem.orthogonal(plateau, column);
  const double a = v.dot(plateau.r), aa = v.squaredNorm();
  const double e = reach(column);
  if (!other) {
    if (!(w == 0 ? room(e, 0.0) : room(0.0, e))) return infinity;
    return aa > 1e-24 ? plateau.rss - a * a / aa : plateau.rss;
  }
  const VectorXd cross = other->V.transpose() * v;
  double best = infinity;
  for (Eigen::Index b = 0; b < other->V.cols(); ++b) {
    const double o = reach(other->columns[std::size_t(b)]);
    if (!(w == 0 ? room(e, o) : room(o, e))) continue;
    best = std::min(best, pair_chi2(plateau, a, aa, other->vr[b], other->vv[b], cross[b]));
  }
  return best;
}

// One wall's profile likelihood in a parameter t (the edge, or log δ) on a grid, each value
// minimised over the wall's other shape parameters and the other wall's candidates; the best t
// refined by Brent; the intervals where χ² − χ²_min ≤ 1 and ≤ the χ²(1) quantile.
struct ProfileResult {
  double best = 0.0;
  Column column;
  Interval sd, interval;
  double half_sd = nan;
};

ProfileResult profile_parameter(const std::vector<double>& grid,
                                const std::function<std::pair<double, Column>(double)>& at,
                                double level_sd, double level_ci) {
  std::vector<double> values;
  for (double t : grid) values.push_back(at(t).first);
  const std::size_t i =
      std::size_t(std::min_element(values.begin(), values.end()) - values.begin());
  double t = grid[i], floor = values[i];
  const auto f = [&](double u) { return at(u).first; };
  if (i > 0 && i + 1 < grid.size())
    std::tie(t, floor) = brent(f, grid[i - 1], t, grid[i + 1], floor);
  ProfileResult r;
  r.best = t;
  r.column = at(t).second;
  r.sd = level_set(grid, values, floor + level_sd, f);
  r.interval = level_set(grid, values, floor + level_ci, f);
  return r;
}

struct Grids {
  std::vector<double> powers_coarse, powers_fine;
  double step_coarse = 0.0, step_fine = 0.0;
  std::vector<double> delta;  // of the exponential excess
};

std::vector<double> edge_grid(double nearest, double max_edge, double step) {
  std::vector<double> edges;
  for (double edge = nearest + step; edge <= max_edge + 1e-12; edge += step) edges.push_back(edge);
  return edges;
}

// The edges' intervals when the model does not hold exactly. The profile likelihood's width comes
// from the curvature of χ² in ℓ near its minimum; where the data's departure is not of the
// model's shape — real layers are not exactly A((ℓ − s)/(ℓ − s₀))² — χ²(ℓ) is flatter far from
// the minimum than its curvature says and has secondary minima, and noise moves ℓ̂ between them
// more than the Δχ² levels allow. Measured on profiles of the real Fig. 2 shape with independent
// noise at the stated errors (bench/layer_coverage.py): the 95% intervals covered the noise-free
// profile's edge in 84–86% of 200 draws at 32,000 and at 100,000 collisions per particle's
// noise, and ℓ̂ scattered 1.8–2× the reported sd. (A sandwich variance at the minimum, which
// corrects the curvature for the misfit, brought 89–92%: the problem is not local.)
//
// So each edge also gets a perturbation bootstrap: the whitened data plus B fresh draws of the
// noise (z ~ N(0, I) in Σ's range), every draw refitted over the same candidates as the fit
// (both walls together): ℓ̂*. The interval is Efron's bias-corrected percentile interval of the
// ℓ̂* — [q(Φ(2z₀ + z_{α/2})), q(Φ(2z₀ + z_{1−α/2}))], z₀ = Φ⁻¹(share of ℓ̂* below ℓ̂) — and the
// reported interval is the hull of it and the profile likelihood's (where the model holds both
// are right; the hull costs 1.5–2.5 points of coverage there); the sd the larger of the two
// half-widths at 68%. Two other bootstrap intervals were tried: the basic (reflected) one,
// right to first order, under-covers on the real shape (89% at Fig. 2's hot wall), because where
// noise has pushed ℓ̂ far out the draws mostly fall back (the law of the shift depends on where ℓ̂
// lies: it is not a pivot); the hull of the basic and the plain percentile ones over-covers
// (98–99%). Coverage with the bias-corrected interval: bench/layer_coverage.py and
// docs/knudsen-layer.md ("Real shapes"); tests/compare/test_change_point.cpp asserts 90–98% on
// the model's own shape and on Fig. 2's real one. The decay length keeps its profile interval:
// its bootstrap on the profile's δ grid (19% steps, as wide as δ's scatter) under-covered, and
// on a 4× finer one it over-covered Fig. 2 (99%) without mending Fig. 5's hot wall (88%).
// The candidates' projections do not depend on the data, so a draw costs one product Vᵀz and
// the pair search: B = 500 take about 20 ms.
//
// Returns the refitted edges per wall.
std::array<std::vector<double>, 2> bootstrap_draws(const std::array<const Candidates*, 2>& walls,
                                                   const Room& room,
                                                   const ChangePointSettings& settings,
                                                   Eigen::Index residuals) {
  std::array<Candidates, 2> star;
  for (int w = 0; w < 2; ++w)
    if (walls[std::size_t(w)]) star[std::size_t(w)] = *walls[std::size_t(w)];
  const bool both = walls[0] && walls[1];
  const MatrixXd cross = both ? MatrixXd(walls[0]->V.transpose() * walls[1]->V) : MatrixXd();
  // the pairs that leave room, once (the search below is the draws' whole cost)
  Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic> allowed(cross.rows(), cross.cols());
  for (Eigen::Index a = 0; a < cross.rows(); ++a)
    for (Eigen::Index b = 0; b < cross.cols(); ++b)
      allowed(a, b) =
          room(reach(walls[0]->columns[std::size_t(a)]), reach(walls[1]->columns[std::size_t(b)]));
  std::mt19937_64 random(settings.seed + 1);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::array<std::vector<double>, 2> draws;
  VectorXd z(residuals);
  for (int draw = 0; draw < settings.interval_draws; ++draw) {
    for (Eigen::Index r = 0; r < residuals; ++r) z[r] = normal(random);
    for (int w = 0; w < 2; ++w) {
      const Candidates* c = walls[std::size_t(w)];
      if (c) star[std::size_t(w)].vr = c->vr + c->V.transpose() * z;
    }
    std::array<std::optional<Eigen::Index>, 2> best;
    double least = infinity;  // χ² less the draw's rss, the same for every candidate
    if (both) {
      for (Eigen::Index b = 0; b < cross.cols(); ++b) {
        for (Eigen::Index a = 0; a < cross.rows(); ++a) {
          if (!allowed(a, b)) continue;
          const double chi2 = pair_chi2(Problem::Base{}, star[0].vr[a], star[0].vv[a],
                                        star[1].vr[b], star[1].vv[b], cross(a, b));
          if (chi2 < least) {
            least = chi2;
            best = {a, b};
          }
        }
      }
    } else {
      const int w = walls[0] ? 0 : 1;
      const Candidates& c = star[std::size_t(w)];
      for (Eigen::Index a = 0; a < c.V.cols(); ++a) {
        const double e = reach(c.columns[std::size_t(a)]);
        if (!(w == 0 ? room(e, 0.0) : room(0.0, e))) continue;
        const double chi2 = single_chi2(Problem::Base{}, c, a);
        if (chi2 < least) {
          least = chi2;
          best[std::size_t(w)] = a;
        }
      }
    }
    for (int w = 0; w < 2; ++w) {
      if (best[std::size_t(w)])
        draws[std::size_t(w)].push_back(
            star[std::size_t(w)].columns[std::size_t(*best[std::size_t(w)])].edge);
    }
  }
  return draws;
}

// The bias-corrected percentile interval of the draws of an edge fitted at `best`, merged into
// the profile likelihood's (hull); an upper end at the grid's last edge is open (the lower end
// is at least the nearest point already). Returns the draws' sd (half their central 68%), or NaN
// when there are too few draws.
double merge_bootstrap(std::vector<double> d, double best, double last, double confidence,
                       Interval& interval) {
  if (d.size() < 20) return nan;
  std::sort(d.begin(), d.end());
  const auto q = [&](double p) {
    return gsl_stats_quantile_from_sorted_data(d.data(), 1, d.size(), p);
  };
  const double n = double(d.size());
  const double below =
      double(std::count_if(d.begin(), d.end(), [&](double v) { return v < best; })) +
      0.5 * double(std::count(d.begin(), d.end(), best));
  const double z0 = gsl_cdf_ugaussian_Pinv(std::clamp(below / n, 0.5 / n, 1.0 - 0.5 / n));
  const double z = gsl_cdf_ugaussian_Pinv(0.5 + 0.5 * confidence);
  const double low = q(gsl_cdf_ugaussian_P(2.0 * z0 - z));
  const double high = q(gsl_cdf_ugaussian_P(2.0 * z0 + z));
  if (interval.low) interval.low = std::min(*interval.low, low);
  if (interval.high) {
    if (high >= last - 1e-12)
      interval.high.reset();
    else
      interval.high = std::max(*interval.high, high);
  }
  return 0.5 * (q(0.841344746) - q(0.158655254));
}

}  // namespace

ChangePointFit fit_change_points(const std::vector<double>& x_all, const std::vector<double>& y_all,
                                 const std::vector<double>& covariance_all,
                                 const std::vector<bool>& use,
                                 const ChangePointSettings& settings) {
  const std::size_t n_all = x_all.size();
  if (y_all.size() != n_all || use.size() != n_all || covariance_all.size() != n_all * n_all) {
    throw std::invalid_argument("fit_change_points: inputs of different lengths");
  }
  ChangePointFit fit;
  std::vector<std::size_t> index;
  for (std::size_t i = 0; i < n_all; ++i)
    if (use[i]) index.push_back(i);
  const int n = int(index.size());
  fit.used_points = n;
  fit.fitted.assign(n_all, nan);
  if (n < settings.min_points) {
    fit.failure = "too few points (" + std::to_string(n) +
                  ") to tell a layer from the interior; at least " +
                  std::to_string(settings.min_points) + " are needed";
    return fit;
  }
  std::vector<double> x(static_cast<std::size_t>(n)), y(static_cast<std::size_t>(n));
  MatrixXd covariance(n, n);
  for (int a = 0; a < n; ++a) {
    x[std::size_t(a)] = x_all[index[std::size_t(a)]];
    y[std::size_t(a)] = y_all[index[std::size_t(a)]];
    for (int b = 0; b < n; ++b) {
      covariance(a, b) = covariance_all[index[std::size_t(a)] * n_all + index[std::size_t(b)]];
    }
  }
  std::optional<Problem> built;
  try {
    built.emplace(x, y, covariance, settings);
  } catch (const std::domain_error& e) {
    fit.failure = e.what();
    return fit;
  }
  const Problem& problem = *built;
  const double h = problem.spacing();
  const bool one_shape = !(settings.max_power > settings.min_power);
  const Grids grids{linear_grid(settings.min_power, settings.max_power, one_shape ? 1 : 5),
                    linear_grid(settings.min_power, settings.max_power, one_shape ? 1 : 17),
                    h / 2.0, h / 8.0, log_grid(h / 8.0, 4.0, 41)};
  const Room room(x, settings.min_interior_points);
  const Problem::Base plateau = problem.base({});

  // The noise draws of the tests' null distributions, made when a test first needs them.
  MatrixXd normals;
  const auto null_draws = [&]() -> const MatrixXd& {
    if (normals.size() == 0) {
      std::mt19937_64 random(settings.seed);
      std::normal_distribution<double> normal(0.0, 1.0);
      normals.resize(problem.residuals(), settings.null_draws);
      for (Eigen::Index c = 0; c < normals.cols(); ++c)
        for (Eigen::Index r = 0; r < normals.rows(); ++r) normals(r, c) = normal(random);
    }
    return normals;
  };

  // The hinges tried at each wall: every edge of the grid (up to max_edge) with every shape.
  std::array<Candidates, 2> coarse, fine;
  for (int w = 0; w < 2; ++w) {
    coarse[std::size_t(w)] =
        candidates(problem, plateau,
                   hinges(w, edge_grid(problem.nearest(w), settings.max_edge, grids.step_coarse),
                          grids.powers_coarse));
    fine[std::size_t(w)] =
        candidates(problem, plateau,
                   hinges(w, edge_grid(problem.nearest(w), settings.max_edge, grids.step_fine),
                          grids.powers_fine));
  }
  const auto fit_walls = [&](const std::array<bool, 2>& in) {
    return best_fit(plateau, {in[0] ? &fine[0] : nullptr, in[1] ? &fine[1] : nullptr}, room);
  };

  // Backward elimination: fit both walls' departures together, test each against the model
  // without it (the other wall's departure kept at its best), drop the least significant one
  // that fails, repeat. A wall dropped keeps the p-value that dropped it.
  std::array<bool, 2> included{true, true};
  Joint joint = fit_walls(included);
  for (int round = 0; round < 2; ++round) {
    int worst = -1;
    for (int w = 0; w < 2; ++w) {
      if (!included[std::size_t(w)]) continue;
      std::vector<Column> fixed;
      const auto& other = joint.best[std::size_t(1 - w)];
      if (included[std::size_t(1 - w)] && other) {
        fixed.push_back(fine[std::size_t(1 - w)].columns[std::size_t(*other)]);
      }
      const double other_edge = fixed.empty() ? 0.0 : reach(fixed.front());
      std::vector<Column> tried;
      for (const Column& c : coarse[std::size_t(w)].columns) {
        if (w == 0 ? room(c.edge, other_edge) : room(other_edge, c.edge)) tried.push_back(c);
      }
      const auto [statistic, p] =
          likelihood_ratio_test(problem, problem.base(fixed), tried, null_draws);
      fit.wall[std::size_t(w)].statistic = statistic;
      fit.wall[std::size_t(w)].p_value = p;
      if (p >= settings.significance && (worst < 0 || p > fit.wall[std::size_t(worst)].p_value)) {
        worst = w;
      }
    }
    if (worst < 0) break;
    included[std::size_t(worst)] = false;
    if (!included[0] && !included[1]) break;
    joint = fit_walls(included);
  }

  // The profile likelihood of each kept wall's edge, minimised over its shape and the other
  // wall's departure; levels from the χ²(1) law (GSL's quantiles).
  const double level_sd = gsl_cdf_chisq_Pinv(0.682689492137086, 1);
  const double level_ci = gsl_cdf_chisq_Pinv(settings.confidence, 1);
  std::array<std::optional<Column>, 2> hinge;
  for (int w = 0; w < 2; ++w) {
    if (included[std::size_t(w)] && joint.best[std::size_t(w)]) {
      hinge[std::size_t(w)] =
          fine[std::size_t(w)].columns[std::size_t(*joint.best[std::size_t(w)])];
    }
  }
  for (int w = 0; w < 2; ++w) {
    if (!hinge[std::size_t(w)]) continue;
    const Candidates* other = hinge[std::size_t(1 - w)] ? &fine[std::size_t(1 - w)] : nullptr;
    const auto at = [&](double edge) {
      std::pair<double, Column> best{infinity, Column{Column::Kind::hinge, w, edge, 0.0}};
      for (double m : grids.powers_fine) {
        const Column c{Column::Kind::hinge, w, edge, m};
        const double value = profile_chi2(problem, plateau, w, c, other, room);
        if (value < best.first) best = {value, c};
      }
      return best;
    };
    const std::vector<double> edges =
        edge_grid(problem.nearest(w), settings.max_edge, grids.step_fine);
    const ProfileResult r = profile_parameter(edges, at, level_sd, level_ci);
    hinge[std::size_t(w)] = r.column;
    WallDeparture& d = fit.wall[std::size_t(w)];
    d.present = true;
    d.edge = r.best;
    d.power = r.column.shape;
    d.edge_interval = r.interval;
    Interval sd = r.sd;
    // A layer the test finds reaches beyond the nearest point: the least edge tried is the
    // data's own lower bound.
    if (!sd.low) sd.low = problem.nearest(w);
    if (!d.edge_interval.low) d.edge_interval.low = problem.nearest(w);
    d.edge_sd = half_width(sd);
  }

  if (settings.interval_draws > 0 && (hinge[0] || hinge[1])) {
    // with a free shape the fine grids hold 17 shapes per edge (3·10⁶ pairs a draw): the coarse
    // ones (5 shapes, edges h/2 apart) keep the bootstrap at the fixed shape's cost
    const auto& grid = one_shape ? fine : coarse;
    const auto draws =
        bootstrap_draws({hinge[0] ? &grid[0] : nullptr, hinge[1] ? &grid[1] : nullptr}, room,
                        settings, problem.residuals());
    for (int w = 0; w < 2; ++w) {
      if (!hinge[std::size_t(w)]) continue;
      WallDeparture& d = fit.wall[std::size_t(w)];
      const double sd =
          merge_bootstrap(draws[std::size_t(w)], d.edge, grid[std::size_t(w)].columns.back().edge,
                          settings.confidence, d.edge_interval);
      if (std::isfinite(d.edge_sd) && std::isfinite(sd)) d.edge_sd = std::max(d.edge_sd, sd);
    }
  }

  // The final fit: generalised least squares at the fitted edges and shapes.
  std::vector<Column> kept;
  for (int w = 0; w < 2; ++w)
    if (hinge[std::size_t(w)]) kept.push_back(*hinge[std::size_t(w)]);
  const int k0 = settings.baseline_degree + 1;
  MatrixXd X(problem.residuals(), k0 + Eigen::Index(kept.size()));
  MatrixXd raw(n, k0 + Eigen::Index(kept.size()));
  raw.leftCols(k0) = problem.baseline();
  for (std::size_t c = 0; c < kept.size(); ++c)
    raw.col(k0 + Eigen::Index(c)) = problem.column(kept[c]);
  for (Eigen::Index c = 0; c < raw.cols(); ++c) X.col(c) = problem.white(raw.col(c));
  const Eigen::LDLT<MatrixXd> ldlt(X.transpose() * X);
  const VectorXd beta = ldlt.solve(X.transpose() * problem.whitened_data());
  const MatrixXd beta_covariance = ldlt.solve(MatrixXd::Identity(X.cols(), X.cols()));
  fit.baseline.assign(beta.data(), beta.data() + k0);
  for (int a = 0; a < k0; ++a)
    for (int b = 0; b < k0; ++b) fit.baseline_covariance.push_back(beta_covariance(a, b));
  const VectorXd fitted = raw * beta;
  for (int a = 0; a < n; ++a) fit.fitted[index[std::size_t(a)]] = fitted[a];
  for (std::size_t c = 0; c < kept.size(); ++c) {
    fit.wall[std::size_t(kept[c].wall)].departure_at_nearest = beta[k0 + Eigen::Index(c)];
  }
  fit.chi2 = (problem.whitened_data() - X * beta).squaredNorm();
  fit.dof = problem.residuals() - k0 - (one_shape ? 2 : 3) * int(kept.size());
  fit.fit_p_value = fit.dof > 0 ? gsl_cdf_chisq_Q(fit.chi2, fit.dof) : nan;

  // The decay length of an exponential excess at the walls with a layer: the second model, both
  // walls' excesses fitted together, each one's profile likelihood in log δ (the other's δ
  // minimised on its grid). The ends of the grid are open: δ below h/8 (a step at the nearest
  // point) or above 4 L (an excess straight across the domain, one with the plateau).
  std::array<Candidates, 2> tails;
  for (int w = 0; w < 2; ++w) {
    if (!hinge[std::size_t(w)]) continue;
    std::vector<Column> columns;
    for (double delta : grids.delta) columns.push_back({Column::Kind::tail, w, 0.0, delta});
    tails[std::size_t(w)] = candidates(problem, plateau, columns);
  }
  std::vector<double> log_delta;
  for (double delta : grids.delta) log_delta.push_back(std::log(delta));
  for (int w = 0; w < 2; ++w) {
    if (!hinge[std::size_t(w)]) continue;
    const Candidates* other = hinge[std::size_t(1 - w)] ? &tails[std::size_t(1 - w)] : nullptr;
    const auto at = [&](double t) {
      const Column c{Column::Kind::tail, w, 0.0, std::exp(t)};
      return std::pair{profile_chi2(problem, plateau, w, c, other, room), c};
    };
    const ProfileResult r = profile_parameter(log_delta, at, level_sd, level_ci);
    const auto to_delta = [](const Interval& i) {
      return Interval{i.low ? std::optional(std::exp(*i.low)) : std::nullopt,
                      i.high ? std::optional(std::exp(*i.high)) : std::nullopt};
    };
    WallDeparture& d = fit.wall[std::size_t(w)];
    d.decay_length = std::exp(r.best);
    d.decay_length_interval = to_delta(r.interval);
    d.decay_length_sd = half_width(to_delta(r.sd));
  }
  return fit;
}

}  // namespace knudsen::compare
