#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <viscogas/app/progress.hpp>

namespace viscogas::app {

Progress::Progress(bool quiet)
    : on_(!quiet), tty_(isatty(STDERR_FILENO) != 0), last_(clock::now()) {}

bool Progress::due() const {
  using std::chrono::seconds;
  return on_ && clock::now() - last_ > (tty_ ? seconds(1) : printed_ ? seconds(60) : seconds(10));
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
  elapsed_ += seconds;
  const double g = (fraction - start_fraction_) / (1.0 - start_fraction_);
  reports_.emplace_back(elapsed_, g);
  // The report at or just after half the elapsed time (older ones are no longer needed).
  while (reports_.size() > 2 && reports_[1].first <= 0.5 * elapsed_) reports_.pop_front();
  if (!(g > 0.0)) return INFINITY;
  if (g >= 1.0) return 0.0;
  const auto [t_half, g_half] = reports_.front();
  double p = 1.0;  // the first report: the plain rate
  if (reports_.size() > 1 && g_half > 0.0 && g > g_half && t_half > 0.0)
    p = std::clamp(std::log(g / g_half) / std::log(elapsed_ / t_half), 0.2, 10.0);
  return elapsed_ * (std::pow(g, -1.0 / p) - 1.0);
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
