// The Krylov path of arkode_imex: PFMG and the Theta-block GMRES (krylov.hpp has the maths).
#include <mpi.h>
#include <nvector/nvector_parallel.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_spgmr.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <viscogas/hydro/decomposition.hpp>
#include <viscogas/hydro/krylov.hpp>
#include <viscogas/hydro/rhs.hpp>

namespace viscogas::hydro {
namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// GMRES's Krylov dimension (no restarts): PFMG leaves 1-2 iterations per Newton iteration on
// prl2004-hd; SPGMR's work per solve grows with it (5 against 30: 2.5 s against 3.2 s to
// C = 100 at 50^2, GMRES on the whole vector), so it is small.
constexpr int kKrylovDimension = 10;

// Difference-quotient attempts: an increment that leaves nu or Theta non-positive is cut by 4,
// twice at most, as ARKODE's own J v does (arkLsDQJtimes).
constexpr int kIncrementAttempts = 3;

// PFMG's relaxations (HYPRE_StructPFMGSetRelaxType).
constexpr int kWeightedJacobi = 1, kRedBlackGaussSeidel = 2;

}  // namespace

bool admissible(const RightHandSide& rhs, const double* y) {
  const StateLayout& L = rhs.layout();
  double ok = 1.0;
  for (std::size_t k = 0; k < L.n && ok == 1.0; ++k)
    if (!(y[L.nu() + k] > 0.0) || !(y[L.theta() + k] > 0.0)) ok = 0.0;
  rhs.min({&ok, 1});
  return ok == 1.0;
}

PfmgPreconditioner::PfmgPreconditioner(MPI_Comm comm, const Grid& global, OwnedCells owned)
    : comm_(comm), g_(global), cells_(owned.count()) {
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
  lower_[0] = owned.i0, lower_[1] = owned.j0;
  upper_[0] = owned.i1 - 1, upper_[1] = owned.j1 - 1;
  HYPRE_StructGridCreate(comm_, 2, &grid_);
  HYPRE_StructGridSetExtents(grid_, lower_, upper_);
  HYPRE_Int periodic[2] = {global.nx, global.ny};
  HYPRE_StructGridSetPeriodic(grid_, periodic);
  HYPRE_StructGridAssemble(grid_);
  HYPRE_StructStencilCreate(2, 5, &stencil_);
  HYPRE_Int offsets[5][2] = {{0, 0}, {-1, 0}, {1, 0}, {0, -1}, {0, 1}};
  for (HYPRE_Int e = 0; e < 5; ++e) HYPRE_StructStencilSetElement(stencil_, e, offsets[e]);
  HYPRE_StructMatrixCreate(comm_, grid_, stencil_, &a_);
  HYPRE_StructMatrixInitialize(a_);
  for (auto* v : {&b_, &x_}) {
    HYPRE_StructVectorCreate(comm_, grid_, v);
    HYPRE_StructVectorInitialize(*v);
  }
  values_.resize(5 * cells_);
  weight_.resize(cells_);
}

PfmgPreconditioner::~PfmgPreconditioner() {
  if (pfmg_) HYPRE_StructPFMGDestroy(pfmg_);
  HYPRE_StructVectorDestroy(b_);
  HYPRE_StructVectorDestroy(x_);
  HYPRE_StructMatrixDestroy(a_);
  HYPRE_StructStencilDestroy(stencil_);
  HYPRE_StructGridDestroy(grid_);
}

