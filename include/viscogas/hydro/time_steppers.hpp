#pragma once
// Explicit time steppers for the hydro right-hand side (physics.md s.9).
//
//   ssp_rk3     Shu & Osher, JCP 77, 439 (1988): 3 stages, order 3, SSP coefficient 1.
//   ssp_rk54    Spiteri & Ruuth, SIAM J. Numer. Anal. 40, 469 (2002): 5 stages, order 4,
//               SSP coefficient 1.508.
//   tvd_ms4     explicit SSP (TVD) linear multistep method of order 4 with 6 steps, the
//               class of Shu, SIAM J. Sci. Stat. Comput. 9, 1073 (1988) that the paper used:
//               u^{n+1} = a0 u^n + a3 u^{n-3} + a4 u^{n-4} + a5 u^{n-5}
//                         + dt (b0 L^n + b3 L^{n-3} + b4 L^{n-4}),  SSP coefficient 0.16476.
//               We did not have Shu's printed coefficients; these are the optimum of the
//               order and SSP conditions, computed by tools/derive_ssp_multistep.py (which
//               reproduces Shu's third-order 4-step scheme 16/27, 11/27 exactly); tests
//               check order 4. Constant step: 0.8 of the stable step when (re)started, kept
//               while it stays within [0.5, 1] of the stable step; started, and restarted
//               when it leaves that band, with ssp_rk54 steps.
//   ssp_rk3_rkl2  the diffusive effects (viscosity, heat_conduction, density_heat_flux) by
//               Runge-Kutta-Legendre super-time-stepping (RKL2, Meyer, Balsara & Aslam,
//               J. Comput. Phys. 257, 594 (2014)), the rest by ssp_rk3, Strang-split; the step
//               is cfl x the forward-Euler bound without diffusion (time_steppers.cpp).
//   arkode_erk  SUNDIALS ARKODE ERKStep, adaptive with rtol/atol; `order` picks ARKODE's
//               default table of that order (4: Zonneveld 5(3)4).
//   arkode_imex SUNDIALS ARKODE ARKStep, additive Runge-Kutta (IMEX), adaptive with
//               rtol/atol: the effects of hydro.implicit (RightHandSide::part) implicit,
//               the rest, the frame terms and the clock explicit; Newton iterations with the
//               sparse Jacobian of implicit_jacobian.hpp factored by KLU (SuiteSparse),
//               ordered by METIS nested dissection (CHOLMOD).
//               `order` picks ARKODE's default ARK pair of that order, 3, 4 or 5 (4:
//               Kennedy & Carpenter ARK4(3)6L[2]SA, Appl. Numer. Math. 44, 139 (2003)).
//               Positivity: nu and Theta are ARKODE inequality constraints (a step that
//               would make one non-positive is retried smaller), and a Newton iterate with
//               a non-positive one is a recoverable failure of F_I (retried smaller too).
//
// Fixed-step methods take dt = cfl x C_ssp x dt_FE, with dt_FE the forward-Euler stable
// step of the enabled effects (RightHandSide::evaluate with dt_fe), so that the same cfl
// gives every method the same margin to its strong-stability limit.

#include <sundials/sundials_context.h>
#include <sundials/sundials_nvector.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>
#include <viscogas/hydro/rhs.hpp>

namespace viscogas::hydro {

struct StepperOptions {
  std::string method = "ssp_rk3";
  double cfl = 0.8;
  double rtol = 1e-6, atol = 1e-9;  // arkode_erk, arkode_imex
  int order = 4;                    // arkode_erk (2-5), arkode_imex (3-5): method order
  // arkode_imex's Newton solves: "klu" (sparse direct) or "gmres_pfmg" (matrix-free GMRES,
  // preconditioned by hypre's PFMG multigrid on the heat conduction operator).
  std::string implicit_solver = "klu";
};

// One method-specific counter: a count since the start (summed over the parts of a resumed
// run) or a size (lu_nonzeros: the newest value stands).
struct StepperCounter {
  std::string name;
  long value;
  bool summed = true;
};

// What a run checkpoint keeps of its stepper: the counters so far, and whatever else the
// next step depends on besides (tau, y).
struct StepperCheckpoint {
  long steps = 0, restarts = 0, failed = 0;
  std::vector<std::pair<std::string, long>> counters;  // TimeStepper::counters()
  std::vector<double> history;  // tvd_ms4: its step and past states; empty for the others
};

class TimeStepper {
 public:
  virtual ~TimeStepper() = default;
  // Advances y from tau by one step of at most max_dt; returns the step taken.
  virtual double step(RightHandSide& rhs, double tau, std::vector<double>& y, double max_dt) = 0;
  virtual std::string name() const = 0;
  // Counts since the start of the run, including the part before a resume.
  long steps() const { return before_.steps + steps_; }
  long restarts() const { return before_.restarts + restarts_; }  // tvd_ms4 history restarts
  long failed_steps() const { return before_.failed + failed_; }  // arkode_* error-test failures
  // Method-specific counters for the run summary (arkode_imex: Newton iterations, ...).
  std::vector<std::pair<std::string, long>> counters() const;

