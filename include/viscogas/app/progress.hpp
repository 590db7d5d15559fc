#pragma once
// Progress reports of long runs on stderr. On a terminal, one line rewritten about every
// second; otherwise (stderr sent to a log file, a batch job) one full line after 10 s, then
// one every minute, so that a background run's log shows how far it got. --quiet turns both
// off.
//
// The time left: the fraction done g (of this part of the run) grows with the wall time t
// about as a power, g ~ t^p, whose exponent the reports measure over the last half of t
// (p = ln(g / g') / ln(t / t'), g' at t' = t/2; held within [0.2, 10]); then the end is at
// t g^(-1/p). A run whose quantity grows at a constant rate (md collisions) has p = 1, the
// plain rate; the paper's hydro run, counted in collisions, speeds up (p ~ 2) as it cools,
// which a rate would take for time left (it overstated a 51 s run as 5 min at 5%).
// Measured on a recorded trace of prl2004-hd (tests/data/progress/): the predicted end is
// within 25% of the true one from a quarter of the wall time on and within 10% from 35% on
// (the rate it replaces: 100% off at a third, 41% at 43%); before a quarter, the run's
// slower first phase misleads it (1 300 s for the 51 s run at 12%).
#include <chrono>
#include <deque>
#include <string>
#include <utility>

namespace viscogas::app {

class Progress {
 public:
  explicit Progress(bool quiet);
  // Whether a report is due now (cheap: call it as often as you like).
  bool due() const;
  // Seconds since the previous report (or since construction), e.g. for a rate over them.
  double seconds_since_report() const;
  // Prints a report; `fraction` in [0, 1] is how much of the run is done, for the time left
  // (time_left).
  void report(const std::string& text, double fraction);
  // The fraction done when the run (this part of it) started: more than 0 for a run that
  // continues a checkpoint, whose first time left would otherwise count the earlier parts'
  // progress as made in its first interval.
  void start_at(double fraction) { start_fraction_ = fraction; }
  // The time left that a report at `fraction`, `seconds` after the previous one (or the
  // start), gives (the power law above); it records the report as report() does (report()
  // calls it).
  double time_left(double fraction, double seconds);
  // Ends the terminal line, if one was being rewritten.
  void finish();

 private:
  using clock = std::chrono::steady_clock;
  bool on_, tty_, printed_ = false;
  clock::time_point last_;
  double start_fraction_ = 0.0, elapsed_ = 0.0;
  std::deque<std::pair<double, double>> reports_;  // (elapsed s, fraction of this part)
};

// "42s", "3m07s", "2h15m"; "?" if not finite.
std::string duration_text(double seconds);

}  // namespace viscogas::app
