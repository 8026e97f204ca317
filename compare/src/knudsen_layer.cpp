#include "knudsen/compare/knudsen_layer.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>

#include <fmt/format.h>

#include "knudsen/common/error.hpp"

namespace knudsen::compare {

namespace {

double median(std::vector<double> values) {
  if (values.empty()) throw std::logic_error("median of nothing");
  const std::size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + mid, values.end());
  const double upper = values[mid];
  if (values.size() % 2 == 1) return upper;
  return 0.5 * (upper + *std::max_element(values.begin(), values.begin() + mid));
}

// Distances from the wall, ascending, with ν at each: the profile seen from one wall.
struct FromWall {
  std::vector<double> s;
  std::vector<double> nu;
};

FromWall from_wall(const std::vector<double>& x, const std::vector<double>& nu, Wall wall) {
  FromWall f{x, nu};
  if (wall == Wall::hot) {
    for (double& xi : f.s) xi = 1.0 - xi;
    std::reverse(f.s.begin(), f.s.end());
    std::reverse(f.nu.begin(), f.nu.end());
  }
  return f;
}

// ∫ν ds from the wall to s_k for each point k (ν held at ν_0 between the wall and s_0,
// linear between points).
std::vector<double> cumulative_solids(const FromWall& f) {
  std::vector<double> cumulative(f.s.size());
  cumulative[0] = f.nu[0] * f.s[0];
  for (std::size_t k = 1; k < f.s.size(); ++k) {
    cumulative[k] = cumulative[k - 1] + 0.5 * (f.nu[k - 1] + f.nu[k]) * (f.s[k] - f.s[k - 1]);
  }
  return cumulative;
}

// A robust straight line: the Theil–Sen estimator (median of the pairwise slopes; intercept the
// median of y − slope x). Insensitive to up to ~29% of outlying points.
struct Line {
  double intercept = 0.0;
  double slope = 0.0;
  double at(double x) const { return intercept + slope * x; }
};

Line theil_sen(const std::vector<double>& x, const std::vector<double>& y,
               const std::vector<std::size_t>& use) {
  std::vector<double> slopes;
  for (std::size_t a = 0; a < use.size(); ++a) {
    for (std::size_t b = a + 1; b < use.size(); ++b) {
      slopes.push_back((y[use[b]] - y[use[a]]) / (x[use[b]] - x[use[a]]));
    }
  }
  Line line;
  line.slope = median(slopes);
  std::vector<double> intercepts;
  for (std::size_t i : use) intercepts.push_back(y[i] - line.slope * x[i]);
  line.intercept = median(intercepts);
  return line;
}

// The spread of re-drawn values: half their central 68% interval (the standard deviation for a
// normal spread, but not inflated by the occasional draw whose layer ends at a noise dip a strip
// early). Zero for fewer than two values.
double robust_spread(std::vector<double> values) {
  if (values.size() < 2) return 0.0;
  std::sort(values.begin(), values.end());
  const auto quantile = [&](double p) {
    const double position = p * double(values.size() - 1);
    const std::size_t below = static_cast<std::size_t>(position);
    const std::size_t above = std::min(below + 1, values.size() - 1);
    return values[below] + (position - double(below)) * (values[above] - values[below]);
  };
  return 0.5 * (quantile(0.8413) - quantile(0.1587));
}

// One pass of the detector on one realisation of the signal (definition in
// docs/knudsen-layer.md).
struct RawDetection {
  std::string failure;                // no plateau could be established
  std::optional<double> distance[2];  // cold, hot
  std::string note[2];
  double resolution[2] = {0.0, 0.0};  // spacing of the two points bracketing the edge
  Line plateau;
};

RawDetection detect_once(const std::vector<double>& x, const std::vector<double>& value,
                         const std::vector<double>& sigma, const EdgeCriterion& criterion,
                         const DetectorSettings& settings) {
  RawDetection result;
  const std::size_t n = x.size();
  if (n < static_cast<std::size_t>(settings.min_points)) {
    result.failure =
        fmt::format("too few points ({}) to tell a layer from the interior; at least {} are needed",
                    n, settings.min_points);
    return result;
  }
  // Start from the middle half of the profile as the interior.
  const double span = x.back() - x.front();
  std::size_t core_begin = 0, core_end = n;  // [begin, end)
  while (x[core_begin] < x.front() + 0.25 * span) ++core_begin;
  while (x[core_end - 1] > x.back() - 0.25 * span) --core_end;

  double threshold = criterion.threshold;
  for (int pass = 0; pass < 20; ++pass) {
    if (core_end < core_begin + 4) {
      result.failure =
          "no interior plateau is left between the two layers (they may fill the "
          "domain)";
      return result;
    }
    std::vector<std::size_t> core(core_end - core_begin);
    std::iota(core.begin(), core.end(), core_begin);
    Line plateau = theil_sen(x, value, core);
    const auto scale_of = [&](const Line& line) {
      double largest = 0.0;
      for (std::size_t i : core) largest = std::max(largest, std::abs(line.at(x[i])));
      return largest;
    };
    if (criterion.kind == EdgeCriterion::Kind::relative_to_plateau) {
      threshold = criterion.threshold * scale_of(plateau);
      std::vector<double> core_sigma;
      for (std::size_t i : core) core_sigma.push_back(sigma[i]);
      if (!(scale_of(plateau) > 2.0 * median(core_sigma)) || !(threshold > 0.0)) {
        result.failure = "no gradient in the interior (above its noise) to compare the walls with";
        return result;
      }
    }
    // Fit only to the points whose noise is below the threshold (the others cannot inform it).
    std::vector<std::size_t> informative;
    for (std::size_t i : core)
      if (sigma[i] <= threshold) informative.push_back(i);
    if (informative.size() < 3) {
      result.failure = fmt::format(
          "the interior is too noisy: fewer than 3 interior points have a standard error below "
          "the detection threshold ({:.3g})",
          threshold);
      return result;
    }
    plateau = theil_sen(x, value, informative);
    if (criterion.kind == EdgeCriterion::Kind::relative_to_plateau) {
      threshold = criterion.threshold * scale_of(plateau);
    }
    std::vector<double> residual;
    for (std::size_t i : informative) residual.push_back(std::abs(value[i] - plateau.at(x[i])));
    if (1.4826 * median(residual) > threshold) {
      result.failure = fmt::format(
          "no plateau: the interior itself scatters by more than the detection threshold "
          "({:.3g})",
          threshold);
      return result;
    }
    result.plateau = plateau;

    // Walk from each wall towards the interior while the points stay in the layer.
    std::size_t last_in_layer[2] = {n, n};  // n: none
    for (int w = 0; w < 2; ++w) {
      const auto index = [&](std::size_t k) { return w == 0 ? k : n - 1 - k; };
      const auto departure = [&](std::size_t k) {
        return std::abs(value[index(k)] - plateau.at(x[index(k)]));
      };
      result.distance[w].reset();
      result.note[w].clear();
      // Noise larger than the signal: the point nearest the wall is noisier than the threshold
      // and its departure is not significant (within two standard errors of the plateau).
      if (sigma[index(0)] > threshold && departure(0) < 2.0 * sigma[index(0)]) {
        result.note[w] = fmt::format(
            "the noise near the wall (standard error {:.3g}) exceeds the detection threshold "
            "({:.3g}) and the departure there ({:.3g}) is not significant: the data cannot "
            "resolve the layer",
            sigma[index(0)], threshold, departure(0));
        continue;
      }
      std::size_t k = 0;
      std::optional<std::size_t> last;
      for (; k < n; ++k) {
        const double d = departure(k);
        if (d > threshold) {
          last = k;
          continue;
        }
        const bool next_in_layer = k + 1 < n && departure(k + 1) > threshold;
        if (next_in_layer && d > threshold - settings.dip_tolerance * sigma[index(k)]) continue;
        break;
      }
      if (!last) {
        result.note[w] = fmt::format(
            "none resolved: the point nearest the wall (at distance {:.4g}) already agrees with "
            "the interior",
            w == 0 ? x.front() : 1.0 - x.back());
        continue;
      }
      if (*last + 1 >= n) {
        result.failure = "the layer from one wall reaches the other: no interior plateau";
        return result;
      }
      last_in_layer[w] = index(*last);
      // Linear interpolation of the crossing of the threshold between the last point in the
      // layer and the next one.
      const double a = departure(*last), b = departure(*last + 1);
      const double x_in = x[index(*last)], x_out = x[index(*last + 1)];
      const double fraction = a > b ? std::clamp((a - threshold) / (a - b), 0.0, 1.0) : 0.5;
      const double crossing = x_in + fraction * (x_out - x_in);
      result.distance[w] = w == 0 ? crossing : 1.0 - crossing;
      result.resolution[w] = std::abs(x_out - x_in);
    }
    // The interior is what lies between the layers, one point clear of each: it grows towards a
    // wall where no layer was found and shrinks where one was. Repeat until it stops changing.
    const std::size_t begin = last_in_layer[0] == n ? 0 : last_in_layer[0] + 2;
    const std::size_t end =
        last_in_layer[1] == n ? n : last_in_layer[1] - std::min<std::size_t>(1, last_in_layer[1]);
    if (begin == core_begin && end == core_end) return result;
    core_begin = begin;
    core_end = std::max(begin, end);
  }
  return result;
}

}  // namespace

