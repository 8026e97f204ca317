// The HDF5 run file (serial HDF5 C API):
//   /            attributes: format, format_version, knudsen_version, N, seed, collisions,
//                collisions_per_particle, wall_seconds, collisions_per_second, e, nu_bar,
//                L_over_d, temperature_unit, gravity (along x, T_unit/(m d)), units
//   /scene       the scene's TOML text          /summary   the summary JSON
//   /warnings    one string per warning
//   /profiles/   reported strips: x, nu, nu_se, T, T_se, q, q_se, q_kin, ..., gamma, gamma_se;
//                their CSV header lines in the string-array attribute /profiles:comments
//   /strips/     every strip: x, x_low, x_high, wall_adjacent, and each column with its _se
//   /strips/blocks/  raw per-block sums [block][strip] (centre_time, volume_time, v2_time,
//                kinetic_flux, collisional_flux, dissipation; engine units d = m = T_unit = 1)
//                and per-block totals (start, end, duration, pair_collisions, virial,
//                kinetic_energy_time, x_sum_time, energy_lost, wall_energy_low/high)
//   /series/     collisions_per_particle, time, T, Z, x_cm, energy_lost
//
// A run of K replicas (knudsen md --replicas K) keeps each replica's own run, in the layout above,
// under /replicas/NNN/ (NNN = 000, 001, ...), and at the top: the attributes (collisions summed
// over the replicas, replicas = K, seed the first replica's), /scene as written, /summary (the
// combined summary), /warnings, and /profiles with the replicas' combined profiles (knudsen
// combine's mean and standard error of the mean) and their header lines in the string-array
// attribute /profiles:comments.

#include <hdf5.h>

#include <fmt/format.h>

#include "knudsen/common/atomic_file.hpp"
#include "knudsen/common/error.hpp"
#include "knudsen/common/version.hpp"
#include "knudsen/md/output.hpp"

namespace knudsen::md {

namespace {

// Owns an HDF5 identifier and closes it with the matching function.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t), const std::string& what) : id_(id), close_(close) {
    if (id_ < 0) throw InputError("HDF5: cannot create " + what);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& other) noexcept : id_(other.id_), close_(other.close_) { other.id_ = -1; }
  Handle& operator=(Handle&&) = delete;
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  operator hid_t() const { return id_; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

void check(herr_t status, const std::string& what) {
  if (status < 0) throw InputError("HDF5: cannot write " + what);
}

Handle group(hid_t parent, const std::string& name) {
  return Handle(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                name);
}

void write_doubles(hid_t parent, const std::string& name, const std::vector<double>& values,
                   hsize_t rows = 0, hsize_t columns = 0) {
  const int rank = rows > 0 ? 2 : 1;
  hsize_t dims[2] = {rows > 0 ? rows : values.size(), columns};
  Handle space(H5Screate_simple(rank, dims, nullptr), H5Sclose, name);
  Handle set(H5Dcreate2(parent, name.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT,
                        H5P_DEFAULT),
             H5Dclose, name);
  if (!values.empty())
    check(H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), name);
}

void write_ints(hid_t parent, const std::string& name, const std::vector<int>& values) {
  hsize_t dims[1] = {values.size()};
  Handle space(H5Screate_simple(1, dims, nullptr), H5Sclose, name);
  Handle set(
      H5Dcreate2(parent, name.c_str(), H5T_STD_I32LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
      H5Dclose, name);
  if (!values.empty())
    check(H5Dwrite(set, H5T_NATIVE_INT, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), name);
}

Handle string_type() {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "string type");
  check(H5Tset_size(type, H5T_VARIABLE), "string type");
  check(H5Tset_cset(type, H5T_CSET_UTF8), "string type");
  return type;
}

void write_strings(hid_t parent, const std::string& name, const std::vector<std::string>& values) {
  const Handle type = string_type();
  std::vector<const char*> pointers;
  for (const auto& v : values) pointers.push_back(v.c_str());
  hsize_t dims[1] = {values.size()};
  Handle space(H5Screate_simple(1, dims, nullptr), H5Sclose, name);
  Handle set(H5Dcreate2(parent, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
             H5Dclose, name);
  if (!values.empty())
    check(H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, pointers.data()), name);
}

void write_text(hid_t parent, const std::string& name, const std::string& text) {
  const Handle type = string_type();
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, name);
  Handle set(H5Dcreate2(parent, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
             H5Dclose, name);
  const char* pointer = text.c_str();
  check(H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, &pointer), name);
}

