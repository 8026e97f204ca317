#include "knudsen/bvp/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace knudsen::bvp {

std::vector<double> uniform_mesh(double a, double b, int intervals) {
  std::vector<double> mesh(intervals + 1);
  for (int i = 0; i <= intervals; ++i) mesh[i] = a + (b - a) * i / intervals;
  mesh.back() = b;
  return mesh;
}

std::vector<double> refined(const std::vector<double>& mesh, int factor) {
  std::vector<double> fine;
  fine.reserve(factor * (mesh.size() - 1) + 1);
  for (std::size_t i = 0; i + 1 < mesh.size(); ++i) {
    for (int k = 0; k < factor; ++k) fine.push_back(mesh[i] + (mesh[i + 1] - mesh[i]) * k / factor);
  }
  fine.push_back(mesh.back());
  return fine;
}

std::vector<double> halved(const std::vector<double>& mesh) {
  return refined(mesh, 2);
}

void grade_mesh(std::vector<double>& mesh, double ratio, double min_interval) {
  // A ratio met exactly in exact arithmetic must not become a split by the rounding of the node
  // differences (0.2 − 0.1 against 0.25 − 0.2): that would make a symmetric mesh asymmetric.
  const double slack = 8 * std::numeric_limits<double>::epsilon() *
                       std::max(std::abs(mesh.front()), std::abs(mesh.back()));
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<double> graded{mesh.front()};
    graded.reserve(mesh.size() + mesh.size() / 4);
    const std::size_t N = mesh.size() - 1;
    for (std::size_t k = 0; k < N; ++k) {
      const double h = mesh[k + 1] - mesh[k];
      const double left = k > 0 ? mesh[k] - mesh[k - 1] : h;
      const double right = k + 1 < N ? mesh[k + 2] - mesh[k + 1] : h;
      if (h >= 2 * min_interval && h > ratio * right + slack && right <= left) {
        // split towards the small right neighbour
        const double piece = std::max(h > 2 * ratio * right ? ratio * right : h / 2, min_interval);
        graded.push_back(mesh[k + 1] - piece);
        changed = true;
      } else if (h >= 2 * min_interval && h > ratio * left + slack) {  // towards the small left one
        const double piece = std::max(h > 2 * ratio * left ? ratio * left : h / 2, min_interval);
        graded.push_back(mesh[k] + piece);
        changed = true;
      }
      graded.push_back(mesh[k + 1]);
    }
    mesh = std::move(graded);
  }
}

std::vector<double> adapt_mesh(const std::vector<double>& mesh, std::span<const double> indicator,
                               double tolerance, int order, const MeshOptions& options) {
  const int N = static_cast<int>(mesh.size()) - 1;
  const double exponent = 1.0 / order;
  const double min_interval = options.min_relative_interval * (mesh.back() - mesh.front());
  const auto value = [&](int i) { return std::isfinite(indicator[i]) ? indicator[i] : 1e300; };
  std::vector<double> adapted{mesh.front()};
  adapted.reserve(2 * mesh.size());
  for (int i = 0; i < N;) {
    const double h = mesh[i + 1] - mesh[i];
    const double e = value(i);
    if (e > tolerance) {
      const double wanted = std::pow(e / (options.safety * tolerance), exponent);
      const double most = std::floor(h / min_interval);
      const int parts = static_cast<int>(std::min(
          std::clamp(std::ceil(wanted), 2.0, options.max_refinement), std::max(most, 1.0)));
      for (int k = 1; k < parts; ++k) adapted.push_back(mesh[i] + h * k / parts);
      adapted.push_back(mesh[i + 1]);
      ++i;
      continue;
    }
    // merge i, i+1, … while the merged interval is predicted far below the tolerance
    int last = i;
    double worst = e;
    while (N > options.min_intervals && last + 1 < N && last + 2 - i <= options.max_coarsening &&
           value(last + 1) <= tolerance) {
      const double candidate = std::max(worst, value(last + 1));
      double smallest = mesh[i + 1] - mesh[i];
      for (int k = i + 1; k <= last + 1; ++k) smallest = std::min(smallest, mesh[k + 1] - mesh[k]);
      const double growth = (mesh[last + 2] - mesh[i]) / smallest;
      if (candidate * std::pow(growth, order) > options.coarsening * tolerance) break;
      worst = candidate;
      ++last;
    }
    if (last > i) {
      adapted.push_back(mesh[last + 1]);
      i = last + 1;
      continue;
    }
    adapted.push_back(mesh[i + 1]);
    ++i;
  }
  grade_mesh(adapted, options.max_neighbour_ratio, min_interval);
  return adapted;
}

}  // namespace knudsen::bvp
