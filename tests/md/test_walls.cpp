// Elastic gas between thermal walls at T_H/T_C = 2 (the paper's Figure 2 system, shorter): the
// heat flux is uniform across the interior strips, the energy balance closes (what one wall gives
// the other takes, and the interior carries it), and the collisional flux — eqs 5–6 with the
// corrected sign — has the kinetic flux's sign and about Enskog's share of it.

#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "knudsen/md/run.hpp"
#include "knudsen/md/time_average_error.hpp"
#include "md_helpers.hpp"
#include "scenes.hpp"

using namespace knudsen::md;
using namespace knudsen::md::testing;

namespace {
// Enskog's collisional-to-kinetic heat-flux ratio at solids fraction ν (Carnahan–Starling g0): the
// kinetic part of the conductivity is κ0 (1 + (3/5) bρg0)/g0, the collisional transfer part
// κ0 [(3/5) bρg0 (1 + (3/5) bρg0) + (32/(25π)) (bρg0)²]/g0, with bρ = 4ν.
double enskog_ratio(double nu) {
  const double g0 = (2.0 - nu) / (2.0 * std::pow(1.0 - nu, 3));
  const double y = 4.0 * nu * g0;
  return (0.6 * y * (1.0 + 0.6 * y) + 32.0 / (25.0 * std::numbers::pi) * y * y) / (1.0 + 0.6 * y);
}
// The measured collisional flux over Enskog's prediction from the measured kinetic flux, summed
// over the strips beyond 2.5 mean free paths λ = d/(6√2 ν) of either wall, with its standard
// error from the jackknife over the raw blocks (neighbouring strips are correlated, so adding
// the strips' own errors in quadrature would understate it).
Estimate enskog_share(const Run& run, double Lx) {
  const RunResults r = run.results(1.0);
  const StripProfiles& strips = r.strips;
  const ProfileColumn& nu = *strips.find("nu");
  const ProfileColumn& q_kin = *strips.find("q_kin");
  const ProfileColumn& q_coll = *strips.find("q_coll");
  std::vector<std::size_t> bulk;
  std::vector<double> weight;
  for (std::size_t s : strips.reported()) {
    CHECK(q_kin.value[s] < 0.0);  // same sign everywhere (eq 5 with ΔE2 − ΔE1)
    CHECK(q_coll.value[s] < 0.0);
    const double lambda = 1.0 / (6.0 * std::sqrt(2.0) * nu.value[s]) / Lx;
    if (strips.x[s] < 2.5 * lambda || strips.x[s] > 1.0 - 2.5 * lambda) continue;
    bulk.push_back(s);
    weight.push_back(enskog_ratio(nu.value[s]));
  }
  const auto& blocks = run.engine().measurements()->blocks();
  return jackknife(blocks.size(), [&](long without) {
    double coll = 0.0, predicted = 0.0;
    for (std::size_t b = 0; b < blocks.size(); ++b) {
      if (static_cast<long>(b) == without) continue;
      for (std::size_t k = 0; k < bulk.size(); ++k) {
        coll += 0.5 * blocks[b].strips.field(StripSums::collisional_flux)[bulk[k]];  // eq 5's 1/2
        predicted += weight[k] * blocks[b].strips.field(StripSums::kinetic_flux)[bulk[k]];
      }
    }
    return coll / predicted;
  });
}
}  // namespace

TEST_CASE("Enskog's ratio reproduces the reference values 0.155, 0.397, 0.758") {
  CHECK(enskog_ratio(0.05) == doctest::Approx(0.155).epsilon(0.003));
  CHECK(enskog_ratio(0.10) == doctest::Approx(0.397).epsilon(0.003));
  CHECK(enskog_ratio(0.15) == doctest::Approx(0.758).epsilon(0.003));
}

