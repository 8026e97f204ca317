#include "knudsen/md/results.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "knudsen/md/time_average_error.hpp"

namespace knudsen::md {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// The collection's blocks, their sums, and the sums without one block (the jackknife's
// leave-one-out samples), from which every estimate and its block series are computed.
struct BlockSums {
  std::vector<const Block*> blocks;
  GlobalTotals global_total;
  StripSums strip_total;

  BlockSums(const std::vector<Block>& all, int strips) {
    strip_total.reset(strips);
    for (const Block& block : all) {
      blocks.push_back(&block);
      global_total = global_total + block.global;
      for (std::size_t k = 0; k < strip_total.data.size(); ++k)
        strip_total.data[k] += block.strips.data[k];
    }
  }
  std::size_t count() const { return blocks.size(); }
  GlobalTotals global(long without) const {
    return without < 0 ? global_total
                       : global_total - blocks[static_cast<std::size_t>(without)]->global;
  }
  double strip(long without, int field, int s) const {
    const double total = strip_total.field(field)[s];
    return without < 0 ? total
                       : total - blocks[static_cast<std::size_t>(without)]->strips.field(field)[s];
  }
};

// An estimate's block series: the jackknife pseudo-values n θ − (n − 1) θ_(−b), whose mean is the
// (bias-corrected) estimate and whose fluctuations are its linearised block values, so that ratios
// (T = ∫C²/3∫n, q = flux/duration, ...) get the errors of their own numerator and denominator
// together. Plain block averaging of the pseudo-values is the jackknife.
template <class Estimator>
std::vector<double> pseudo_values(std::size_t blocks, Estimator&& estimate) {
  const double all = estimate(-1);
  const double n = static_cast<double>(blocks);
  std::vector<double> p(blocks);
  for (std::size_t b = 0; b < blocks; ++b)
    p[b] = n * all - (n - 1.0) * estimate(static_cast<long>(b));
  return p;
}

// The standard errors of several estimates of one quantity (the strips of a profile, which share
// the system's correlation time), from the model of their blocking curves
// (time_average_error.hpp). `name` and the block length (collisions per particle) go into a
// warning when the run is too short for the model to measure the correlation time.
// The finest time scale the model of the block series sees, in collisions per particle. Below
// it a heat flux's blocks carry a fast anti-correlated part (sound crossing the strips: a lag-one
// autocorrelation of −0.6 between blocks of 2 collisions per particle) whose integral is bounded
// and adds only O(1/n²) to the variance of the run's mean; fitted with the same single
// exponential as the slower exchange of energy with the walls, it left that slower part to look
// like white noise and made q's errors up to twice too large on runs of 2,000 collisions per
// particle (Fig. 7: reported/actual 2.05 with every scale, 1.08–1.15 from 8, 16 or 32 onwards;
// one seed's 16 stretches, bench/calibrate_errors.py). Between 8 and 32 the choice changes no
// ratio by more than its noise; T's and ν's correlation times (tens of collisions per particle)
// lie above it.
constexpr double finest_scale = 16.0;

std::vector<double> errors_of(const std::vector<std::vector<double>>& series,
                              const std::string& name, double block_length,
                              std::vector<std::string>& warnings) {
  if (series.empty() || series.front().size() < 4) {
    return std::vector<double>(series.size(), std::numeric_limits<double>::quiet_NaN());
  }
  const TimeAverageErrors e = time_average_errors(
      series, static_cast<std::size_t>(std::max(1.0, finest_scale / block_length)));
  if (e.at_bound) {
    warnings.push_back(fmt::format(
        "{}: the correlation time is at least an eighth of the collection ({:.0f} collisions per "
        "particle): the run is too short to measure its own standard errors; run longer or "
        "combine seeds (knudsen combine checks them against the seeds' scatter)",
        name, e.correlation_time * block_length));
  }
  return e.standard_error;
}

// Relative linear trend of per-block values over the collection: slope × duration / mean.
double relative_drift(const std::vector<double>& time, const std::vector<double>& value) {
  const std::size_t n = value.size();
  if (n < 3) return 0.0;
  double mt = 0.0, mv = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    mt += time[k];
    mv += value[k];
  }
  mt /= static_cast<double>(n);
  mv /= static_cast<double>(n);
  double stt = 0.0, stv = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    stt += (time[k] - mt) * (time[k] - mt);
    stv += (time[k] - mt) * (value[k] - mv);
  }
  if (stt <= 0.0 || mv == 0.0) return 0.0;
  const double span = time.back() - time.front();
  return stv / stt * span / std::abs(mv);
}

