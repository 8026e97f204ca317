#include <cmath>

#include <doctest/doctest.h>

#include "knudsen/common/error.hpp"
#include "knudsen/compare/combine.hpp"

using namespace knudsen;

namespace {
Table run(const char* name, int seed, std::vector<double> T, std::vector<double> T_se) {
  Table t({"x", "T", "T_se"}, name);
  t.comments = {"knudsen md " + std::string(name) +
                ": N = 10, nu_bar = 0.1, e = 1, L/d = [35, 35, "
                "35], seed = " +
                std::to_string(seed)};
  for (std::size_t i = 0; i < T.size(); ++i) t.add_row({0.1 * double(i + 1), T[i], T_se[i]});
  return t;
}
}  // namespace

TEST_CASE("combine: the mean of the runs and the standard error of the mean") {
  std::vector<std::string> warnings;
  // T = 1.0 ± 0.03 and 1.2 ± 0.04: mean 1.1, se √(0.03² + 0.04²)/2 = 0.05/2 = 0.025
  const Table c = compare::combine_runs(
      {run("a.csv", 1, {1.0, 2.0}, {0.03, 0.1}), run("b.csv", 2, {1.2, 2.2}, {0.04, 0.1})},
      warnings);
  CHECK(c.column("x") == std::vector<double>{0.1, 0.2});
  CHECK(c.column("T")[0] == doctest::Approx(1.1));
  CHECK(c.column("T_se")[0] == doctest::Approx(0.025));
  CHECK(c.column("T_se")[1] == doctest::Approx(0.1 / std::sqrt(2.0)));
  CHECK(warnings.empty());
  CHECK(c.comments.front().find("e = 1, L/d = [35") != std::string::npos);  // e, L/d still readable
}

TEST_CASE("combine: mismatched runs are refused, a shared seed is flagged") {
  std::vector<std::string> warnings;
  Table shifted = run("b.csv", 2, {1.2, 2.2}, {0.04, 0.1});
  Table other({"x", "T", "T_se"}, "c.csv");
  other.add_row({0.1, 1, 0.1});
  other.add_row({0.25, 1, 0.1});
  CHECK_THROWS_WITH_AS(
      compare::combine_runs({run("a.csv", 1, {1, 2}, {0.1, 0.1}), other}, warnings),
      doctest::Contains("x = 0.25 where a.csv has x = 0.2"), InputError);
  CHECK_THROWS_AS(compare::combine_runs({run("a.csv", 1, {1, 2}, {0.1, 0.1})}, warnings),
                  InputError);
  compare::combine_runs({run("a.csv", 3, {1, 2}, {0.1, 0.1}), run("b.csv", 3, {1, 2}, {0.1, 0.1})},
                        warnings);
  REQUIRE(warnings.size() == 1);
  CHECK(warnings[0].find("not independent") != std::string::npos);
}
