// arkode_imex: ARKODE ARKStep with the hydro right-hand side split by each effect's part
// (RightHandSide::part: the effect's own Part, or as hydro.implicit chooses)
// (time_steppers.hpp has the method; implicit_jacobian.hpp the Newton matrix).
#include <arkode/arkode_arkstep.h>
#include <cholmod.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <HYPRE_struct_ls.h>
#include <mpi.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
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

// The preconditioner of the Krylov path (hydro.implicit_solver = "gmres_pfmg"): the Newton
// matrix M = I - gamma J of heat conduction (heat_conduction.cpp),
//   (M z)_Theta = z_Theta - gamma (4 / nu) div(kappa^ grad z_Theta),  kappa^ on a face the
//   mean of its two cells,
// with nu and kappa^ frozen at the setup's state, and the identity on the other unknowns
// (nu, p: nothing implicit acts on them). Multiplied by nu/4 it is the symmetric positive
// definite 5-point operator A = nu/4 - gamma div(kappa^ grad) on the periodic grid, which
// hypre's PFMG (structured multigrid, one V-cycle from a zero guess) approximately inverts:
// z_Theta = A^-1 (nu/4) r_Theta. GMRES corrects what the frozen coefficients and the
// one cycle miss (J v itself is ARKODE's difference quotient of F_I).
// GMRES's Krylov dimension (no restarts): PFMG leaves 1-2 iterations per Newton iteration
// on prl2004-hd; SPGMR's work per solve grows with it (5 against 30: 2.5 s against 3.2 s to
// C = 100 at 50^2), so it is small.
constexpr int kKrylovDimension = 10;

class PfmgPreconditioner {
 public:
  explicit PfmgPreconditioner(const Grid& g) : g_(g) {
    int initialised = 0;
    MPI_Initialized(&initialised);
    if (!initialised) {  // hypre speaks MPI even on one process
      MPI_Init(nullptr, nullptr);
      std::atexit([] {
        int done = 0;
        MPI_Finalized(&done);
        if (!done) MPI_Finalize();
      });
    }
    lower_[0] = lower_[1] = 0;
    upper_[0] = g.nx - 1, upper_[1] = g.ny - 1;
    HYPRE_StructGridCreate(MPI_COMM_SELF, 2, &grid_);
    HYPRE_StructGridSetExtents(grid_, lower_, upper_);
    HYPRE_Int periodic[2] = {g.nx, g.ny};
    HYPRE_StructGridSetPeriodic(grid_, periodic);
    HYPRE_StructGridAssemble(grid_);
    HYPRE_StructStencilCreate(2, 5, &stencil_);
    HYPRE_Int offsets[5][2] = {{0, 0}, {-1, 0}, {1, 0}, {0, -1}, {0, 1}};
    for (HYPRE_Int e = 0; e < 5; ++e) HYPRE_StructStencilSetElement(stencil_, e, offsets[e]);
    HYPRE_StructMatrixCreate(MPI_COMM_SELF, grid_, stencil_, &a_);
    HYPRE_StructMatrixInitialize(a_);
    for (auto* v : {&b_, &x_}) {
      HYPRE_StructVectorCreate(MPI_COMM_SELF, grid_, v);
      HYPRE_StructVectorInitialize(*v);
    }
    values_.resize(5 * g.cells());
    weight_.resize(g.cells());
  }
  ~PfmgPreconditioner() {
    if (pfmg_) HYPRE_StructPFMGDestroy(pfmg_);
    HYPRE_StructVectorDestroy(b_);
    HYPRE_StructVectorDestroy(x_);
    HYPRE_StructMatrixDestroy(a_);
    HYPRE_StructStencilDestroy(stencil_);
    HYPRE_StructGridDestroy(grid_);
  }
  PfmgPreconditioner(const PfmgPreconditioner&) = delete;
  PfmgPreconditioner& operator=(const PfmgPreconditioner&) = delete;

