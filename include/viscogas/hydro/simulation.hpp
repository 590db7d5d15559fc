#pragma once
// The hydro run loop: steps until the end condition, records the time series, takes
// snapshots at requested collision counts, reports progress and honours a stop request.

#include <functional>
#include <string>
#include <vector>
#include <viscogas/hydro/diagnostics.hpp>
#include <viscogas/hydro/time_steppers.hpp>

namespace viscogas::hydro {

enum class EndUnit { kCollisions, kTau, kTime };

struct RunSettings {
  EndUnit end_unit = EndUnit::kTau;
  double end_value = 1.0;
  int series_every = 1;                     // record every n-th step (and the first and last)
  std::vector<double> snapshot_collisions;  // taken at the first step reaching each
  std::vector<int> mode_indices;            // Fourier amplitudes in the time series
  long max_steps = 100000000;
};

struct Snapshot {
  double tau, collisions;
  CentredFields fields;
};

struct RunResult {
  std::vector<Diagnostics> series;
  std::vector<Snapshot> snapshots;
  std::string status = "completed";  // or "interrupted", "failed: ..."
  long steps = 0, rhs_evaluations = 0, restarts = 0, failed_steps = 0;
  std::vector<std::pair<std::string, long>> stepper_counters;  // TimeStepper::counters()
  double wall_seconds = 0;
  std::vector<double> final_state;
};

struct RunHooks {
  std::function<bool()> should_stop;  // checked every step
  // Progress reports: progress_due is asked after every step (it must be cheap); when it says
  // yes, the full diagnostics of the current state go to progress. Both or neither.
  std::function<bool()> progress_due;
  std::function<void(const Diagnostics&, double fraction)> progress;
};

RunResult run(RightHandSide& rhs, TimeStepper& stepper, std::vector<double> y, const RunSettings& s,
              const RunHooks& hooks = {});

}  // namespace viscogas::hydro