void string_array_attribute(hid_t object, const std::string& name,
                            const std::vector<std::string>& values) {
  const Handle type = string_type();
  std::vector<const char*> pointers;
  for (const auto& v : values) pointers.push_back(v.c_str());
  hsize_t dims[1] = {values.size()};
  Handle space(H5Screate_simple(1, dims, nullptr), H5Sclose, name);
  Handle attr(H5Acreate2(object, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
              name);
  if (!values.empty()) check(H5Awrite(attr, type, pointers.data()), name);
}

template <class T>
void attribute(hid_t object, const std::string& name, const T& value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, name);
  if constexpr (std::is_same_v<T, std::string>) {
    const Handle type = string_type();
    Handle attr(H5Acreate2(object, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                name);
    const char* pointer = value.c_str();
    check(H5Awrite(attr, type, &pointer), name);
  } else if constexpr (std::is_floating_point_v<T>) {
    Handle attr(H5Acreate2(object, name.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT),
                H5Aclose, name);
    const double v = value;
    check(H5Awrite(attr, H5T_NATIVE_DOUBLE, &v), name);
  } else {
    Handle attr(H5Acreate2(object, name.c_str(), H5T_STD_I64LE, space, H5P_DEFAULT, H5P_DEFAULT),
                H5Aclose, name);
    const auto v = static_cast<long long>(value);
    check(H5Awrite(attr, H5T_NATIVE_LLONG, &v), name);
  }
}

void write_columns(hid_t parent, const StripProfiles& strips,
                   const std::vector<std::size_t>& rows) {
  auto pick = [&](const std::vector<double>& v) {
    std::vector<double> out;
    for (std::size_t s : rows) out.push_back(v[s]);
    return out;
  };
  write_doubles(parent, "x", pick(strips.x));
  for (const ProfileColumn& c : strips.columns) {
    write_doubles(parent, c.name, pick(c.value));
    write_doubles(parent, c.name + "_se", pick(c.error));
  }
}

void write_file(hid_t file, const Scene& scene, const RunResults& r, const Measurements* m) {
  attribute(file, "format", std::string("knudsen-md-run"));
  attribute(file, "format_version", 1);
  attribute(file, "knudsen_version", std::string(knudsen::version));
  attribute(file, "N", r.N);
  attribute(file, "seed", scene.seed);
  attribute(file, "collisions", r.collisions);
  attribute(file, "collisions_per_particle", r.collisions_per_particle);
  attribute(file, "wall_seconds", r.wall_seconds);
  attribute(file, "collisions_per_second", r.collisions_per_second);
  attribute(file, "e", scene.restitution);
  attribute(file, "nu_bar", scene.nu_bar);
  attribute(file, "temperature_unit", scene.temperature_unit);
  attribute(file, "gravity", scene.gravity);
  attribute(
      file, "units",
      fmt::format("m = 1, lengths in L_x (d = {:.8g}), temperatures in T_unit", 1.0 / scene.box.x));
  write_doubles(file, "L_over_d", {scene.box.x, scene.box.y, scene.box.z});
  write_text(file, "scene", scene.text);
  write_text(file, "summary", summary_json(scene, r));
  write_strings(file, "warnings", r.warnings);

  const StripProfiles& strips = r.strips;
  {
    const Handle profiles = group(file, "profiles");
    write_columns(profiles, strips, strips.reported());
    string_array_attribute(profiles, "comments", profiles_table(scene, r).comments);
  }
  const Handle all = group(file, "strips");
  std::vector<std::size_t> every(strips.x.size());
  for (std::size_t s = 0; s < every.size(); ++s) every[s] = s;
  write_columns(all, strips, every);
  write_doubles(all, "x_low", strips.x_low);
  write_doubles(all, "x_high", strips.x_high);
  write_ints(all, "wall_adjacent", strips.wall_adjacent);
  if (m && !m->blocks().empty()) {
    const Handle blocks = group(all, "blocks");
    const auto& list = m->blocks();
    const auto B = static_cast<hsize_t>(list.size());
    const auto S = static_cast<hsize_t>(m->strip_count());
    const char* fields[] = {"centre_time",  "volume_time",      "v2_time",
                            "kinetic_flux", "collisional_flux", "dissipation"};
    for (int f = 0; f < StripSums::field_count; ++f) {
      std::vector<double> data;
      for (const Block& b : list) data.insert(data.end(), b.strips.field(f), b.strips.field(f) + S);
      write_doubles(blocks, fields[f], data, B, S);
    }
    auto per_block = [&](const std::string& name, auto&& get) {
      std::vector<double> v;
      for (const Block& b : list) v.push_back(get(b));
      write_doubles(blocks, name, v);
    };
    per_block("start", [](const Block& b) { return b.start; });
    per_block("end", [](const Block& b) { return b.end; });
    per_block("duration", [](const Block& b) { return b.global.duration; });
    per_block("pair_collisions", [](const Block& b) { return b.global.pair_collisions; });
    per_block("virial", [](const Block& b) { return b.global.virial; });
    per_block("kinetic_energy_time", [](const Block& b) { return b.global.kinetic_energy_time; });
    per_block("x_sum_time", [](const Block& b) { return b.global.x_sum_time; });
    per_block("energy_lost", [](const Block& b) { return b.global.energy_lost; });
    per_block("wall_energy_low", [](const Block& b) { return b.global.wall_energy[0]; });
    per_block("wall_energy_high", [](const Block& b) { return b.global.wall_energy[1]; });
  }
  const Handle series = group(file, "series");
  std::vector<double> columns[6];
  for (const SeriesRow& row : r.series) {
    const double values[6] = {
        row.collisions_per_particle, row.time, row.T, row.Z, row.x_cm, row.energy_lost};
    for (int k = 0; k < 6; ++k) columns[k].push_back(values[k]);
  }
  const char* names[6] = {"collisions_per_particle", "time", "T", "Z", "x_cm", "energy_lost"};
  for (int k = 0; k < 6; ++k) write_doubles(series, names[k], columns[k]);
}

// Writes the file through a temporary one, renamed into place once complete.
template <class Fill>
void write_atomically(const std::string& path, Fill fill) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors become exceptions, not stderr noise
  const auto temporary = temporary_path_for(path);
  try {
    {
      Handle file(H5Fcreate(temporary.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose,
                  fmt::format("'{}'", path));
      fill(file);
      check(H5Fflush(file, H5F_SCOPE_GLOBAL), fmt::format("'{}'", path));
    }
    commit_file(temporary, path);
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw;
  }
}

}  // namespace

