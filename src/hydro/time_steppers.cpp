#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_parallel.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <deque>
#include <stdexcept>
#include <viscogas/hydro/decomposition.hpp>
#include <viscogas/hydro/time_steppers.hpp>

namespace viscogas::hydro {
namespace {

using Vec = std::vector<double>;

// SSP coefficients: Shu-Osher 1988 (rk3), Spiteri-Ruuth 2002 (rk54), and the fourth-order,
// six-step SSP multistep method (tools/derive_ssp_multistep.py --order 4 --steps 6).
constexpr double kRk3C = 1.0;
constexpr double kRk54C = 1.508;
constexpr double kMsC = 0.1647592523847369;
// tvd_ms4 (re)starts its constant step at this fraction of the stable step (see step()).
constexpr double kMsRestartFraction = 0.8;

// y_out = a*y + b*z + c*dt*f (element-wise), the building block of Shu-Osher forms.
void combine(Vec& out, double a, const Vec& y, double b, const Vec& z, double cdt, const Vec& f) {
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = a * y[i] + b * z[i] + cdt * f[i];
}

// One Shu-Osher SSP-RK3 step of dt on the part `which` of F, from f = F(tau, y) (its first
// stage, which the caller has evaluated); u1, u2 are scratch.
void ssp_rk3_stages(RightHandSide& rhs, double tau, Vec& y, double dt, Vec& f, Vec& u1, Vec& u2,
                    Which which) {
  combine(u1, 1.0, y, 0.0, y, dt, f);
  rhs.evaluate(tau + dt, u1.data(), f.data(), which);
  combine(u2, 0.75, y, 0.25, u1, 0.25 * dt, f);
  rhs.evaluate(tau + 0.5 * dt, u2.data(), f.data(), which);
  combine(y, 1.0 / 3.0, y, 2.0 / 3.0, u2, 2.0 / 3.0 * dt, f);
}

class SspRk3 final : public TimeStepper {
 public:
  explicit SspRk3(const StepperOptions& o, std::size_t n) : cfl_(o.cfl), f_(n), u1_(n), u2_(n) {}
  std::string name() const override { return "ssp_rk3"; }
  double step(RightHandSide& rhs, double tau, Vec& y, double max_dt) override {
    double dt_fe = 0.0;
    rhs.evaluate(tau, y.data(), f_.data(), Which::kAll, &dt_fe);
    const double dt = std::min(max_dt, cfl_ * kRk3C * dt_fe);
    ssp_rk3_stages(rhs, tau, y, dt, f_, u1_, u2_, Which::kAll);
    ++steps_;
    return dt;
  }

 private:
  double cfl_;
  Vec f_, u1_, u2_;
};

// ssp_rk3_rkl2: the diffusive effects (those whose RightHandSide::part is implicit:
// viscosity, heat_conduction, density_heat_flux) by Runge-Kutta-Legendre super-time-stepping,
// the rest by ssp_rk3, Strang-split: D(dt/2) H(dt) D(dt/2). H's step is cfl x its own
// forward-Euler bound (advection, sound, the sources), without diffusion; each D(dt/2) is one
// s-stage RKL2 step (Meyer, Balsara & Aslam, J. Comput. Phys. 257, 594 (2014), Eqs. 16-17),
// stable for dt/2 <= dt_FE,D (s^2 + s - 2) / 4, with s the smallest such (at least 2) and
// dt_FE,D the diffusive forward-Euler bound at the step's start with the margin cfl.
class SspRk3Rkl2 final : public TimeStepper {
 public:
  SspRk3Rkl2(const StepperOptions& o, std::size_t n)
      : cfl_(o.cfl), f_(n), f0_(n), u1_(n), u2_(n), y0_(n), ym1_(n), ym2_(n) {}
  std::string name() const override { return "ssp_rk3_rkl2"; }
  double step(RightHandSide& rhs, double tau, Vec& y, double max_dt) override {
    // F_D at y and both bounds from one evaluation: the first RKL2 stage's L(Y_0).
    double dt_fe = 0.0;
    rhs.evaluate(tau, y.data(), f0_.data(), Which::kImplicit, &dt_fe);
    const auto bounds = rhs.last_step_bounds();
    const double dt = std::min(max_dt, cfl_ * kRk3C * bounds.hyperbolic);
    const int s = stages(0.5 * dt, cfl_ * bounds.diffusive);
    rkl2(rhs, tau, y, 0.5 * dt, s, true);
    // H(dt): ssp_rk3 on the explicit part (with the frame terms and the clock).
    rhs.evaluate(tau, y.data(), f_.data(), Which::kExplicit);
    ssp_rk3_stages(rhs, tau, y, dt, f_, u1_, u2_, Which::kExplicit);
    rkl2(rhs, tau + 0.5 * dt, y, 0.5 * dt, s, false);
    ++steps_;
    stages_ += 2 * s;
    return dt;
  }