TEST_CASE("thermal walls, e = 1: uniform heat flux, closed energy balance, Enskog's flux ratio") {
  SceneText text;
  text.Lx = text.Ly = text.Lz = 35.0;
  text.nu_bar = 0.05;  // N = 4094, the paper's Figure 2 system
  text.walls = true;
  text.T_low = 1.0;
  text.T_high = 2.0;
  text.equilibrate = 500.0;
  text.collect = 3000.0;
  text.quantities = R"(["nu", "T", "q", "Z"])";
  Run run(text.scene());
  const RunResults r = run_to_end(run);
  const StripProfiles& strips = r.strips;
  const auto rows = strips.reported();
  REQUIRE(rows.size() == 28);
  const ProfileColumn& q = *strips.find("q");

  // Uniform, as the issue puts it: every interior strip's q within 4 of its standard errors of
  // the mean. That error is mostly a common mode (the whole profile's flux fluctuates together from
  // block to block), so the deviations q_s − mean(q) are also tested with their own jackknife
  // errors from the raw blocks: χ² below dof + 4 sqrt(2 dof). (It comes out well below dof: the
  // energy between two strips is bounded, so the blocks' flux differences telescope and block
  // averaging overstates their error — conservative for this test.)
  const Measurements& m = *run.engine().measurements();
  std::vector<Block> blocks = m.blocks();
  auto flux = [&](long without, std::size_t s) {  // engine units (the test needs no conversion)
    double kin = 0.0, coll = 0.0, duration = 0.0;
    for (std::size_t b = 0; b < blocks.size(); ++b) {
      if (static_cast<long>(b) == without) continue;
      kin += blocks[b].strips.field(StripSums::kinetic_flux)[s];
      coll += blocks[b].strips.field(StripSums::collisional_flux)[s];
      duration += blocks[b].global.duration;
    }
    return (kin + 0.5 * coll) / duration;
  };
  auto deviation = [&](long without, std::size_t s) {
    double mean = 0.0;
    for (std::size_t k : rows) mean += flux(without, k);
    return flux(without, s) - mean / static_cast<double>(rows.size());
  };
  // The reported T errors are the model of md/time_average_error.hpp applied to the jackknife
  // pseudo-values of every strip's T, all strips together (they share the correlation time):
  // recomputed here from the raw blocks, independently of results.cpp's sums. (Its 64 blocks are
  // 47 collisions per particle each, longer than results.cpp's finest scale: every Haar scale is
  // used, as by default.)
  const ProfileColumn& T = *strips.find("T");
  REQUIRE(blocks.size() == 64);
  const std::size_t S = strips.x.size();
  auto temperature = [&](long without, std::size_t s) {
    double v2 = 0.0, centre = 0.0;
    for (std::size_t b = 0; b < blocks.size(); ++b) {
      if (static_cast<long>(b) == without) continue;
      v2 += blocks[b].strips.field(StripSums::v2_time)[s];
      centre += blocks[b].strips.field(StripSums::centre_time)[s];
    }
    return v2 / (3.0 * centre);
  };
  std::vector<std::vector<double>> pseudo(S);
  const double n = static_cast<double>(blocks.size());
  for (std::size_t s = 0; s < S; ++s) {
    for (std::size_t b = 0; b < blocks.size(); ++b)
      pseudo[s].push_back(n * temperature(-1, s) - (n - 1.0) * temperature(long(b), s));
  }
  const knudsen::md::TimeAverageErrors model = knudsen::md::time_average_errors(pseudo);
  for (std::size_t s : rows) {
    CHECK(T.value[s] == doctest::Approx(temperature(-1, s)).epsilon(1e-12));
    CHECK(T.error[s] == doctest::Approx(model.standard_error[s]).epsilon(1e-9));
  }

  // q's reported errors come from the energy balance (results.cpp): at e = 1 the energy through
  // every plane is the cold wall's, up to bounded terms, so every interior strip's error is the
  // model's error of the cold-wall flux series (one copy per strip, fitted together), recomputed
  // here from the raw blocks — not the strip's own series, whose middle errors the model reads
  // too small (docs/accuracy-vs-time.md, "Where in the box").
  {
    const double L3 = text.Lx * text.Lx * text.Lx, area = text.Ly * text.Lz;
    auto wall = [&](long without) {
      double energy = 0.0, duration = 0.0;
      for (std::size_t b = 0; b < blocks.size(); ++b) {
        if (static_cast<long>(b) == without) continue;
        energy += blocks[b].global.wall_energy[0];
        duration += blocks[b].global.duration;
      }
      return energy / (area * duration) * L3;
    };
    std::vector<double> series;
    for (std::size_t b = 0; b < blocks.size(); ++b)
      series.push_back(n * wall(-1) - (n - 1.0) * wall(long(b)));
    const knudsen::md::TimeAverageErrors balance =
        knudsen::md::time_average_errors(std::vector<std::vector<double>>(rows.size(), series));
    for (std::size_t s : rows)
      CHECK(q.error[s] == doctest::Approx(balance.standard_error[0]).epsilon(1e-9));
  }

  double chi2 = 0.0;
  for (std::size_t s : rows) {
    const Estimate d =
        jackknife(blocks.size(), [&](long without) { return deviation(without, s); });
    chi2 += (d.value / d.error) * (d.value / d.error);
  }
  double mean = 0.0, mean_var = 0.0;
  for (std::size_t s : rows) {
    mean += q.value[s] / static_cast<double>(rows.size());
    mean_var += q.error[s] * q.error[s] /
                static_cast<double>(rows.size());  // (the common mode: not reduced by averaging)
  }
  const double mean_se = std::sqrt(mean_var);
  double largest = 0.0;
  for (std::size_t s : rows) {
    CHECK(std::abs(q.value[s] - mean) < 4.0 * q.error[s]);
    largest = std::max(largest, std::abs(q.value[s] / mean - 1.0));
  }
  MESSAGE("largest relative deviation of a strip's q from the mean: ", largest);
  const double dof = static_cast<double>(rows.size() - 1);
  MESSAGE("q = ", mean, " +- ", mean_se, " (paper units); deviations from uniform: chi2 = ", chi2,
          " for ", dof, " degrees of freedom");
  CHECK(chi2 < dof + 4.0 * std::sqrt(2.0 * dof));
  CHECK(mean < 0.0);  // heat flows from the hot wall at x = L_x towards x = 0

  // Energy balance: the wall at x = 0 takes what the wall at x = L_x gives, and the interior
  // carries the same flux (each within 4 standard errors).
  const Estimate low = *r.heat_flux_wall_low, high = *r.heat_flux_wall_high;
  MESSAGE("wall fluxes: x = 0: ", low.value, " +- ", low.error, ", x = L: ", high.value, " +- ",
          high.error);
  CHECK(std::abs(low.value - high.value) < 4.0 * std::hypot(low.error, high.error));
  CHECK(std::abs(mean - 0.5 * (low.value + high.value)) <
        4.0 * std::hypot(mean_se, 0.5 * std::hypot(low.error, high.error)));

  // Same sign in every interior strip (eq 5 with ΔE2 − ΔE1), and Enskog's share outside the
  // Knudsen layers. Enskog's theory is itself approximate (molecular chaos at contact); at these
  // densities its conductivity is within a few percent of MD. Tolerance: 10% plus 3 standard
  // errors.
  const Estimate share = enskog_share(run, text.Lx);
  MESSAGE("nu = 0.05: measured q_coll over Enskog's = ", share.value, " +- ", share.error);
  CHECK(std::abs(share.value - 1.0) < 0.10 + 3.0 * share.error);
}

