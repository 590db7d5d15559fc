#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <viscogas/app/progress.hpp>

namespace viscogas::app {

Progress::Progress(bool quiet)
    : on_(!quiet), tty_(isatty(STDERR_FILENO) != 0), last_(clock::now()) {}

bool Progress::due() const {
  return on_ && clock::now() - last_ > (tty_ ? std::chrono::seconds(1) : std::chrono::seconds(60));
}

double Progress::seconds_since_report() const {
  return std::chrono::duration<double>(clock::now() - last_).count();
}

void Progress::report(const std::string& text, double fraction) {
  if (!on_) return;
  const double left = time_left(fraction, seconds_since_report());
  fmt::print(stderr, "{}{} ({:.1f}%, about {} left){}", tty_ ? "\r" : "", text, 100 * fraction,
             duration_text(left), tty_ ? "   " : "\n");
  std::fflush(stderr);
  printed_ = true;
  last_ = clock::now();
}

double Progress::time_left(double fraction, double seconds) {
  // Rate of progress, smoothed over the last few reports (runs slow down as the gas
  // clusters, so the rate since the start would promise too little time left).
  const double rate = seconds > 0 ? (fraction - last_fraction_) / seconds : 0.0;
  rate_ = rate_ > 0 ? 0.7 * rate_ + 0.3 * rate : rate;
  last_fraction_ = fraction;
  return rate_ > 0 ? (1.0 - fraction) / rate_ : INFINITY;
}

void Progress::finish() {
  if (on_ && tty_ && printed_) fmt::print(stderr, "\n");
}

std::string duration_text(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const auto r = static_cast<long long>(std::llround(s));
  if (r < 60) return fmt::format("{}s", r);
  if (r < 3600) return fmt::format("{}m{:02}s", r / 60, r % 60);
  const auto m = static_cast<long long>(std::llround(s / 60));
  return fmt::format("{}h{:02}m", m / 60, m % 60);
}

}  // namespace viscogas::app
