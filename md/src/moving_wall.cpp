#include "knudsen/md/moving_wall.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "knudsen/common/error.hpp"
#include "knudsen/md/pair_collision.hpp"

namespace knudsen::md {

namespace {

// The delay until u(τ) = u + w τ + ½ a τ² has fallen by `drop` > 0, or never.
double time_to_fall(double drop, double w, double a) {
  const double discriminant = w * w - 2.0 * a * drop;
  if (w < 0.0) {  // falling now: reached before turning round if the discriminant allows it
    if (discriminant < 0.0) return never;
    return 2.0 * drop / (-w + std::sqrt(discriminant));
  }
  if (a >= 0.0) return never;                   // rising or at rest, never pulled back
  return (w + std::sqrt(discriminant)) / (-a);  // turns round, then falls
}

}  // namespace

double surface_contact_delay(const WallLaw& wall, double T0, double u0, double w0, double a,
                             double horizon) {
  constexpr double touching = 1e-12;  // d
  constexpr int most_steps = 1000000;
  const double reach = wall.reach();
  const double K = std::abs(a) + wall.largest_acceleration();
  double tau = 0.0;
  for (int step = 0; step < most_steps; ++step) {
    if (!std::isfinite(tau) || tau > horizon) return never;  // also no return from beyond reach
    const double u = u0 + (w0 + 0.5 * a * tau) * tau;
    const double w = w0 + a * tau;
    if (u > reach + touching) {  // beyond the surface's reach: skip to the return, if any
      tau += time_to_fall(u - reach, w, a);
      continue;
    }
    const WallLaw::SurfaceMotion surface = wall.surface_at(T0 + tau);
    double gap = u - surface.displacement;
    const double closing = w - surface.rate;  // s'
    if (gap <= touching) {
      if (closing < 0.0) return tau;
      gap = std::max(gap, 0.0);
    }
    // The first zero of gap + closing Δ − ½ K Δ², in the form that does not cancel.
    const double root = std::sqrt(closing * closing + 2.0 * K * gap);
    double advance = closing < 0.0 ? 2.0 * gap / (root - closing) : (closing + root) / K;
    // Touching with no relative motion (measure zero): step past it by the distance round-off
    // allows, after which a gap closed by the motion is a contact.
    if (!(advance > 0.0)) advance = std::sqrt(2.0 * touching / K);
    tau += advance;
  }
  throw SolverError(fmt::format(
      "the contact search with the moving wall '{}' did not end after {} steps (a centre at "
      "{:.17g} d from the contact plane moving at {:.17g}, time {:.17g})",
      wall.name(), most_steps, u0, w0, T0));
}

double MovingWallBoundary::edge_delay(int side, const Particle& p, double clock, double g,
                                      double contact_plane, double face_delay, bool toward_far,
                                      bool& up) const {
  // Along the wall's inward normal: +x at x = 0, −x at x = L_x.
  const double inward = side == 0 ? 1.0 : -1.0;
  const WallLaw& wall = side == 0 ? *low : *high;
  const double delay = surface_contact_delay(wall, clock, inward * (p.position.x - contact_plane),
                                             inward * p.velocity.x, inward * g, face_delay);
  if (delay <= face_delay || !toward_far) {  // the wall: moving down in x at x = 0, up at L_x
    up = side == 1;
    // Reaching the rest contact plane, the centre meets the wall there at the latest (a search
    // that missed it by round-off ends there).
    return std::min(delay, face_delay);
  }
  up = side == 0;
  return face_delay;
}

}  // namespace knudsen::md