void write_replicated_run_hdf5(const std::string& path, const Scene& scene, const Table& profiles,
                               const std::string& summary, const std::vector<std::string>& warnings,
                               double wall_seconds, const std::vector<ReplicaRun>& replicas) {
  write_atomically(path, [&](hid_t file) {
    std::uint64_t collisions = 0;
    for (const ReplicaRun& r : replicas) collisions += r.results->collisions;
    attribute(file, "format", std::string("knudsen-md-run"));
    attribute(file, "format_version", 1);
    attribute(file, "knudsen_version", std::string(knudsen::version));
    attribute(file, "replicas", replicas.size());
    attribute(file, "N", scene.N);
    attribute(file, "seed", replicas.empty() ? scene.seed : replicas.front().scene->seed);
    attribute(file, "collisions", collisions);
    attribute(file, "wall_seconds", wall_seconds);
    attribute(file, "e", scene.restitution);
    attribute(file, "nu_bar", scene.nu_bar);
    attribute(file, "temperature_unit", scene.temperature_unit);
    attribute(file, "gravity", scene.gravity);
    attribute(file, "units",
              fmt::format("m = 1, lengths in L_x (d = {:.8g}), temperatures in T_unit",
                          1.0 / scene.box.x));
    write_doubles(file, "L_over_d", {scene.box.x, scene.box.y, scene.box.z});
    write_text(file, "scene", scene.text);
    write_text(file, "summary", summary);
    write_strings(file, "warnings", warnings);
    {
      const Handle group_profiles = group(file, "profiles");
      for (std::size_t c = 0; c < profiles.columns(); ++c)
        write_doubles(group_profiles, profiles.names()[c], profiles.column(c));
      string_array_attribute(group_profiles, "comments", profiles.comments);
    }
    const Handle all = group(file, "replicas");
    for (std::size_t k = 0; k < replicas.size(); ++k) {
      const Handle one = group(all, fmt::format("{:03}", k));
      write_file(one, *replicas[k].scene, *replicas[k].results, replicas[k].measurements);
    }
  });
}

void write_run_hdf5(const std::string& path, const Scene& scene, const RunResults& results,
                    const Measurements* measurements) {
  write_atomically(path, [&](hid_t file) { write_file(file, scene, results, measurements); });
}

}  // namespace knudsen::md