 protected:
  std::vector<StepperCounter> own_counters() const override {
    return {{"rkl2_stages", stages_}};
  }

 private:
  // The fewest stages s >= 2 with h <= dt_fe (s^2 + s - 2) / 4.
  static int stages(double h, double dt_fe) {
    const double ratio = h / std::max(dt_fe, 1e-300);
    int s = static_cast<int>(std::ceil(0.5 * (-1.0 + std::sqrt(9.0 + 16.0 * ratio))));
    s = std::max(s, 2);
    while (0.25 * (s * s + s - 2) < ratio) ++s;  // round-off of the root
    return s;
  }
  // One RKL2 step of h on the diffusive part; f0_ holds F_D(y) if `have_f0`.
  void rkl2(RightHandSide& rhs, double tau, Vec& y, double h, int s, bool have_f0) {
    if (!have_f0) rhs.evaluate(tau, y.data(), f0_.data(), Which::kImplicit);
    const double w1 = 4.0 / (s * s + s - 2.0);
    auto b = [](int j) { return j < 2 ? 1.0 / 3.0 : (j * j + j - 2.0) / (2.0 * j * (j + 1.0)); };
    y0_ = y;
    ym2_ = y;  // Y_{j-2}
    for (std::size_t i = 0; i < y.size(); ++i) ym1_[i] = y[i] + b(1) * w1 * h * f0_[i];  // Y_1
    // Stage times (F_D depends on tau through delta'(T_h) only): c_1 = w1 / 3, then
    // c_j = (j^2 + j - 2) / (s^2 + s - 2), so that c_s = 1.
    auto c = [&](int j) { return j == 1 ? w1 / 3.0 : (j * j + j - 2.0) / (s * s + s - 2.0); };
    for (int j = 2; j <= s; ++j) {
      const double mu = (2.0 * j - 1.0) / j * b(j) / b(j - 1);
      const double nu = -(j - 1.0) / j * b(j) / b(j - 2);
      const double mu_t = mu * w1, gamma_t = -(1.0 - b(j - 1)) * mu_t;
      rhs.evaluate(tau + c(j - 1) * h, ym1_.data(), f_.data(), Which::kImplicit);
      for (std::size_t i = 0; i < y.size(); ++i)
        y[i] = mu * ym1_[i] + nu * ym2_[i] + (1.0 - mu - nu) * y0_[i] + mu_t * h * f_[i] +
               gamma_t * h * f0_[i];
      std::swap(ym2_, ym1_);
      ym1_ = y;  // Y_j
    }
  }
  double cfl_;
  long stages_ = 0;
  Vec f_, f0_, u1_, u2_, y0_, ym1_, ym2_;
};

// Spiteri-Ruuth SSPRK(5,4) in Shu-Osher form; the stage times c_i are those of the method.
struct Rk54 {
  Vec f, u1, u2, u3, u4, f3;
  explicit Rk54(std::size_t n) : f(n), u1(n), u2(n), u3(n), u4(n), f3(n) {}
  // First stage: f = F(tau, y) already in `f` (so the caller can take dt from it).
  void first_stage(RightHandSide& rhs, double tau, const Vec& y, double* dt_fe) {
    rhs.evaluate(tau, y.data(), f.data(), Which::kAll, dt_fe);
  }
  void step(RightHandSide& rhs, double tau, Vec& y, double dt) {
    first_stage(rhs, tau, y, nullptr);
    finish(rhs, tau, y, dt);
  }
  void finish(RightHandSide& rhs, double tau, Vec& y, double dt) {
    combine(u1, 1.0, y, 0.0, y, 0.391752226571890 * dt, f);
    rhs.evaluate(tau + 0.39175222700392 * dt, u1.data(), f.data());
    combine(u2, 0.444370493651235, y, 0.555629506348765, u1, 0.368410593050371 * dt, f);
    rhs.evaluate(tau + 0.58607968896779 * dt, u2.data(), f.data());
    combine(u3, 0.620101851488403, y, 0.379898148511597, u2, 0.251891774271694 * dt, f);
    rhs.evaluate(tau + 0.47454236302687 * dt, u3.data(), f3.data());
    combine(u4, 0.178079954393132, y, 0.821920045606868, u3, 0.544974750228521 * dt, f3);
    rhs.evaluate(tau + 0.93501063100924 * dt, u4.data(), f.data());
    for (std::size_t i = 0; i < y.size(); ++i)
      y[i] = 0.517231671970585 * u2[i] + 0.096059710526147 * u3[i] +
             0.063692468666290 * dt * f3[i] + 0.386708617503269 * u4[i] +
             0.226007483236906 * dt * f[i];
  }
};

class SspRk54 final : public TimeStepper {
 public:
  SspRk54(const StepperOptions& o, std::size_t n) : cfl_(o.cfl), rk_(n) {}
  std::string name() const override { return "ssp_rk54"; }
  double step(RightHandSide& rhs, double tau, Vec& y, double max_dt) override {
    double dt_fe = 0.0;
    rk_.first_stage(rhs, tau, y, &dt_fe);
    const double dt = std::min(max_dt, cfl_ * kRk54C * dt_fe);
    rk_.finish(rhs, tau, y, dt);
    ++steps_;
    return dt;
  }

