#include <cmath>

#include <doctest/doctest.h>

#include "finite_difference.hpp"
#include "knudsen/common/error.hpp"
#include "knudsen/theory/radial_distribution.hpp"

using namespace knudsen::theory;
using knudsen::testing::central_difference;

TEST_CASE("Carnahan-Starling g0 at hand-computed points (eq 16)") {
  const auto g = make_radial_distribution("carnahan-starling");
  // ν = 0.1: g0 = (2 − 0.1)/(2 · 0.9³) = 1.9/1.458 = 950/729
  CHECK(g->g0(0.1) == doctest::Approx(950.0 / 729.0).epsilon(1e-15));
  // g0' = (5 − 0.2)/(2 · 0.9⁴) = 4.8/1.3122 = 3.657979...
  CHECK(g->dg0(0.1) == doctest::Approx(4.8 / 1.3122).epsilon(1e-15));
  // ν = 0.5: g0 = 1.5/(2 · 0.125) = 6; g0' = 4/(2 · 0.0625) = 32
  CHECK(g->g0(0.5) == doctest::Approx(6.0).epsilon(1e-15));
  CHECK(g->dg0(0.5) == doctest::Approx(32.0).epsilon(1e-15));
  // Z_CS = 1 + 4ν g0 = (1 + ν + ν² − ν³)/(1 − ν)³ (the Carnahan–Starling equation of state)
  for (double nu : {0.01, 0.1, 0.3, 0.5}) {
    const double z = (1 + nu + nu * nu - nu * nu * nu) / std::pow(1 - nu, 3);
    CHECK(1 + 4 * nu * g->g0(nu) == doctest::Approx(z).epsilon(1e-14));
  }
  CHECK(g->pole() == 1.0);
}

TEST_CASE("dense-branch g0 forms diverge at random close packing and agree with CS when dilute") {
  const auto cs = make_radial_distribution("carnahan-starling");
  for (const char* name : {"lun-savage", "torquato"}) {
    CAPTURE(name);
    const auto g = make_radial_distribution(name);
    CHECK(g->pole() == random_close_packing);
    CHECK(g->g0(0.64 - 1e-9) > 1e6);
    // g0 = 1 + (5/2)ν + O(ν²) for both: at ν = 1e-4 the difference is O(1e-8)
    CHECK(std::abs(g->g0(1e-4) - cs->g0(1e-4)) < 1e-7);
  }
  // Torquato is continuous at freezing (ν = 0.49)
  const auto t = make_radial_distribution("torquato");
  CHECK(t->g0(0.49 - 1e-13) == doctest::Approx(t->g0(0.49)).epsilon(1e-11));
  // Lun–Savage: (1 − 0.32/0.64)^(−1.6) = 2^1.6
  CHECK(make_radial_distribution("lun-savage")->g0(0.32) ==
        doctest::Approx(std::pow(2.0, 1.6)).epsilon(1e-15));
}

TEST_CASE("g0 derivatives agree with central differences") {
  for (const auto& name : radial_distribution_names()) {
    const auto g = make_radial_distribution(name);
    for (double nu : {1e-4, 1e-3, 0.01, 0.05, 0.1, 0.2, 0.3, 0.4, 0.45, 0.55, 0.6}) {
      CAPTURE(name);
      CAPTURE(nu);
      const double h = 1e-3 * std::min(nu, g->pole() - nu);
      const auto d = g->derivatives(nu);
      for (int k = 0; k < 3; ++k) {
        CAPTURE(k);
        const auto fd = central_difference([&](double x) { return g->derivatives(x)[k]; }, nu, h);
        CHECK(std::abs(d[k + 1] - fd.value) <= fd.tolerance);
      }
    }
  }
}

TEST_CASE("an unknown g0 name lists the valid ones") {
  try {
    make_radial_distribution("carnahan-starlin");
    FAIL("no error");
  } catch (const knudsen::InputError& error) {
    const std::string message = error.what();
    CHECK(message.find("lun-savage") != std::string::npos);
    CHECK(message.find("did you mean 'carnahan-starling'") != std::string::npos);
  }
}
