#pragma once
// Volume of a sphere (d = 1) on the far side of a plane: what a strip's solids fraction counts
// of a sphere whose centre lies in a neighbouring strip (paper Section 2: "including only the
// volume of the particles that are within the data collection strip").

#include <numbers>

namespace knudsen::md {

constexpr double sphere_radius = 0.5;
constexpr double sphere_volume = std::numbers::pi / 6.0;

// The cap of the unit-diameter sphere beyond a plane at distance h ∈ [0, r] from its centre:
// π (r − h)² (2r + h) / 3. Half the sphere at h = 0, nothing at h = r. A cubic in h, so its
// integral along a straight path is exact by Simpson's rule.
constexpr double cap_volume(double h) {
  if (h >= sphere_radius) return 0.0;
  const double depth = sphere_radius - h;
  return std::numbers::pi * depth * depth * (2.0 * sphere_radius + h) / 3.0;
}

// ∫ cap_volume(h) dh from h = r − s to h = r, i.e. over the last s of the cap's range:
// with s = r − h, cap = π (r s² − s³/3), so the integral is π s³ (4r − s) / 12. The integral of
// the cap over [h₁, h₂] is cap_moment(r − h₁) − cap_moment(r − h₂).
constexpr double cap_moment(double s) {
  return std::numbers::pi * s * s * s * (4.0 * sphere_radius - s) / 12.0;
}

// Volume of the sphere centred at x inside the slab [lower, upper] (upper − lower ≥ d/2 not
// required): the sphere's volume minus the caps beyond each face.
constexpr double slab_volume(double x, double lower, double upper) {
  const double r = sphere_radius;
  if (x + r <= lower || x - r >= upper) return 0.0;
  auto beyond = [](double h) {  // volume on the far side of a plane at signed distance h
    if (h >= 0.0) return cap_volume(h);
    return sphere_volume - cap_volume(-h);
  };
  // below `lower`: the part with coordinate < lower; above `upper` likewise.
  const double below = beyond(x - lower);
  const double above = beyond(upper - x);
  return sphere_volume - below - above;
}

}  // namespace knudsen::md