 private:
  double cfl_;
  Rk54 rk_;
};

// Coefficients of the fourth-order, six-step SSP multistep method (SSP coefficient kMsC).
constexpr double kMsA[6] = {0.34246085571701324, 0, 0, 0.1917982594347365, 0.093562124939009436,
                            0.37217875990924093};
constexpr double kMsB[6] = {2.0785531055780537, 0, 0, 1.1641122222796907, 0.56787174974870736, 0};

class TvdMs4 final : public TimeStepper {
 public:
  TvdMs4(const StepperOptions& o, std::size_t n) : cfl_(o.cfl), n_(n), rk_(n), f_(n) {}
  std::string name() const override { return "tvd_ms4"; }
  double step(RightHandSide& rhs, double tau, Vec& y, double max_dt) override {
    double dt_fe = 0.0;
    rhs.evaluate(tau, y.data(), f_.data(), Which::kAll, &dt_fe);
    const double stable = cfl_ * kMsC * dt_fe;
    // Keep a constant step while it stays within [0.5, 1] of the stable step; else restart,
    // at kMsRestartFraction of it, so that a stable step that shrinks as clusters form does
    // not restart the history at every step (at 1.0: 10 097 restarts in 88 655 steps of
    // prl2004-hd to 2 000 collisions, 131 415 evaluations; at 0.8: 88 in 94 647, 96 427).
    if (history_.empty() || dt_ > stable || dt_ < 0.5 * stable) {
      if (!history_.empty()) ++restarts_;
      history_.clear();
      dt_ = kMsRestartFraction * stable;
    }
    if (max_dt < dt_) {  // a shortened final step: one Runge-Kutta step, history dropped
      rk_.f = f_;
      rk_.finish(rhs, tau, y, max_dt);
      history_.clear();
      ++steps_;
      return max_dt;
    }
    history_.push_front({y, f_});
    if (history_.size() < 6) {  // start-up with the fourth-order SSP Runge-Kutta method
      rk_.f = f_;
      rk_.finish(rhs, tau, y, dt_);
    } else {
      history_.resize(6);
      std::fill(y.begin(), y.end(), 0.0);
      for (int j = 0; j < 6; ++j) {
        if (kMsA[j] == 0.0 && kMsB[j] == 0.0) continue;
        const auto& [u, l] = history_[j];
        for (std::size_t i = 0; i < n_; ++i) y[i] += kMsA[j] * u[i] + kMsB[j] * dt_ * l[i];
      }
    }
    ++steps_;
    return dt_;
  }