// dy/dx on a uniform grid of spacing h: centred inside, second-order one-sided at the ends.
std::vector<double> uniform_derivative(const std::vector<double>& y, double h) {
  const std::size_t n = y.size();
  std::vector<double> d(n, nan);
  if (n < 3) return d;
  for (std::size_t k = 1; k + 1 < n; ++k) d[k] = (y[k + 1] - y[k - 1]) / (2.0 * h);
  d[0] = (-3.0 * y[0] + 4.0 * y[1] - y[2]) / (2.0 * h);
  d[n - 1] = (3.0 * y[n - 1] - 4.0 * y[n - 2] + y[n - 3]) / (2.0 * h);
  return d;
}

}  // namespace

const ProfileColumn* StripProfiles::find(const std::string& name) const {
  for (const auto& column : columns) {
    if (column.name == name) return &column;
  }
  return nullptr;
}

std::vector<std::size_t> StripProfiles::reported() const {
  std::vector<std::size_t> rows;
  for (std::size_t s = 0; s < x.size(); ++s) {
    if (!wall_adjacent[s]) rows.push_back(s);
  }
  return rows;
}

RunResults compute_results(const Scene& scene, const Measurements* measurements,
                           const RunFacts& facts) {
  if (!measurements) return compute_results(scene, Collection{}, facts);
  Collection c{measurements->quantities(), measurements->strip_count(), measurements->strip_width(),
               measurements->blocks(), measurements->series()};
  return compute_results(scene, c, facts);
}

