#include "knudsen/md/state.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace knudsen::md {

Geometry make_geometry(const Vec3& box, bool walls, double cell_size, double nu_bar,
                       std::array<double, 2> wall_reach) {
  // Automatic width: 1 d (plus the round-off margin) at every density. Wider cells mean fewer
  // crossings in a dilute gas but more candidates per scan, and lose: at nu_bar 0.05 with walls,
  // `knudsen_md_speed --cell-size 1.17 / 1.3 / 1.46` ran slower than the default.
  (void)nu_bar;
  const double target = cell_size > 0.0 ? cell_size : 1.0;
  // Cells must be wider than d by more than round-off in positions (~1e-13 d).
  constexpr double smallest = 1.0 + 1e-9;
  Geometry g;
  g.box = box;
  g.walls = walls;
  for (int a = 0; a < 3; ++a) {
    int n = std::max(1, static_cast<int>(std::floor(box[a] / target)));
    while (n > 1 && box[a] / n < smallest) --n;
    g.cells[a] = n;
    g.cell_width[a] = box[a] / n;
    auto& faces = g.faces[static_cast<std::size_t>(a)];
    faces.resize(static_cast<std::size_t>(n) + 1);
    for (int c = 0; c <= n; ++c) faces[static_cast<std::size_t>(c)] = c * g.cell_width[a];
    faces[static_cast<std::size_t>(n)] = box[a];
  }
  if (walls) {  // a centre touches the wall half a diameter from it
    auto& faces = g.faces[0];
    faces.front() = 0.5;
    faces.back() = box.x - 0.5;
    // A moving wall's contact plane sweeps up to `reach` into the box: the cell next to it spans
    // that sweep (its inner faces are dropped), so that only a particle in it can meet the wall.
    constexpr double margin = 1e-9;
    while (faces.size() > 2 && faces[1] <= faces.front() + wall_reach[0] + margin) {
      faces.erase(faces.begin() + 1);
    }
    while (faces.size() > 2 && faces[faces.size() - 2] >= faces.back() - wall_reach[1] - margin) {
      faces.erase(faces.end() - 2);
    }
    g.cells[0] = static_cast<int>(faces.size()) - 1;
    if ((wall_reach[0] > 0.0 || wall_reach[1] > 0.0) && g.cells[0] < 3) {
      throw std::invalid_argument("moving walls need at least three cells in x between them");
    }
  }
  const std::array<int, 3> stride{1, g.cells[0], g.cells[0] * g.cells[1]};
  const std::array<int, 3> stride_y_major{g.cells[1], 1, g.cells[0] * g.cells[1]};
  for (int a = 0; a < 3; ++a) {
    const int n = g.cells[a];
    auto& table = g.neighbours[static_cast<std::size_t>(a)];
    table.resize(static_cast<std::size_t>(n));
    for (int centre = 0; centre < n; ++centre) {
      AxisNeighbours& around = table[static_cast<std::size_t>(centre)];
      for (int k = 0; k < 3; ++k) {
        int c = centre + k - 1;
        double shift = 0.0;
        bool exists = true;
        if (c < 0 || c >= n) {
          if (g.periodic(a)) {
            shift = c < 0 ? -box[a] : box[a];
            c = c < 0 ? c + n : c - n;
          } else {
            exists = false;  // beyond a wall: points at the centre cell, and is masked out
            c = centre;
          }
        }
        around.index[static_cast<std::size_t>(k)] = c * stride[static_cast<std::size_t>(a)];
        around.index_y_major[static_cast<std::size_t>(k)] =
            c * stride_y_major[static_cast<std::size_t>(a)];
        around.shift[static_cast<std::size_t>(k)] = shift;
        if (exists) around.exists |= 1U << k;
      }
      around.in_row = centre >= 1 && centre + 1 < n;
    }
  }
  return g;
}

void EngineState::renumber(const std::vector<std::int32_t>& order) {
  const std::size_t n = size();
  std::vector<std::int32_t> renamed(n, -1);  // the new index of each old one
  bool permutation = order.size() == n;
  for (std::size_t k = 0; permutation && k < n; ++k) {
    const auto old = static_cast<std::size_t>(order[k]);
    permutation = order[k] >= 0 && old < n && renamed[old] < 0;
    if (permutation) renamed[old] = static_cast<std::int32_t>(k);
  }
  if (!permutation) {
    throw std::invalid_argument("EngineState::renumber: not a permutation of the particles");
  }
  const auto moved = [&](std::int32_t i) {
    return i < 0 ? i : renamed[static_cast<std::size_t>(i)];
  };
  permute(particles, order);  // (one array at a time: a copy of one array is the peak memory)
  permute(schedule, order);
  for (Schedule& next : schedule) next.partner = moved(next.partner);
  if (!last_collision.empty()) permute(last_collision, order);
  for (std::int32_t& head : cell_head) head = moved(head);
  LargeArray<std::int32_t> next_in_cell(n);
  for (std::size_t k = 0; k < n; ++k) {
    next_in_cell[k] = moved(cell_next[static_cast<std::size_t>(order[k])]);
  }
  cell_next.swap(next_in_cell);
}

std::vector<std::int32_t> EngineState::cell_order() const {
  const std::size_t n = size();
  std::vector<std::uint64_t> keys(n);  // cell, then index: a total order, so the sort is unique
  for (std::size_t i = 0; i < n; ++i) {
    keys[i] = static_cast<std::uint64_t>(static_cast<std::uint32_t>(particles[i].cell)) << 32 | i;
  }
  std::sort(keys.begin(), keys.end());
  std::vector<std::int32_t> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = static_cast<std::int32_t>(keys[k] & 0xffffffffU);
  return order;
}

double EngineState::kinetic_energy() const {
  double sum = 0.0;
  if (gravity == 0.0) {
    for (const Particle& p : particles) sum += norm2(p.velocity);
  } else {
    for (std::size_t i = 0; i < size(); ++i) sum += norm2(velocity_at(i, now));
  }
  return 0.5 * sum;
}

std::size_t EngineState::memory_bytes() const {
  std::size_t faces = 0;
  for (const auto& f : geometry.faces) faces += f.capacity() * sizeof(double);
  return particles.capacity() * sizeof(Particle) + schedule.capacity() * sizeof(Schedule) +
         (cell_head.capacity() + cell_next.capacity()) * sizeof(std::int32_t) +
         (occupied.capacity() + occupied_y.capacity()) * sizeof(std::uint64_t) +
         last_collision.capacity() * sizeof(double) + calendar.memory_bytes() + faces;
}

}  // namespace knudsen::md