 protected:
  // Layout: dt, the number of entries, then u^{n-j} and L(u^{n-j}) for each, newest first.
  std::vector<double> history() const override {
    std::vector<double> h = {dt_, static_cast<double>(history_.size())};
    for (const auto& [u, l] : history_) {
      h.insert(h.end(), u.begin(), u.end());
      h.insert(h.end(), l.begin(), l.end());
    }
    return h;
  }
  void restore_history(const std::vector<double>& h) override {
    const auto entries = h.size() >= 2 ? static_cast<std::size_t>(h[1]) : 0;
    if (h.size() < 2 || h.size() != 2 + 2 * n_ * entries)
      throw std::runtime_error("tvd_ms4: the checkpoint's history does not fit this grid");
    dt_ = h[0];
    history_.clear();
    for (std::size_t e = 0; e < entries; ++e) {
      const auto u = h.begin() + static_cast<std::ptrdiff_t>(2 + 2 * n_ * e);
      history_.push_back(
          {Vec(u, u + static_cast<std::ptrdiff_t>(n_)),
           Vec(u + static_cast<std::ptrdiff_t>(n_), u + static_cast<std::ptrdiff_t>(2 * n_))});
    }
  }

 private:
  double cfl_;
  std::size_t n_;
  Rk54 rk_;
  Vec f_;
  double dt_ = 0.0;
  std::deque<std::pair<Vec, Vec>> history_;  // (u^{n-j}, L(u^{n-j})), newest first
};

// ARKODE's weighted RMS norm sqrt(sum (x_i w_i)^2 / N), which its step-size control reads,
// summed in fixed point (decomposition.hpp), so that a run on P ranks takes the serial run's
// steps bit for bit: each term (x_i w_i)^2 over the global maximum m^2 = max (x_i w_i)^2.
sunrealtype reproducible_wrms_norm(N_Vector x, N_Vector w) {
  const bool parallel = N_VGetVectorID(x) == SUNDIALS_NVEC_PARALLEL;
  const sunindextype n = parallel ? N_VGetLocalLength_Parallel(x) : N_VGetLength(x);
  const double *a = N_VGetArrayPointer(x), *b = N_VGetArrayPointer(w);
  double top[2] = {0.0, 0.0};  // max |x_i w_i|, and 1 if one is not finite
  for (sunindextype i = 0; i < n; ++i) {
    const double t = std::abs(a[i] * b[i]);
    if (std::isfinite(t))
      top[0] = std::max(top[0], t);
    else
      top[1] = 1.0;
  }
  MPI_Comm comm = parallel ? NV_COMM_P(x) : MPI_COMM_NULL;
  if (parallel) MPI_Allreduce(MPI_IN_PLACE, top, 2, MPI_DOUBLE, MPI_MAX, comm);
  if (top[1] != 0.0) return NAN;
  if (top[0] == 0.0) return 0.0;
  // The terms (x_i w_i)^2 against the bound top^2, as (x_i w_i / top)^2 in [0, 1].
  const double inv = 1.0 / top[0];
  FixedPointSum sum = 0;
  for (sunindextype i = 0; i < n; ++i) {
    const double r = a[i] * b[i] * inv;
    sum += to_fixed_point(r * r * kFixedPointOne);
  }
  sum_fixed_point({&sum, 1}, comm);
  return top[0] * std::sqrt(from_fixed_point(sum, kFixedPointOne) /
                            static_cast<double>(N_VGetLength(x)));
}

// ARKODE ERKStep, adaptive, one internal step per call, on an ArkodeStateVector whose
// norm is reproducible_wrms_norm (a run on P ranks is the serial run bit for bit).
class ArkodeErk final : public TimeStepper {
 public:
  ArkodeErk(const StepperOptions& o, std::size_t n) : opts_(o), n_(n) {
    if (SUNContext_Create(nullptr, &ctx_) != 0)
      throw std::runtime_error("SUNContext_Create failed");
  }
  ~ArkodeErk() override {
    if (mem_) ERKStepFree(&mem_);
    y_.reset();
    if (ctx_) SUNContext_Free(&ctx_);
  }
  std::string name() const override { return "arkode_erk"; }
  bool resumes_exactly() const override { return false; }

