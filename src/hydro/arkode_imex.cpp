// arkode_imex: ARKODE ARKStep with the hydro right-hand side split by each effect's part
// (RightHandSide::part: the effect's own Part, or as hydro.implicit chooses)
// (time_steppers.hpp has the method; implicit_jacobian.hpp the Newton matrix).
#include <arkode/arkode_arkstep.h>
#include <cholmod.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <viscogas/hydro/implicit_jacobian.hpp>
#include <viscogas/hydro/time_steppers.hpp>

namespace viscogas::hydro {
namespace {

// nu > 0 and Theta > 0 in every cell: the states the right-hand side is defined for.
bool admissible(const StateLayout& L, const double* y) {
  for (std::size_t k = 0; k < L.n; ++k)
    if (!(y[L.nu() + k] > 0.0) || !(y[L.theta() + k] > 0.0)) return false;
  return true;
}

// KLU's fill-reducing ordering of each block of its block triangular form: METIS nested
// dissection through CHOLMOD (KLU's user ordering, common.ordering = 3), instead of KLU's
// default AMD. Measured on this grid's matrices (docs/hydro.md): LU factors 1.8x smaller at
// 50^2 and 64^2, 2.4x at 128^2, and IMEX runs 1.6x, 1.8x and 4.4x faster. The block's
// pattern is structurally symmetric (viscosity and heat conduction are symmetric stencils),
// so it is ordered as a symmetric graph.
SuiteSparse_long nested_dissection(SuiteSparse_long n, SuiteSparse_long* col_start,
                                   SuiteSparse_long* row_index, SuiteSparse_long* perm,
                                   klu_l_common*) {
  cholmod_common cc;
  cholmod_l_start(&cc);
  cholmod_sparse a{};
  a.nrow = a.ncol = static_cast<std::size_t>(n);
  a.nzmax = static_cast<std::size_t>(col_start[n]);
  a.p = col_start;
  a.i = row_index;
  a.stype = 1;  // symmetric: its upper triangle is read
  a.itype = CHOLMOD_LONG;
  a.xtype = CHOLMOD_PATTERN;
  a.dtype = CHOLMOD_DOUBLE;
  a.sorted = 0;
  a.packed = 1;
  const int ok = cholmod_l_metis(&a, nullptr, 0, 1, perm, &cc);
  cholmod_l_finish(&cc);
  return ok ? 1 : 0;  // KLU: 0 is a failure
}

class ArkodeImex final : public TimeStepper {
 public:
  ArkodeImex(const StepperOptions& o, std::size_t n) : opts_(o), n_(n) {
    if (SUNContext_Create(nullptr, &ctx_) != 0)
      throw std::runtime_error("SUNContext_Create failed");
    y_ = N_VNew_Serial(static_cast<sunindextype>(n), ctx_);
  }
  ~ArkodeImex() override {
    if (mem_) ARKStepFree(&mem_);
    if (solver_) SUNLinSolFree(solver_);
    if (matrix_) SUNMatDestroy(matrix_);
    if (constraints_) N_VDestroy(constraints_);
    if (y_) N_VDestroy(y_);
    if (ctx_) SUNContext_Free(&ctx_);
  }
  std::string name() const override { return "arkode_imex"; }

