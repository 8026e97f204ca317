// Homogeneous cooling at e = 0.9: −d ln T/dτ (τ = collisions per particle) against the theory's
// (1 − e²)/3 · (1 + 3a₂/16)/(1 − a₂/16) with a₂ = c*/2 (eq 13): 0.0631.

#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "knudsen/md/engine.hpp"
#include "knudsen/theory/garzo_dufty.hpp"
#include "scenes.hpp"

using namespace knudsen::md;
using namespace knudsen::md::testing;

// A dilute periodic box (ν = 0.05, L = 32 d ≈ 15 mean free paths, small enough that neither the
// shear nor the clustering instability grows within τ = 50 at e = 0.9). After τ = 10, by which
// a₂ has relaxed from 0 (the initial Maxwellian) to its cooling-state value, the decay rate is
// measured over 40 collisions per particle in 20 intervals of 2, in four independent systems
// (2.5e5 collisions in all): the rate's standard error, from the scatter of the 80 intervals, is
// about 0.2%, so the 1% is some five standard errors.
TEST_CASE("homogeneous cooling: -dlnT/dtau = 0.0631 at e = 0.9 within 1%") {
  const double e = 0.9;
  const double a2 = knudsen::theory::garzo_dufty::c_star(e) / 2.0;
  const double theory = (1.0 - e * e) / 3.0 * (1.0 + 3.0 * a2 / 16.0) / (1.0 - a2 / 16.0);
  CHECK(theory == doctest::Approx(0.0631).epsilon(0.001));
  std::vector<double> rates;
  double tc_fraction = 0.0;
  for (long seed = 1; seed <= 4; ++seed) {
    SceneText text;
    text.Lx = text.Ly = text.Lz = 32.0;
    text.nu_bar = 0.05;
    text.e = e;
    text.seed = seed;
    text.quantities = "[]";
    const Scene scene = text.scene();
    auto engine = make_engine(scene);
    const double N = static_cast<double>(scene.N);
    auto run_to = [&](double tau) {
      engine->run(static_cast<std::uint64_t>(std::llround(tau * N / 2.0)), ~std::uint64_t{0});
      // τ exactly as counted (the last pair collision), and T then
      return std::pair{2.0 * static_cast<double>(engine->state().counters.pair_collisions) / N,
                       engine->state().kinetic_energy()};
    };
    auto [tau0, K0] = run_to(10.0);
    for (int k = 1; k <= 20; ++k) {
      const auto [tau1, K1] = run_to(10.0 + 2.0 * k);
      rates.push_back(-(std::log(K1) - std::log(K0)) / (tau1 - tau0));
      tau0 = tau1;
      K0 = K1;
    }
    tc_fraction =
        std::max(tc_fraction, static_cast<double>(engine->state().counters.elastic_by_tc) /
                                  static_cast<double>(engine->state().counters.pair_collisions));
  }
  double mean = 0.0;
  for (double r : rates) mean += r;
  mean /= static_cast<double>(rates.size());
  double var = 0.0;
  for (double r : rates) var += (r - mean) * (r - mean);
  const double se =
      std::sqrt(var / static_cast<double>(rates.size() - 1) / static_cast<double>(rates.size()));
  MESSAGE("-dlnT/dtau = ", mean, " +- ", se, " (theory ", theory, ", ", (mean - theory) / se,
          " standard errors); TC model made ", tc_fraction, " of the collisions elastic");
  CHECK(se < 0.003 * theory);
  CHECK(std::abs(mean - theory) < 0.01 * theory);
  CHECK(tc_fraction < 1e-4);  // the remedy does not touch a cooling gas that is not collapsing
}
