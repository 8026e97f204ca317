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
// instruction count per collision is lowest near 3 (1: +1%, 8: +4%, 0.5: +5%).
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
  last_time_ = now;
  pops_ = advances_ = overflow_moves_ = 0;
  check_interval_ =
      std::max<std::uint64_t>(std::uint64_t{1} << 16, 8 * static_cast<std::uint64_t>(n));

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
    ++advances_;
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
      ++overflow_moves_;
      insert(i, node.time);
    }
    i = next;
  }
}

void EventCalendar::retune() {
  // pops per bucket stepped through, against the target; and how much passed through overflow
  const double per_bucket =
      static_cast<double>(pops_) / static_cast<double>(std::max<std::uint64_t>(advances_, 1));
  const bool drifted = per_bucket > 4.0 * events_per_bucket ||
                       per_bucket < 0.25 * events_per_bucket || overflow_moves_ > pops_ / 4;
  if (!drifted) {
    pops_ = advances_ = overflow_moves_ = 0;
    return;
  }
  std::vector<double> times(nodes_.size());
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    if (nodes_[i].slot ==
        not_scheduled) {  // (only a calendar with every particle in it is re-sized)
      pops_ = advances_ = overflow_moves_ = 0;
      return;
    }
    times[i] = nodes_[i].time;
  }
  rebuild(times, last_time_);
}

std::size_t EventCalendar::memory_bytes() const {
  return nodes_.capacity() * sizeof(Node) + ring_.capacity() * sizeof(std::int32_t) +
         current_events_.capacity() * sizeof(Entry);
}

}  // namespace knudsen::md
