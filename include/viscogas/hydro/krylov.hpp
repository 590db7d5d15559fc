#pragma once
// The Krylov path of arkode_imex (hydro.implicit_solver = "gmres_pfmg", heat conduction alone
// implicit): the Newton systems (I - gamma J) x = b solved by GMRES on the Theta rows,
// preconditioned by hypre's PFMG. arkode_imex.cpp hands them to ARKODE; the tests drive them
// directly.
#include <HYPRE_struct_ls.h>
#include <mpi.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_nvector.h>

#include <functional>
#include <vector>
#include <viscogas/hydro/grid.hpp>

namespace viscogas::hydro {

class RightHandSide;

// nu > 0 and Theta > 0 in every cell of the state y (rhs's layout) on every rank: the states
// the right-hand side is defined for. Collective with a decomposition, so that every rank
// takes the same decision.
bool admissible(const RightHandSide& rhs, const double* y);

// The preconditioner: the Newton matrix M = I - gamma J of heat conduction
// (effects/heat_conduction.cpp),
//   (M z)_Theta = z_Theta - gamma (4 / nu) div(kappa^ grad z_Theta),  kappa^ on a face the
//   mean of its two cells,
// with nu and kappa^ frozen at the setup's state. Multiplied by nu/4 it is the symmetric
// positive definite 5-point operator A = nu/4 - gamma div(kappa^ grad) on the periodic grid,
// which PFMG (structured multigrid, one V-cycle from a zero guess) approximately inverts:
// z_Theta = A^-1 (nu/4) r_Theta. GMRES corrects what the frozen coefficients and the one
// cycle miss. hypre's struct grid is the whole periodic grid, each rank owning its block of
// the domain decomposition (decomposition.hpp; serial: one rank owns it all).
// Relaxation: red-black Gauss-Seidel, one sweep each way. On some periodic grids hypre 2.26's
// red-black relaxation keeps state from one cycle to the next (measured: 16 x 12, 32 x 24 and
// 40 x 30; not on square grids, 24 x 16 or 100 x 50): two cycles of one vector differ, so the
// preconditioner is no fixed linear operator, and GMRES's residual estimate loses touch with
// the true residual (on 40 x 30 it reported 1e-9 with the true one at 60 times the
// right-hand side). So each setup applies two cycles to one vector; if they differ PFMG is
// rebuilt with weighted Jacobi relaxation, repeatable on every grid tried (and at 50^2 14%
// slower on prl2004-hd, 2 812 GMRES iterations instead of 1 803).
class PfmgPreconditioner {
 public:
  // `owned`: this rank's cells of the global grid, in global indices.
  PfmgPreconditioner(MPI_Comm comm, const Grid& global, OwnedCells owned);
  ~PfmgPreconditioner();
  PfmgPreconditioner(const PfmgPreconditioner&) = delete;
  PfmgPreconditioner& operator=(const PfmgPreconditioner&) = delete;

  // A from nu (owned cells, compact), kappa^ on the padded block the effects see (with its
  // neighbour tables and where the owned cells lie in it) and gamma; PFMG's hierarchy built
  // anew. Collective.
  void setup(const double* nu, const std::vector<double>& kappa, const Neighbours& nb,
             const Grid& block, OwnedCells owned_in_block, double gamma);
  // z_Theta = A^-1 (nu/4) r_Theta on the owned cells, by one V-cycle. Collective.
  void solve(const double* r, double* z);

  long setups() const { return setups_; }
  // Setups whose red-black cycles did not repeat, so weighted Jacobi relaxes.
  long jacobi_setups() const { return jacobi_setups_; }
  long solves() const { return solves_; }
  double setup_seconds() const { return setup_seconds_; }
  double solve_seconds() const { return solve_seconds_; }

 private:
  void build(int relaxation);              // PFMG's hierarchy for a_
  bool repeatable();                       // two cycles of one vector agree to the bit
  void cycle(const double* r, double* z);  // the V-cycle itself

