// arkode_imex: ARKODE ARKStep with the hydro right-hand side split by each effect's part
// (RightHandSide::part: the effect's own Part, or as hydro.implicit chooses)
// (time_steppers.hpp has the method; implicit_jacobian.hpp the Newton matrix).
#include <arkode/arkode_arkstep.h>
#include <cholmod.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <viscogas/hydro/decomposition.hpp>
#include <viscogas/hydro/implicit_jacobian.hpp>
#include <viscogas/hydro/krylov.hpp>
#include <viscogas/hydro/time_steppers.hpp>

namespace viscogas::hydro {
namespace {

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

// On an ArkodeStateVector (time_steppers.hpp): serial, or with a decomposition (the Krylov
// path only) parallel over the ranks' owned cells.
class ArkodeImex final : public TimeStepper {
 public:
  ArkodeImex(const StepperOptions& o, std::size_t n) : opts_(o), n_(n) {
    if (SUNContext_Create(nullptr, &ctx_) != 0)
      throw std::runtime_error("SUNContext_Create failed");
  }
  ~ArkodeImex() override {
    if (mem_) ARKStepFree(&mem_);
    if (solver_) SUNLinSolFree(solver_);
    if (matrix_) SUNMatDestroy(matrix_);
    if (constraints_) N_VDestroy(constraints_);
    theta_block_.reset();
    y_.reset();
    if (ctx_) SUNContext_Free(&ctx_);
  }
  std::string name() const override { return "arkode_imex"; }