// The paper's Figure 7 system (e = 0.9, ν̄ = 0.05, T_H = T_C), shorter: the energy balance
// dq/dx = −γ (eq 18) holds strip by strip away from the walls (residuals within their errors: rms
// of residual/error below 1.6, none beyond 4.5 errors among 24 strips; the two reported strips
// next to each wall are left out, where the finite differences' truncation error on profiles
// that bend on the scale of the mean free path reaches a few percent of γ in long runs), and
// what the walls put in is what the collisions dissipate.
TEST_CASE("thermal walls, e = 0.9: dq/dx = -gamma strip by strip, wall input = dissipation") {
  SceneText text;
  text.Lx = text.Ly = text.Lz = 35.0;
  text.nu_bar = 0.05;
  text.e = 0.9;
  text.walls = true;
  text.T_low = 1.0;
  text.T_high = 1.0;
  text.equilibrate = 300.0;
  text.collect = 1500.0;
  text.quantities = R"(["q", "gamma"])";
  Run run(text.scene());
  const RunResults r = run_to_end(run);
  REQUIRE(r.energy_balance_residual_interior_rms_se);
  MESSAGE("energy balance: max |dq/dx + gamma| = ", *r.energy_balance_residual_max,
          " (paper units); residual/error: rms ", *r.energy_balance_residual_rms_se, ", largest ",
          *r.energy_balance_residual_max_se, "; away from the walls: rms ",
          *r.energy_balance_residual_interior_rms_se, ", largest ",
          *r.energy_balance_residual_interior_max_se);
  CHECK(*r.energy_balance_residual_interior_rms_se < 1.6);
  CHECK(*r.energy_balance_residual_interior_max_se < 4.5);
  // walls' input q(0) − q(L) against the whole box's dissipation ∫ γ dx (L_x = 1)
  const Estimate in = {r.heat_flux_wall_low->value - r.heat_flux_wall_high->value,
                       std::hypot(r.heat_flux_wall_low->error, r.heat_flux_wall_high->error)};
  const Estimate lost = *r.dissipation_rate;
  MESSAGE("walls put in ", in.value, " +- ", in.error, "; collisions dissipate ", lost.value,
          " +- ", lost.error);
  CHECK(std::abs(in.value - lost.value) < 4.0 * std::hypot(in.error, lost.error));
  CHECK(r.heat_flux_wall_low->value > 0.0);  // heat flows in at both walls
  CHECK(r.heat_flux_wall_high->value < 0.0);
}

// The same ratio in a dense gas, where the collisional part is three quarters of the kinetic one:
// ν̄ = 0.15 between walls 1 : 2, L_x = 35 d with a narrower cross-section (12 d × 12 d, N = 1444;
// the ratio is local); 12000 collisions per particle make its error about 2%.
TEST_CASE("thermal walls, e = 1, nu = 0.15: q_coll and q_kin have one sign, their ratio Enskog's") {
  SceneText text;
  text.Lx = 35.0;
  text.Ly = text.Lz = 12.0;
  text.nu_bar = 0.15;
  text.walls = true;
  text.equilibrate = 300.0;
  text.collect = 12000.0;
  text.quantities = R"(["nu", "q"])";
  Run run(text.scene());
  run_to_end(run);
  const Estimate share = enskog_share(run, text.Lx);
  MESSAGE("nu = 0.15: measured q_coll over Enskog's = ", share.value, " +- ", share.error);
  CHECK(std::abs(share.value - 1.0) < 0.10 + 3.0 * share.error);
}
