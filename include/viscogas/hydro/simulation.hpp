#pragma once
// The hydro run loop: steps until the end condition, records the time series, takes
// snapshots at requested collisions, tau or times, reports progress, honours a stop request,
// hands out checkpoints and continues from one.

#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <vector>
#include <viscogas/hydro/diagnostics.hpp>
#include <viscogas/hydro/time_steppers.hpp>

namespace viscogas::hydro {

// The units a run's end and its snapshots are given in: collisions per particle (of the
// reference clock, dC/dtau = sqrt(<Theta>)/2), tau, physical time.
enum class RunUnit { kCollisions, kTau, kTime };
RunUnit run_unit(const std::string& name);        // "collisions", "tau", "time"
double in_unit(RunUnit u, const Diagnostics& d);  // d.collisions, d.tau or d.time

struct RunSettings {
  RunUnit end_unit = RunUnit::kTau;
  double end_value = 1.0;
  int series_every = 1;             // record every n-th step (and the first and last)
  RunUnit snapshot_unit = RunUnit::kCollisions;
  std::vector<double> snapshots;    // in snapshot_unit; taken at the first step reaching each
  std::vector<int> mode_indices;    // Fourier amplitudes in the time series
  // The cluster measures' coarse-graining (diagnostics.hpp; 0: over cells) and the
  // equilibrium variance of its boxes' nu, S(0) / (disks per box) (NaN: not known).
  int coarse_boxes = 0;
  double coarse_thermal_variance = NAN;
  long max_steps = 100000000;
  // A step in tau below min_step_ratio x the run's first step (not one cut short to land on
  // the end) fails the run: it has stalled. 0: never.
  double min_step_ratio = 1e-5;
};

// The first value of state y that a run refuses, field by field (nu, p_x, p_y, Theta) and cell
// by cell: not finite, or nu or Theta <= 0. None for a sound state. For the run loop's
// failure report and for checkpoints read back.
struct BadValue {
  const char* field;
  std::size_t cell;
  double value;
  std::size_t field_index = 0;  // 0-3: nu, p_x, p_y, Theta
};
std::optional<BadValue> first_bad_value(const StateLayout& L, const double* y);

struct Snapshot {
  double tau, collisions;
  CentredFields fields;
};

// What the run summary reports of the whole run, tracked at every step (not only at the
// recorded rows, whose spacing is output.series_every steps): collisions per particle at
// which E/E_HCS first leaves its initial value by 1% and 10%; at which the coarse-grained
// density variance (Diagnostics::density_variance_cg) first exceeds 10x its equilibrium
// value `variance_thermal` (clusters form; without one, 10x its initial value and 1e-3),
// peaks, and stays below 10% of its peak from there to the end (clusters dissolved); the
// extremes of nu and Theta. NaN: never.
struct Milestones {
  double energy0 = NAN, variance0 = NAN;  // at the start
  double variance_thermal = NAN;
  double hcs_1pc = NAN, hcs_10pc = NAN, clusters_form = NAN;
  double variance_peak = 0.0, variance_peak_at = NAN;
  double clusters_dissolved = NAN;  // the first step below 10% of the peak after the last above
  double nu_min = INFINITY, nu_max = 0.0, theta_min = INFINITY;
  void update(const Diagnostics& d);
};

struct RunResult {
  std::vector<Diagnostics> series;
  std::vector<Snapshot> snapshots;
  Milestones milestones;
  std::string status = "completed";  // or "interrupted", "failed: ..."
  long steps = 0, rhs_evaluations = 0, restarts = 0, failed_steps = 0;
  std::vector<std::pair<std::string, long>> stepper_counters;  // TimeStepper::counters()
  double wall_seconds = 0;
  // The state the run ended in; a failed run's is the last one it kept (`kept`).
  std::vector<double> final_state;
  // A failed run: the last finite state (the step before a non-finite or non-positive one),
  // or the state whose packing passed the closure's limit. Written to results.h5.
  std::optional<Snapshot> kept;
};

// A run between two steps, everything its continuation depends on: the state, the loop's
// position, the outputs so far and the stepper's part. run() from it takes the steps the
// uninterrupted run takes (bit for bit if the stepper resumes_exactly()).
struct RunCheckpoint {
  double tau = 0;
  long step = 0;  // steps taken (the series records every series_every-th)
  std::vector<double> y;
  std::vector<Diagnostics> series;
  std::vector<Snapshot> snapshots;
  Milestones milestones;
  StepperCheckpoint stepper;
  long rhs_evaluations = 0;
  double wall_seconds = 0;  // of the run so far
};

struct RunHooks {
  std::function<bool()> should_stop;  // checked every step; a stop hands out a checkpoint
  // Checkpoints: checkpoint_due is asked before every step (it must be cheap); when it says
  // yes, when the run stops on request and when it completes, checkpoint gets the run as it
  // stands.
  std::function<bool()> checkpoint_due;
  std::function<void(const RunCheckpoint&)> checkpoint;
  // Progress reports: progress_due is asked after every step (it must be cheap); when it says
  // yes, the full diagnostics of the current state go to progress. Both or neither.
  // progress_start, if given, is told once, before the first step, how much of the run is
  // done already (more than 0 when it continues a checkpoint).
  std::function<bool()> progress_due;
  std::function<void(const Diagnostics&, double fraction)> progress;
  std::function<void(double fraction)> progress_start;
};

// Runs from the initial state y, or, with `from`, continues that checkpoint (y unused; the
// stepper must be new, and of the method and grid that made it).
RunResult run(RightHandSide& rhs, TimeStepper& stepper, std::vector<double> y, const RunSettings& s,
              const RunHooks& hooks = {}, const RunCheckpoint* from = nullptr);

}  // namespace viscogas::hydro
