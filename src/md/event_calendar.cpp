#include <algorithm>
#include <bit>
#include <stdexcept>
#include <viscogas/md/event_calendar.hpp>

namespace viscogas::md {

void EventCalendar::reset(int n, double now, double width, int buckets) {
  if (!(width > 0.0) || !std::isfinite(width) || buckets < 1)
    throw std::invalid_argument("EventCalendar: width and buckets must be positive");
  buckets_ = static_cast<int>(std::bit_ceil(static_cast<unsigned>(buckets)));
  width_ = width;
  inv_width_ = 1.0 / width;
  node_.assign(n, Node{INFINITY, -1, kNotQueued});
  head_.assign(static_cast<std::size_t>(buckets_) + 1, -1);
  current_ = 0;
  current_ = bucket_of(now) == INT64_MAX ? 0 : bucket_of(now);
}

std::int64_t EventCalendar::bucket_of(double t) const {
  const double b = t * inv_width_;
  if (!(b < 9.0e18)) return INT64_MAX;  // far future or infinite: overflow for good
  return b > 0.0 ? static_cast<std::int64_t>(b) : 0;
}

void EventCalendar::link(int i, int list) {
  Node& nd = node_[i];
  nd.prev = -list - 1;
  nd.next = head_[list];
  if (nd.next >= 0) node_[nd.next].prev = i;
  head_[list] = i;
}

void EventCalendar::unlink(int i) {
  Node& nd = node_[i];
  if (nd.next >= 0) node_[nd.next].prev = nd.prev;
  if (nd.prev >= 0)
    node_[nd.prev].next = nd.next;
  else
    head_[-nd.prev - 1] = nd.next;
  nd.prev = kNotQueued;
}

void EventCalendar::insert(int i, double t) {
  node_[i].time = t;
  const std::int64_t b = std::max(current_, bucket_of(t));
  if (b - current_ < buckets_)
    link(i, static_cast<int>(b & (buckets_ - 1)));
  else
    link(i, buckets_);
}

void EventCalendar::erase(int i) {
  if (node_[i].prev != kNotQueued) unlink(i);
}

// Moves the overflow items that now fall inside the ring [current_, current_ + buckets_).
void EventCalendar::refill_from_overflow() {
  for (int i = head_[buckets_]; i >= 0;) {
    const int next = node_[i].next;
    const std::int64_t b = bucket_of(node_[i].time);
    if (b - current_ < buckets_) {
      unlink(i);
      link(i, static_cast<int>(std::max(b, current_) & (buckets_ - 1)));
    }
    i = next;
  }
}

// The ring is empty: make the bucket of the earliest overflow item current.
bool EventCalendar::jump_to_overflow() {
  std::int64_t first = INT64_MAX;
  for (int i = head_[buckets_]; i >= 0; i = node_[i].next)
    first = std::min(first, bucket_of(node_[i].time));
  if (first == INT64_MAX) return false;
  current_ = first;
  refill_from_overflow();
  return true;
}

int EventCalendar::top() {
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
      // The runner-up, or else the first item of the next bucket: likely the next top().
      next_ = second >= 0 ? second : head_[(current_ + 1) & mask];
      return top_ = best;
    }
    if (++empty > buckets_) {  // a whole turn without an item: the ring is empty
      if (!jump_to_overflow()) return -1;
      empty = 0;
      continue;
    }
    ++current_;
    if ((current_ & mask) == 0) refill_from_overflow();
  }
}

}  // namespace viscogas::md
