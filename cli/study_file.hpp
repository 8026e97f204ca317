#pragma once
// A study file (knudsen study): a base scene, the axes of a grid of points, the replicas per point
// and the analyses wanted.
//
//   [study]
//   scene = "base.toml"              # relative to the study file
//   replicas = 4                     # per point (default 1): seeds seed .. seed + 3, collect / 4
//   analyses = ["layer", "compare", "bvp"]   # any of them (default all three)
//   theories = ["jenkins", "garzo-dufty"]    # default: every closure
//   g0 = "carnahan-starling"         # radial distribution of the theories (default)
//   edge_method = "change-point"     # the layer-edge detector (knudsen layer --edge-method;
//                                    # default: that command's, the change-point model)
//   threshold = 5.0                  # the threshold method's departure of the heat-flux error
//                                    # that marks the layer (given alone, it selects the method)
//   bvp_tolerance = 1e-6             # the BVP's tolerance (knudsen compare --tol)
//   equilibrate = 10000              # collisions per particle, each replica (default: the scene's)
//   collect = 100000                 # collisions per particle, a point's replicas together
//                                    # (default: the scene's); each replica collects collect /
//                                    replicas
//   [axes]                           # any of nu_bar, e, ratio (T_H/T_C), L_over_d (L_x/d)
//   nu_bar = [0.025, 0.05, 0.1, 0.15]
//   e = "0.9:1.0:3"                  # FROM:TO:COUNT
//
// The points are every combination of the axes' values, in the order nu_bar, e, ratio, L_over_d
// (the last varying fastest). A point's scene is the base scene with an [[overrides]] table
// (md/scene.hpp): system.nu_bar, system.e, walls.x_high.T = ratio × the x_low wall's T (both walls
// thermal), system.L_over_d[0] (L_y and L_z stay). Everything is checked before any MD starts: an
// unknown key, an empty list, a point whose scene is not valid, each an InputError naming the key
// (file:line: key).

#include <optional>
#include <string>
#include <vector>

#include "knudsen/md/scene.hpp"

namespace knudsen::cli {

inline const std::vector<std::string> study_axis_names{"nu_bar", "e", "ratio", "L_over_d"};
inline const std::vector<std::string> study_analysis_names{"layer", "compare", "bvp"};

struct StudyAxis {
  std::string name;  // one of study_axis_names
  std::vector<double> values;
};

struct StudyPoint {
  std::size_t index = 0;
  std::string name;            // "p003_nu_bar0.05_e0.99": its directory under DIR/points/
  std::vector<double> values;  // one per axis, in the order of Study::axes
  md::Scene scene;
  std::vector<md::Scene> replicas;  // replica r: seed + r, collect / replicas (cli/replicas.hpp)
  double knudsen_number = 0;        // Kn = 1/(6 ν̄ L/d), the paper's convention
};

struct Study {
  std::string source;  // the study file
  std::string text;
  md::Scene base;
  std::size_t replicas = 1;
  std::vector<std::string> analyses;
  std::vector<std::string> theories;
  std::string g0 = "carnahan-starling";
  std::optional<std::string> edge_method;  // unset: knudsen layer's default
  std::optional<double> threshold;         // unset: the threshold method's default
  double bvp_tolerance = 1e-6;
  std::vector<StudyAxis> axes;  // in the order of study_axis_names
  std::vector<StudyPoint> points;

  bool wants(const std::string& analysis) const;
  // The detector's options for knudsen layer / compare: --edge-method, --threshold as set.
  std::vector<std::string> layer_arguments() const;
};

Study parse_study(const std::string& text, const std::string& source);
Study read_study(const std::string& path);

}  // namespace knudsen::cli
