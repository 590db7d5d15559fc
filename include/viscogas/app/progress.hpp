#pragma once
// Progress reports of long runs on stderr. On a terminal, one line rewritten about every
// second; otherwise (stderr sent to a log file, a batch job) one full line every minute, so
// that a background run's log shows how far it got. --quiet turns both off.
#include <chrono>
#include <string>

namespace viscogas::app {

class Progress {
 public:
  explicit Progress(bool quiet);
  // Whether a report is due now (cheap: call it as often as you like).
  bool due() const;
  // Seconds since the previous report (or since construction), e.g. for a rate over them.
  double seconds_since_report() const;
  // Prints a report; `fraction` in [0, 1] is how much of the run is done, for the time left
  // (estimated from the progress made since the previous report).
  void report(const std::string& text, double fraction);
  // The fraction done when the run (this part of it) started: more than 0 for a run that
  // continues a checkpoint, whose first time left would otherwise count the earlier parts'
  // progress as made in its first interval.
  void start_at(double fraction) { last_fraction_ = fraction; }
  // The time left that a report at `fraction`, `seconds` after the previous one (or the
  // start), gives; it updates the smoothed rate as report() does (report() calls it).
  double time_left(double fraction, double seconds);
  // Ends the terminal line, if one was being rewritten.
  void finish();

 private:
  using clock = std::chrono::steady_clock;
  bool on_, tty_, printed_ = false;
  clock::time_point last_;
  double last_fraction_ = 0.0, rate_ = 0.0;
};

// "42s", "3m07s", "2h15m"; "?" if not finite.
std::string duration_text(double seconds);

}  // namespace viscogas::app
