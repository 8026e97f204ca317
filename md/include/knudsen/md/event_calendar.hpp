#pragma once
// The event calendar: one event per particle, popped in order of (time, particle index).
//
// Two levels, after the fastest published event-driven codes (Paul 2007; Smallenburg 2022): only
// the events that fall in the current short time bucket (a handful) sit in a small array searched
// for its minimum; later events drop in O(1) into an unsorted ring of time buckets (doubly linked
// lists), and events beyond the ring's horizon into an overflow list that is redistributed once per
// revolution. Most events are rescheduled or invalidated before their bucket comes up, so they are
// never sorted at all.
//
// The order of events depends only on their times and indices, never on the bucket width or the
// history of the structure, so the calendar can be rebuilt (after a time-origin reset, or on
// resume from a checkpoint) without changing the trajectory.

#include <cstdint>
#include <limits>
#include <vector>

#include "knudsen/md/large_array.hpp"

namespace knudsen::md {

class EventCalendar {
 public:
  // Empties the calendar and sizes it for n particles whose events are `times`, all ≥ now.
  // Inserts every finite or infinite time in index order.
  void rebuild(const std::vector<double>& times, double now);

  // Schedules particle i at time t, replacing its previous event if it had one.
  void schedule(std::int32_t i, double t) {
    if (nodes_[static_cast<std::size_t>(i)].slot != not_scheduled) erase(i);
    insert(i, t);
  }
  // Removes and returns the particle with the earliest event (ties: the lowest index).
  std::int32_t pop();
  double time(std::int32_t i) const { return nodes_[static_cast<std::size_t>(i)].time; }
  bool scheduled(std::int32_t i) const {
    return nodes_[static_cast<std::size_t>(i)].slot != not_scheduled;
  }
  std::size_t memory_bytes() const;
  // Calls f(i) for the particles whose events come next: those left in the current bucket, and
  // the first of the next bucket. A hint for prefetching their data; changes nothing.
  template <class F>
  void for_each_upcoming(F&& f) const {
    for (const Entry& e : current_events_) f(e.id);
    const std::int32_t head = ring_[static_cast<std::size_t>((current_ + 1) & mask_)];
    if (head >= 0) f(head);
  }
  void prefetch_node(std::int32_t i) const { prefetch(&nodes_[static_cast<std::size_t>(i)]); }
  double bucket_width() const { return width_; }
  std::size_t bucket_count() const { return ring_.size(); }

 private:
  static constexpr std::int32_t not_scheduled = -1;
  static constexpr std::int32_t in_overflow = -2;
  static constexpr std::int32_t in_current = -3;
  struct Node {
    double time = 0.0;
    std::int32_t next = -1;  // bucket list links; in the current bucket, `prev` is the position
    std::int32_t prev = -1;
    std::int32_t slot = not_scheduled;  // ring bucket, or one of the codes above
    std::int32_t unused = 0;
  };
  struct Entry {
    double time;
    std::int32_t id;
  };
  static bool earlier(const Entry& a, const Entry& b) {
    return a.time < b.time || (a.time == b.time && a.id < b.id);
  }

  void insert(std::int32_t i, double t);
  void erase(std::int32_t i);
  void link(std::int32_t& head, std::int32_t i);
  void unlink(std::int32_t& head, std::int32_t i);
  void add_current(std::int32_t i);
  void remove_current(std::size_t position);
  void advance_bucket();
  void redistribute_overflow();
  // Re-sizes the buckets for the current event rate when their occupancy has drifted far from
  // the target (a cooling or heating gas, or a start from a lattice); changes no order.
  void retune();

  LargeArray<Node> nodes_;
  LargeArray<std::int32_t> ring_;  // heads of the bucket lists
  std::int32_t overflow_ = -1;
  std::vector<Entry> current_events_;  // the current bucket, unsorted
  std::size_t ring_count_ = 0;         // events in the ring
  std::size_t overflow_count_ = 0;
  double origin_ = 0.0;
  double width_ = 1.0;
  double inverse_width_ = 1.0;
  std::int64_t current_ = 0;  // absolute index of the current bucket
  std::int64_t mask_ = 0;
  // occupancy statistics since the last sizing
  double last_time_ = 0.0;            // time of the last popped event
  std::uint64_t pops_ = 0;            // events popped
  std::uint64_t check_interval_ = 1;  // pops between checks: a re-sizing (O(N)) stays rare
  std::uint64_t advances_ = 0;        // buckets stepped through
  std::uint64_t overflow_moves_ = 0;  // events moved out of the overflow list
};

// ---- the hot path, inline

inline void EventCalendar::insert(std::int32_t i, double t) {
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

inline void EventCalendar::erase(std::int32_t i) {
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

inline std::int32_t EventCalendar::pop() {
  if (++pops_ == check_interval_) retune();
  while (current_events_.empty()) advance_bucket();
  std::size_t first = 0;
  for (std::size_t k = 1; k < current_events_.size(); ++k) {
    if (earlier(current_events_[k], current_events_[first])) first = k;
  }
  const std::int32_t id = current_events_[first].id;
  last_time_ = current_events_[first].time;
  remove_current(first);
  nodes_[static_cast<std::size_t>(id)].slot = not_scheduled;
  return id;
}

inline void EventCalendar::link(std::int32_t& head, std::int32_t i) {
  Node& node = nodes_[static_cast<std::size_t>(i)];
  node.next = head;
  node.prev = -1;
  if (head >= 0) nodes_[static_cast<std::size_t>(head)].prev = i;
  head = i;
}

inline void EventCalendar::unlink(std::int32_t& head, std::int32_t i) {
  const Node& node = nodes_[static_cast<std::size_t>(i)];
  if (node.prev >= 0) {
    nodes_[static_cast<std::size_t>(node.prev)].next = node.next;
  } else {
    head = node.next;
  }
  if (node.next >= 0) nodes_[static_cast<std::size_t>(node.next)].prev = node.prev;
}

inline void EventCalendar::add_current(std::int32_t i) {
  Node& node = nodes_[static_cast<std::size_t>(i)];
  node.slot = in_current;
  node.prev = static_cast<std::int32_t>(current_events_.size());
  current_events_.push_back({node.time, i});
}

inline void EventCalendar::remove_current(std::size_t position) {
  const Entry last = current_events_.back();
  current_events_.pop_back();
  if (position < current_events_.size()) {
    current_events_[position] = last;
    nodes_[static_cast<std::size_t>(last.id)].prev = static_cast<std::int32_t>(position);
  }
}

}  // namespace knudsen::md