void PfmgPreconditioner::setup(const double* nu, const std::vector<double>& kappa,
                               const Neighbours& nb, const Grid& block, OwnedCells owned,
                               double gamma) {
  const auto start = std::chrono::steady_clock::now();
  const double ax = gamma / (g_.hx * g_.hx), ay = gamma / (g_.hy * g_.hy);
  std::size_t k = 0;  // owned cells, compact: i fastest, as hypre's box values
  for (int j = owned.j0; j < owned.j1; ++j)
    for (int i = owned.i0; i < owned.i1; ++i, ++k) {
      const std::size_t c = static_cast<std::size_t>(j) * block.nx + i;  // on the block
      const double w = 0.5 * ax * (kappa[c] + kappa[nb.w[c]]),
                   e = 0.5 * ax * (kappa[c] + kappa[nb.e[c]]);
      const double s = 0.5 * ay * (kappa[c] + kappa[nb.s[c]]),
                   n = 0.5 * ay * (kappa[c] + kappa[nb.n[c]]);
      weight_[k] = 0.25 * nu[k];
      double* v = values_.data() + 5 * k;
      v[0] = weight_[k] + w + e + s + n;
      v[1] = -w, v[2] = -e, v[3] = -s, v[4] = -n;
    }
  HYPRE_Int entries[5] = {0, 1, 2, 3, 4};
  HYPRE_StructMatrixSetBoxValues(a_, lower_, upper_, 5, entries, values_.data());
  HYPRE_StructMatrixAssemble(a_);
  build(kRedBlackGaussSeidel);
  if (!repeatable()) {
    build(kWeightedJacobi);
    ++jacobi_setups_;
  }
  ++setups_;
  setup_seconds_ += seconds_since(start);
}

void PfmgPreconditioner::build(int relaxation) {
  if (pfmg_) HYPRE_StructPFMGDestroy(pfmg_);
  HYPRE_StructPFMGCreate(comm_, &pfmg_);
  HYPRE_StructPFMGSetMaxIter(pfmg_, 1);
  HYPRE_StructPFMGSetTol(pfmg_, 0.0);
  HYPRE_StructPFMGSetZeroGuess(pfmg_);
  HYPRE_StructPFMGSetRelaxType(pfmg_, relaxation);
  HYPRE_StructPFMGSetNumPreRelax(pfmg_, 1);
  HYPRE_StructPFMGSetNumPostRelax(pfmg_, 1);
  HYPRE_StructPFMGSetup(pfmg_, a_, b_, x_);
}

bool PfmgPreconditioner::repeatable() {
  std::vector<double> r(cells_), first(cells_), second(cells_);
  for (std::size_t k = 0; k < cells_; ++k) r[k] = std::cos(0.7 * static_cast<double>(k)) + 0.3;
  cycle(r.data(), first.data());
  cycle(r.data(), second.data());
  int same = first == second ? 1 : 0;  // on every rank, or every rank rebuilds
  MPI_Allreduce(MPI_IN_PLACE, &same, 1, MPI_INT, MPI_MIN, comm_);
  return same == 1;
}

void PfmgPreconditioner::solve(const double* r, double* z) {
  const auto start = std::chrono::steady_clock::now();
  cycle(r, z);
  ++solves_;
  solve_seconds_ += seconds_since(start);
}

void PfmgPreconditioner::cycle(const double* r, double* z) {
  scratch_.resize(cells_);
  for (std::size_t k = 0; k < cells_; ++k) scratch_[k] = weight_[k] * r[k];
  HYPRE_StructVectorSetBoxValues(b_, lower_, upper_, scratch_.data());
  HYPRE_StructVectorAssemble(b_);
  HYPRE_StructVectorSetConstantValues(x_, 0.0);
  HYPRE_StructVectorAssemble(x_);
  HYPRE_StructPFMGSetZeroGuess(pfmg_);  // x_ is zero: the first relaxation can skip it
  HYPRE_StructPFMGSolve(pfmg_, a_, b_, x_);
  HYPRE_ClearAllErrors();  // one cycle, tolerance 0: "not converged" is expected
  HYPRE_StructVectorGetBoxValues(x_, lower_, upper_, z);
}

namespace {
ThetaBlockSolver* self_of(SUNLinearSolver s) {
  return static_cast<ThetaBlockSolver*>(s->content);
}
}  // namespace