  MPI_Comm comm_;
  Grid g_;
  std::size_t cells_;  // owned
  HYPRE_Int lower_[2], upper_[2];
  HYPRE_StructGrid grid_ = nullptr;
  HYPRE_StructStencil stencil_ = nullptr;
  HYPRE_StructMatrix a_ = nullptr;
  HYPRE_StructVector b_ = nullptr, x_ = nullptr;
  HYPRE_StructSolver pfmg_ = nullptr;
  std::vector<double> values_, weight_, scratch_;
  long setups_ = 0, jacobi_setups_ = 0, solves_ = 0;
  double setup_seconds_ = 0.0, solve_seconds_ = 0.0;
};

// The state the Newton matrix is taken at: time, the Newton iterate z, F_I(z), and gamma
// (ARKODE's current ones, from ARKStepGetNonlinearSystemData).
struct NewtonPoint {
  double t = 0.0;
  const double* z = nullptr;
  const double* fz = nullptr;
  double gamma = 0.0;
};

// The linear solver, a SUNLinearSolver, on ARKODE's vector: serial, or with a decomposition
// parallel over the ranks' owned cells with the clock on rank 0 alone (as arkode_erk's).
// F_I moves only Theta (arkode_imex checks it), so
// M = I - gamma J is the identity on the rows of nu, p and the clock, and M x = b splits into
//   x_o = b_o                                        (o: nu, p and the clock),
//   (I - gamma J_TT) x_T = b_T + gamma J_To b_o      (T: Theta),
// the second solved by SUNDIALS' GMRES (SPGMR, left-preconditioned by PFMG) on vectors of the
// N Theta unknowns instead of all 4N + 1. J_To b_o and J_TT v are forward differences of F_I
// at z, with ARKODE's increment 1 / ||v||_WRMS, as its own J v is.
// The tolerance is ARKODE's: ||s1 P^-1 (b - M x)||_2 < tol over the whole vector, with s1 its
// residual weights (SUNLinSolSetScalingVectors); the rows of o are solved exactly, so the same
// bound on the Theta rows alone is the same test.
// To ARKODE it is an iterative solver (SUNLINEARSOLVER_ITERATIVE), not a matrix-embedded one:
// ARKODE never calls a matrix-embedded solver's setup, and with it the preconditioner setup
// and its heuristics (after a failure, when gamma has changed). So SUNLinSolSetup calls the
// preconditioner setup ARKODE attached (SUNLinSolSetPreconditioner); the ATimes and PSolve it
// hands over are not used, as the products are taken here, on Theta.
class ThetaBlockSolver {
 public:
  ThetaBlockSolver(SUNContext ctx, RightHandSide& rhs, PfmgPreconditioner& pfmg,
                   std::function<NewtonPoint()> at);
  ~ThetaBlockSolver();
  ThetaBlockSolver(const ThetaBlockSolver&) = delete;
  ThetaBlockSolver& operator=(const ThetaBlockSolver&) = delete;

  SUNLinearSolver handle() const { return ls_; }
  // The right-hand side whose F_I the products difference (the one ARKODE integrates).
  void bind(RightHandSide& rhs) { rhs_ = &rhs; }
  // Difference quotients of F_I taken: GMRES's J_TT v and the J_To b_o of each solve.
  long products() const { return products_; }

 private:
  int solve(N_Vector x, N_Vector b, double tol);
  static int times(void* data, N_Vector v, N_Vector mv);
  static int precondition(void* data, N_Vector r, N_Vector z, double, int);
  N_Vector view(SUNContext ctx, bool own) const;  // n Theta rows, serial or parallel

  RightHandSide* rhs_;
  PfmgPreconditioner& pfmg_;
  std::function<NewtonPoint()> at_;
  StateLayout layout_;
  std::size_t local_ = 0;  // ARKODE's vector here: layout_.size(), less the clock off rank 0
  double global_ = 0.0;    // ARKODE's vector's length over all ranks
  SUNLinearSolver ls_ = nullptr, inner_ = nullptr;
  N_Vector x_ = nullptr, b_ = nullptr, s1_ = nullptr, s2_ = nullptr;  // views of Theta rows
  N_Vector scratch_ = nullptr;                                        // SPGMR's template
  N_Vector rwt_ = nullptr, ewt_ = nullptr;                            // ARKODE's weights
  SUNPSetupFn arkode_setup_ = nullptr;
  void* arkode_setup_data_ = nullptr;
  std::vector<double> work_, fi_;  // a perturbed state and F_I at it
  NewtonPoint point_;              // of the current solve
  long products_ = 0;
};

}  // namespace viscogas::hydro
