// Sphere–slab volumes and the exact time integrals of a straight path over the strips.

#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "knudsen/md/measurements.hpp"
#include "knudsen/md/sphere_slab.hpp"
#include "knudsen/md/state.hpp"
#include "scenes.hpp"

using namespace knudsen::md;
using knudsen::md::testing::SceneText;

TEST_CASE("sphere-slab volume: caps and slabs add up to the sphere") {
  CHECK(cap_volume(0.0) ==
        doctest::Approx(std::numbers::pi / 12.0).epsilon(1e-15));  // a half sphere
  CHECK(cap_volume(0.5) == 0.0);
  for (double x : {0.3, 0.51, 0.77, 1.0, 1.4}) {
    // three strips of width 1.2 around x: the sphere's volume is all in them
    const double total =
        slab_volume(x, -1.2, 0.0) + slab_volume(x, 0.0, 1.2) + slab_volume(x, 1.2, 2.4);
    CHECK(total == doctest::Approx(sphere_volume).epsilon(1e-14));
  }
  // against a numerical integral of the cross-section π (r² − s²)
  const double x = 0.2, lower = 0.0, upper = 1.2;
  double integral = 0.0;
  const int n = 200000;
  for (int k = 0; k < n; ++k) {
    const double s = -0.5 + (k + 0.5) / n;
    if (x + s >= lower && x + s <= upper) integral += std::numbers::pi * (0.25 - s * s) / n;
  }
  CHECK(slab_volume(x, lower, upper) == doctest::Approx(integral).epsilon(1e-8));
}

TEST_CASE(
    "strip integrals of a path are exact: Simpson on the cubic pieces, total volume conserved") {
  for (bool walls : {true, false}) {
    SceneText text;
    text.Lx = 12.0;
    text.walls = walls;
    text.strips = 10;  // width 1.2 d
    const Scene scene = text.scene();
    const Geometry g = make_geometry(scene.box, scene.walls, 0.0, scene.nu_bar);
    const Measurements m(scene, g, 1);
    const double w = m.strip_width();
    for (auto [x0, vx, duration] :
         {std::tuple{0.8, 1.3, 3.0}, std::tuple{5.55, -0.7, 4.0}, std::tuple{3.6, 0.0, 2.0},
          std::tuple{2.4, 1e-9, 1.0}, std::tuple{walls ? 11.0 : 11.5, walls ? -2.0 : 0.9, 2.5}}) {
      StripSums sums;
      sums.reset(scene.strips);
      m.add_segment(sums, x0, vx, 1.0, duration);
      double volume = 0.0, time = 0.0;
      for (int s = 0; s < scene.strips; ++s) {
        volume += sums.field(StripSums::volume_time)[s];
        time += sums.field(StripSums::centre_time)[s];
      }
      CHECK(time == doctest::Approx(duration).epsilon(1e-14));
      CHECK(volume == doctest::Approx(sphere_volume * duration).epsilon(1e-14));
      // each strip's ∫ volume dt against a fine midpoint rule of slab_volume along the path
      const int n = 200000;
      for (int s = 0; s < scene.strips; ++s) {
        double reference = 0.0;
        for (int k = 0; k < n; ++k) {
          double x = x0 + vx * duration * (k + 0.5) / n;
          if (!walls) x = std::fmod(x + 10.0 * scene.box.x, scene.box.x);
          double v = slab_volume(x, s * w, (s + 1) * w);
          if (!walls)
            v += slab_volume(x, s * w - scene.box.x, (s + 1) * w - scene.box.x) +
                 slab_volume(x, s * w + scene.box.x, (s + 1) * w + scene.box.x);
          reference += v * duration / n;
        }
        CHECK(sums.field(StripSums::volume_time)[s] ==
              doctest::Approx(reference).epsilon(1e-7).scale(1e-3));
      }
    }
  }
}
