// The md event queue (Paul's calendar queue, include/viscogas/md/event_calendar.hpp)
// against a reference ordered set, through the use the engine makes of it: pop the
// earliest, reschedule it and a few others later, never in the past.
#include <catch2/catch.hpp>
#include <random>
#include <set>
#include <utility>
#include <viscogas/md/event_calendar.hpp>

using viscogas::md::EventCalendar;

TEST_CASE("md event calendar pops in time order through ring wraps and the overflow", "[unit]") {
  const int n = 500;
  std::mt19937_64 eng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  // Bucket width 0.01 and 64 buckets: the ring spans 0.64, while event horizons reach 5,
  // so many items go through the overflow; some never happen (INFINITY).
  auto horizon = [&]() -> double {
    const double r = u(eng);
    if (r < 0.02) return INFINITY;
    return r < 0.2 ? 5.0 * u(eng) : 0.05 * u(eng);
  };
  EventCalendar q;
  q.reset(n, 0.0, 0.01, 64);
  std::set<std::pair<double, int>> ref;
  std::vector<double> t(n);
  for (int i = 0; i < n; ++i) {
    t[i] = horizon();
    q.update(i, t[i]);
    ref.insert({t[i], i});
  }
  double now = 0.0;
  for (int step = 0; step < 200000; ++step) {
    const int i = q.top();
    REQUIRE(i >= 0);
    REQUIRE(q.time(i) == ref.begin()->first);  // the earliest (ties: any of them)
    REQUIRE(t[i] == q.time(i));
    REQUIRE(q.time(i) >= now);
    now = q.time(i);
    q.pop();
    ref.erase({t[i], i});
    t[i] = NAN;
    // Reschedule it, and sometimes another item (a collision partner), sometimes twice
    // (a stale entry left behind in a bucket that later comes round).
    for (int k : {i, static_cast<int>(eng() % n)}) {
      if (k != i && u(eng) < 0.5) continue;
      for (int rep = u(eng) < 0.2 ? 2 : 1; rep > 0; --rep) {
        if (!std::isnan(t[k])) ref.erase({t[k], k});
        t[k] = now + horizon();
        q.update(k, t[k]);
        ref.insert({t[k], k});
      }
    }
  }
  // Everything finite was popped in order; drain: the remaining order matches too.
  for (int k = 0; k < n; ++k) {
    const int i = q.top();
    if (!std::isfinite(ref.begin()->first)) {
      CHECK(i == -1);  // only never-happening items are left
      break;
    }
    REQUIRE(q.time(i) == ref.begin()->first);
    ref.erase({t[i], i});
    q.pop();
  }
}

TEST_CASE("md event calendar: an empty ring jumps to the overflow; nothing left gives -1",
          "[unit]") {
  EventCalendar q;
  q.reset(3, 0.0, 1.0, 4);
  CHECK(q.top() == -1);
  q.update(0, 1000.5);  // far beyond the ring
  q.update(1, INFINITY);
  q.update(2, 2.5);
  CHECK(q.top() == 2);
  q.pop();
  CHECK(q.top() == 0);
  CHECK(q.time(0) == 1000.5);
  q.update(0, 1000.25);
  CHECK(q.top() == 0);
  CHECK(q.time(0) == 1000.25);
  q.pop();
  CHECK(q.top() == -1);
}

TEST_CASE("md event calendar: an item moved in from the overflow after an empty lap is found",
          "[unit]") {
  // Ring of 64 buckets of width 1 from bucket 0; an item at 65.5 waits in the overflow. The
  // first top() passes 64 empty buckets, moves it into the ring at the lap boundary, and
  // must go on to find it (it once counted the empty buckets from before the move and gave
  // up: -1, "no events left", with events left).
  EventCalendar q;
  q.reset(2, 0.0, 1.0, 64);
  q.update(0, 65.5);
  q.update(1, INFINITY);
  CHECK(q.top() == 0);
  CHECK(q.time(0) == 65.5);
}

TEST_CASE("md event calendar: overflow entries left by erasing are never taken for live ones",
          "[unit]") {
  // The overflow is an array whose erased entries stay until the next lap's scan. An item
  // rescheduled many times beyond the ring, to the same time too, must come out once, at
  // its last time.
  EventCalendar q;
  q.reset(3, 0.0, 1.0, 8);
  for (int rep = 0; rep < 1000; ++rep) {
    q.update(0, 20.5);                // the same far time again and again
    q.update(1, 30.0 + 0.001 * rep);  // a new far time each round
    q.update(2, rep % 2 ? INFINITY : 40.0);
  }
  q.update(2, 5.5);  // from the overflow into the ring
  CHECK(q.top() == 2);
  q.pop();
  CHECK(q.top() == 0);
  CHECK(q.time(0) == 20.5);
  q.pop();
  CHECK(q.top() == 1);
  CHECK(q.time(1) == Approx(30.999));
  q.pop();
  CHECK(q.top() == -1);
}