  // A from nu and kappa^ (cells) and gamma; PFMG's hierarchy built anew.
  void setup(const Neighbours& nb, const double* nu, const std::vector<double>& kappa,
             double gamma) {
    const double ax = gamma / (g_.hx * g_.hx), ay = gamma / (g_.hy * g_.hy);
    for (std::size_t k = 0; k < g_.cells(); ++k) {
      const double w = 0.5 * ax * (kappa[k] + kappa[nb.w[k]]), e = 0.5 * ax * (kappa[k] + kappa[nb.e[k]]);
      const double s = 0.5 * ay * (kappa[k] + kappa[nb.s[k]]), n = 0.5 * ay * (kappa[k] + kappa[nb.n[k]]);
      weight_[k] = 0.25 * nu[k];
      double* v = values_.data() + 5 * k;
      v[0] = weight_[k] + w + e + s + n;
      v[1] = -w, v[2] = -e, v[3] = -s, v[4] = -n;
    }
    HYPRE_Int entries[5] = {0, 1, 2, 3, 4};
    HYPRE_StructMatrixSetBoxValues(a_, lower_, upper_, 5, entries, values_.data());
    HYPRE_StructMatrixAssemble(a_);
    if (pfmg_) HYPRE_StructPFMGDestroy(pfmg_);
    HYPRE_StructPFMGCreate(MPI_COMM_SELF, &pfmg_);
    HYPRE_StructPFMGSetMaxIter(pfmg_, 1);
    HYPRE_StructPFMGSetTol(pfmg_, 0.0);
    HYPRE_StructPFMGSetZeroGuess(pfmg_);
    HYPRE_StructPFMGSetRelaxType(pfmg_, 2);  // red-black Gauss-Seidel
    HYPRE_StructPFMGSetNumPreRelax(pfmg_, 1);
    HYPRE_StructPFMGSetNumPostRelax(pfmg_, 1);
    HYPRE_StructPFMGSetup(pfmg_, a_, b_, x_);
    ++setups_;
  }
  // z_Theta = A^-1 (nu/4) r_Theta.
  void solve(const double* r, double* z) {
    const auto n = g_.cells();
    scratch_.resize(n);
    for (std::size_t k = 0; k < n; ++k) scratch_[k] = weight_[k] * r[k];
    HYPRE_StructVectorSetBoxValues(b_, lower_, upper_, scratch_.data());
    HYPRE_StructVectorAssemble(b_);
    HYPRE_StructVectorSetConstantValues(x_, 0.0);
    HYPRE_StructVectorAssemble(x_);
    HYPRE_StructPFMGSolve(pfmg_, a_, b_, x_);
    HYPRE_ClearAllErrors();  // one cycle, tolerance 0: "not converged" is expected
    HYPRE_StructVectorGetBoxValues(x_, lower_, upper_, z);
  }
  long setups() const { return setups_; }

