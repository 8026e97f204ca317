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
constexpr double events_per_bucket = 4.0;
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

void EventCalendar::insert(std::int32_t i, double t) {
  Node& node = nodes_[static_cast<std::size_t>(i)];
  node.time = t;
  const double bucket = (t - origin_) * inverse_width_;
  if (bucket < static_cast<double>(current_ + 1)) {
    add_current(i);
  } else if (bucket < static_cast<double>(current_ + mask_ + 1)) {
    const auto slot = static_cast<std::int32_t>(static_cast<std::int64_t>(bucket) & mask_);
    link(ring_[static_cast<std::size_t>(slot)], i);
    node.slot = slot;
    ++ring_count_;
  } else {  // beyond the ring's horizon (or infinite: a particle that never meets anything)
    link(overflow_, i);
    node.slot = in_overflow;
    ++overflow_count_;
  }
}

void EventCalendar::erase(std::int32_t i) {
  Node& node = nodes_[static_cast<std::size_t>(i)];
  if (node.slot == in_current) {
    remove_current(static_cast<std::size_t>(node.prev));
  } else if (node.slot == in_overflow) {
    unlink(overflow_, i);
    --overflow_count_;
  } else {
    unlink(ring_[static_cast<std::size_t>(node.slot)], i);
    --ring_count_;
  }
  node.slot = not_scheduled;
}

std::int32_t EventCalendar::pop() {
  while (current_events_.empty()) advance_bucket();
  std::size_t first = 0;
  for (std::size_t k = 1; k < current_events_.size(); ++k) {
    if (earlier(current_events_[k], current_events_[first])) first = k;
  }
  const std::int32_t id = current_events_[first].id;
  remove_current(first);
  nodes_[static_cast<std::size_t>(id)].slot = not_scheduled;
  return id;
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

void EventCalendar::link(std::int32_t& head, std::int32_t i) {
  Node& node = nodes_[static_cast<std::size_t>(i)];
  node.next = head;
  node.prev = -1;
  if (head >= 0) nodes_[static_cast<std::size_t>(head)].prev = i;
  head = i;
}

void EventCalendar::unlink(std::int32_t& head, std::int32_t i) {
  const Node& node = nodes_[static_cast<std::size_t>(i)];
  if (node.prev >= 0) {
    nodes_[static_cast<std::size_t>(node.prev)].next = node.next;
  } else {
    head = node.next;
  }
  if (node.next >= 0) nodes_[static_cast<std::size_t>(node.next)].prev = node.prev;
}

void EventCalendar::add_current(std::int32_t i) {
  Node& node = nodes_[static_cast<std::size_t>(i)];
  node.slot = in_current;
  node.prev = static_cast<std::int32_t>(current_events_.size());
  current_events_.push_back({node.time, i});
}

void EventCalendar::remove_current(std::size_t position) {
  const Entry last = current_events_.back();
  current_events_.pop_back();
  if (position < current_events_.size()) {
    current_events_[position] = last;
    nodes_[static_cast<std::size_t>(last.id)].prev = static_cast<std::int32_t>(position);
  }
}

std::size_t EventCalendar::memory_bytes() const {
  return nodes_.capacity() * sizeof(Node) + ring_.capacity() * sizeof(std::int32_t) +
         current_events_.capacity() * sizeof(Entry);
}

}  // namespace knudsen::md