double mean_free_paths(const std::vector<double>& x, const std::vector<double>& nu, double diameter,
                       Wall wall, double distance) {
  const FromWall f = from_wall(x, nu, wall);
  const std::vector<double> cumulative = cumulative_solids(f);
  double integral;
  if (distance <= f.s[0]) {
    integral = f.nu[0] * distance;
  } else if (distance >= f.s.back()) {
    integral = cumulative.back() + f.nu.back() * (distance - f.s.back());
  } else {
    std::size_t k = 0;
    while (f.s[k + 1] < distance) ++k;
    const double h = f.s[k + 1] - f.s[k], t = distance - f.s[k];
    integral = cumulative[k] + f.nu[k] * t + 0.5 * (f.nu[k + 1] - f.nu[k]) / h * t * t;
  }
  return 6.0 * integral / diameter;
}

std::optional<double> mean_free_path_distance(const std::vector<double>& x,
                                              const std::vector<double>& nu, double diameter,
                                              Wall wall, double ratio) {
  const FromWall f = from_wall(x, nu, wall);
  const std::vector<double> cumulative = cumulative_solids(f);
  const double target = ratio * diameter / 6.0;  // ∫ν ds over the layer
  if (target <= cumulative[0]) return target / f.nu[0];
  for (std::size_t k = 0; k + 1 < f.s.size(); ++k) {
    if (cumulative[k + 1] < target) continue;
    // Solve cumulative[k] + ν_k t + (ν_{k+1} − ν_k)/(2h) t² = target for t in [0, h].
    const double h = f.s[k + 1] - f.s[k];
    const double a = 0.5 * (f.nu[k + 1] - f.nu[k]) / h, b = f.nu[k], c = cumulative[k] - target;
    const double t = std::abs(a) < 1e-14 * b / h
                         ? -c / b
                         : 2.0 * -c / (b + std::sqrt(std::max(0.0, b * b - 4.0 * a * c)));
    return f.s[k] + t;
  }
  return std::nullopt;
}

