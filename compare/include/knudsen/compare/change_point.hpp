#pragma once
// The change-point model of a signal across the domain: where a Knudsen layer begins, as a
// measurement (docs/knudsen-layer.md, "The change-point detector"). The signal y (the heat-flux
// error, or dT/dx) at the points x ∈ [0, 1], with its full covariance Σ, is fitted by
// generalised least squares with
//
//   y(x) = p(x) + Σ_w A_w ((ℓ_w − s_w)/(ℓ_w − s_w,0))^{m_w}  for s_w < ℓ_w  (0 beyond),
//
// p a polynomial in x (the interior plateau: a straight line for the heat-flux error), w the two
// walls, s_w the distance from wall w (s = x at the cold wall, 1 − x at the hot wall), s_w,0 that
// of the point nearest the wall, m_w the shape (2 by default: the lowest power with a smooth onset;
// 1 would be a kink, larger ones steeper towards the wall). The departure is zero beyond ℓ_w and
// grows towards the wall; ℓ_w is the edge (the model's change point); A_w the departure at the
// nearest point.
//
//   - Is there a layer at wall w? A likelihood-ratio test of the model with that wall's departure
//     against the model without it: Λ = χ²(without) − min over (ℓ, m) of χ²(with). The change
//     point and the shape are undefined without a departure, so Λ does not follow a χ² law; its
//     null distribution is simulated from Σ (exact for Gaussian noise: Λ is the largest squared
//     projection of the whitened residual on the departures' directions).
//   - The edge: its profile likelihood, with the interval where χ² − χ²_min stays within the χ²(1)
//     quantile (1 for one standard deviation, 3.84 for 95%).
//   - A threshold-free thickness beside it, from a second model of the same data: the decay
//     length δ_w of an exponential excess, y(x) = p(x) + Σ_w B_w exp(−(s_w − s_w,0)/δ_w), for the
//     walls where a layer is found, with its profile-likelihood interval.
//
// Coverage, bias and false-layer rates of this detector on synthetic profiles are measured in
// tests/compare/test_change_point.cpp and quoted in docs/knudsen-layer.md.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace knudsen::compare {

struct ChangePointSettings {
  int baseline_degree = 1;  // the interior plateau: a polynomial of this degree in x
  // The departure's shape m ∈ [min_power, max_power]. The default, m = 2, is the lowest power
  // whose onset is smooth (the departure and its slope vanish at the edge); a free m trades
  // precision for the edge against the shape (docs/knudsen-layer.md measures both).
  double min_power = 2.0;
  double max_power = 2.0;
  double significance = 0.01;   // a layer is reported at a wall when the test's p-value is below
  double confidence = 0.95;     // of the intervals
  int null_draws = 1000;        // simulated noise draws for the test's null distribution
  std::uint64_t seed = 1;       // of those draws: the same input gives the same report
  int interval_draws = 500;     // the edges' perturbation bootstrap (0: profile likelihood only)
  int min_points = 8;           // fewer used points cannot separate two layers from an interior
  int min_interior_points = 4;  // points that no departure reaches, at any edge tried
  double max_edge = 0.5;        // a layer reaches at most this far from its wall (units of L):
                                // beyond, a departure from one wall could stand in for the
                                // plateau and the other wall's layer
};

// A range [low, high]; nullopt for an end the data do not bound (within the range searched).
struct Interval {
  std::optional<double> low;
  std::optional<double> high;
};

struct WallDeparture {
  bool present = false;    // the test rejects "no layer at this wall"
  double statistic = 0.0;  // Λ = χ²(without) − χ²(with)
  double p_value = 1.0;    // P(Λ ≥ observed | no layer), from the simulated null; when Λ is far
                           // beyond every draw, the bound P(χ²_{n−k} ≥ Λ) (Λ is at most the
  // whitened residual's squared norm, a χ² with n − k degrees of freedom)
  // Filled when present:
  double edge = 0.0;       // ℓ, distance from the wall (units of L): the best fit
  double edge_sd = 0.0;    // the larger of half the width of {ℓ: Δχ² ≤ 1} (NaN when that is
                           // unbounded) and half the bootstrap's central 68% range
  Interval edge_interval;  // the hull of {ℓ: Δχ² ≤ χ²(1) quantile at `confidence`} and the
                           // perturbation bootstrap's interval (change_point.cpp says why)
  double power = 1.0;         // m of the best fit
  double departure_at_nearest = 0.0;   // A: the fitted departure at the nearest point
  std::optional<double> decay_length;  // δ of the exponential excess; nullopt: no fit
  double decay_length_sd = 0.0;        // NaN when unbounded
  Interval decay_length_interval;
};

struct ChangePointFit {
  std::string failure;                // set when the model cannot be fitted: the reason
  std::array<WallDeparture, 2> wall;  // [0] cold (x = 0), [1] hot (x = 1)
  // The plateau p(x) = Σ_k c_k (x − 1/2)^k and the covariance of its coefficients (row-major,
  // (degree+1)²), at the fitted edges and shapes.
  std::vector<double> baseline;
  std::vector<double> baseline_covariance;
  std::vector<double> fitted;  // the model at every point (NaN at unused points)
  double chi2 = 0.0;           // of the fitted model
  int dof = 0;  // rank of Σ − fitted parameters (per layer: A, ℓ, and m when it is free)
  double fit_p_value = 0.0;  // P(χ²_dof ≥ chi2): small when the model or the errors are wrong
  int used_points = 0;
};

// Fits the model to the points with use[i] set. covariance: n × n, row-major, of all n points
// (the unused rows and columns are ignored). Throws std::invalid_argument on inconsistent sizes.
ChangePointFit fit_change_points(const std::vector<double>& x, const std::vector<double>& y,
                                 const std::vector<double>& covariance,
                                 const std::vector<bool>& use,
                                 const ChangePointSettings& settings = {});

}  // namespace knudsen::compare
