#pragma once
// Walls that move (wall laws with reach() > 0, such as the vibrating plate): the event loop's
// boundary component for them, and the search for a particle's first contact with a moving
// surface.
//
// A moving wall's contact plane (where a centre touches it, d/2 from its surface) stays within
// `reach` of its rest position. The cell next to such a wall is made wide enough (make_geometry)
// that the contact plane never leaves it, so only a particle in that edge cell can meet the wall,
// and for such a particle the boundary, not the motion, gives the next event in x: the earlier of
// its contact with the moving surface and its crossing of the cell's far face. Everywhere else
// the loop is as with fixed walls.

#include <memory>

#include "knudsen/md/state.hpp"
#include "knudsen/md/wall_law.hpp"

namespace knudsen::md {

// The earliest delay τ ≥ 0, not after `horizon`, at which a centre meets the contact plane of a
// moving surface while approaching it, or `never`. Coordinates along the wall's inward normal: the
// centre is u0 beyond the contact plane's rest position (the surface's rest position plus d/2),
// moves at w0 with acceleration a (so u(τ) = u0 + w0 τ + ½ a τ²); the contact plane is
// wall.surface_at(T0 + τ).displacement beyond its rest position, T0 the absolute time at τ = 0.
//
// Conservative advancement: with K = |a| + wall.largest_acceleration() bounding |s''| of the gap
// s(τ) = u(τ) − δ(T0 + τ), the gap cannot close sooner than the first zero of s + s' Δ − ½ K Δ²,
// so stepping by that zero never steps over a contact, and near a contact the steps converge
// quadratically onto it; while the centre is beyond the surface's reach the search jumps to its
// return. A contact is a gap below 1e-12 d with s' < 0 (a gap closed by round-off counts, so that
// no overlap with the wall grows). Throws SolverError if the search does not end (it always does
// unless the centre and surface move alike for ever).
double surface_contact_delay(const WallLaw& wall, double T0, double u0, double w0, double a,
                             double horizon);

struct MovingWallBoundary {
  static constexpr bool has_walls = true;
  static constexpr bool moving = true;
  std::shared_ptr<const WallLaw> low;   // x = 0
  std::shared_ptr<const WallLaw> high;  // x = L_x

  // The velocity after a hit at absolute time `time`.
  Vec3 emit(int side, const Vec3& incoming, Random& random, double time) const {
    return side == 0 ? low->emit_at(incoming, +1.0, time, random)
                     : high->emit_at(incoming, -1.0, time, random);
  }

  // For a particle p in the edge cell next to `side`, whose motion reaches a face of that cell
  // after `face_delay` (from p's clock) — the far face if `toward_far`, else the face at the wall's
  // rest contact plane, which the moving wall (never behind its rest position) must meet first:
  // the delay of p's next event in x, and whether it is a move up in x (at x = 0 the far face, at
  // x = L_x the wall). `contact_plane` is the rest contact plane (faces[0][0] or faces[0][n]),
  // `clock` the absolute time of p's clock, g the acceleration along x.
  double edge_delay(int side, const Particle& p, double clock, double g, double contact_plane,
                    double face_delay, bool toward_far, bool& up) const;
};

}  // namespace knudsen::md