EdgePair detect_edges(const Signal& signal, const EdgeCriterion& criterion,
                      const DetectorSettings& settings) {
  const std::size_t n = signal.x.size();
  if (signal.value.size() != n || (signal.sigma && signal.sigma->size() != n)) {
    throw std::invalid_argument("detect_edges: columns of different lengths");
  }
  EdgePair pair;
  // Standard errors: given, or estimated from the interior scatter about the plateau.
  std::vector<double> sigma;
  if (signal.sigma) {
    sigma = *signal.sigma;
  } else {
    const RawDetection first =
        detect_once(signal.x, signal.value, std::vector<double>(n, 0.0), criterion, settings);
    std::vector<double> residual;
    const double span = signal.x.back() - signal.x.front();
    for (std::size_t i = 0; i < n; ++i) {
      if (std::abs(signal.x[i] - signal.x.front() - 0.5 * span) <= 0.25 * span) {
        residual.push_back(std::abs(signal.value[i] - first.plateau.at(signal.x[i])));
      }
    }
    const double scale = residual.empty() ? 0.0 : 1.4826 * median(residual);
    sigma.assign(n, scale);
  }

  const RawDetection best = detect_once(signal.x, signal.value, sigma, criterion, settings);
  if (!best.failure.empty()) {
    pair.failure = best.failure;
    pair.cold.note = pair.hot.note = best.failure;
    return pair;
  }
  pair.plateau_at_centre = best.plateau.at(0.5 * (signal.x.front() + signal.x.back()));

  // Uncertainty: re-draw the signal within its standard errors and re-detect (a parametric
  // bootstrap); add the resolution of the point spacing (uniform within it: spacing/√12).
  std::mt19937_64 random(settings.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> draws[2];
  std::vector<double> plateaus;
  const double centre = 0.5 * (signal.x.front() + signal.x.back());
  std::vector<double> redrawn(n);
  for (int b = 0; b < settings.bootstrap_draws; ++b) {
    if (signal.redraw) {
      redrawn = signal.redraw(random);
    } else {
      for (std::size_t i = 0; i < n; ++i) redrawn[i] = signal.value[i] + sigma[i] * normal(random);
    }
    const RawDetection d = detect_once(signal.x, redrawn, sigma, criterion, settings);
    if (!d.failure.empty()) continue;
    plateaus.push_back(d.plateau.at(centre));
    for (int w = 0; w < 2; ++w)
      if (d.distance[w]) draws[w].push_back(*d.distance[w]);
  }
  pair.plateau_uncertainty = robust_spread(plateaus);
  Edge* edges[2] = {&pair.cold, &pair.hot};
  for (int w = 0; w < 2; ++w) {
    Edge& edge = *edges[w];
    edge.distance = best.distance[w];
    edge.note = best.note[w];
    edge.detected_fraction =
        settings.bootstrap_draws > 0 ? double(draws[w].size()) / settings.bootstrap_draws : 0.0;
    if (!edge.distance) continue;
    const double spread = robust_spread(draws[w]);
    const double resolution = best.resolution[w] / std::sqrt(12.0);
    edge.uncertainty = std::hypot(spread, resolution);
    if (edge.detected_fraction < 0.5) {
      edge.note = fmt::format("marginal: found in only {:.0f}% of noise re-draws",
                              100.0 * edge.detected_fraction);
    }
  }
  return pair;
}

const char* edge_method_name(EdgeMethod method) {
  return method == EdgeMethod::change_point ? "change-point" : "threshold";
}

namespace {

// The covariance (n × n, row-major) of a signal computed from the profile's measured quantities,
// linearised in them: Σ = Σ_j σ_j² J_j J_jᵀ, J_j the derivative of the signal at every point with
// respect to input j (q_j, T_j or ν_j; a forward difference of 10⁻³ σ_j), the inputs' errors
// independent. The differences dT/dx, dν/dx share points, so neighbouring points' errors are
// correlated (at lag 2 for the centred differences: negatively).
std::vector<double> propagated_covariance(
    const Profile& profile, const std::function<std::vector<double>(const Profile&)>& signal) {
  const std::vector<double> at = signal(profile);
  const std::size_t n = at.size();
  std::vector<double> covariance(n * n, 0.0);
  using Member = std::vector<double>& (*)(Profile&);
  const std::pair<Member, const std::optional<std::vector<double>>*> inputs[] = {
      {[](Profile& p) -> std::vector<double>& { return *p.q; }, &profile.q_se},
      {[](Profile& p) -> std::vector<double>& { return p.T; }, &profile.T_se},
      {[](Profile& p) -> std::vector<double>& { return p.nu; }, &profile.nu_se}};
  std::vector<double> column(n);
  for (const auto& [member, se] : inputs) {
    if (!*se) continue;
    for (std::size_t j = 0; j < n; ++j) {
      const double sigma = (**se)[j];
      if (!(sigma > 0.0)) continue;
      Profile perturbed = profile;
      const double step = 1e-3 * sigma;
      member(perturbed)[j] += step;
      const std::vector<double> moved = signal(perturbed);
      for (std::size_t i = 0; i < n; ++i) {
        const double derivative = (moved[i] - at[i]) / step;
        column[i] = std::isfinite(derivative) ? derivative : 0.0;
      }
      for (std::size_t a = 0; a < n; ++a) {
        if (column[a] == 0.0) continue;
        for (std::size_t b = 0; b < n; ++b)
          covariance[a * n + b] += sigma * sigma * column[a] * column[b];
      }
    }
  }
  return covariance;
}

std::string number(double value) {
  return fmt::format("{:.3g}", value);
}

// The edges of the change-point model at both walls, with the fit's summary.
struct ModelEdges {
  Edge edge[2];
  ModelSummary summary;
};

ModelEdges model_edges(const std::vector<double>& x, const std::vector<double>& value,
                       const std::vector<double>& covariance, const std::vector<bool>& use,
                       const ChangePointSettings& settings) {
  ModelEdges result;
  const ChangePointFit fit = fit_change_points(x, value, covariance, use, settings);
  ModelSummary& s = result.summary;
  s.failure = fit.failure;
  s.used_points = fit.used_points;
  for (int w = 0; w < 2; ++w) result.edge[w].method = edge_method_name(EdgeMethod::change_point);
  if (!fit.failure.empty()) {
    result.edge[0].note = result.edge[1].note = fit.failure;
    return result;
  }
  s.plateau = fit.baseline;
  s.plateau_covariance = fit.baseline_covariance;
  s.chi2 = fit.chi2;
  s.dof = fit.dof;
  s.p_value = fit.fit_p_value;
  double nearest[2] = {1.0, 1.0};
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!use[i]) continue;
    nearest[0] = std::min(nearest[0], x[i]);
    nearest[1] = std::min(nearest[1], 1.0 - x[i]);
  }
  for (int w = 0; w < 2; ++w) {
    const WallDeparture& d = fit.wall[w];
    Edge& e = result.edge[w];
    e.p_value = d.p_value;
    if (!d.present) {
      e.note = fmt::format(
          "no layer: the departure from the plateau is not significant (p = {}; a layer is "
          "reported at p < {}), and a layer thinner than the nearest point's distance ({} L) "
          "could not be seen",
          number(d.p_value), number(settings.significance), number(nearest[w]));
      continue;
    }
    e.distance = d.edge;
    e.uncertainty = d.edge_sd;
    e.interval = d.edge_interval;
    e.decay_length = d.decay_length;
    e.decay_length_uncertainty = d.decay_length_sd;
    e.decay_length_interval = d.decay_length_interval;
    e.departure_at_nearest = d.departure_at_nearest;
    e.shape_power = d.power;
    std::vector<std::string> notes;
    if (!d.edge_interval.high) {
      notes.push_back(
          "the data do not bound the edge from above: its interval reaches the farthest edge "
          "tried (the plateau needs points beyond both layers)");
    }
    if (fit.fit_p_value < 1e-3) {
      notes.push_back(fmt::format(
          "the model misfits the data (chi2 = {:.1f} for {} degrees of freedom, p = {}): the "
          "interval may be too narrow",
          fit.chi2, fit.dof, number(fit.fit_p_value)));
    }
    for (std::size_t k = 0; k < notes.size(); ++k) e.note += (k ? "; " : "") + notes[k];
  }
  return result;
}