  double step(RightHandSide& rhs, double tau, Vec& y, double max_dt) override {
    rhs_ = &rhs;
    if (!y_) {
      y_ = std::make_unique<ArkodeStateVector>(rhs, n_, ctx_);
      y_->get()->ops->nvwrmsnorm = reproducible_wrms_norm;  // the clones ARKODE makes inherit it
    }
    y_->load(y);
    if (!mem_) {
      mem_ = ERKStepCreate(f, tau, y_->get(), ctx_);
      if (!mem_) throw std::runtime_error("ERKStepCreate failed");
      ERKStepSetUserData(mem_, this);
      ERKStepSetOrder(mem_, opts_.order);
      ERKStepSStolerances(mem_, opts_.rtol, opts_.atol);
      ERKStepSetMaxNumSteps(mem_, 100000);
      ERKStepSetInitStep(mem_, forward_euler_step(rhs, tau, y));
      tau_ = tau;
    } else if (arkode_restart_needed(tau, tau_)) {
      ERKStepReInit(mem_, f, tau, y_->get());
      ERKStepSetInitStep(mem_, forward_euler_step(rhs, tau, y));
      tau_ = tau;
    }
    if (std::isfinite(max_dt)) ERKStepSetStopTime(mem_, tau + max_dt);
    sunrealtype reached = tau;
    const int flag =
        ERKStepEvolve(mem_, arkode_output_time(tau, max_dt), y_->get(), &reached, ARK_ONE_STEP);
    if (flag < 0)
      throw std::runtime_error(std::string("ARKODE ERKStep: ") + ERKStepGetReturnFlagName(flag));
    y_->store(rhs, y);
    long fails = 0;
    ERKStepGetNumErrTestFails(mem_, &fails);
    failed_ = fails;
    ++steps_;
    const double dt = reached - tau;
    tau_ = reached;
    return dt;
  }