  double step(RightHandSide& rhs, double tau, std::vector<double>& y, double max_dt) override {
    rhs_ = &rhs;
    if (theta_block_) theta_block_->bind(rhs);
    if (!y_) {
      if (rhs.decomposition() && rhs.has_implicit() && opts_.implicit_solver != "gmres_pfmg")
        throw std::logic_error("arkode_imex: KLU is serial; with a decomposition only gmres_pfmg");
      y_ = std::make_unique<ArkodeStateVector>(rhs, n_, ctx_);
    }
    y_->load(y);
    if (!mem_) {
      create(rhs, tau, y);
    } else if (arkode_restart_needed(tau, tau_)) {
      check(ARKStepReInit(mem_, fe, rhs.has_implicit() ? fi : nullptr, tau, y_->get()),
            "ARKStepReInit");
      check(ARKStepSetInitStep(mem_, forward_euler_step(rhs, tau, y)), "ARKStepSetInitStep");
    }
    tau_ = tau;
    if (std::isfinite(max_dt)) ARKStepSetStopTime(mem_, tau + max_dt);
    sunrealtype reached = tau;
    inadmissible_explicit_ = false;
    const int flag =
        ARKStepEvolve(mem_, arkode_output_time(tau, max_dt), y_->get(), &reached, ARK_ONE_STEP);
    if (flag < 0) {
      if (inadmissible_explicit_)
        throw std::runtime_error(
            "ARKODE ARKStep: an explicit stage reached a non-positive density or temperature");
      throw std::runtime_error(std::string("ARKODE ARKStep: ") + ARKStepGetReturnFlagName(flag));
    }
    y_->store(rhs, y);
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
    std::vector<StepperCounter> c = {{"explicit_evaluations", nfe},
                                     {"implicit_evaluations", nfi},
                                     {"newton_iterations", newton},
                                     {"newton_convergence_failures", conv_fails},
                                     {"constraint_failures", constraint}};
    if (jacobian_ || pfmg_) ARKStepGetNumLinSolvSetups(mem_, &setups);
    if (pfmg_) {  // the Krylov path
      long lin = 0, lin_fails = 0, psets = 0;
      ARKStepGetNumLinIters(mem_, &lin);
      ARKStepGetNumLinConvFails(mem_, &lin_fails);
      ARKStepGetNumPrecEvals(mem_, &psets);
      const auto us = [](double s) { return static_cast<long>(1e6 * s); };
      c.insert(c.end(), {{"linear_solver_setups", setups},
                         {"linear_iterations", lin},
                         {"linear_convergence_failures", lin_fails},
                         {"preconditioner_coefficient_updates", psets},
                         {"preconditioner_setups", pfmg_->setups()},
                         {"preconditioner_jacobi_setups", pfmg_->jacobi_setups()},
                         {"preconditioner_solves", pfmg_->solves()},
                         {"jacobian_times_vector", theta_block_->products()},
                         {"preconditioner_setup_us", us(pfmg_->setup_seconds())},
                         {"preconditioner_solve_us", us(pfmg_->solve_seconds())}});
      return c;
    }
    if (jacobian_) ARKStepGetNumJacEvals(mem_, &jac);
    c.insert(c.end(),
             {{"jacobian_evaluations", jac},
              {"jacobian_colours", jacobian_ ? jacobian_->colours() : 0, false},
              {"jacobian_nonzeros", jacobian_ ? static_cast<long>(jacobian_->nonzeros()) : 0, false},
              {"linear_solver_setups", setups},
              {"lu_nonzeros", lu_nonzeros(), false}});
    return c;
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

  // dy = F(t, y) (the part asked for) into ARKODE's vector ydot; false if y is not
  // admissible on some rank (every rank returns the same, as ARKODE's decisions must agree).
  bool evaluate(double t, N_Vector y, N_Vector ydot, Which which) {
    const double* state = y_->state_of(y);
    if (!admissible(*rhs_, state)) return false;
    y_->evaluate(*rhs_, t, state, ydot, which);
    return true;
  }

  void create(RightHandSide& rhs, double tau, const std::vector<double>& y) {
    const bool implicit = rhs.has_implicit();
    const bool krylov = implicit && opts_.implicit_solver == "gmres_pfmg";
    if (implicit && !krylov) jacobian_ = std::make_unique<ImplicitJacobian>(rhs);
    mem_ = ARKStepCreate(fe, implicit ? fi : nullptr, tau, y_->get(), ctx_);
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
    constraints_ = N_VClone(y_->get());
    N_VConst(0.0, constraints_);
    double* c = N_VGetArrayPointer(constraints_);
    std::fill(c + L.nu(), c + L.nu() + L.n, 2.0);  // 2: > 0 (ARKODE's convention)
    std::fill(c + L.theta(), c + L.theta() + L.n, 2.0);
    check(ARKStepSetConstraints(mem_, constraints_), "ARKStepSetConstraints");
    if (krylov) {
      // Matrix-free GMRES on the Theta rows (ThetaBlockSolver), preconditioned from the left
      // by PFMG; ARKODE rebuilds the preconditioner when its Newton iteration asks (psetup
      // with jok false: every 20 steps by default, after a convergence failure, or when
      // gamma has changed by more than 20%).
      check_implicit_moves_theta_alone(rhs, tau, y);
      const Decomposition* dec = rhs.decomposition();
      pfmg_ = std::make_unique<PfmgPreconditioner>(dec ? dec->comm() : MPI_COMM_SELF, rhs.grid(),
                                                   rhs.owned_global());
      theta_block_ = std::make_unique<ThetaBlockSolver>(ctx_, rhs, *pfmg_, [this] {
        NewtonPoint p;
        N_Vector zpred = nullptr, z = nullptr, fz = nullptr, sdata = nullptr;
        void* user = nullptr;
        ARKStepGetNonlinearSystemData(mem_, &p.t, &zpred, &z, &fz, &p.gamma, &sdata, &user);
        p.z = N_VGetArrayPointer(z), p.fz = N_VGetArrayPointer(fz);
        return p;
      });
      check(ARKStepSetLinearSolver(mem_, theta_block_->handle(), nullptr),
            "ARKStepSetLinearSolver");
      check(ARKStepSetPreconditioner(mem_, psetup, nullptr), "ARKStepSetPreconditioner");
    } else if (implicit) {
      matrix_ = SUNSparseMatrix(static_cast<sunindextype>(n_), static_cast<sunindextype>(n_),
                                static_cast<sunindextype>(jacobian_->nonzeros()), CSC_MAT, ctx_);
      solver_ = SUNLinSol_KLU(y_->get(), matrix_, ctx_);
      if (!matrix_ || !solver_) throw std::runtime_error("SUNDIALS sparse matrix or KLU failed");
      sun_klu_common* klu = SUNLinSol_KLUGetCommon(solver_);
      klu->ordering = 3;  // the user ordering
      klu->user_order = nested_dissection;
      check(ARKStepSetLinearSolver(mem_, solver_, matrix_), "ARKStepSetLinearSolver");
      check(ARKStepSetJacFn(mem_, jac), "ARKStepSetJacFn");
    }
  }

  // The Theta-block solve holds only if F_I is zero on every row but Theta's: true of
  // heat conduction, the one effect gmres_pfmg takes (schema_hydro.cpp); checked here on
  // the initial state so that a new implicit effect cannot be solved wrongly in silence.
  static void check_implicit_moves_theta_alone(RightHandSide& rhs, double tau,
                                               const std::vector<double>& y) {
    const StateLayout& L = rhs.layout();
    std::vector<double> f(y.size());
    rhs.evaluate(tau, y.data(), f.data(), Which::kImplicit);
    for (std::size_t i = 0; i < f.size(); ++i)
      if (f[i] != 0.0 && (i < L.theta() || i >= L.theta() + L.n))
        throw std::logic_error(
            "arkode_imex gmres_pfmg: the implicit part moves more than Theta, which its "
            "Theta-block solve assumes");
  }

  static int fe(sunrealtype t, N_Vector y, N_Vector ydot, void* ud) {
    auto* self = static_cast<ArkodeImex*>(ud);
    if (self->evaluate(t, y, ydot, Which::kExplicit)) return 0;
    self->inadmissible_explicit_ = true;
    return 1;
  }
  static int fi(sunrealtype t, N_Vector y, N_Vector ydot, void* ud) {
    auto* self = static_cast<ArkodeImex*>(ud);
    return self->evaluate(t, y, ydot, Which::kImplicit) ? 0 : 1;  // 1: Newton retries smaller
  }
  static int psetup(sunrealtype t, N_Vector y, N_Vector, sunbooleantype jok,
                    sunbooleantype* jcur, sunrealtype gamma, void* ud) {
    auto* self = static_cast<ArkodeImex*>(ud);
    RightHandSide& rhs = *self->rhs_;
    if (!jok || !self->frozen_) {  // new coefficients (a collective call)
      const double* state = self->y_->state_of(y);
      self->kappa_ = rhs.derived_at(t, state, kTransport).kappa;  // on the block
      self->nu_.assign(state + rhs.layout().nu(), state + rhs.layout().nu() + rhs.layout().n);
      self->frozen_ = true;
      *jcur = SUNTRUE;
    } else {
      *jcur = SUNFALSE;
    }
    self->pfmg_->setup(self->nu_.data(), self->kappa_, rhs.neighbours(), rhs.block(), rhs.owned(),
                       gamma);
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
  std::unique_ptr<ArkodeStateVector> y_;
  N_Vector constraints_ = nullptr;
  SUNMatrix matrix_ = nullptr;
  SUNLinearSolver solver_ = nullptr;
  void* mem_ = nullptr;
  RightHandSide* rhs_ = nullptr;
  std::unique_ptr<ImplicitJacobian> jacobian_;
  std::unique_ptr<PfmgPreconditioner> pfmg_;  // the Krylov path's
  std::unique_ptr<ThetaBlockSolver> theta_block_;
  std::vector<double> nu_, kappa_;  // its frozen coefficients
  bool frozen_ = false;
  double tau_ = 0.0;
  bool inadmissible_explicit_ = false;
};

}  // namespace

std::unique_ptr<TimeStepper> make_arkode_imex(const StepperOptions& o, std::size_t n) {
  return std::make_unique<ArkodeImex>(o, n);
}

}  // namespace viscogas::hydro
