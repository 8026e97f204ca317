// Checkpoints: a run saved and resumed — several times, in the equilibration and in the collection,
// across time-origin resets — ends bit-identical to the same run done in one go.

#include <doctest/doctest.h>

#include <cstring>
#include <sstream>

#include "knudsen/common/error.hpp"
#include "knudsen/md/run.hpp"
#include "md_helpers.hpp"
#include "scenes.hpp"

using namespace knudsen;
using namespace knudsen::md;
using namespace knudsen::md::testing;

namespace {
SceneText resume_scene() {
  SceneText text = small_walled_scene();
  // more than 128 collisions per particle: time-origin resets on both sides
  text.equilibrate = 150.0;
  text.collect = 300.0;
  text.blocks = 16;
  return text;
}

void check_same(const RunResults& a, const RunResults& b) {
  REQUIRE(a.strips.columns.size() == b.strips.columns.size());
  for (std::size_t c = 0; c < a.strips.columns.size(); ++c) {
    // bit for bit (memcmp, so that the NaNs of the unreported strips compare equal too)
    const auto& x = a.strips.columns[c];
    const auto& y = b.strips.columns[c];
    REQUIRE(x.value.size() == y.value.size());
    CHECK(std::memcmp(x.value.data(), y.value.data(), x.value.size() * sizeof(double)) == 0);
    CHECK(std::memcmp(x.error.data(), y.error.data(), x.error.size() * sizeof(double)) == 0);
  }
  REQUIRE(a.series.size() == b.series.size());
  for (std::size_t k = 0; k < a.series.size(); ++k) {
    CHECK(a.series[k].time == b.series[k].time);
    CHECK(a.series[k].T == b.series[k].T);
    CHECK(a.series[k].Z == b.series[k].Z);
    CHECK(a.series[k].x_cm == b.series[k].x_cm);
  }
  CHECK(a.Z->value == b.Z->value);
  CHECK(a.T_mean->value == b.T_mean->value);
  CHECK(a.collisions == b.collisions);
  CHECK(a.events == b.events);
}
}  // namespace

TEST_CASE("resume: checkpoints anywhere give results bit-identical to an uninterrupted run") {
  SceneText text = resume_scene();
  SUBCASE("straight paths") {}
  SUBCASE("under gravity") {
    text.gravity = -0.1;
  }
  SUBCASE("on a vibrating floor, under gravity") {  // the plate's phase from the absolute time
    text.gravity = -0.5;
    text.x_low = R"({ type = "vibrating", A = 0.5, omega = 3.0, phase = 0.3 })";
  }
  const Scene scene = text.scene();
  Run straight(scene);
  const RunResults expected = run_to_end(straight);
  CHECK(expected.blocks == 16);
  CHECK(expected.series.size() == 90);

  // The same run in uneven pieces, saved and resumed at three points.
  auto run = std::make_unique<Run>(scene);
  for (std::uint64_t pause : {40000u, 190000u, 333333u}) {
    while (run->engine().state().counters.events < pause && !run->finished()) run->advance(7777);
    std::stringstream checkpoint;
    run->save(checkpoint, 12.5);
    run.reset();
    double wall = 0.0;
    run = Run::resume(scene, checkpoint, "memory", wall);
    CHECK(wall == 12.5);
  }
  const RunResults resumed = run_to_end(*run);
  check_same(expected, resumed);
  CHECK(same_particles(straight.engine().state(), run->engine().state()));
}

TEST_CASE("resume: a checkpoint of another scene, or a damaged one, is refused") {
  const Scene scene = resume_scene().scene();
  Run run(scene);
  run.advance(10000);
  std::stringstream checkpoint;
  run.save(checkpoint, 0.0);
  SceneText other = resume_scene();
  other.seed = 9;
  double wall = 0.0;
  std::stringstream copy(checkpoint.str());
  CHECK_THROWS_WITH_AS(Run::resume(other.scene(), copy, "run.h5.checkpoint", wall),
                       doctest::Contains("belongs to another scene"), InputError);
  std::stringstream truncated(checkpoint.str().substr(0, checkpoint.str().size() / 2));
  CHECK_THROWS_WITH_AS(Run::resume(scene, truncated, "run.h5.checkpoint", wall),
                       doctest::Contains("truncated"), InputError);
  std::stringstream garbage("not a checkpoint at all, just text");
  CHECK_THROWS_AS(Run::resume(scene, garbage, "x", wall), InputError);
}
