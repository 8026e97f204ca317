// The thermal wall (eqs 1–3): a Kolmogorov–Smirnov test of each emitted component against its
// law — tangential components Gaussian with variance T/m, the normal one Rayleigh (flux-weighted,
// P(v_n < v) = 1 − exp(−v²/2T)) and directed into the domain — and the mean energy 2T it carries.

#include <doctest/doctest.h>

#include <string>

#include "knudsen/common/error.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "knudsen/md/wall_law.hpp"

using namespace knudsen::md;

namespace {
// sup |F_n − F|
double ks_statistic(std::vector<double> sample, const std::function<double(double)>& cdf) {
  std::sort(sample.begin(), sample.end());
  const double n = static_cast<double>(sample.size());
  double d = 0.0;
  for (std::size_t k = 0; k < sample.size(); ++k) {
    const double F = cdf(sample[k]);
    d = std::max({d, std::abs(F - k / n), std::abs((k + 1) / n - F)});
  }
  return d;
}
}  // namespace

TEST_CASE("thermal wall: each component follows eqs 1-3 (Kolmogorov-Smirnov)") {
  const double T = 2.5;
  WallSpec spec{"thermal", {{"T", T}}, "test: walls.x_high"};
  const auto wall = make_wall_law(spec, 1.0);
  CHECK(wall->temperature() == T);
  Random random(11);
  const std::size_t n = 200000;
  for (double inward : {+1.0, -1.0}) {
    std::vector<double> vx, vy, vz;
    double energy = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      const Vec3 v = wall->emit(Vec3{-inward, 0.3, 0.1}, inward, random);
      REQUIRE(v.x * inward > 0.0);  // always back into the domain
      vx.push_back(std::abs(v.x));
      vy.push_back(v.y);
      vz.push_back(v.z);
      energy += 0.5 * norm2(v);
    }
    // Critical value at significance 0.001: 1.949 / sqrt(n). (A half-Gaussian normal component,
    // the usual mistake, gives D ≈ 0.1 here, fifty times larger.)
    const double critical = 1.949 / std::sqrt(static_cast<double>(n));
    const auto gaussian = [T](double v) { return 0.5 * std::erfc(-v / std::sqrt(2.0 * T)); };
    const auto rayleigh = [T](double v) { return 1.0 - std::exp(-v * v / (2.0 * T)); };
    CHECK(ks_statistic(vy, gaussian) < critical);
    CHECK(ks_statistic(vz, gaussian) < critical);
    CHECK(ks_statistic(vx, rayleigh) < critical);
    // mean energy carried off: T/2 + T/2 + T = 2T; its standard error is about 1.4 T/sqrt(n)
    CHECK(std::abs(energy / n - 2.0 * T) < 4.0 * 1.42 * T / std::sqrt(static_cast<double>(n)));
  }
  // the specular wall reverses the normal component only
  const auto mirror = make_wall_law(WallSpec{"specular", {}, "test"}, 1.0);
  const Vec3 v = mirror->emit(Vec3{-1.5, 0.2, -0.3}, +1.0, random);
  CHECK(v.x == 1.5);
  CHECK(v.y == 0.2);
  CHECK(v.z == -0.3);
  // the sawtooth wall reverses the normal velocity relative to its plate, which moves in at U
  // (here U = 0.5 sqrt(T_C/m) with the unit T_C = 4: 0.25 in engine units)
  const auto plate = make_wall_law(WallSpec{"sawtooth", {{"U", 0.5}}, "test"}, 4.0);
  for (double inward : {+1.0, -1.0}) {
    const Vec3 in{-inward * 1.5, 0.2, -0.3};
    const Vec3 out = plate->emit(in, inward, random);
    CHECK(out.x == inward * (2.0 * 0.25 + 1.5));
    CHECK(out.y == 0.2);
    CHECK(out.z == -0.3);
    // energy gained: 2U (U + |v_n|)
    CHECK(0.5 * (norm2(out) - norm2(in)) == doctest::Approx(2.0 * 0.25 * (0.25 + 1.5)));
  }
  try {
    (void)make_wall_law(WallSpec{"sawtooth", {{"U", -1.0}}, "scene.toml: walls.x_low"}, 1.0);
    FAIL("expected an InputError");
  } catch (const knudsen::InputError& error) {
    CHECK(std::string(error.what()).find("walls.x_low.U") != std::string::npos);
  }
}