RunResults compute_results(const Scene& scene, const Collection& collection,
                           const RunFacts& facts) {
  RunResults out;
  const double N = static_cast<double>(scene.N);
  const double Lx = scene.box.x;  // L_x in d: the unit of length of every output
  const double volume = scene.box.x * scene.box.y * scene.box.z;
  const double area = scene.box.y * scene.box.z;
  out.N = scene.N;
  out.collisions = facts.collisions;
  out.collisions_per_particle = 2.0 * static_cast<double>(facts.collisions) / N;
  out.collect_collisions = facts.collect_collisions;
  out.wall_seconds = facts.wall_seconds;
  out.collisions_per_second =
      facts.wall_seconds > 0.0 ? static_cast<double>(facts.collisions) / facts.wall_seconds : nan;
  out.events = facts.events;
  out.crossings = facts.crossings;
  out.wall_hits = facts.wall_hits;
  out.stale = facts.stale;
  out.memory_bytes = facts.memory_bytes;
  out.energy_drift_rel = facts.energy_drift_rel;
  out.tc_elastic_fraction = facts.collisions > 0 ? static_cast<double>(facts.elastic_by_tc) /
                                                       static_cast<double>(facts.collisions)
                                                 : 0.0;
  if (out.tc_elastic_fraction > 1e-3) {
    out.warnings.push_back(
        fmt::format("the TC model made {:.3g}% of the collisions elastic (engine.collapse_time = "
                    "{}): the gas is "
                    "collapsing into clusters, or t_c is too long for it",
                    100.0 * out.tc_elastic_fraction, scene.collapse_time));
  }
  if (out.energy_drift_rel && *out.energy_drift_rel > 1e-9) {
    out.warnings.push_back(fmt::format(
        "total energy drifted by {:.3g} (relative) in an elastic box", *out.energy_drift_rel));
  }
  if (collection.blocks.empty() && collection.series.empty() && collection.strips == 0) return out;

  // ---- time series, in paper units
  for (SeriesRow row : collection.series) {
    row.time /= Lx;
    row.x_cm /= Lx;
    out.series.push_back(row);
  }

  const Quantities& q = collection.quantities;
  const int S = collection.strips;
  BlockSums sums(collection.blocks, S);
  const std::size_t B = sums.count();
  out.blocks = B;
  if (B == 0) return out;
  out.collect_time = sums.global_total.duration / Lx;
  if (B < 16) {
    out.warnings.push_back(
        fmt::format("only {} blocks: standard errors are rough (measure.blocks, "
                    "or a longer run.collect)",
                    B));
  }
  // collisions per particle per block (blocks hold equal numbers of pair collisions)
  const double block_length =
      2.0 * static_cast<double>(facts.collect_collisions) / N / static_cast<double>(B);

  // ---- global quantities, each with its own model of its block series
  auto global = [&](const std::string& name, auto&& f) {
    Estimate e;
    e.value = f(sums.global_total);
    e.error = errors_of({pseudo_values(B, [&](long without) { return f(sums.global(without)); })},
                        name, block_length, out.warnings)
                  .front();
    return e;
  };
  out.T_mean = global("T_mean", [&](const GlobalTotals& g) {
    return 2.0 * g.kinetic_energy_time / (3.0 * N * g.duration);
  });
  // the heat flux each wall delivers, q_x(0) and q_x(L_x) (energy per area and time)
  auto wall_low = [&](const GlobalTotals& g) {
    return g.wall_energy[0] / (area * g.duration) * Lx * Lx * Lx;
  };
  auto wall_high = [&](const GlobalTotals& g) {
    return -g.wall_energy[1] / (area * g.duration) * Lx * Lx * Lx;
  };
  if (scene.walls) {
    out.x_cm =
        global("x_cm", [&](const GlobalTotals& g) { return g.x_sum_time / (N * g.duration) / Lx; });
    // The two walls' heat fluxes share one model of their block series (one correlation time,
    // each wall its own white and correlated parts), as a profile's strips do: the energy the gas
    // holds relaxes with one time and both walls exchange it. Fitted apart, each wall's short run
    // often missed its anti-correlation and reported white noise, errors too large: reported /
    // actual at 2,000 collisions per particle, apart → together, over 128-304 stretches of
    // independent seeds (bench/calibrate_errors.py, docs/accuracy-vs-time.md section 3): Fig. 2
    // 1.22 → 1.02 (cold wall), 1.35 → 1.27 (hot); Fig. 5 1.29 → 1.09, 1.33 → 1.15; Fig. 7 1.07 →
    // 1.00, 1.10 → 1.00; Fig. 8c 1.22 → 1.14, 1.17 → 1.08; from 8,000 on, changes within ±0.04.
    // (Sharing it with the strips' q as well made the errors too large at 8,000: Fig. 2's hot
    // wall 1.30.)
    const std::vector<double> wall_errors =
        errors_of({pseudo_values(B, [&](long without) { return wall_low(sums.global(without)); }),
                   pseudo_values(B, [&](long without) { return wall_high(sums.global(without)); })},
                  "heat_flux_wall_low/high", block_length, out.warnings);
    out.heat_flux_wall_low = Estimate{wall_low(sums.global_total), wall_errors[0]};
    out.heat_flux_wall_high = Estimate{wall_high(sums.global_total), wall_errors[1]};
  }
  if (scene.restitution < 1.0) {
    out.dissipation_rate = global("dissipation_rate", [&](const GlobalTotals& g) {
      return g.energy_lost / (volume * g.duration) * Lx * Lx * Lx * Lx;
    });
  }
  if (q.Z) {
    // Z = P/(nT) = 1 + Σ D|J| / (2 ∫K dt); P = (2∫K dt/3 + Σ D|J|/3) / (V Δt); ω = 2 N_coll/(N Δt)
    out.Z = global(
        "Z", [&](const GlobalTotals& g) { return 1.0 + g.virial / (2.0 * g.kinetic_energy_time); });
    out.pressure = global("pressure", [&](const GlobalTotals& g) {
      return (2.0 * g.kinetic_energy_time + g.virial) / (3.0 * volume * g.duration) * Lx * Lx * Lx;
    });
    out.collision_rate = global("collision_rate", [&](const GlobalTotals& g) {
      return 2.0 * g.pair_collisions / (N * g.duration) * Lx;
    });
    // The exact identity of elastic hard spheres in equilibrium, ω = 6 (Z − 1) √T / (d √π), as a
    // residual with its own error (ω and Z are correlated; the jackknife accounts for it).
    out.collision_rate_identity_residual =
        global("collision_rate_identity_residual", [&](const GlobalTotals& g) {
          const double omega = 2.0 * g.pair_collisions / (N * g.duration);
          const double Z = 1.0 + g.virial / (2.0 * g.kinetic_energy_time);
          const double T = 2.0 * g.kinetic_energy_time / (3.0 * N * g.duration);
          return (omega - 6.0 * (Z - 1.0) * std::sqrt(T) / std::sqrt(std::numbers::pi)) * Lx;
        });
  }

  // ---- steady state: linear trends of T and x_cm over the collection
  {
    std::vector<double> mid, T, x;
    for (const Block* block : sums.blocks) {
      mid.push_back(0.5 * (block->start + block->end));
      T.push_back(2.0 * block->global.kinetic_energy_time / (3.0 * N * block->global.duration));
      x.push_back(block->global.x_sum_time / (N * block->global.duration));
    }
    out.T_drift_rel = relative_drift(mid, T);
    if (std::abs(*out.T_drift_rel) > 0.05) {
      out.warnings.push_back(
          fmt::format("not steady: the mean temperature drifted by {:+.1f}% during data collection "
                      "(more than 5%)",
                      100.0 * *out.T_drift_rel));
    }
    if (scene.walls) {
      out.x_cm_drift_rel = relative_drift(mid, x);
      if (std::abs(*out.x_cm_drift_rel) > 0.05) {
        out.warnings.push_back(fmt::format(
            "not steady: the centre of mass drifted by {:+.1f}% in x during data collection (more "
            "than 5%)",
            100.0 * *out.x_cm_drift_rel));
      }
    }
  }

  // ---- strips
  StripProfiles& strips = out.strips;
  const double w = collection.strip_width;
  const double strip_volume = area * w;
  for (int s = 0; s < S; ++s) {
    strips.x_low.push_back(s * w / Lx);
    strips.x_high.push_back((s + 1) * w / Lx);
    strips.x.push_back((s + 0.5) * w / Lx);
    strips.wall_adjacent.push_back(scene.walls && (s == 0 || s == S - 1) ? 1 : 0);
  }
  if (!q.strips()) return out;
  auto duration = [&](long without) { return sums.global(without).duration; };
  // `warn`: whether the fit's warnings reach the run's (not for a column whose reported errors
  // come from another series)
  auto column = [&](const std::string& name, auto&& f, bool warn = true) {
    ProfileColumn c;
    c.name = name;
    std::vector<std::vector<double>> series;
    for (int s = 0; s < S; ++s) {
      c.value.push_back(f(-1L, s));
      series.push_back(pseudo_values(B, [&](long without) { return f(without, s); }));
    }
    std::vector<std::string> unused;
    c.error = errors_of(series, name, block_length, warn ? out.warnings : unused);
    std::vector<std::vector<double>> reported;
    for (std::size_t s : strips.reported()) reported.push_back(std::move(series[s]));
    if (const double independent = independent_count(reported); independent >= 1.0)
      c.independent_strips = independent;
    strips.columns.push_back(std::move(c));
  };
  const double L3 = Lx * Lx * Lx;
  auto kinetic = [&](long b, int s) {  // eq 4
    return sums.strip(b, StripSums::kinetic_flux, s) / (strip_volume * duration(b)) * L3;
  };
  auto collisional = [&](long b, int s) {  // eqs 5–6, sign corrected
    return sums.strip(b, StripSums::collisional_flux, s) / (2.0 * strip_volume * duration(b)) * L3;
  };
  auto dissipation = [&](long b, int s) {
    return sums.strip(b, StripSums::dissipation, s) / (strip_volume * duration(b)) * L3 * Lx;
  };
  if (q.nu) {
    column("nu", [&](long b, int s) {
      return sums.strip(b, StripSums::volume_time, s) / (strip_volume * duration(b));
    });
  }
  if (q.segments()) {
    column("n", [&](long b, int s) {
      return sums.strip(b, StripSums::centre_time, s) / (strip_volume * duration(b)) * L3;
    });
  }
  if (q.T) {
    column("T", [&](long b, int s) {
      return sums.strip(b, StripSums::v2_time, s) /
             (3.0 * sums.strip(b, StripSums::centre_time, s));
    });
  }
  if (q.q) {
    // q's standard error from the energy balance (eq 18). In a steady state the energy that
    // crosses the plane x in a time t is what the cold wall delivered less what was dissipated in
    // [0, x], up to the change of the energy held in [0, x] (bounded): so a strip's flux and
    // q_wall_low − ∫₀ˣ γ dx′ have the same mean and the same long-time variance (at e = 1 the
    // second is the wall's flux at every x, and the seeds' scatter of q is indeed flat across the
    // interior). The strip's own block series is anti-correlated over the time the energy between
    // it and the walls relaxes, longest in the middle of the box, and the one-exponential model
    // (time_average_error.hpp) read the middle strips' errors too small; the balance's series it
    // reads right. Reported/actual over the outer thirds / the central third of the interior
    // strips, 2,000 collisions per particle (bench/calibrate_errors.py, "where in the box"): Fig. 2
    // 0.93 / 0.74 → 0.88 / 0.87 (304 stretches), Fig. 5 0.92 / 0.73 → 0.92 / 0.92, Fig. 7 0.92 /
    // 0.84 → 0.90 / 0.94; at 8,000 the middle third 0.79–0.82 → 0.91–0.97. The value stays the
    // strip's own measurement. Used where the balance is exact: fixed walls, no gravity (its work
    // on the particles in [0, x] is not bounded), and γ measured unless e = 1.
    const bool fixed_walls =
        scene.walls && scene.wall_reach[0] == 0.0 && scene.wall_reach[1] == 0.0;
    const bool balance_errors =
        fixed_walls && scene.gravity == 0.0 && (q.gamma || scene.restitution == 1.0);
    column(
        "q", [&](long b, int s) { return kinetic(b, s) + collisional(b, s); }, !balance_errors);
    if (balance_errors) {
      const double h = w / Lx;
      auto balance = [&](long b, int s) {  // q_wall_low − ∫₀^{x_s} γ dx (eq 18), x_s the centre
        double flux = wall_low(sums.global(b));
        if (q.gamma) {
          for (int k = 0; k < s; ++k) flux -= h * dissipation(b, k);
          flux -= 0.5 * h * dissipation(b, s);
        }
        return flux;
      };
      std::vector<std::vector<double>> series;
      const std::vector<std::size_t> rows = strips.reported();
      for (std::size_t s : rows) {
        series.push_back(
            pseudo_values(B, [&](long without) { return balance(without, static_cast<int>(s)); }));
      }
      const std::vector<double> errors = errors_of(series, "q", block_length, out.warnings);
      ProfileColumn& flux = strips.columns.back();
      for (std::size_t k = 0; k < rows.size(); ++k) flux.error[rows[k]] = errors[k];
    }
    column("q_kin", kinetic);
    column("q_coll", collisional);
  }
  if (q.gamma) column("gamma", dissipation);

  // ---- energy balance dq/dx = −γ (eq 18) over the reported strips
  if (q.q && q.gamma) {
    const std::vector<std::size_t> rows = strips.reported();
    const double h = w / Lx;
    auto residuals = [&](long b) {
      std::vector<double> flux;
      for (std::size_t s : rows)
        flux.push_back(kinetic(b, static_cast<int>(s)) + collisional(b, static_cast<int>(s)));
      std::vector<double> r = uniform_derivative(flux, h);
      for (std::size_t k = 0; k < rows.size(); ++k)
        r[k] += dissipation(b, static_cast<int>(rows[k]));
      return r;
    };
    const std::vector<double> full = residuals(-1);
    std::vector<std::vector<double>> partial;
    for (std::size_t b = 0; b < B; ++b) partial.push_back(residuals(static_cast<long>(b)));
    ProfileColumn c;
    c.name = "energy_balance_residual";
    c.value.assign(static_cast<std::size_t>(S), nan);
    c.error.assign(static_cast<std::size_t>(S), nan);
    double largest = 0.0, largest_se = 0.0, sum_se2 = 0.0, inner_largest_se = 0.0,
           inner_sum_se2 = 0.0;
    std::size_t inner = 0;
    // the residuals' block series (pseudo-values, as for every other estimate)
    std::vector<std::vector<double>> series(rows.size(), std::vector<double>(B));
    const double n = static_cast<double>(B);
    for (std::size_t b = 0; b < B; ++b)
      for (std::size_t k = 0; k < rows.size(); ++k)
        series[k][b] = n * full[k] - (n - 1.0) * partial[b][k];
    const std::vector<double> errors =
        errors_of(series, "energy_balance_residual", block_length, out.warnings);
    for (std::size_t k = 0; k < rows.size(); ++k) {
      const double se = errors[k];
      c.value[rows[k]] = full[k];
      c.error[rows[k]] = se;
      largest = std::max(largest, std::abs(full[k]));
      largest_se = std::max(largest_se, std::abs(full[k]) / se);
      sum_se2 += (full[k] / se) * (full[k] / se);
      if (!scene.walls || (k >= 2 && k + 2 < rows.size())) {
        inner_largest_se = std::max(inner_largest_se, std::abs(full[k]) / se);
        inner_sum_se2 += (full[k] / se) * (full[k] / se);
        ++inner;
      }
    }
    strips.columns.push_back(std::move(c));
    if (!rows.empty()) {
      out.energy_balance_residual_max = largest;
      out.energy_balance_residual_max_se = largest_se;
      out.energy_balance_residual_rms_se = std::sqrt(sum_se2 / static_cast<double>(rows.size()));
    }
    if (inner > 0) {
      out.energy_balance_residual_interior_max_se = inner_largest_se;
      out.energy_balance_residual_interior_rms_se =
          std::sqrt(inner_sum_se2 / static_cast<double>(inner));
      if (inner_largest_se > 5.0) {
        out.warnings.push_back(
            fmt::format("energy balance dq/dx = -gamma: a residual of {:.1f} standard errors away "
                        "from the walls "
                        "(not steady, or too few strips for the profiles' curvature)",
                        inner_largest_se));
      }
    }
  }
  return out;
}

}  // namespace knudsen::md