ThetaBlockSolver::ThetaBlockSolver(SUNContext ctx, RightHandSide& rhs, PfmgPreconditioner& pfmg,
                                   std::function<NewtonPoint()> at)
    : rhs_(&rhs),
      pfmg_(pfmg),
      at_(std::move(at)),
      layout_(rhs.layout()),
      work_(layout_.size()),
      fi_(layout_.size()) {
  const Decomposition* dec = rhs.decomposition();
  local_ = layout_.size() - (dec && dec->rank() != 0 ? 1 : 0);
  global_ = static_cast<double>(StateLayout(rhs.grid()).size());
  for (auto* v : {&x_, &b_, &s1_, &s2_}) *v = view(ctx, false);
  scratch_ = view(ctx, true);
  inner_ = SUNLinSol_SPGMR(scratch_, SUN_PREC_LEFT, kKrylovDimension, ctx);
  ls_ = SUNLinSolNewEmpty(ctx);
  if (!x_ || !b_ || !s1_ || !s2_ || !scratch_ || !inner_ || !ls_)
    throw std::runtime_error("SUNDIALS: the Theta-block GMRES could not be created");
  SUNLinSolSetATimes(inner_, this, times);
  SUNLinSolSetPreconditioner(inner_, this, nullptr, precondition);
  ls_->content = this;
  ls_->ops->gettype = [](SUNLinearSolver) { return SUNLINEARSOLVER_ITERATIVE; };
  ls_->ops->getid = [](SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; };
  ls_->ops->setatimes = [](SUNLinearSolver, void*, SUNATimesFn) { return 0; };  // not used
  ls_->ops->setpreconditioner = [](SUNLinearSolver s, void* data, SUNPSetupFn setup, SUNPSolveFn) {
    self_of(s)->arkode_setup_ = setup, self_of(s)->arkode_setup_data_ = data;
    return 0;
  };
  ls_->ops->setscalingvectors = [](SUNLinearSolver s, N_Vector s1, N_Vector s2) {
    self_of(s)->rwt_ = s1, self_of(s)->ewt_ = s2;
    return 0;
  };
  ls_->ops->setzeroguess = [](SUNLinearSolver s, sunbooleantype on) {
    return SUNLinSolSetZeroGuess(self_of(s)->inner_, on);
  };
  ls_->ops->initialize = [](SUNLinearSolver s) { return SUNLinSolInitialize(self_of(s)->inner_); };
  ls_->ops->setup = [](SUNLinearSolver s, SUNMatrix) {
    // ARKODE's preconditioner setup (arkLsPSetup, which calls arkode_imex's psetup with
    // ARKODE's jok and gamma): 0, > 0 recoverable, < 0 not.
    ThetaBlockSolver* self = self_of(s);
    if (!self->arkode_setup_) return 0;
    const int flag = self->arkode_setup_(self->arkode_setup_data_);
    return flag == 0 ? 0 : flag > 0 ? SUNLS_PSET_FAIL_REC : SUNLS_PSET_FAIL_UNREC;
  };
  ls_->ops->solve = [](SUNLinearSolver s, SUNMatrix, N_Vector x, N_Vector b, sunrealtype tol) {
    return self_of(s)->solve(x, b, tol);
  };
  ls_->ops->numiters = [](SUNLinearSolver s) { return SUNLinSolNumIters(self_of(s)->inner_); };
  ls_->ops->resnorm = [](SUNLinearSolver s) { return SUNLinSolResNorm(self_of(s)->inner_); };
  ls_->ops->lastflag = [](SUNLinearSolver s) { return SUNLinSolLastFlag(self_of(s)->inner_); };
}

N_Vector ThetaBlockSolver::view(SUNContext ctx, bool own) const {
  const auto n = static_cast<sunindextype>(layout_.n);
  const Decomposition* dec = rhs_->decomposition();
  if (!dec) return own ? N_VNew_Serial(n, ctx) : N_VMake_Serial(n, nullptr, ctx);
  const auto all = static_cast<sunindextype>(rhs_->grid().cells());
  return own ? N_VNew_Parallel(dec->comm(), n, all, ctx)
             : N_VMake_Parallel(dec->comm(), n, all, nullptr, ctx);
}

ThetaBlockSolver::~ThetaBlockSolver() {
  if (ls_) SUNLinSolFreeEmpty(ls_);
  if (inner_) SUNLinSolFree(inner_);
  for (N_Vector v : {x_, b_, s1_, s2_, scratch_})
    if (v) N_VDestroy(v);
}

