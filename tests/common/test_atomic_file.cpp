#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <doctest/doctest.h>

#include "knudsen/common/atomic_file.hpp"
#include "knudsen/common/error.hpp"

using namespace knudsen;
namespace fs = std::filesystem;

TEST_CASE("AtomicFile: the target appears only on commit; an abandoned write leaves nothing") {
  const fs::path dir = fs::temp_directory_path() / "knudsen-atomic-test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path target = dir / "out.csv";
  {
    AtomicFile file(target);
    file.stream() << "half";
    CHECK_FALSE(fs::exists(target));
    // destroyed without commit, as when an exception unwinds
  }
  CHECK_FALSE(fs::exists(target));
  CHECK(fs::is_empty(dir));
  {
    std::ofstream(target) << "old";
    AtomicFile file(target);
    file.stream() << "new";
    // until commit the old content is intact
    std::ifstream in(target);
    std::string content;
    in >> content;
    CHECK(content == "old");
    file.commit();
  }
  std::ifstream in(target);
  std::string content;
  in >> content;
  CHECK(content == "new");
  CHECK(std::distance(fs::directory_iterator(dir), fs::directory_iterator()) == 1);
  CHECK_THROWS_AS(AtomicFile(dir / "no-such-dir" / "x.csv"), InputError);
  fs::remove_all(dir);
}
