#pragma once
// Wall laws: what a wall at x = 0 or x = L_x does to a particle that hits it. Each law is a
// component in its own source file that registers itself by name (the scene's walls.*.type), so a
// new law — a vibrating plate, a partially diffuse wall — is one new file, not an edit of the event
// loop. Wall hits are rare next to collisions and cell crossings, so a virtual call costs nothing.

#include <memory>
#include <string>

#include "knudsen/common/registry.hpp"
#include "knudsen/md/random.hpp"
#include "knudsen/md/scene.hpp"
#include "knudsen/md/vec3.hpp"

namespace knudsen::md {

class WallLaw {
 public:
  virtual ~WallLaw() = default;
  // The velocity with which a particle leaves the wall. `inward` is +1 at x = 0 (the particle
  // must leave towards +x) and −1 at x = L_x. Velocities in units of sqrt(T_unit / m).
  virtual Vec3 emit(const Vec3& incoming, double inward, Random& random) const = 0;
  // The same for a wall that moves: `time` is the absolute time of the hit. Fixed walls ignore it.
  virtual Vec3 emit_at(const Vec3& incoming, double inward, double time, Random& random) const {
    (void)time;
    return emit(incoming, inward, random);
  }
  // How far into the box the wall's surface can move, in d: 0 for a fixed wall. A moving wall
  // (reach > 0) also gives, at an absolute time, how far its surface then is from its rest
  // position (0 … reach, into the box) and how fast that distance grows, and a bound on the size
  // of its acceleration (moving_wall.hpp uses them to find contacts).
  virtual double reach() const { return 0.0; }
  struct SurfaceMotion {
    double displacement = 0.0;  // into the box from the rest position, in d
    double rate = 0.0;          // its time derivative
  };
  virtual SurfaceMotion surface_at(double time) const {
    (void)time;
    return {};
  }
  virtual double largest_acceleration() const { return 0.0; }
  // The wall's temperature in engine units, if it has one (thermal walls); otherwise NaN.
  virtual double temperature() const;
  virtual std::string name() const = 0;
};

// Factories take the scene's wall entry (type, parameters, where) and the scene's temperature
// unit; they throw InputError naming walls.<side>.<parameter> for a missing or bad parameter.
using WallLawRegistry = Registry<WallLaw, const WallSpec&, double>;
WallLawRegistry& wall_law_registry();
std::unique_ptr<WallLaw> make_wall_law(const WallSpec& spec, double temperature_unit);

// For the laws' factories: the parameter `name` of `spec`, or an InputError naming it; and a check
// that `spec` has no parameter outside `allowed`.
double wall_parameter(const WallSpec& spec, const std::string& name);
void check_wall_parameters(const WallSpec& spec, const std::vector<std::string>& allowed);

}  // namespace knudsen::md
