#pragma once
// The event queue of the md engine: a calendar (bucket) queue with O(1) insert, erase and
// pop, after G. Paul, "A complexity O(1) priority queue for event driven molecular dynamics
// simulations", J. Comput. Phys. 221, 615 (2007).
//
// Each of n items (disks) has at most one time. Time is cut into buckets of width w; bucket
// b = floor(t / w) holds the items whose time falls in [b w, (b + 1) w), as a singly linked
// list (an insert writes only the bucket head and the item's own node; an erase walks its
// bucket, about two items, to the item). Only the `buckets` buckets from the current one on
// are kept as lists (a ring); items further in the future wait in an overflow array, which
// is scanned each time the current bucket passes a multiple of `buckets` (an item inserted
// there lies at least `buckets` buckets ahead, so it is moved in before its bucket becomes
// current); an erased item's overflow entry is left there, dead, until that scan drops it.
// top() scans the current bucket for its earliest item; with w set so that a bucket holds
// about one to two items, that costs a few comparisons. Ties are broken by list order,
// which depends only on the sequence of calls: the queue is deterministic.
//
// The owner must never insert a time earlier than the time of the last top() (events are
// never scheduled in the past); such a time would be put into the current bucket.

#include <cmath>
#include <cstdint>
#include <vector>

namespace viscogas::md {

class EventCalendar {
 public:
  // Empties the queue for items 0..n-1; the current bucket is the one holding `now`.
  void reset(int n, double now, double width, int buckets);
  void insert(int i, double t);
  void erase(int i);
  void update(int i, double t) {
    erase(i);
    insert(i, t);
  }
  // The item with the earliest time (moving the current bucket forward as needed), or -1
  // if no item has a finite time. It stays queued until pop() or update().
  int top();
  // A guess at the item the next top() returns (the runner-up of the last top(), else the
  // first item of the following bucket; -1 if none), for prefetching its data.
  int next_hint() const { return next_; }
  // Removes the item top() returned.
  void pop() { erase(top_); }
  double time(int i) const { return node_[i].time; }
  double width() const { return width_; }
  std::size_t memory_bytes() const {
    return node_.capacity() * sizeof(Node) + head_.capacity() * sizeof(int) +
           far_.capacity() * sizeof(int);
  }

 private:
  struct Node {
    double time;
    int next;  // in a ring bucket: the next item (-1: the last); in the overflow: its entry
    int list;  // the ring bucket it is in, kOverflow, or kNotQueued
  };
  // far_[k] is live while its item is in the overflow and its node names entry k.
  bool live(std::size_t k) const {
    const Node& nd = node_[far_[k]];
    return nd.list == kOverflow && nd.next == static_cast<int>(k);
  }
  static constexpr int kNotQueued = -1, kOverflow = -2;
  static constexpr int kPrefetchAhead = 3;  // see top()
  std::int64_t bucket_of(double t) const;
  void link(int i, int list);
  void unlink(int i);
  bool refill_from_overflow();  // whether it moved any item
  bool jump_to_overflow();
  int earliest_ahead() const;

  std::vector<Node> node_;
  std::vector<int> head_;  // the ring's buckets, singly linked lists
  // The overflow's items in insertion order; dead entries stay until the next refill.
  std::vector<int> far_;
  int buckets_ = 0;           // a power of two
  std::int64_t current_ = 0;  // absolute index of the current bucket
  int top_ = -1;              // what top() returned last
  int next_ = -1;             // next_hint()
  double width_ = 1.0, inv_width_ = 1.0;
};

// Hot paths, inline: they run several times per event.

inline std::int64_t EventCalendar::bucket_of(double t) const {
  const double b = t * inv_width_;
  if (!(b < 9.0e18)) return INT64_MAX;  // far future or infinite: overflow for good
  return b > 0.0 ? static_cast<std::int64_t>(b) : 0;
}

inline void EventCalendar::link(int i, int list) {
  Node& nd = node_[i];
  nd.list = list;
  nd.next = head_[list];
  head_[list] = i;
}

// Takes i out of its ring bucket (buckets hold about two items: a short walk).
inline void EventCalendar::unlink(int i) {
  Node& nd = node_[i];
  int* at = &head_[nd.list];
  while (*at != i) at = &node_[*at].next;
  *at = nd.next;
  nd.list = kNotQueued;
}

inline void EventCalendar::insert(int i, double t) {
  node_[i].time = t;
  const std::int64_t b = std::max(current_, bucket_of(t));
  if (b - current_ < buckets_) {
    link(i, static_cast<int>(b & (buckets_ - 1)));
  } else {
    node_[i].list = kOverflow;
    node_[i].next = static_cast<int>(far_.size());
    far_.push_back(i);
  }
}

inline void EventCalendar::erase(int i) {
  if (node_[i].list >= 0)
    unlink(i);
  else
    node_[i].list = kNotQueued;  // an overflow entry of i is now stale
}

inline int EventCalendar::top() {
  const std::int64_t mask = buckets_ - 1;
  int empty = 0;
  while (true) {
    int i = head_[current_ & mask];
    if (i >= 0) {
      int best = i, second = -1;
      double best_time = node_[i].time, second_time = INFINITY;
      for (i = node_[i].next; i >= 0; i = node_[i].next) {
        const double t = node_[i].time;
        if (t < best_time) {
          second = best;
          second_time = best_time;
          best = i;
          best_time = t;
        } else if (t < second_time) {
          second = i;
          second_time = t;
        }
      }
      // The runner-up, or else the earliest item of the next non-empty bucket among the
      // following few: likely the next top().
      if (second < 0) second = earliest_ahead();
      next_ = second;
      // The bucket kPrefetchAhead ahead becomes the hint's bucket some events from now (a
      // bucket holds about two): its first item's node, a random line at large n, is asked
      // for now, so that earliest_ahead() finds it in the cache then (measured +3% at
      // N = 1e5 in the vortex phase; 2 or 4 buckets ahead measured no better).
      const int ahead = head_[(current_ + kPrefetchAhead) & mask];
      if (ahead >= 0) __builtin_prefetch(&node_[ahead]);
      return top_ = best;
    }
    if (++empty > buckets_) {  // a whole turn without an item: the ring is empty
      if (!jump_to_overflow()) return -1;
      empty = 0;
      continue;
    }
    ++current_;
    // A new lap: the overflow items that fall into it come in, and the empty buckets passed
    // so far no longer mean an empty ring.
    if ((current_ & mask) == 0 && refill_from_overflow()) empty = 0;
  }
}

}  // namespace viscogas::md