 private:
  Grid g_;
  HYPRE_Int lower_[2], upper_[2];
  HYPRE_StructGrid grid_ = nullptr;
  HYPRE_StructStencil stencil_ = nullptr;
  HYPRE_StructMatrix a_ = nullptr;
  HYPRE_StructVector b_ = nullptr, x_ = nullptr;
  HYPRE_StructSolver pfmg_ = nullptr;
  std::vector<double> values_, weight_, scratch_;
  long setups_ = 0;
};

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
    std::vector<StepperCounter> c = {{"explicit_evaluations", nfe},
                                     {"implicit_evaluations", nfi},
                                     {"newton_iterations", newton},
                                     {"newton_convergence_failures", conv_fails},
                                     {"constraint_failures", constraint}};
    if (jacobian_ || pfmg_) ARKStepGetNumLinSolvSetups(mem_, &setups);
    if (pfmg_) {  // the Krylov path
      long lin = 0, lin_fails = 0, psets = 0, psolves = 0, jtv = 0;
      ARKStepGetNumLinIters(mem_, &lin);
      ARKStepGetNumLinConvFails(mem_, &lin_fails);
      ARKStepGetNumPrecEvals(mem_, &psets);
      ARKStepGetNumPrecSolves(mem_, &psolves);
      ARKStepGetNumJtimesEvals(mem_, &jtv);
      c.insert(c.end(), {{"linear_solver_setups", setups},
                         {"linear_iterations", lin},
                         {"linear_convergence_failures", lin_fails},
                         {"preconditioner_coefficient_updates", psets},
                         {"preconditioner_setups", pfmg_->setups()},
                         {"preconditioner_solves", psolves},
                         {"jacobian_times_vector", jtv},
                         {"preconditioner_setup_us", static_cast<long>(1e6 * setup_seconds_)},
                         {"preconditioner_solve_us", static_cast<long>(1e6 * solve_seconds_)}});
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
    if (implicit && opts_.implicit_solver == "gmres_pfmg") {
      // Matrix-free GMRES (J v by ARKODE's difference quotient of F_I), preconditioned from
      // the left by PFMG; ARKODE rebuilds the preconditioner when its Newton iteration asks
      // (psetup with jok false: every 20 steps by default, after a convergence failure, or
      // when gamma has changed by more than 20%).
      jacobian_.reset();
      pfmg_ = std::make_unique<PfmgPreconditioner>(rhs.grid());
      solver_ = SUNLinSol_SPGMR(y_, SUN_PREC_LEFT, kKrylovDimension, ctx_);
      if (!solver_) throw std::runtime_error("SUNLinSol_SPGMR failed");
      check(ARKStepSetLinearSolver(mem_, solver_, nullptr), "ARKStepSetLinearSolver");
      check(ARKStepSetPreconditioner(mem_, psetup, psolve), "ARKStepSetPreconditioner");
    } else if (implicit) {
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
  static int psetup(sunrealtype t, N_Vector y, N_Vector, sunbooleantype jok,
                    sunbooleantype* jcur, sunrealtype gamma, void* ud) {
    auto* self = static_cast<ArkodeImex*>(ud);
    const auto start = std::chrono::steady_clock::now();
    const double* yd = N_VGetArrayPointer(y);
    if (!jok || !self->frozen_) {  // new coefficients
      const Derived& d = self->rhs_->derived_at(t, yd, kTransport);
      self->kappa_ = d.kappa;
      self->nu_.assign(yd + self->rhs_->layout().nu(),
                       yd + self->rhs_->layout().nu() + self->rhs_->layout().n);
      self->frozen_ = true;
      *jcur = SUNTRUE;
    } else {
      *jcur = SUNFALSE;
    }
    self->pfmg_->setup(self->rhs_->neighbours(), self->nu_.data(), self->kappa_, gamma);
    self->setup_seconds_ +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return 0;
  }
  static int psolve(sunrealtype, N_Vector, N_Vector, N_Vector r, N_Vector z, sunrealtype,
                    sunrealtype, int, void* ud) {
    auto* self = static_cast<ArkodeImex*>(ud);
    const auto start = std::chrono::steady_clock::now();
    const StateLayout& L = self->rhs_->layout();
    const double* rd = N_VGetArrayPointer(r);
    double* zd = N_VGetArrayPointer(z);
    std::copy(rd, rd + self->n_, zd);  // the identity on nu, p and the clock
    self->pfmg_->solve(rd + L.theta(), zd + L.theta());
    self->solve_seconds_ +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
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
  std::unique_ptr<PfmgPreconditioner> pfmg_;  // the Krylov path's
  std::vector<double> nu_, kappa_;             // its frozen coefficients
  bool frozen_ = false;
  double setup_seconds_ = 0.0, solve_seconds_ = 0.0;
  double tau_ = 0.0;
  bool inadmissible_explicit_ = false;
};

}  // namespace

std::unique_ptr<TimeStepper> make_arkode_imex(const StepperOptions& o, std::size_t n) {
  return std::make_unique<ArkodeImex>(o, n);
}

}  // namespace viscogas::hydro