// An edge of the threshold detector with its interval (normal: ± 1.96 standard deviations).
Edge threshold_edge(Edge edge) {
  edge.method = edge_method_name(EdgeMethod::threshold);
  if (edge.distance) {
    edge.interval = Interval{std::max(0.0, *edge.distance - 1.96 * edge.uncertainty),
                             *edge.distance + 1.96 * edge.uncertainty};
  }
  return edge;
}

// The decay length (and the model's p-value) beside a threshold edge.
void add_model_thickness(Edge& edge, const Edge& model) {
  edge.p_value = model.p_value;
  edge.decay_length = model.decay_length;
  edge.decay_length_uncertainty = model.decay_length_uncertainty;
  edge.decay_length_interval = model.decay_length_interval;
  edge.departure_at_nearest = model.departure_at_nearest;
}

// One signal's edges at both walls by the method asked for (the threshold one when the profile
// has no standard errors for the model), the decay lengths from the model where it can be fitted.
struct SignalEdges {
  Edge edge[2];
  ModelSummary model;
  std::optional<double> interior;
  double interior_uncertainty = 0.0;
  std::string failure;
};

SignalEdges signal_edges(const Signal& signal, const EdgeCriterion& criterion,
                         const std::optional<std::vector<double>>& covariance,
                         const std::vector<bool>& use, const ChangePointSettings& model_settings,
                         const LayerSettings& settings) {
  SignalEdges result;
  std::optional<ModelEdges> model;
  if (covariance) {
    model = model_edges(signal.x, signal.value, *covariance, use, model_settings);
    result.model = model->summary;
  } else {
    result.model.failure =
        "the profile gives no standard errors for this signal: the change-point model needs them";
  }
  if (settings.method == EdgeMethod::change_point && model) {
    for (int w = 0; w < 2; ++w) result.edge[w] = model->edge[w];
    result.failure = model->summary.failure;
    if (result.failure.empty()) {
      result.interior = result.model.plateau[0];
      result.interior_uncertainty = std::sqrt(result.model.plateau_covariance[0]);
    }
    return result;
  }
  const EdgePair pair = detect_edges(signal, criterion, settings.detector);
  result.edge[0] = threshold_edge(pair.cold);
  result.edge[1] = threshold_edge(pair.hot);
  result.failure = pair.failure;
  result.interior = pair.plateau_at_centre;
  result.interior_uncertainty = pair.plateau_uncertainty;
  for (int w = 0; w < 2; ++w) {
    if (model) add_model_thickness(result.edge[w], model->edge[w]);
    if (settings.method == EdgeMethod::change_point) {  // asked for the model, but it cannot run
      result.edge[w].note += std::string(result.edge[w].note.empty() ? "" : "; ") +
                             "threshold detector: " + result.model.failure;
    }
  }
  return result;
}

}  // namespace

