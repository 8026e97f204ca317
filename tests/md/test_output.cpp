// The run's files: the profiles CSV that `knudsen flux` reads, the series CSV, the summary JSON
// with the keys, and the HDF5 file with profiles, raw strips and blocks.

#include <doctest/doctest.h>

#include <hdf5.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "knudsen/common/csv.hpp"
#include "knudsen/md/output.hpp"
#include "knudsen/md/run.hpp"
#include "md_helpers.hpp"
#include "scenes.hpp"

using namespace knudsen;
using namespace knudsen::md;
using namespace knudsen::md::testing;
namespace fs = std::filesystem;

TEST_CASE("output: CSV header and units, JSON keys, HDF5 contents") {
  SceneText text = small_walled_scene();
  text.e = 0.95;
  text.series_every = 10.0;
  const Scene scene = text.scene();
  Run run(scene);
  const RunResults r = run_to_end(run);
  const fs::path dir = fs::temp_directory_path() / "knudsen-md-output-test";
  fs::remove_all(dir);
  fs::create_directories(dir);

  write_profiles_csv((dir / "p.csv").string(), scene, r);
  const Table profiles = read_csv((dir / "p.csv").string());
  CHECK(profiles.names() == std::vector<std::string>{"x", "nu", "T", "q", "q_kin", "q_coll",
                                                     "gamma", "nu_se", "T_se", "q_se", "q_kin_se",
                                                     "q_coll_se", "gamma_se"});
  CHECK(profiles.rows() ==
        static_cast<std::size_t>(scene.strips - 2));  // wall-adjacent strips left out
  CHECK(profiles.column("x").front() == doctest::Approx(1.5 / scene.strips));  // x in units of L_x
  CHECK(profiles.column("x").back() == doctest::Approx(1.0 - 1.5 / scene.strips));

  write_series_csv((dir / "s.csv").string(), r);
  const Table series = read_csv((dir / "s.csv").string());
  CHECK(series.names() == std::vector<std::string>{"collisions_per_particle", "time", "T", "Z",
                                                   "x_cm", "energy_lost"});
  CHECK(series.rows() == 8);  // every 10 collisions per particle up to 80

  write_summary_json((dir / "s.json").string(), scene, r);
  std::ifstream in(dir / "s.json");
  const auto j = nlohmann::json::parse(in);
  for (const char* key : {"N", "collisions", "collisions_per_particle", "wall_seconds",
                          "collisions_per_second", "T_mean", "Z", "Z_se", "collision_rate",
                          "collision_rate_se", "energy_drift_rel", "warnings"}) {
    CHECK_MESSAGE(j.contains(key), key);
  }
  CHECK(j["N"] == scene.N);
  CHECK(j["energy_drift_rel"].is_null());  // only for an elastic box without walls

  write_run_hdf5((dir / "run.h5").string(), scene, r, run.engine().measurements());
  const hid_t file = H5Fopen((dir / "run.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(file >= 0);
  auto length = [&](const char* name) {
    const hid_t set = H5Dopen2(file, name, H5P_DEFAULT);
    REQUIRE(set >= 0);
    const hid_t space = H5Dget_space(set);
    hsize_t dims[2] = {0, 0};
    H5Sget_simple_extent_dims(space, dims, nullptr);
    H5Sclose(space);
    H5Dclose(set);
    return dims[0];
  };
  CHECK(length("/profiles/nu") == static_cast<hsize_t>(scene.strips - 2));
  CHECK(length("/profiles/q_se") == static_cast<hsize_t>(scene.strips - 2));
  CHECK(length("/strips/nu") == static_cast<hsize_t>(scene.strips));
  CHECK(length("/strips/wall_adjacent") == static_cast<hsize_t>(scene.strips));
  CHECK(length("/strips/blocks/volume_time") == 8);
  CHECK(length("/series/T") == 8);
  std::vector<double> nu(static_cast<std::size_t>(scene.strips));
  const hid_t set = H5Dopen2(file, "/strips/nu", H5P_DEFAULT);
  H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, nu.data());
  H5Dclose(set);
  CHECK(nu == r.strips.find("nu")->value);
  CHECK(H5Aexists(file, "collisions_per_second") > 0);
  H5Fclose(file);
  fs::remove_all(dir);
}
