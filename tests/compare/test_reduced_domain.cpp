#include <doctest/doctest.h>

#include "knudsen/compare/reduced_domain.hpp"

using namespace knudsen::compare;

TEST_CASE("reduced-domain parameters at a hand-computed case") {
  // 30 strips of width 1/30; the 28 reported centres run from 1.5/30 = 0.05 to 28.5/30 = 0.95.
  // ν = 0.06 − 0.02x is linear, so its mean over [0.05, 0.95] is its value at the middle,
  // 0.06 − 0.02 · 0.5 = 0.05. T = 1.1 + x: T_C′ = 1.15, T_H′ = 2.05, ratio 2.05/1.15 = 1.7826087.
  Profile p;
  for (int strip = 2; strip <= 29; ++strip) {
    const double x = (strip - 0.5) / 30.0;
    p.x.push_back(x);
    p.nu.push_back(0.06 - 0.02 * x);
    p.T.push_back(1.1 + x);
  }
  const ReducedDomain r = reduced_domain(p, 35.0);
  CHECK(r.x_begin == doctest::Approx(0.05));
  CHECK(r.x_end == doctest::Approx(0.95));
  CHECK(r.width() == doctest::Approx(1.0 - 3.0 / 30.0));  // L − 3Δx
  CHECK(r.L_over_d == doctest::Approx(31.5));             // 0.9 · 35
  CHECK(r.T_cold == doctest::Approx(1.15));
  CHECK(r.temperature_ratio == doctest::Approx(2.05 / 1.15).epsilon(1e-14));
  CHECK(r.nu_bar == doctest::Approx(0.05).epsilon(1e-14));
  CHECK(r.to_reduced(0.5) == doctest::Approx(0.5));
  CHECK(r.from_reduced(1.0) == doctest::Approx(0.95));
  // A curved ν: ν = x² on the same points, trapezoidal rule by hand: the exact ∫x² over
  // [0.05, 0.95] is (0.95³ − 0.05³)/3 = 0.285750, and the trapezoidal rule adds Δx²/12 · (b − a)
  // · 2 = (1/30)² / 12 · 0.9 · 2 = 0.000166667, so ν̄ = 0.285917/0.9 = 0.317685.
  for (std::size_t i = 0; i < p.x.size(); ++i) p.nu[i] = p.x[i] * p.x[i];
  CHECK(reduced_domain(p, 35.0).nu_bar ==
        doctest::Approx((0.285750 + 0.9 * 2.0 / 12.0 / 900.0) / 0.9).epsilon(1e-6));
}
