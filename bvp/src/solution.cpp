#include "knudsen/bvp/solution.hpp"

#include <algorithm>
#include <array>

#include "sizes.hpp"

namespace knudsen::bvp {

namespace {
constexpr int max_stages = 8;
}

Solution::Solution(const Scheme& scheme, int components, std::vector<double> mesh,
                   std::vector<double> nodes, std::vector<double> slopes)
    : scheme_(&scheme),
      n_(components),
      mesh_(std::move(mesh)),
      nodes_(std::move(nodes)),
      slopes_(std::move(slopes)) {}

int Solution::locate(double x, double& t) const {
  const int N = intervals();
  x = std::clamp(x, mesh_.front(), mesh_.back());
  int i = static_cast<int>(std::upper_bound(mesh_.begin(), mesh_.end(), x) - mesh_.begin()) - 1;
  i = std::clamp(i, 0, N - 1);
  t = (x - mesh_[i]) / (mesh_[i + 1] - mesh_[i]);
  return i;
}

void Solution::evaluate(double x, std::span<double> y) const {
  double t;
  const int i = locate(x, t);
  if (t == 0.0 || t == 1.0) {  // a node: its value exactly
    const auto v = node(t == 0.0 ? i : i + 1);
    std::copy(v.begin(), v.end(), y.begin());
    return;
  }
  const int s = scheme_->stages();
  std::array<double, max_stages> w{};
  scheme_->integrated_basis(t, std::span<double>(w.data(), s));
  evaluate_in(i, std::span<const double>(w.data(), s), y);
}

namespace {

// u = y_i + h Σ_j w_j f_ij, the sum in the order of j for each component; n components and s
// stages either compile-time constants (the loops unroll) or run-time values, the same
// arithmetic either way.
template <class Components, class Stages>
void interpolate(Components n, Stages s, const double* __restrict f, const double* __restrict node,
                 const double* __restrict weight, double h, double* __restrict out) {
  for (int c = 0; c < n; ++c) {
    double sum = 0.0;
    for (int j = 0; j < s; ++j) sum += weight[j] * f[j * n + c];
    out[c] = node[c] + h * sum;
  }
}

}  // namespace

void Solution::evaluate_in(int i, std::span<const double> w, std::span<double> y) const {
  const int s = scheme_->stages(), n = n_;
  const double h = mesh_[i + 1] - mesh_[i];
  const double* f = slopes_.data() + std::size_t(i) * s * n;
  const double* node = nodes_.data() + std::size_t(i) * n;
  detail::with_sizes(n, s, [&](auto components, auto stages) {
    interpolate(components, stages, f, node, w.data(), h, y.data());
  });
}

void Solution::derivative(double x, std::span<double> dy) const {
  double t;
  const int i = locate(x, t);
  const int s = scheme_->stages();
  std::array<double, max_stages> l{};
  scheme_->basis(t, std::span<double>(l.data(), s));
  const double* f = slopes_.data() + std::size_t(i) * s * n_;
  for (int c = 0; c < n_; ++c) {
    double sum = 0.0;
    for (int j = 0; j < s; ++j) sum += l[j] * f[j * n_ + c];
    dy[c] = sum;
  }
}

std::vector<double> Solution::component(int c, const std::vector<double>& x) const {
  std::vector<double> out(x.size()), y(n_);
  for (std::size_t k = 0; k < x.size(); ++k) {
    evaluate(x[k], y);
    out[k] = y[c];
  }
  return out;
}

}  // namespace knudsen::bvp