 private:
  static int f(sunrealtype t, N_Vector y, N_Vector ydot, void* ud) {
    auto* self = static_cast<ArkodeErk*>(ud);
    self->y_->evaluate(*self->rhs_, t, self->y_->state_of(y), ydot, Which::kAll);
    return 0;
  }
  StepperOptions opts_;
  std::size_t n_;
  SUNContext ctx_ = nullptr;
  std::unique_ptr<ArkodeStateVector> y_;
  void* mem_ = nullptr;
  RightHandSide* rhs_ = nullptr;
  double tau_ = 0.0;
};

}  // namespace

std::vector<std::pair<std::string, long>> TimeStepper::counters() const {
  const auto own = own_counters();
  if (own.empty()) return before_.counters;  // resumed and not stepped yet
  std::vector<std::pair<std::string, long>> all;
  for (const auto& c : own) {
    long value = c.value;
    if (c.summed)
      for (const auto& [name, earlier] : before_.counters)
        if (name == c.name) value += earlier;
    all.emplace_back(c.name, value);
  }
  return all;
}

StepperCheckpoint TimeStepper::checkpoint() const {
  return {steps(), restarts(), failed_steps(), counters(), history()};
}

void TimeStepper::resume(const StepperCheckpoint& c) {
  restore_history(c.history);
  before_ = c;
  before_.history.clear();
  steps_ = restarts_ = failed_ = 0;
}

double forward_euler_step(RightHandSide& rhs, double tau, const std::vector<double>& y) {
  std::vector<double> f(y.size());
  double dt_fe = 0.0;
  rhs.evaluate(tau, y.data(), f.data(), Which::kAll, &dt_fe);
  return dt_fe;
}

ArkodeStateVector::ArkodeStateVector(const RightHandSide& rhs, std::size_t state_size,
                                     SUNContext ctx)
    : n_(state_size) {
  const Decomposition* dec = rhs.decomposition();
  if (!dec) {
    v_ = N_VNew_Serial(static_cast<sunindextype>(n_), ctx);
  } else {
    clock_here_ = dec->rank() == 0;
    const auto local = static_cast<sunindextype>(n_ - 1 + (clock_here_ ? 1 : 0));
    const auto global = static_cast<sunindextype>(StateLayout(rhs.grid()).size());
    v_ = N_VNew_Parallel(dec->comm(), local, global, ctx);
    y_full_.resize(n_);
    dy_full_.resize(n_);
  }
  if (!v_) throw std::runtime_error("SUNDIALS: ARKODE's state vector could not be created");
}

ArkodeStateVector::~ArkodeStateVector() {
  N_VDestroy(v_);
}

void ArkodeStateVector::copy_shared(const double* from, double* to) const {
  std::copy(from, from + n_ - 1 + (clock_here_ ? 1 : 0), to);
}

void ArkodeStateVector::load(const std::vector<double>& state) {
  copy_shared(state.data(), N_VGetArrayPointer(v_));
}

void ArkodeStateVector::store(const RightHandSide& rhs, std::vector<double>& state) const {
  copy_shared(N_VGetArrayPointer(v_), state.data());
  if (rhs.decomposition()) {  // the clock, from rank 0 to all
    double clock = clock_here_ ? state[n_ - 1] : -INFINITY;
    rhs.max({&clock, 1});
    state[n_ - 1] = clock;
  }
}

const double* ArkodeStateVector::state_of(N_Vector y) {
  if (y_full_.empty()) return N_VGetArrayPointer(y);
  y_full_.back() = 0.0;  // the clock, unread by F
  copy_shared(N_VGetArrayPointer(y), y_full_.data());
  return y_full_.data();
}

void ArkodeStateVector::evaluate(RightHandSide& rhs, double tau, const double* state, N_Vector ydot,
                                 Which which) {
  if (y_full_.empty()) {
    rhs.evaluate(tau, state, N_VGetArrayPointer(ydot), which);
    return;
  }
  rhs.evaluate(tau, state, dy_full_.data(), which);
  copy_shared(dy_full_.data(), N_VGetArrayPointer(ydot));
}

bool arkode_restart_needed(double tau, double last_reached) {
  return std::abs(tau - last_reached) > 1e-13 * std::max(1.0, std::abs(tau));
}

double arkode_output_time(double tau, double max_dt) {
  return tau + (std::isfinite(max_dt) ? max_dt : 1e300);
}

const std::vector<std::string>& time_stepper_names() {
  static const std::vector<std::string> names = {"ssp_rk3", "ssp_rk54", "tvd_ms4", "arkode_erk",
                                                 "arkode_imex", "ssp_rk3_rkl2"};
  return names;
}

double ssp_coefficient(const std::string& method) {
  if (method == "ssp_rk3" || method == "ssp_rk3_rkl2") return kRk3C;
  if (method == "ssp_rk54") return kRk54C;
  if (method == "tvd_ms4") return kMsC;
  return 0.0;
}

std::unique_ptr<TimeStepper> make_time_stepper(const StepperOptions& o, std::size_t n) {
  if (o.method == "ssp_rk3") return std::make_unique<SspRk3>(o, n);
  if (o.method == "ssp_rk54") return std::make_unique<SspRk54>(o, n);
  if (o.method == "ssp_rk3_rkl2") return std::make_unique<SspRk3Rkl2>(o, n);
  if (o.method == "tvd_ms4") return std::make_unique<TvdMs4>(o, n);
  if (o.method == "arkode_erk") return std::make_unique<ArkodeErk>(o, n);
  if (o.method == "arkode_imex") return make_arkode_imex(o, n);
  throw std::invalid_argument("unknown time stepper: " + o.method);
}

}  // namespace viscogas::hydro
