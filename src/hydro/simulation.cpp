#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <viscogas/hydro/decomposition.hpp>
#include <viscogas/hydro/simulation.hpp>
#include <viscogas/physics/gas.hpp>

namespace viscogas::hydro {

void Milestones::update(const Diagnostics& d) {
  if (std::isnan(energy0)) {
    energy0 = d.energy_hcs;
    variance0 = d.density_variance_cg;
  }
  const double c = d.collisions, var = d.density_variance_cg;
  const double off = std::abs(d.energy_hcs / energy0 - 1.0);
  if (std::isnan(hcs_1pc) && off > 0.01) hcs_1pc = c;
  if (std::isnan(hcs_10pc) && off > 0.10) hcs_10pc = c;
  const bool above = std::isnan(variance_thermal) ? var > 10.0 * variance0 && var > 1e-3
                                                  : var > 10.0 * variance_thermal;
  if (std::isnan(clusters_form) && above) clusters_form = c;
  if (var > variance_peak) {
    variance_peak = var;
    variance_peak_at = c;
  }
  // Above 10% of the peak so far: not dissolved (yet). Once the peak is final this is
  // exactly "below 10% of the peak from here to the end"; before it, the peak step resets.
  if (var >= 0.1 * variance_peak)
    clusters_dissolved = NAN;
  else if (std::isnan(clusters_dissolved))
    clusters_dissolved = c;
  nu_min = std::min(nu_min, d.nu_min);
  nu_max = std::max(nu_max, d.nu_max);
  theta_min = std::min(theta_min, d.theta_min);
}

std::optional<BadValue> first_bad_value(const StateLayout& L, const double* y) {
  const char* names[] = {"nu", "p_x", "p_y", "Theta"};
  for (std::size_t f = 0; f < 4; ++f)
    for (std::size_t k = 0; k < L.n; ++k) {
      const double v = y[f * L.n + k];
      if (!std::isfinite(v) || ((f == 0 || f == 3) && v <= 0.0)) return BadValue{names[f], k, v, f};
    }
  return std::nullopt;
}

RunUnit run_unit(const std::string& name) {
  return name == "collisions" ? RunUnit::kCollisions
         : name == "tau"      ? RunUnit::kTau
                              : RunUnit::kTime;
}

double in_unit(RunUnit u, const Diagnostics& d) {
  return u == RunUnit::kCollisions ? d.collisions : u == RunUnit::kTau ? d.tau : d.time;
}

namespace {
// A rank's cell k of its compact layout as the whole grid's cell number j nx + i.
std::size_t global_cell(const RightHandSide& rhs, std::size_t k) {
  if (!rhs.decomposition()) return k;
  const OwnedCells o = rhs.owned_global();
  const auto ni = static_cast<std::size_t>(o.i1 - o.i0);
  return rhs.grid().index(o.i0 + static_cast<int>(k % ni), o.j0 + static_cast<int>(k / ni));
}

// first_bad_value over every rank's cells, cell numbers global (j nx + i): the one the serial
// run finds, the same on every rank (a collective call with a decomposition).
std::optional<BadValue> global_bad_value(const RightHandSide& rhs, const std::vector<double>& y) {
  const auto local = first_bad_value(rhs.layout(), y.data());
  if (!rhs.decomposition()) return local;
  const double total = static_cast<double>(rhs.grid().cells());
  double key = INFINITY;  // field x cells + cell: the serial search order
  if (local)
    key = static_cast<double>(local->field_index) * total +
          static_cast<double>(global_cell(rhs, local->cell));
  double first = key;
  rhs.min({&first, 1});
  if (std::isinf(first)) return std::nullopt;
  double value = first == key ? local->value : 0.0;  // the owner's value, 0 from the others
  rhs.sum({&value, 1});
  const char* names[] = {"nu", "p_x", "p_y", "Theta"};
  const auto f = static_cast<std::size_t>(first / total);
  return BadValue{names[f], static_cast<std::size_t>(first - static_cast<double>(f) * total),
                  value, f};
}

// "nu in [.., ..], Theta in [.., ..]": the extremes of a state's diagnostics, for the statuses.
std::string extremes_text(const Diagnostics& d) {
  char buf[120];
  std::snprintf(buf, sizeof buf, "nu in [%.4g, %.4g], Theta in [%.4g, %.4g]", d.nu_min, d.nu_max,
                d.theta_min, d.theta_max);
  return buf;
}

// What a failed run's last finite state says of its packing phi_h nu_max, as the status's
// first words: at or past the closure's limit, past hexagonal close packing, or nothing.
std::string packing_cause(const Transport& t, double nu_max) {
  const double phi = nu_max * t.packing_fraction();
  char buf[240];
  if (phi >= t.packing_limit())
    std::snprintf(buf, sizeof buf,
                  "local packing phi = %.4g, at or past the limit %.4g of gas.pair_correlation = "
                  "\"%s\", then ",
                  phi, t.packing_limit(), physics::pair_correlation_name(t.pair_correlation()));
  else if (phi > physics::kHexagonalClosePacking)
    std::snprintf(buf, sizeof buf,
                  "local packing phi = %.4g, past hexagonal close packing (0.9069, which no "
                  "packing of disks exceeds; %s), then ",
                  phi,
                  t.params().eos == Eos::kIdeal
                      ? "with hydro.eos = \"ideal\" no pressure resists it"
                      : "gas.pair_correlation = \"torquato\" resists it");
  else
    return "";
  return buf;
}

// The status of a run whose step from `last` (the diagnostics of the last finite state) to
// tau left y non-finite or non-positive: the first offending cell, field and value, when,
// and the last finite state's extremes; first, what its packing says of the cause.
std::string failure_report(const RightHandSide& rhs, const std::vector<double>& y, double tau,
                           const Diagnostics& last) {
  const auto bad = global_bad_value(rhs, y);
  if (!bad) return "failed: non-finite state (the clock)";
  const auto nx = static_cast<std::size_t>(rhs.grid().nx);
  char buf[512];
  std::snprintf(
      buf, sizeof buf,
      "%s: %s = %.6g in cell (%zu, %zu) in the step from tau = %.8g, C = %.8g to tau = "
      "%.8g; the last finite state had ",
      std::isfinite(bad->value) ? "non-positive density or temperature" : "non-finite state",
      bad->field, bad->value, bad->cell % nx, bad->cell / nx, last.tau, last.collisions, tau);
  return "failed: " + packing_cause(rhs.transport(), last.nu_max) + buf + extremes_text(last);
}

// The cell of the largest nu (the first such in j nx + i order), global, and its nu: a
// collective call with a decomposition.
std::pair<std::size_t, double> densest_cell(const RightHandSide& rhs,
                                            const std::vector<double>& y) {
  const auto& L = rhs.layout();
  std::size_t at = 0;
  for (std::size_t k = 1; k < L.n; ++k)
    if (y[k] > y[at]) at = k;
  const double nu = y[at];
  if (!rhs.decomposition()) return {at, nu};
  double top = nu;
  rhs.max({&top, 1});
  double key = nu == top ? static_cast<double>(global_cell(rhs, at)) : INFINITY;
  rhs.min({&key, 1});
  return {static_cast<std::size_t>(key), top};
}

// The status of a run whose state y at tau (diagnostics d) packs a cell at or past the
// closure's limit: the cell, its phi, when, and the key that changes the closure.
std::string packing_report(const RightHandSide& rhs, const std::vector<double>& y,
                           const Diagnostics& d) {
  const auto [cell, nu] = densest_cell(rhs, y);
  const auto nx = static_cast<std::size_t>(rhs.grid().nx);
  const auto& t = rhs.transport();
  const char* hint =
      t.params().eos == Eos::kIdeal ? " (hydro.eos = \"ideal\": no pressure resists the packing)"
      : t.pair_correlation() == physics::PairCorrelation::kHenderson
          ? " (where Henderson's g2 diverges; \"torquato\" makes the pressure diverge at random "
            "close packing, 0.82)"
          : "";
  char buf[640];
  std::snprintf(buf, sizeof buf,
                "failed: local packing past the model's limit: phi = %.6g (nu = %.6g) in cell "
                "(%zu, %zu) at tau = %.8g, C = %.8g, at or past %.4g, the limit of "
                "gas.pair_correlation = \"%s\"%s; ",
                nu * t.packing_fraction(), nu, cell % nx, cell / nx, d.tau, d.collisions,
                t.packing_limit(), physics::pair_correlation_name(t.pair_correlation()), hint);
  return buf + extremes_text(d);
}

// The status of a run whose step fell below min_step_ratio x its first one: when, the step,
// the densest cell and the coldest temperature (what sets the explicit step there).
std::string stall_report(const RightHandSide& rhs, const std::vector<double>& y,
                         const Diagnostics& d, double dtau, double first, double ratio) {
  const auto [cell, nu] = densest_cell(rhs, y);
  const auto nx = static_cast<std::size_t>(rhs.grid().nx);
  const auto& t = rhs.transport();
  char buf[640];
  std::snprintf(buf, sizeof buf,
                "the time step collapsed: dtau = %.3g at tau = %.8g, C = %.8g, below "
                "hydro.min_step_ratio = %.3g times the first step (%.3g); the densest cell "
                "(%zu, %zu) has phi = %.6g (the limit of gas.pair_correlation = \"%s\" is %.4g), ",
                dtau, d.tau, d.collisions, ratio, first, cell % nx, cell / nx,
                nu * t.packing_fraction(), physics::pair_correlation_name(t.pair_correlation()),
                t.packing_limit());
  return "failed: " + packing_cause(t, d.nu_max) + buf + extremes_text(d);
}

// A stepper's history (time_steppers.hpp: two numbers, then whole states) between a rank's
// compact states and global ones.
std::vector<double> map_history(const std::vector<double>& h, std::size_t from_size,
                                const std::function<std::vector<double>(const std::vector<double>&)>& map) {
  if (h.size() < 2) return h;
  std::vector<double> out(h.begin(), h.begin() + 2);
  for (std::size_t at = 2; at + from_size <= h.size(); at += from_size) {
    const auto mapped =
        map(std::vector<double>(h.begin() + static_cast<std::ptrdiff_t>(at),
                                h.begin() + static_cast<std::ptrdiff_t>(at + from_size)));
    out.insert(out.end(), mapped.begin(), mapped.end());
  }
  return out;
}
}  // namespace

RunResult run(RightHandSide& rhs, TimeStepper& stepper, std::vector<double> y, const RunSettings& s,
              const RunHooks& hooks, const RunCheckpoint* from) {
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  RunResult r;
  const auto& L = rhs.layout();
  double tau = 0.0;
  long step = 0;
  long evaluations_before = 0;  // of the run's part before the checkpoint resumed from
  double wall_before = 0.0;
  // With a decomposition, y, the checkpoints, snapshots and final state are global (whole
  // grid) at the boundary of run() and on rank 0, and compact local inside it.
  const Decomposition* dec = rhs.decomposition();
  const bool root = !dec || dec->rank() == 0;
  const std::size_t global_size = StateLayout(rhs.grid()).size();
  if (from) {
    tau = from->tau;
    step = from->step;
    y = from->y;
    r.series = from->series;
    r.snapshots = from->snapshots;
    r.milestones = from->milestones;
    StepperCheckpoint sc = from->stepper;
    if (dec)
      sc.history = map_history(sc.history, global_size,
                               [&](const std::vector<double>& v) { return dec->extract_state(v); });
    stepper.resume(sc);
    evaluations_before = from->rhs_evaluations;
    wall_before = from->wall_seconds;
  }
  if (dec) y = dec->extract_state(y);
  auto wall = [&] {
    return wall_before + std::chrono::duration<double>(clock::now() - start).count();
  };
  auto checkpoint = [&] {  // collective: every rank's part gathered to rank 0, which writes
    StepperCheckpoint sc = stepper.checkpoint();
    if (dec)
      sc.history = map_history(sc.history, L.size(),
                               [&](const std::vector<double>& v) { return dec->gather_state(v); });
    const auto global = dec ? dec->gather_state(y) : y;
    if (root)
      hooks.checkpoint({tau, step, global, r.series, r.snapshots, r.milestones, sc,
                        evaluations_before + rhs.evaluations(), wall()});
  };
  std::size_t next_snapshot = r.snapshots.size();  // snapshots are taken in order
  auto progress_of = [&](const Diagnostics& d) { return in_unit(s.end_unit, d) / s.end_value; };
  // A state's centred fields as a snapshot: rank 0 keeps the whole grid's fields, the
  // others only the times (a collective call with a decomposition).
  auto snapshot_of = [&](const std::vector<double>& state, const Diagnostics& at) {
    CentredFields c = centred_fields(rhs, state);
    if (dec)
      for (auto* f : {&c.nu, &c.theta, &c.wx, &c.wy}) *f = dec->gather(f->data());
    return Snapshot{at.tau, at.collisions, std::move(c)};
  };
  auto take_snapshots = [&](const Diagnostics& d) {
    while (next_snapshot < s.snapshots.size() &&
           in_unit(s.snapshot_unit, d) >= s.snapshots[next_snapshot]) {
      r.snapshots.push_back(snapshot_of(y, d));
      ++next_snapshot;
    }
  };
  const CoarseGrain coarse =
      s.coarse_boxes > 0 ? CoarseGrain(rhs.grid(), s.coarse_boxes) : CoarseGrain();
  Diagnostics d = diagnose(rhs, tau, y, s.mode_indices, coarse);
  if (!from) {
    r.milestones.variance_thermal = s.coarse_thermal_variance;
    r.series.push_back(d);
    r.milestones.update(d);
    take_snapshots(d);
  }
  // tau at which the run ends, if the end is given in tau or time (exact landing). The
  // reference clock t(tau) does not depend on the state, so a physical end time is
  // inverted once, by bisection (t is monotone in tau).
  double tau_end = s.end_unit == RunUnit::kTau ? s.end_value : INFINITY;
  if (s.end_unit == RunUnit::kTime) {
    double lo = 0.0, hi = 1.0;
    while (rhs.frame().time(hi) < s.end_value) hi *= 2.0;
    for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; ++i) {
      const double mid = 0.5 * (lo + hi);
      (rhs.frame().time(mid) < s.end_value ? lo : hi) = mid;
    }
    tau_end = hi;
  }
  if (root && hooks.progress_start) hooks.progress_start(progress_of(d));
  bool failed = false;  // by a non-finite or non-positive state: y is not the series' end
  // The state before each step (d's), kept for a failed run's report; ~0.3% of a step's
  // time at 50^2 (docs/hydro.md, "Failures").
  std::vector<double> y_before;
  const double nu_limit = rhs.transport().packing_limit() / rhs.transport().packing_fraction();
  double first_step = NAN;  // in tau, of this part of the run
  try {
    while (progress_of(d) < 1.0 - 1e-14) {
      // One decision for all ranks: a stop asked of any of them, rank 0's checkpoint schedule.
      double asked[2] = {hooks.should_stop && hooks.should_stop() ? 1.0 : 0.0,
                         root && hooks.checkpoint_due && hooks.checkpoint_due() ? 1.0 : 0.0};
      rhs.max(asked);
      if (asked[0] != 0.0) {
        r.status = "interrupted";
        if (hooks.checkpoint) checkpoint();
        break;
      }
      if (asked[1] != 0.0) checkpoint();
      if (step >= s.max_steps) {
        r.status = "failed: step limit reached";
        break;
      }
      y_before = y;
      const double dtau = stepper.step(rhs, tau, y, tau_end - tau);
      tau += dtau;
      ++step;
      if (std::isnan(first_step)) first_step = dtau;
      // Every step: finite and positive (first_bad_value, on every rank's cells), then the
      // diagnostics (the milestones follow every step; ~3% of a step's time at 50^2);
      // recorded rows every series_every steps.
      double sound = first_bad_value(L, y.data()) ? 0.0 : 1.0;
      rhs.min({&sound, 1});
      const bool record = step % s.series_every == 0;
      if (sound == 0.0) {
        // Say what, where and when; the series and extremes end with the last finite state,
        // the previous step's (d), as the milestones already do.
        r.status = failure_report(rhs, y, tau, d);
        if (r.series.back().tau != d.tau) r.series.push_back(d);
        failed = true;
        y = std::move(y_before);
        r.kept = snapshot_of(y, d);
        break;
      }
      d = diagnose(rhs, tau, y, s.mode_indices, coarse);
      r.milestones.update(d);
      // The packing guard, then the stall guard: the state is finite, and kept.
      const std::string guard = d.nu_max >= nu_limit ? packing_report(rhs, y, d)
                                : dtau < s.min_step_ratio * first_step && tau != tau_end
                                    ? stall_report(rhs, y, d, dtau, first_step, s.min_step_ratio)
                                    : std::string();
      if (!guard.empty()) {
        r.status = guard;
        r.series.push_back(d);
        r.kept = snapshot_of(y, d);
        failed = true;
        break;
      }
      const bool done = progress_of(d) >= 1.0 - 1e-14;
      const bool report = root && hooks.progress && hooks.progress_due && hooks.progress_due();
      if (record || done) r.series.push_back(d);
      take_snapshots(d);
      if (report) hooks.progress(d, progress_of(d));
    }
  } catch (const std::exception& e) {
    r.status = std::string("failed: ") + e.what();
    // A stepper that threw (ARKODE) leaves y undefined: keep the state before the step. With a
    // decomposition the gather could wait on a rank that did not throw; y stays as it is.
    if (!dec && y_before.size() == y.size()) {
      y = std::move(y_before);
      r.kept = snapshot_of(y, d);
      if (r.series.back().tau != d.tau) r.series.push_back(d);
      failed = true;
    }
  }
  // A completed run hands out its last checkpoint too: from it, it can be extended.
  if (r.status == "completed" && hooks.checkpoint) checkpoint();
  if (!failed && r.series.back().tau != tau)
    r.series.push_back(diagnose(rhs, tau, y, s.mode_indices, coarse));
  r.steps = stepper.steps();
  r.restarts = stepper.restarts();
  r.failed_steps = stepper.failed_steps();
  r.stepper_counters = stepper.counters();
  r.rhs_evaluations = evaluations_before + rhs.evaluations();
  r.wall_seconds = wall();
  r.final_state = dec ? dec->gather_state(y) : std::move(y);
  return r;
}

}  // namespace viscogas::hydro
