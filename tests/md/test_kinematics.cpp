// Pair kinematics: contact prediction against the exact root, the stable prediction for
// overlapping pairs, and the collision rule's conservation laws and loss (1 − e²)/4 v_n².

#include <doctest/doctest.h>

#include <cmath>

#include "knudsen/md/pair_collision.hpp"
#include "knudsen/md/random.hpp"

using namespace knudsen::md;

TEST_CASE("contact prediction: earlier root of |r + v t| = d, rejections, and overlaps") {
  Random random(5);
  int found = 0;
  for (int k = 0; k < 10000; ++k) {
    Particle a, b;
    a.position = {random.uniform(0, 3), random.uniform(0, 3), random.uniform(0, 3)};
    b.position = {random.uniform(0, 3), random.uniform(0, 3), random.uniform(0, 3)};
    a.velocity = {random.uniform(-1, 1), random.uniform(-1, 1), random.uniform(-1, 1)};
    b.velocity = {random.uniform(-1, 1), random.uniform(-1, 1), random.uniform(-1, 1)};
    b.time = -random.uniform(0, 0.5);  // b's clock is behind: it is extrapolated to now = 0
    const Vec3 r = b.position + (-b.time) * b.velocity - a.position;
    const Vec3 v = b.velocity - a.velocity;
    if (norm2(r) <= 1.0) continue;
    double best = never;
    const bool hit = sooner_contact(a, b, Vec3{} - a.position, 0.0, best);
    // reference: solve v² t² + 2 (r·v) t + r² − 1 = 0 directly
    const double A = norm2(v), B = dot(r, v), C = norm2(r) - 1.0, D = B * B - A * C;
    const bool expected = B < 0.0 && D > 0.0;
    CHECK(hit == expected);
    if (hit) {
      ++found;
      const double t = (-B - std::sqrt(D)) / A;
      CHECK(best == doctest::Approx(t).epsilon(1e-10));
      // a bound that is earlier rejects it
      double earlier = 0.999 * t;
      CHECK_FALSE(sooner_contact(a, b, Vec3{} - a.position, 0.0, earlier));
    }
  }
  CHECK(found > 500);  // (about 7% of random pairs meet)
  // overlapping by round-off and approaching: collide now
  Particle a, b;
  b.position = {1.0 - 1e-13, 0, 0};
  b.velocity = {-1, 0, 0};
  double best = never;
  CHECK(sooner_contact(a, b, Vec3{} - a.position, 0.0, best));
  CHECK(best == 0.0);
  b.velocity = {1, 0, 0};  // overlapping but separating: no collision
  best = never;
  CHECK_FALSE(sooner_contact(a, b, Vec3{} - a.position, 0.0, best));
}