  double step(RightHandSide& rhs, double tau, std::vector<double>& y, double max_dt) override {
    rhs_ = &rhs;
    std::copy(y.begin(), y.end(), N_VGetArrayPointer(y_));
    if (!mem_) {
      create(rhs, tau, y);
    } else if (arkode_restart_needed(tau, tau_)) {
      check(ARKStepReInit(mem_, fe, jacobian_ ? fi : nullptr, tau, y_), "ARKStepReInit");
      check(ARKStepSetInitStep(mem_, forward_euler_step(rhs, tau, y)), "ARKStepSetInitStep");
    }
    tau_ = tau;
    if (std::isfinite(max_dt)) ARKStepSetStopTime(mem_, tau + max_dt);
    sunrealtype reached = tau;
    inadmissible_explicit_ = false;
    const int flag =
        ARKStepEvolve(mem_, arkode_output_time(tau, max_dt), y_, &reached, ARK_ONE_STEP);
    if (flag < 0) {
      if (inadmissible_explicit_)
        throw std::runtime_error(
            "ARKODE ARKStep: an explicit stage reached a non-positive density or temperature");
      throw std::runtime_error(std::string("ARKODE ARKStep: ") + ARKStepGetReturnFlagName(flag));
    }
    std::copy(N_VGetArrayPointer(y_), N_VGetArrayPointer(y_) + n_, y.begin());
    long fails = 0;
    ARKStepGetNumErrTestFails(mem_, &fails);
    failed_ = fails;
    ++steps_;
    const double dt = reached - tau;
    tau_ = reached;
    return dt;
  }

  bool resumes_exactly() const override { return false; }

 protected:
  std::vector<StepperCounter> own_counters() const override {
    if (!mem_) return {};
    long nfe = 0, nfi = 0, newton = 0, conv_fails = 0, jac = 0, setups = 0, constraint = 0;
    ARKStepGetNumRhsEvals(mem_, &nfe, &nfi);
    ARKStepGetNumNonlinSolvIters(mem_, &newton);
    ARKStepGetNumNonlinSolvConvFails(mem_, &conv_fails);
    ARKStepGetNumConstrFails(mem_, &constraint);
    if (jacobian_) {
      ARKStepGetNumJacEvals(mem_, &jac);
      ARKStepGetNumLinSolvSetups(mem_, &setups);
    }
    return {{"explicit_evaluations", nfe},
            {"implicit_evaluations", nfi},
            {"newton_iterations", newton},
            {"newton_convergence_failures", conv_fails},
            {"constraint_failures", constraint},
            {"jacobian_evaluations", jac},
            {"jacobian_colours", jacobian_ ? jacobian_->colours() : 0, false},
            {"jacobian_nonzeros", jacobian_ ? static_cast<long>(jacobian_->nonzeros()) : 0, false},
            {"linear_solver_setups", setups},
            {"lu_nonzeros", lu_nonzeros(), false}};
  }

 private:
  // Nonzeros of KLU's L and U factors (with the off-diagonal blocks of its block triangular
  // form): the memory and the work of one triangular solve.
  long lu_nonzeros() const {
    if (!solver_) return 0;
    const sun_klu_numeric* num = SUNLinSol_KLUGetNumeric(solver_);
    return num ? static_cast<long>(num->lnz) + num->unz + num->nzoff : 0;
  }

  static void check(int flag, const char* what) {
    if (flag < 0) throw std::runtime_error(std::string("ARKODE: ") + what + " failed");
  }

