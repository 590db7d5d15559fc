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
  head_.assign(static_cast<std::size_t>(buckets_), -1);
  far_.clear();
  current_ = 0;
  current_ = bucket_of(now) == INT64_MAX ? 0 : bucket_of(now);
}

// Moves the overflow items that now fall inside the ring [current_, current_ + buckets_),
// newest first (as from a list with insertions at its head: ties keep the order they had
// with such a list), and drops the entries no longer live.
bool EventCalendar::refill_from_overflow() {
  bool moved = false;
  for (std::size_t k = far_.size(); k-- > 0;) {
    if (!live(k)) continue;
    const std::int64_t b = bucket_of(node_[far_[k]].time);
    if (b - current_ < buckets_) {
      link(far_[k], static_cast<int>(std::max(b, current_) & (buckets_ - 1)));
      moved = true;
    }
  }
  std::size_t kept = 0;
  for (std::size_t k = 0; k < far_.size(); ++k)
    if (live(k)) {
      node_[far_[k]].next = static_cast<int>(kept);
      far_[kept++] = far_[k];
    }
  far_.resize(kept);
  return moved;
}

// The ring is empty: make the bucket of the earliest overflow item current.
bool EventCalendar::jump_to_overflow() {
  std::int64_t first = INT64_MAX;
  for (std::size_t k = 0; k < far_.size(); ++k)
    if (live(k)) first = std::min(first, bucket_of(node_[far_[k]].time));
  if (first == INT64_MAX) {
    far_.clear();  // all dead
    return false;
  }
  current_ = first;
  refill_from_overflow();
  return true;
}

// The earliest item of the first non-empty bucket among the kHintBuckets after the
// current one (-1 if they are all empty): the next top() unless an earlier item is
// inserted in between.
int EventCalendar::earliest_ahead() const {
  constexpr int kHintBuckets = 4;
  const std::int64_t mask = buckets_ - 1;
  for (int k = 1; k <= kHintBuckets; ++k) {
    int i = head_[(current_ + k) & mask];
    if (i < 0) continue;
    int best = i;
    double best_time = node_[i].time;
    for (i = node_[i].next; i >= 0; i = node_[i].next)
      if (node_[i].time < best_time) {
        best = i;
        best_time = node_[i].time;
      }
    return best;
  }
  return -1;
}

}  // namespace viscogas::md
