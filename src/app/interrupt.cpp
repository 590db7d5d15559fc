#include <unistd.h>

#include <atomic>
#include <csignal>
#include <ctime>
#include <viscogas/app/interrupt.hpp>

namespace viscogas::app {
namespace {
// CLOCK_MONOTONIC time of the first signal in ns (0: none yet). clock_gettime is
// async-signal-safe (POSIX), and a lock-free atomic may be used in a handler.
std::atomic<long long> g_first_signal_ns{0};
static_assert(std::atomic<long long>::is_always_lock_free);
constexpr long long kSameRequestNs = 500'000'000;
std::atomic<bool> g_announce{true};
static_assert(std::atomic<bool>::is_always_lock_free);

// Said once, at the first request: an md run stops only where it can be resumed exactly (at
// its next md.series_interval), which at large N can take seconds, and a second signal then
// would lose the outputs.
constexpr char kAnnouncement[] =
    "\nviscogas: stop requested; the run stops at its next resumable point and writes its "
    "outputs (a second Ctrl-C quits at once, without writing)\n";

extern "C" void on_signal(int) {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  const long long now = ts.tv_sec * 1'000'000'000LL + ts.tv_nsec + 1;  // never 0
  long long first = 0;
  if (g_first_signal_ns.compare_exchange_strong(first, now)) {  // the first request
    if (g_announce.load()) {
      const ssize_t ignored = write(STDERR_FILENO, kAnnouncement, sizeof kAnnouncement - 1);
      (void)ignored;  // (write is async-signal-safe; nothing to do if stderr is gone)
    }
    return;
  }
  if (now - first > kSameRequestNs) _exit(130);  // a second one
}
}  // namespace

void install_interrupt_handlers(bool announce) {
  g_announce.store(announce);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

bool stop_requested() {
  return g_first_signal_ns.load() != 0;
}

}  // namespace viscogas::app