int ThetaBlockSolver::solve(N_Vector x, N_Vector b, double tol) {
  if (!rwt_ || !ewt_) return SUNLS_ILL_INPUT;  // ARKODE sets them before each solve
  point_ = at_();
  const std::size_t T = layout_.theta(), n = layout_.n, all = local_;
  const auto other = [&](std::size_t i) { return i < T || i >= T + n; };
  double* xd = N_VGetArrayPointer(x);
  double* bd = N_VGetArrayPointer(b);
  double* ewt = N_VGetArrayPointer(ewt_);
  std::copy(bd, bd + all, xd);  // x_o = b_o; x_T is GMRES's below
  // b_T += gamma J_To b_o: a forward difference along b_o, Theta held. b_o is the predictor's
  // error in nu on a stage's first Newton iteration, and zero after it.
  double sum = 0.0;
  for (std::size_t i = 0; i < all; ++i)
    if (other(i)) sum += (bd[i] * ewt[i]) * (bd[i] * ewt[i]);
  rhs_->sum({&sum, 1});
  work_.back() = 0.0;  // the clock (unread by F_I), where ARKODE's vector has none
  if (sum > 0.0) {
    double sigma = 1.0 / std::sqrt(sum / global_);
    for (int attempt = 1;; ++attempt, sigma *= 0.25) {
      for (std::size_t i = 0; i < all; ++i)
        work_[i] = other(i) ? point_.z[i] + sigma * bd[i] : point_.z[i];
      if (admissible(*rhs_, work_.data())) break;
      if (attempt == kIncrementAttempts) return SUNLS_ATIMES_FAIL_REC;
    }
    rhs_->evaluate(point_.t, work_.data(), fi_.data(), Which::kImplicit);
    ++products_;
    for (std::size_t k = T; k < T + n; ++k) bd[k] += point_.gamma * (fi_[k] - point_.fz[k]) / sigma;
  }
  // GMRES on the Theta rows, with ARKODE's weights restricted to them.
  N_VSetArrayPointer(xd + T, x_);
  N_VSetArrayPointer(bd + T, b_);
  N_VSetArrayPointer(N_VGetArrayPointer(rwt_) + T, s1_);
  N_VSetArrayPointer(ewt + T, s2_);
  SUNLinSolSetScalingVectors(inner_, s1_, s2_);
  std::copy(point_.z, point_.z + all, work_.begin());  // times() moves only its Theta rows
  return SUNLinSolSolve(inner_, nullptr, x_, b_, tol);
}

// Mv = v - gamma J_TT v on the Theta rows, J_TT v a forward difference of F_I at z.
int ThetaBlockSolver::times(void* data, N_Vector v, N_Vector mv) {
  auto* self = static_cast<ThetaBlockSolver*>(data);
  const NewtonPoint& p = self->point_;
  const std::size_t T = self->layout_.theta(), n = self->layout_.n;
  const double* vd = N_VGetArrayPointer(v);
  double* out = N_VGetArrayPointer(mv);
  const double norm = N_VWrmsNorm(v, self->s2_);
  if (!(norm > 0.0)) {
    std::copy(vd, vd + n, out);
    return 0;
  }
  double sigma = 1.0 / norm;
  for (int attempt = 1;; ++attempt, sigma *= 0.25) {
    for (std::size_t k = 0; k < n; ++k) self->work_[T + k] = p.z[T + k] + sigma * vd[k];
    if (admissible(*self->rhs_, self->work_.data())) break;
    if (attempt == kIncrementAttempts) return 1;  // recoverable: Newton retries a smaller step
  }
  self->rhs_->evaluate(p.t, self->work_.data(), self->fi_.data(), Which::kImplicit);
  ++self->products_;
  for (std::size_t k = 0; k < n; ++k)
    out[k] = vd[k] - p.gamma * (self->fi_[T + k] - p.fz[T + k]) / sigma;
  return 0;
}

int ThetaBlockSolver::precondition(void* data, N_Vector r, N_Vector z, double, int) {
  static_cast<ThetaBlockSolver*>(data)->pfmg_.solve(N_VGetArrayPointer(r), N_VGetArrayPointer(z));
  return 0;
}

}  // namespace viscogas::hydro
