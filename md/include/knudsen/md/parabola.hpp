#pragma once
// Motion under a uniform acceleration g along one axis: when a parabola reaches a given
// displacement. Shared by the gravity component's crossing times (policies.hpp) and the
// measurements' exact integrals along parabolic paths (measurements.cpp).

#include <algorithm>
#include <cmath>

#include "knudsen/md/state.hpp"

namespace knudsen::md {

// On a parabola ½ g τ² + v τ from a point moving `rising` (up if v > 0, or if v = 0 and g > 0),
// the earlier time at which it has moved by Δ (which it reaches before turning round), in the form
// that does not cancel: 2Δ / (v ± sqrt(v² + 2gΔ)) with the sign of the motion. 0 for the 0/0 of
// a point at rest that has not moved; a tiny negative v² + 2gΔ from round-off counts as 0.
KNUDSEN_HOT_INLINE double parabola_time_to(double delta, double v, double g, bool rising) {
  const double root = std::sqrt(std::max(v * v + 2.0 * g * delta, 0.0));
  const double denominator = v + (rising ? root : -root);
  return denominator == 0.0 ? 0.0 : 2.0 * delta / denominator;
}

}  // namespace knudsen::md
