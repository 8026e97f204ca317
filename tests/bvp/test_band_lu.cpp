// The band LU of the condensed collocation system (bvp/src/band_lu.hpp): it solves A x = b to
// rounding, and its compile-time-width path (the common collocation shapes) gives the same
// factors, pivots and solutions, to the bit, as the run-time path it stands in for.

#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "../../bvp/src/band_lu.hpp"

namespace {

using knudsen::bvp::detail::band_factor;
using knudsen::bvp::detail::band_factor_with;
using knudsen::bvp::detail::band_solve;
using knudsen::bvp::detail::band_solve_with;
using knudsen::bvp::detail::BandShape;

// The condensed system of an n-component problem with k left conditions on N intervals.
BandShape collocation_shape(long n, long k, long N) {
  return {n * (N + 1), k + n - 1, 2 * n - 1 - k};
}

struct Band {
  BandShape shape;
  std::vector<double> a;      // band storage, fill-in rows zero
  std::vector<double> dense;  // the same matrix, row-major

  double& at(long i, long j) {
    return a[static_cast<std::size_t>(j * shape.leading_dimension() + shape.stored_upper() + i -
                                      j)];
  }
};

// A random band matrix with some zero entries (the factorisation skips zero multipliers) whose
// pivoting has work to do: the diagonal is not dominant. Its zeros can make it singular.
Band random_band(const BandShape& shape, std::mt19937& random) {
  Band band{shape, std::vector<double>(static_cast<std::size_t>(shape.storage()), 0.0),
            std::vector<double>(static_cast<std::size_t>(shape.size * shape.size), 0.0)};
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  std::bernoulli_distribution zero(0.1);
  for (long j = 0; j < shape.size; ++j) {
    for (long i = std::max(0L, j - shape.upper); i <= std::min(shape.size - 1, j + shape.lower);
         ++i) {
      const double v = i != j && zero(random) ? 0.0 : value(random);  // no zero diagonal
      band.at(i, j) = v;
      band.dense[static_cast<std::size_t>(i * shape.size + j)] = v;
    }
  }
  return band;
}

bool same_bits(const std::vector<double>& x, const std::vector<double>& y) {
  return x.size() == y.size() && std::memcmp(x.data(), y.data(), x.size() * sizeof(double)) == 0;
}

}  // namespace

TEST_CASE(
    "the band LU solves the condensed collocation systems to rounding, and its compile-time "
    "widths change no bit") {
  std::mt19937 random(20261220);
  // (n, k): the shapes with compile-time widths, and two without (n = 1; n = 5)
  const std::vector<std::pair<long, long>> systems = {{2, 1}, {3, 1}, {3, 2}, {4, 1},
                                                      {4, 2}, {4, 3}, {1, 1}, {5, 2}};
  for (const auto& [n, k] : systems) {
    for (long N : {1L, 2L, 3L, 7L, 16L}) {
      const BandShape shape = collocation_shape(n, k, N);
      CAPTURE(n);
      CAPTURE(k);
      CAPTURE(N);
      int solved = 0;
      for (int trial = 0; trial < 5; ++trial) {
        const Band original = random_band(shape, random);
        std::vector<double> b(static_cast<std::size_t>(shape.size));
        std::uniform_real_distribution<double> value(-1.0, 1.0);
        for (double& v : b) v = value(random);
        if (trial == 4) {  // zero right-hand-side entries are skipped too
          for (std::size_t i = 0; i < b.size(); i += 3) b[i] = 0.0;
        }

        Band factored = original;
        std::vector<long> pivots(static_cast<std::size_t>(shape.size));
        const bool regular = band_factor(shape, factored.a, pivots);

        // the run-time path, whatever the shape
        Band reference = original;
        std::vector<long> reference_pivots(pivots.size());
        const bool reference_regular = band_factor_with(
            shape, reference.a.data(), reference_pivots.data(), shape.lower, shape.stored_upper());
        CHECK(regular == reference_regular);
        if (!regular) continue;  // a random zero pattern made it singular: both said so
        ++solved;
        std::vector<double> x = b;
        band_solve(shape, factored.a, pivots, x);
        std::vector<double> y = b;
        band_solve_with(shape, reference.a.data(), reference_pivots.data(), y.data(), shape.lower,
                        shape.stored_upper());
        CHECK(same_bits(factored.a, reference.a));
        CHECK(pivots == reference_pivots);
        CHECK(same_bits(x, y));

        // A x = b: the backward error of Gaussian elimination with partial pivoting is a modest
        // multiple of n ε ‖A‖ ‖x‖ (random matrices, no pathological growth)
        double worst = 0.0, scale = 0.0;
        for (long i = 0; i < shape.size; ++i) {
          double sum = 0.0, size = 0.0;
          for (long j = 0; j < shape.size; ++j) {
            const double term = original.dense[static_cast<std::size_t>(i * shape.size + j)] *
                                x[static_cast<std::size_t>(j)];
            sum += term;
            size += std::abs(term);
          }
          worst = std::max(worst, std::abs(sum - b[static_cast<std::size_t>(i)]));
          scale = std::max(scale, size);
        }
        CHECK(worst <= 100.0 * static_cast<double>(shape.size) *
                           std::numeric_limits<double>::epsilon() * scale);
      }
      CHECK(solved >= 3);
    }
  }
}

TEST_CASE("the band LU reports a singular matrix") {
  const BandShape shape = collocation_shape(4, 2, 5);
  std::mt19937 random(7);
  Band band = random_band(shape, random);
  for (long i = std::max(0L, 9 - shape.upper); i <= std::min(shape.size - 1, 9 + shape.lower); ++i)
    band.at(i, 9) = 0.0;  // column 9 zero
  std::vector<long> pivots(static_cast<std::size_t>(shape.size));
  CHECK_FALSE(band_factor(shape, band.a, pivots));
}
