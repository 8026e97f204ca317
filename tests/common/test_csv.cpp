#include <sstream>

#include <doctest/doctest.h>

#include "knudsen/common/csv.hpp"
#include "knudsen/common/error.hpp"

using namespace knudsen;

TEST_CASE("CSV: named columns in any order, comments, blank lines, spaces") {
  const Table t =
      parse_csv("# a comment\n\n T , x,nu\n1.5, 0.1, 0.05\n# inside\n2.0,0.2,+4e-2\n", "p.csv");
  CHECK(t.rows() == 2);
  CHECK(t.column("x") == std::vector<double>{0.1, 0.2});
  CHECK(t.column("T") == std::vector<double>{1.5, 2.0});
  CHECK(t.column("nu")[1] == 0.04);
  CHECK(t.comments == std::vector<std::string>{"a comment", "inside"});
  CHECK(t.where(1) == "p.csv:6");
}

TEST_CASE("CSV: bad input names the file, line and column") {
  CHECK_THROWS_WITH_AS(parse_csv("x,nu\n0.1,abc\n", "p.csv"),
                       doctest::Contains("p.csv:2: column 'nu': 'abc' is not a number"),
                       InputError);
  CHECK_THROWS_WITH_AS(parse_csv("x,nu\n0.1,nan\n", "p.csv"),
                       doctest::Contains("p.csv:2: column 'nu': 'nan' is not a finite number"),
                       InputError);
  CHECK_THROWS_WITH_AS(parse_csv("x,nu\n0.1,inf\n", "p.csv"), doctest::Contains("not a finite"),
                       InputError);
  CHECK_THROWS_WITH_AS(parse_csv("x,nu\n0.1\n", "p.csv"),
                       doctest::Contains("p.csv:2: 1 fields, but the header names 2"), InputError);
  CHECK_THROWS_WITH_AS(parse_csv("x,nu\n0.1,\n", "p.csv"), doctest::Contains("'' is not a number"),
                       InputError);
  CHECK_THROWS_WITH_AS(parse_csv("x,x\n", "p.csv"), doctest::Contains("duplicate column 'x'"),
                       InputError);
  CHECK_THROWS_WITH_AS(parse_csv("# only\n", "p.csv"), doctest::Contains("no header"), InputError);
  const Table t = parse_csv("x,nu\n1,2\n", "p.csv");
  CHECK_THROWS_WITH_AS(t.column("T"), doctest::Contains("p.csv: missing column 'T'"), InputError);
  CHECK_THROWS_AS(read_csv("/nonexistent/file.csv"), InputError);
}

TEST_CASE("CSV: written tables read back exactly") {
  Table t({"x", "q"}, "mem");
  t.add_row({0.1, 1.0 / 3.0});
  t.add_row({1e-300, -2.5e10});
  t.comments = {"made in memory"};
  std::ostringstream out;
  write_csv(out, t);
  const Table back = parse_csv(out.str(), "back");
  CHECK(back.column("x") == t.column("x"));
  CHECK(back.column("q") == t.column("q"));
  CHECK(back.comments == t.comments);
}