  void create(RightHandSide& rhs, double tau, const std::vector<double>& y) {
    const bool implicit = rhs.has_implicit();
    if (implicit) jacobian_ = std::make_unique<ImplicitJacobian>(rhs);
    mem_ = ARKStepCreate(fe, implicit ? fi : nullptr, tau, y_, ctx_);
    if (!mem_) throw std::runtime_error("ARKStepCreate failed");
    check(ARKStepSetUserData(mem_, this), "ARKStepSetUserData");
    check(ARKStepSetOrder(mem_, opts_.order), "ARKStepSetOrder");
    check(ARKStepSStolerances(mem_, opts_.rtol, opts_.atol), "ARKStepSStolerances");
    check(ARKStepSetMaxNumSteps(mem_, 100000), "ARKStepSetMaxNumSteps");
    // Newton's first iterate from the maximum-order interpolant of the last step, not the
    // trivial predictor: on the work-precision problem (64^2, rtol 1e-6) 529 instead of 931
    // Newton iterations (5.9 s instead of 9.0 s), on prl2004-hd to 2 000 collisions 21 660
    // instead of 25 201 (130 s instead of 158 s; both with AMD ordering; docs/hydro.md).
    check(ARKStepSetPredictorMethod(mem_, 1), "ARKStepSetPredictorMethod");
    check(ARKStepSetInitStep(mem_, forward_euler_step(rhs, tau, y)), "ARKStepSetInitStep");
    const StateLayout& L = rhs.layout();
    constraints_ = N_VNew_Serial(static_cast<sunindextype>(n_), ctx_);
    double* c = N_VGetArrayPointer(constraints_);
    std::fill(c, c + n_, 0.0);
    std::fill(c + L.nu(), c + L.nu() + L.n, 2.0);  // 2: > 0 (ARKODE's convention)
    std::fill(c + L.theta(), c + L.theta() + L.n, 2.0);
    check(ARKStepSetConstraints(mem_, constraints_), "ARKStepSetConstraints");
    if (implicit) {
      matrix_ = SUNSparseMatrix(static_cast<sunindextype>(n_), static_cast<sunindextype>(n_),
                                static_cast<sunindextype>(jacobian_->nonzeros()), CSC_MAT, ctx_);
      solver_ = SUNLinSol_KLU(y_, matrix_, ctx_);
      if (!matrix_ || !solver_) throw std::runtime_error("SUNDIALS sparse matrix or KLU failed");
      sun_klu_common* klu = SUNLinSol_KLUGetCommon(solver_);
      klu->ordering = 3;  // the user ordering
      klu->user_order = nested_dissection;
      check(ARKStepSetLinearSolver(mem_, solver_, matrix_), "ARKStepSetLinearSolver");
      check(ARKStepSetJacFn(mem_, jac), "ARKStepSetJacFn");
    }
  }

  static int fe(sunrealtype t, N_Vector y, N_Vector ydot, void* ud) {
    auto* self = static_cast<ArkodeImex*>(ud);
    const double* yd = N_VGetArrayPointer(y);
    if (!admissible(self->rhs_->layout(), yd)) {
      self->inadmissible_explicit_ = true;
      return 1;
    }
    self->rhs_->evaluate(t, yd, N_VGetArrayPointer(ydot), Which::kExplicit);
    return 0;
  }
  static int fi(sunrealtype t, N_Vector y, N_Vector ydot, void* ud) {
    auto* self = static_cast<ArkodeImex*>(ud);
    const double* yd = N_VGetArrayPointer(y);
    if (!admissible(self->rhs_->layout(), yd)) return 1;  // Newton retries with a smaller step
    self->rhs_->evaluate(t, yd, N_VGetArrayPointer(ydot), Which::kImplicit);
    return 0;
  }
  static int jac(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void* ud, N_Vector, N_Vector,
                 N_Vector) {
    auto* self = static_cast<ArkodeImex*>(ud);
    const ImplicitJacobian& pattern = *self->jacobian_;
    std::copy(pattern.start().begin(), pattern.start().end(), SUNSparseMatrix_IndexPointers(J));
    std::copy(pattern.index().begin(), pattern.index().end(), SUNSparseMatrix_IndexValues(J));
    self->jacobian_->evaluate(*self->rhs_, t, N_VGetArrayPointer(y), N_VGetArrayPointer(fy),
                              SUNSparseMatrix_Data(J));
    return 0;
  }

  StepperOptions opts_;
  std::size_t n_;
  SUNContext ctx_ = nullptr;
  N_Vector y_ = nullptr, constraints_ = nullptr;
  SUNMatrix matrix_ = nullptr;
  SUNLinearSolver solver_ = nullptr;
  void* mem_ = nullptr;
  RightHandSide* rhs_ = nullptr;
  std::unique_ptr<ImplicitJacobian> jacobian_;
  double tau_ = 0.0;
  bool inadmissible_explicit_ = false;
};

}  // namespace

std::unique_ptr<TimeStepper> make_arkode_imex(const StepperOptions& o, std::size_t n) {
  return std::make_unique<ArkodeImex>(o, n);
}

}  // namespace viscogas::hydro
