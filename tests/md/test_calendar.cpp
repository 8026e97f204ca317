// The event calendar pops events in (time, index) order whatever the bucket layout: checked
// against an ordered set under random schedules, replacements, far-future and infinite times.

#include <doctest/doctest.h>

#include <limits>
#include <set>
#include <utility>
#include <vector>

#include "knudsen/md/event_calendar.hpp"
#include "knudsen/md/random.hpp"

using namespace knudsen::md;

TEST_CASE("calendar: pops in (time, index) order like an ordered set") {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    Random random(seed);
    const int n = 500;
    std::vector<double> times(n);
    double now = 0.0;
    for (int i = 0; i < n; ++i) times[static_cast<std::size_t>(i)] = random.uniform(0.0, 2.0);
    times[7] = std::numeric_limits<double>::infinity();  // a particle that never meets anything
    times[8] = 1e6;                                      // far beyond the ring's horizon
    EventCalendar calendar;
    calendar.rebuild(times, now);
    std::set<std::pair<double, int>> reference;
    for (int i = 0; i < n; ++i) reference.insert({times[static_cast<std::size_t>(i)], i});
    // 200000 steps, the event rate changing a hundredfold at half-time so that the calendar
    // re-sizes its buckets on the way (after 65536 pops it checks their occupancy)
    for (int step = 0; step < 200000; ++step) {
      const double scale = step < 100000 ? 1.0 : 100.0;
      const int i = calendar.pop();
      REQUIRE(!reference.empty());
      CHECK(*reference.begin() == std::make_pair(calendar.time(i), i));
      reference.erase(reference.begin());
      now = calendar.time(i);
      // reschedule the popped one, sometimes at the same time as others, sometimes far away
      const double u = random.uniform();
      const double t =
          u < 0.05 ? now
                   : (u < 0.07 ? now + 500.0 * scale : now + scale * random.uniform(0.0, 2.0));
      calendar.schedule(i, t);
      reference.insert({t, i});
      // and replace a random other particle's event (a partner's new prediction)
      const int j = static_cast<int>(random.uniform() * n);
      if (calendar.scheduled(j)) {
        reference.erase({calendar.time(j), j});
        const double tj = now + scale * random.uniform(0.0, 3.0);
        calendar.schedule(j, tj);
        reference.insert({tj, j});
      }
    }
    // a rebuild (as after a time-origin reset or on resume) keeps the order
    std::vector<double> now_times(n);
    for (int i = 0; i < n; ++i) now_times[static_cast<std::size_t>(i)] = calendar.time(i);
    EventCalendar rebuilt;
    rebuilt.rebuild(now_times, now);
    for (int k = 0; k < 100; ++k) CHECK(rebuilt.pop() == calendar.pop());
  }
}
