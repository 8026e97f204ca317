// Reading back a run file's profiles (the layout is described in run_file_hdf5.cpp).

#include <hdf5.h>

#include <optional>

#include <cmath>
#include <iterator>

#include <fmt/format.h>

#include "knudsen/common/error.hpp"
#include "knudsen/md/output.hpp"

namespace knudsen::md {

namespace {

// Owns an HDF5 identifier; an invalid one is an InputError naming what could not be opened.
class Opened {
 public:
  Opened(hid_t id, herr_t (*close)(hid_t), const std::string& what) : id_(id), close_(close) {
    if (id_ < 0) throw InputError(what);
  }
  Opened(const Opened&) = delete;
  Opened& operator=(const Opened&) = delete;
  ~Opened() { close_(id_); }
  operator hid_t() const { return id_; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

std::vector<double> read_doubles(hid_t group, const std::string& name, const std::string& path,
                                 const std::string& group_name = "profiles") {
  const Opened set(H5Dopen2(group, name.c_str(), H5P_DEFAULT), H5Dclose,
                   fmt::format("{}: no dataset /{}/{}", path, group_name, name));
  const Opened space(H5Dget_space(set), H5Sclose,
                     fmt::format("{}: /{}/{}", path, group_name, name));
  if (H5Sget_simple_extent_ndims(space) != 1) {
    throw InputError(fmt::format("{}: /{}/{} is not one-dimensional", path, group_name, name));
  }
  hsize_t size = 0;
  H5Sget_simple_extent_dims(space, &size, nullptr);
  std::vector<double> values(size);
  if (size > 0 &&
      H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0) {
    throw InputError(fmt::format("{}: cannot read /{}/{}", path, group_name, name));
  }
  return values;
}

std::string read_text(hid_t file, const std::string& name, const std::string& path) {
  const Opened set(H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose,
                   fmt::format("{}: no dataset /{} (not a knudsen md run file?)", path, name));
  const Opened type(H5Dget_type(set), H5Tclose, fmt::format("{}: /{}", path, name));
  char* text = nullptr;
  if (H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, &text) < 0 || text == nullptr) {
    throw InputError(fmt::format("{}: cannot read /{}", path, name));
  }
  std::string result(text);
  H5free_memory(text);
  return result;
}

// The string-array attribute `name` of `object`, if it has one.
std::optional<std::vector<std::string>> read_string_array_attribute(hid_t object,
                                                                    const std::string& name,
                                                                    const std::string& path) {
  if (H5Aexists(object, name.c_str()) <= 0) return std::nullopt;
  const Opened attr(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose,
                    fmt::format("{}: cannot open the attribute {}", path, name));
  const Opened type(H5Aget_type(attr), H5Tclose, fmt::format("{}: attribute {}", path, name));
  const Opened space(H5Aget_space(attr), H5Sclose, fmt::format("{}: attribute {}", path, name));
  hsize_t size = 0;
  if (H5Sget_simple_extent_ndims(space) != 1 || H5Tis_variable_str(type) <= 0) {
    throw InputError(fmt::format("{}: the attribute {} is not a list of strings", path, name));
  }
  H5Sget_simple_extent_dims(space, &size, nullptr);
  std::vector<char*> pointers(size, nullptr);
  if (size > 0 && H5Aread(attr, type, pointers.data()) < 0) {
    throw InputError(fmt::format("{}: cannot read the attribute {}", path, name));
  }
  std::vector<std::string> values;
  for (char* p : pointers) {
    values.emplace_back(p ? p : "");
    H5free_memory(p);
  }
  return values;
}

// A two-dimensional dataset [rows][columns], row-major.
std::vector<double> read_matrix(hid_t group, const std::string& name, const std::string& path,
                                hsize_t& rows, hsize_t& columns) {
  const Opened set(H5Dopen2(group, name.c_str(), H5P_DEFAULT), H5Dclose,
                   fmt::format("{}: no dataset /strips/blocks/{}", path, name));
  const Opened space(H5Dget_space(set), H5Sclose, fmt::format("{}: /strips/blocks/{}", path, name));
  if (H5Sget_simple_extent_ndims(space) != 2) {
    throw InputError(fmt::format("{}: /strips/blocks/{} is not two-dimensional", path, name));
  }
  hsize_t dims[2] = {0, 0};
  H5Sget_simple_extent_dims(space, dims, nullptr);
  rows = dims[0];
  columns = dims[1];
  std::vector<double> values(rows * columns);
  if (!values.empty() &&
      H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0) {
    throw InputError(fmt::format("{}: cannot read /strips/blocks/{}", path, name));
  }
  return values;
}

}  // namespace

RunBlocks read_run_blocks(const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const Opened file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose,
                    fmt::format("cannot open '{}' as an HDF5 file", path));
  RunBlocks run;
  run.scene = parse_scene(read_text(file, "scene", path), path);
  const Opened blocks(H5Gopen2(file, "strips/blocks", H5P_DEFAULT), H5Gclose,
                      fmt::format("{}: no /strips/blocks group (a run without measurements, or "
                                  "not a single knudsen md run)",
                                  path));
  const char* fields[] = {"centre_time",  "volume_time",      "v2_time",
                          "kinetic_flux", "collisional_flux", "dissipation"};
  static_assert(std::size(fields) == StripSums::field_count);
  std::vector<std::vector<double>> data;
  hsize_t B = 0, S = 0;
  for (const char* name : fields) {
    hsize_t rows = 0, columns = 0;
    data.push_back(read_matrix(blocks, name, path, rows, columns));
    if (!data.front().empty() && (rows != (B ? B : rows) || columns != (S ? S : columns))) {
      throw InputError(fmt::format("{}: /strips/blocks/{} has another shape", path, name));
    }
    B = rows;
    S = columns;
  }
  auto per_block = [&](const char* name) {
    std::vector<double> v = read_doubles(blocks, name, path, "strips/blocks");
    if (v.size() != B) {
      throw InputError(fmt::format("{}: /strips/blocks/{} has {} entries for {} blocks", path,
                                   name, v.size(), B));
    }
    return v;
  };
  const auto start = per_block("start"), end = per_block("end"), duration = per_block("duration"),
             pairs = per_block("pair_collisions"), virial = per_block("virial"),
             kinetic = per_block("kinetic_energy_time"), x_sum = per_block("x_sum_time"),
             lost = per_block("energy_lost"), wall_low = per_block("wall_energy_low"),
             wall_high = per_block("wall_energy_high");
  Collection& c = run.collection;
  c.quantities = run.scene.quantities;
  c.strips = static_cast<int>(S);
  c.strip_width = run.scene.box.x / static_cast<double>(S);
  for (hsize_t b = 0; b < B; ++b) {
    Block block;
    block.start = start[b];
    block.end = end[b];
    block.global.duration = duration[b];
    block.global.pair_collisions = pairs[b];
    block.global.virial = virial[b];
    block.global.kinetic_energy_time = kinetic[b];
    block.global.x_sum_time = x_sum[b];
    block.global.energy_lost = lost[b];
    block.global.wall_energy = {wall_low[b], wall_high[b]};
    block.strips.reset(static_cast<int>(S));
    for (int f = 0; f < StripSums::field_count; ++f)
      for (hsize_t s = 0; s < S; ++s) block.strips.field(f)[s] = data[f][b * S + s];
    c.blocks.push_back(std::move(block));
    run.facts.collect_collisions += static_cast<std::uint64_t>(std::llround(pairs[b]));
  }
  run.facts.collisions = run.facts.collect_collisions;
  return run;
}

Table read_run_profiles(const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors are reported as InputError, not printed
  const Opened file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose,
                    fmt::format("cannot open '{}' as an HDF5 file", path));
  const Scene scene = parse_scene(read_text(file, "scene", path), path);
  const Opened profiles(H5Gopen2(file, "profiles", H5P_DEFAULT), H5Gclose,
                        fmt::format("{}: no /profiles group (not a knudsen md run file?)", path));
  Table table(std::vector<std::string>{}, path);
  // a replicated run's combined profiles carry the header of their combination
  table.comments =
      read_string_array_attribute(profiles, "comments", path).value_or(profile_comments(scene));
  table.add_column("x", read_doubles(profiles, "x", path));
  // The profiles_table order: each measured quantity, then their standard errors.
  std::vector<std::string> measured;
  for (const char* name : profile_quantities) {
    if (H5Lexists(profiles, name, H5P_DEFAULT) > 0) measured.emplace_back(name);
  }
  for (const auto& name : measured) table.add_column(name, read_doubles(profiles, name, path));
  for (const auto& name : measured) {
    if (H5Lexists(profiles, (name + "_se").c_str(), H5P_DEFAULT) > 0) {
      table.add_column(name + "_se", read_doubles(profiles, name + "_se", path));
    }
  }
  return table;
}

RunFile read_run_file(const std::string& path) {
  RunFile run;
  run.profiles = read_run_profiles(path);  // checks that it is a run file
  const Opened file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose,
                    fmt::format("cannot open '{}' as an HDF5 file", path));
  run.scene = read_text(file, "scene", path);
  run.summary = read_text(file, "summary", path);
  const Opened series(H5Gopen2(file, "series", H5P_DEFAULT), H5Gclose,
                      fmt::format("{}: no /series group (not a knudsen md run file?)", path));
  const Table empty = series_table(RunResults{});  // the columns, in order
  run.series = Table(std::vector<std::string>{}, path);
  run.series.comments = empty.comments;
  for (const std::string& name : empty.names()) {
    run.series.add_column(name, read_doubles(series, name, path, "series"));
  }
  return run;
}

}  // namespace knudsen::md
