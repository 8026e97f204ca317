#include "knudsen/md/event_calendar.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>

#include "knudsen/common/error.hpp"

namespace knudsen::md {

namespace {
// Sizing: a bucket holds about this many events on average, and the ring spans this many mean
// event intervals; later events wait in the overflow list. Measured in bench/md_speed: the
// collision rate is flat within a few percent for 2–16 events per bucket.
constexpr double events_per_bucket = 3.0;
constexpr double horizon_in_mean_intervals = 4.0;
}  // namespace

void EventCalendar::rebuild(const std::vector<double>& times, double now) {
  const std::size_t n = times.size();
  nodes_.assign(n, Node{});
  current_events_.clear();
  current_events_.reserve(64);
  overflow_ = -1;
  ring_count_ = 0;
  overflow_count_ = 0;
  origin_ = now;
  current_ = 0;

  double sum = 0.0;
  std::size_t finite = 0;
  for (double t : times) {
    if (std::isfinite(t)) {
      sum += t - now;
      ++finite;
    }
  }
  const double mean_interval = finite > 0 ? sum / static_cast<double>(finite) : 0.0;
  width_ = mean_interval > 0.0 && n > 0 ? events_per_bucket * mean_interval / static_cast<double>(n)
                                        : 1.0;
  inverse_width_ = 1.0 / width_;
  const double buckets = horizon_in_mean_intervals * static_cast<double>(n) / events_per_bucket;
  const std::size_t ring_size =
      std::bit_ceil(static_cast<std::size_t>(std::clamp(buckets, 64.0, 1.0e8)));
  ring_.assign(ring_size, -1);
  mask_ = static_cast<std::int64_t>(ring_size) - 1;

  for (std::size_t i = 0; i < n; ++i) insert(static_cast<std::int32_t>(i), times[i]);
}

void EventCalendar::advance_bucket() {
  if (ring_count_ == 0) {
    // Nothing in the ring: jump straight to the earliest overflow event rather than stepping
    // through empty buckets. With the current bucket and the ring empty the origin is free.
    double earliest = std::numeric_limits<double>::infinity();
    for (std::int32_t i = overflow_; i >= 0; i = nodes_[static_cast<std::size_t>(i)].next) {
      earliest = std::min(earliest, nodes_[static_cast<std::size_t>(i)].time);
    }
    if (!std::isfinite(earliest)) {
      throw SolverError(
          "no event left to process: every particle moves freely forever "
          "(is every velocity zero?)");
    }
    origin_ = earliest;
    current_ = 0;
    redistribute_overflow();
  } else {
    ++current_;
    if ((current_ & mask_) == 0) redistribute_overflow();
  }
  const auto slot = static_cast<std::size_t>(current_ & mask_);
  std::int32_t i = ring_[slot];
  ring_[slot] = -1;
  while (i >= 0) {
    const std::int32_t next = nodes_[static_cast<std::size_t>(i)].next;
    add_current(i);
    --ring_count_;
    i = next;
  }
}

void EventCalendar::redistribute_overflow() {
  std::int32_t i = overflow_;
  const double horizon = static_cast<double>(current_ + mask_ + 1);
  while (i >= 0) {
    Node& node = nodes_[static_cast<std::size_t>(i)];
    const std::int32_t next = node.next;
    if ((node.time - origin_) * inverse_width_ < horizon) {
      unlink(overflow_, i);
      --overflow_count_;
      insert(i, node.time);
    }
    i = next;
  }
}

std::size_t EventCalendar::memory_bytes() const {
  return nodes_.capacity() * sizeof(Node) + ring_.capacity() * sizeof(std::int32_t) +
         current_events_.capacity() * sizeof(Entry);
}

}  // namespace knudsen::md