  // Checkpoints. A stepper made anew and given checkpoint() by resume() takes the same steps
  // as the one that made it, bit for bit, if resumes_exactly(): the one-step SSP methods
  // (nothing to keep) and tvd_ms4 (its history is kept). The ARKODE steppers restart their
  // integrator instead (step size, error history and Newton predictor start afresh), so a
  // resumed run differs from the uninterrupted one by about the integration error (which a
  // chaotic flow such as prl2004-hd's then amplifies).
  StepperCheckpoint checkpoint() const;
  void resume(const StepperCheckpoint& c);
  virtual bool resumes_exactly() const { return true; }

 protected:
  // This stepper's own counters since it was made (counters() adds those before a resume).
  virtual std::vector<StepperCounter> own_counters() const { return {}; }
  // Two numbers, then whole state vectors (so the run loop can gather them from the ranks
  // of a decomposition and scatter them back on resume).
  virtual std::vector<double> history() const { return {}; }
  virtual void restore_history(const std::vector<double>& /*history*/) {}
  long steps_ = 0, restarts_ = 0, failed_ = 0;

 private:
  StepperCheckpoint before_;  // counters at the checkpoint this stepper resumed from
};

std::unique_ptr<TimeStepper> make_time_stepper(const StepperOptions& o, std::size_t state_size);
// The SSP coefficient of a fixed-step method (0 for adaptive ones).
double ssp_coefficient(const std::string& method);
// The forward-Euler stable step dt_FE at (tau, y): the first step of the ARKODE methods
// (ARKODE's own estimate starts from the distance to the output time, which is unbounded
// when a run ends at a collision count). The fixed-step methods get the same dt_FE from
// their first evaluation of each step.
double forward_euler_step(RightHandSide& rhs, double tau, const std::vector<double>& y);
// For the two ARKODE steppers, which take one internal step per call to step():
// whether tau is not where their last step ended (the caller moved the state: restart), and
// the output time of a step of at most max_dt (infinite when a run ends at a collision
// count: then no stop time is set, and the output time is only far away).
bool arkode_restart_needed(double tau, double last_reached);
double arkode_output_time(double tau, double max_dt);
// ARKODE's vector of the hydro state (fields and clock), for the two ARKODE steppers.
// Serial: an NVECTOR_SERIAL over the state. With a decomposition: an NVECTOR_PARALLEL over
// every rank's owned cells and the clock on rank 0 only, so that ARKODE's norms are those of
// the serial run's vector.
class ArkodeStateVector {
 public:
  ArkodeStateVector(const RightHandSide& rhs, std::size_t state_size, SUNContext ctx);
  ~ArkodeStateVector();
  ArkodeStateVector(const ArkodeStateVector&) = delete;
  ArkodeStateVector& operator=(const ArkodeStateVector&) = delete;
  N_Vector get() const { return v_; }
  // A state (fields, clock) into the vector; the vector back into a state, with the clock
  // from rank 0 on every rank (a collective call with a decomposition).
  void load(const std::vector<double>& state);
  void store(const RightHandSide& rhs, std::vector<double>& state) const;
  // The state F reads for a vector y of this layout: y itself when serial, else y completed
  // with a clock (unread by F); valid until the next call.
  const double* state_of(N_Vector y);
  // ydot = F(tau, state) (the part asked for), state = state_of(y).
  void evaluate(RightHandSide& rhs, double tau, const double* state, N_Vector ydot, Which which);

 private:
  void copy_shared(const double* from, double* to) const;  // the values both layouts hold
  std::size_t n_;
  bool clock_here_ = true;                // whether the vector holds the clock on this rank
  std::vector<double> y_full_, dy_full_;  // with a decomposition: the state for F
  N_Vector v_ = nullptr;
};
// The IMEX stepper (src/hydro/arkode_imex.cpp); make_time_stepper calls it.
std::unique_ptr<TimeStepper> make_arkode_imex(const StepperOptions& o, std::size_t state_size);
const std::vector<std::string>& time_stepper_names();

}  // namespace viscogas::hydro