LayerReport analyse_knudsen_layers(const theory::Closure& closure, const Profile& profile,
                                   const LayerSettings& settings) {
  const std::size_t n = profile.x.size();
  if (profile.x.front() < 0.0 || profile.x.back() > 1.0) {
    throw InputError(fmt::format(
        "x runs from {} to {}; it must lie in [0, 1] (x in units of L, walls at x = 0 and x = 1)",
        profile.x.front(), profile.x.back()));
  }
  const double d = closure.diameter();
  LayerReport report;
  report.theory = std::string(closure.name());
  report.x = profile.x;

  // The 2.5 and 5.0 mean-free-path rules.
  WallLayers* walls[2] = {&report.cold, &report.hot};
  const Wall which[2] = {Wall::cold, Wall::hot};
  for (int w = 0; w < 2; ++w) {
    walls[w]->rule_2_5 = mean_free_path_distance(profile.x, profile.nu, d, which[w], 2.5);
    walls[w]->rule_5_0 = mean_free_path_distance(profile.x, profile.nu, d, which[w], 5.0);
    if (walls[w]->rule_2_5) walls[w]->lambda_wall = *walls[w]->rule_2_5 / 2.5;
  }

  const TheoryFlux flux = theory_heat_flux(closure, profile);
  report.dT_dx = flux.dT_dx;

  // The dT/dx edge: dT/dx from the second-order differences of T, its covariance from T_se.
  {
    Signal signal{profile.x, flux.dT_dx, std::nullopt, {}};
    std::optional<std::vector<double>> covariance;
    if (profile.T_se) {
      signal.sigma = derivative_standard_error(profile.x, *profile.T_se);
      covariance =
          propagated_covariance(profile, [](const Profile& p) { return derivative(p.x, p.T); });
      signal.redraw = [&profile](std::mt19937_64& random) {
        std::normal_distribution<double> normal(0.0, 1.0);
        std::vector<double> T = profile.T;
        for (std::size_t i = 0; i < T.size(); ++i) T[i] += (*profile.T_se)[i] * normal(random);
        return derivative(profile.x, T);
      };
    }
    const SignalEdges edges = signal_edges(
        signal, {EdgeCriterion::Kind::relative_to_plateau, settings.dTdx_threshold_relative},
        covariance, std::vector<bool>(n, true), settings.dTdx_model, settings);
    report.cold.dTdx_edge = edges.edge[0];
    report.hot.dTdx_edge = edges.edge[1];
    report.dTdx_model = edges.model;
  }

  // The error edge, from the percent error E = 100 (q_theory − q)/q of the theory's heat flux,
  // with its covariance propagated from the standard errors of q, T and ν.
  if (flux.q_error_percent) {
    const auto& q = *profile.q;
    report.q_error_percent = *flux.q_error_percent;
    const bool have_se = profile.q_se || profile.T_se || profile.nu_se;
    std::optional<std::vector<double>> covariance;
    if (have_se) {
      covariance = propagated_covariance(profile, [&closure](const Profile& p) {
        return *theory_heat_flux(closure, p).q_error_percent;
      });
      report.q_error_se.resize(n);
      for (std::size_t i = 0; i < n; ++i)
        report.q_error_se[i] = std::sqrt((*covariance)[i * n + i]);
    }
    // Points where |q| is too small for a meaningful percentage are left out.
    double q_largest = 0.0;
    for (double qi : q) q_largest = std::max(q_largest, std::abs(qi));
    report.q_error_masked.assign(n, false);
    std::vector<bool> use(n, true);
    for (std::size_t i = 0; i < n; ++i) {
      const double q_se = profile.q_se ? (*profile.q_se)[i] : 0.0;
      report.q_error_masked[i] = q[i] == 0.0 || !std::isfinite(report.q_error_percent[i]) ||
                                 std::abs(q[i]) < settings.min_q_over_se * q_se ||
                                 std::abs(q[i]) < settings.min_q_fraction * q_largest;
      use[i] = !report.q_error_masked[i];
    }
    std::vector<double> value = report.q_error_percent;
    std::vector<double> sigma = have_se ? report.q_error_se : std::vector<double>(n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      if (report.q_error_masked[i]) {  // no information for the threshold detector either
        value[i] = 0.0;
        sigma[i] = std::numeric_limits<double>::infinity();
      }
    }
    const bool any_masked = std::find(use.begin(), use.end(), false) != use.end();
    Signal signal{
        profile.x, value, have_se || any_masked ? std::optional(sigma) : std::nullopt, {}};
    if (have_se) {
      // Re-draw the measured q, T and ν within their standard errors and recompute the error.
      signal.redraw = [&profile, &closure, &report](std::mt19937_64& random) {
        std::normal_distribution<double> normal(0.0, 1.0);
        Profile drawn = profile;
        const auto perturb = [&](std::vector<double>& values,
                                 const std::optional<std::vector<double>>& se) {
          if (!se) return;
          for (std::size_t i = 0; i < values.size(); ++i) values[i] += (*se)[i] * normal(random);
        };
        perturb(*drawn.q, profile.q_se);
        perturb(drawn.T, profile.T_se);
        perturb(drawn.nu, profile.nu_se);
        for (std::size_t i = 0; i < drawn.x.size(); ++i) {  // keep the closure in its domain
          drawn.T[i] = std::max(drawn.T[i], 1e-3 * profile.T[i]);
          drawn.nu[i] = std::clamp(drawn.nu[i], 1e-3 * profile.nu[i],
                                   0.99 * closure.radial_distribution().pole());
        }
        std::vector<double> error = *theory_heat_flux(closure, drawn).q_error_percent;
        for (std::size_t i = 0; i < error.size(); ++i)
          if (report.q_error_masked[i] || !std::isfinite(error[i])) error[i] = 0.0;
        return error;
      };
    }
    SignalEdges edges =
        signal_edges(signal, {EdgeCriterion::Kind::absolute, settings.error_threshold_percent},
                     covariance, use, settings.error_model, settings);
    const std::size_t masked = std::size_t(std::count(use.begin(), use.end(), false));
    if (masked > 0 && !edges.failure.empty()) {
      // Say why points are missing.
      const std::string why = fmt::format(
          "{} of {} points are left out (|q| below {} standard errors or {}% of its largest "
          "value: too small for a percentage); ",
          masked, n, settings.min_q_over_se, 100 * settings.min_q_fraction);
      edges.failure = why + edges.failure;
      for (Edge& e : edges.edge) e.note = why + e.note;
    }
    report.cold.error_edge = edges.edge[0];
    report.hot.error_edge = edges.edge[1];
    report.error_model = edges.model;
    report.interior_error_percent = edges.interior;
    report.interior_error_uncertainty = edges.interior_uncertainty;
    report.error_failure = edges.failure;
  } else {
    report.error_failure = "the profile has no measured heat flux (column q)";
    report.cold.error_edge.note = report.hot.error_edge.note = report.error_failure;
    report.error_model.failure = report.error_failure;
  }

  for (int w = 0; w < 2; ++w) {
    WallLayers& layer = *walls[w];
    const auto in_mean_free_paths = [&](const std::optional<double>& distance) {
      return distance
                 ? std::optional(mean_free_paths(profile.x, profile.nu, d, which[w], *distance))
                 : std::nullopt;
    };
    layer.error_edge_mean_free_paths = in_mean_free_paths(layer.error_edge.distance);
    layer.dTdx_edge_mean_free_paths = in_mean_free_paths(layer.dTdx_edge.distance);
    layer.error_decay_length_mean_free_paths = in_mean_free_paths(layer.error_edge.decay_length);
    layer.dTdx_decay_length_mean_free_paths = in_mean_free_paths(layer.dTdx_edge.decay_length);
  }
  if (report.cold.error_edge.distance && report.hot.error_edge.distance) {
    report.layer_share =
        std::min(1.0, *report.cold.error_edge.distance + *report.hot.error_edge.distance);
    report.layer_share_method = "error_edge";
  } else if (report.cold.rule_2_5 && report.hot.rule_2_5) {
    report.layer_share = std::min(1.0, *report.cold.rule_2_5 + *report.hot.rule_2_5);
    report.layer_share_method = "rule_2_5";
  }
  return report;
}

}  // namespace knudsen::compare
