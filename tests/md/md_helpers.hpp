#pragma once
// Shared by the md tests: running a scene to its end, and checking the state.

#include <cmath>
#include <cstring>
#include <vector>

#include "knudsen/md/run.hpp"

namespace knudsen::md::testing {

// Kinetic plus potential energy, Σ ½ v² − g Σ x, at the state's time.
inline double total_energy(const EngineState& s) {
  double energy = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    energy += 0.5 * norm2(s.velocity_at(i, s.now)) - s.gravity * s.position_at(i, s.now).x;
  }
  return energy;
}

inline RunResults run_to_end(Run& run) {
  while (!run.finished()) run.advance(std::uint64_t{1} << 24);
  return run.results(1.0);
}

// The smallest centre distance over all pairs (minimum image), at the current time.
inline double closest_pair(const EngineState& s) {
  const Geometry& g = s.geometry;
  std::vector<Vec3> r(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) r[i] = s.position_at(i, s.now);
  double closest = 1e300;
  for (std::size_t i = 0; i < s.size(); ++i) {
    for (std::size_t j = i + 1; j < s.size(); ++j) {
      Vec3 d = r[j] - r[i];
      for (int a = 0; a < 3; ++a) {
        if (g.periodic(a)) d[a] -= g.box[a] * std::round(d[a] / g.box[a]);
      }
      closest = std::min(closest, norm2(d));
    }
  }
  return std::sqrt(closest);
}

// True if two states hold the same particles bit for bit.
inline bool same_particles(const EngineState& a, const EngineState& b) {
  return a.particles.size() == b.particles.size() &&
         std::memcmp(a.particles.data(), b.particles.data(),
                     a.particles.size() * sizeof(Particle)) == 0;
}

}  // namespace knudsen::md::testing
