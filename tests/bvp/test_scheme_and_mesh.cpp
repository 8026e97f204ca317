// The Lobatto IIIA tableaux (collocation and quadrature conditions) and the mesh rules.

#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "knudsen/bvp/mesh.hpp"
#include "knudsen/bvp/scheme.hpp"
#include "knudsen/common/error.hpp"

using namespace knudsen;
using knudsen::bvp::Scheme;

TEST_CASE("Lobatto IIIA tableaux satisfy the collocation and quadrature conditions") {
  for (int order : {4, 6, 8, 10}) {
    CAPTURE(order);
    const Scheme& scheme = Scheme::of_order(order);
    const int s = scheme.stages();
    CHECK(scheme.order() == order);
    CHECK(s == order / 2 + 1);
    CHECK(scheme.c(0) == 0.0);
    CHECK(scheme.c(s - 1) == doctest::Approx(1.0).epsilon(1e-15));
    for (int j = 0; j < s; ++j) CHECK(scheme.c(j) + scheme.c(s - 1 - j) == doctest::Approx(1.0));
    // B(2s − 2): the weights integrate t^(m−1) exactly up to m = 2s − 2 (the nodal order)
    for (int m = 1; m <= 2 * s - 2; ++m) {
      double sum = 0.0;
      for (int j = 0; j < s; ++j) sum += scheme.b(j) * std::pow(scheme.c(j), m - 1);
      CHECK(sum == doctest::Approx(1.0 / m).epsilon(1e-14));
    }
    // C(s): the stages integrate t^(m−1) exactly up to m = s
    for (int k = 0; k < s; ++k) {
      for (int m = 1; m <= s; ++m) {
        double sum = 0.0;
        for (int j = 0; j < s; ++j) sum += scheme.a(k, j) * std::pow(scheme.c(j), m - 1);
        CHECK(sum == doctest::Approx(std::pow(scheme.c(k), m) / m).epsilon(1e-14));
      }
    }
    // the interpolation weights reproduce the tableau at the collocation points
    std::vector<double> w(s), l(s);
    for (int k = 0; k < s; ++k) {
      scheme.integrated_basis(scheme.c(k), w);
      scheme.basis(scheme.c(k), l);
      for (int j = 0; j < s; ++j) {
        CHECK(w[j] == doctest::Approx(scheme.a(k, j)).epsilon(1e-13));
        CHECK(l[j] == doctest::Approx(j == k ? 1.0 : 0.0).epsilon(1e-13));
      }
    }
    // the residual sample points integrate polynomials of degree 2s + 1 exactly
    for (int m = 0; m <= 2 * s + 1; ++m) {
      double sum = 0.0;
      for (std::size_t q = 0; q < scheme.sample_points().size(); ++q) {
        sum += scheme.sample_weights()[q] * std::pow(scheme.sample_points()[q], m);
      }
      CHECK(sum == doctest::Approx(1.0 / (m + 1)).epsilon(1e-14));
    }
  }
}

TEST_CASE("order 4 is bvp4c's Simpson scheme with an explicit midpoint; orders 6-10 are implicit") {
  const Scheme& four = Scheme::of_order(4);
  CHECK(four.c(1) == doctest::Approx(0.5));
  CHECK(four.b(0) == doctest::Approx(1.0 / 6));
  CHECK(four.b(1) == doctest::Approx(2.0 / 3));
  CHECK(four.explicit_stages());
  // Y_mid = (y_i + y_{i+1})/2 + h/8 (f_i − f_{i+1})
  CHECK(four.a_tilde(1, 0) == doctest::Approx(1.0 / 8));
  CHECK(four.a_tilde(1, 2) == doctest::Approx(-1.0 / 8));
  const Scheme& six = Scheme::of_order(6);
  CHECK(six.c(1) == doctest::Approx((5 - std::sqrt(5.0)) / 10).epsilon(1e-15));
  CHECK_FALSE(six.explicit_stages());
  CHECK_FALSE(Scheme::of_order(8).explicit_stages());
  CHECK_FALSE(Scheme::of_order(10).explicit_stages());
  CHECK_THROWS_AS(Scheme::of_order(5), InputError);
  CHECK_THROWS_AS(Scheme::of_order(12), InputError);
}

TEST_CASE("adapt_mesh refines where the indicator exceeds the tolerance and coarsens far below") {
  const std::vector<double> mesh = bvp::uniform_mesh(0.0, 1.0, 16);
  std::vector<double> indicator(16, 1e-12);
  indicator[7] = 1e-2;  // one failing interval in a region far below tolerance
  bvp::MeshOptions options;
  const auto adapted = bvp::adapt_mesh(mesh, indicator, 1e-6, 4, options);
  // the failing interval [7/16, 8/16] is split into max_refinement parts
  int inside = 0;
  for (double x : adapted) inside += x > 7.0 / 16 + 1e-12 && x < 8.0 / 16 - 1e-12;
  CHECK(inside == static_cast<int>(options.max_refinement) - 1);
  // elsewhere intervals merge: fewer nodes far away than before
  int far = 0;
  for (double x : adapted) far += x < 0.25;
  CHECK(far < 4);
  // neighbours within the grading ratio, ends kept
  CHECK(adapted.front() == 0.0);
  CHECK(adapted.back() == 1.0);
  for (std::size_t i = 1; i + 1 < adapted.size(); ++i) {
    const double left = adapted[i] - adapted[i - 1], right = adapted[i + 1] - adapted[i];
    CHECK(std::max(left, right) / std::min(left, right) <= options.max_neighbour_ratio + 1e-9);
  }
}

TEST_CASE("grading stops at the shortest interval allowed instead of splitting forever") {
  std::vector<double> mesh{0.0, 1e-300, 0.5, 1.0};
  bvp::grade_mesh(mesh, 2.0, 1e-12);
  CHECK(mesh.size() < 100);
  for (std::size_t i = 0; i + 1 < mesh.size(); ++i) CHECK(mesh[i + 1] > mesh[i]);
  // a layer of width 1e-9 next to an interval of 0.5 grades geometrically: about log2(5e8) nodes
  std::vector<double> layer{0.0, 1e-9, 0.5};
  bvp::grade_mesh(layer, 2.0, 1e-12);
  CHECK(layer.size() < 70);  // about two nodes per doubling
  CHECK(bvp::halved(bvp::uniform_mesh(0, 1, 3)).size() == 7);
}
