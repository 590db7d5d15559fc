#pragma once
// The Jacobian J = dF_I/dy of the implicit part of the right-hand side (the effects with
// Part::kImplicit, rhs.hpp), for the Newton solves of the IMEX stepper (arkode_imex,
// time_steppers.hpp). Stored as a compressed sparse column (CSC) matrix, the layout of
// SUNDIALS' SUNSparseMatrix(CSC_MAT) and KLU's own (with CSR, SUNDIALS' KLU module solves
// the transposed system: the same speed here).
//
// Sparsity. The discretisation is the same at every cell of the periodic grid, so each
// column's pattern is a translate of the pattern of one cell. It is found once by
// probing: at a generic state (seeded random, positive nu and Theta) each of the four
// variables of one cell is perturbed, and every entry of F_I that changes is a structural
// nonzero; two probe cells are taken and their patterns joined. Every diagonal entry is
// stored, including the rows F_I does not touch (nu, the clock), as the Newton matrix
// I - gamma J needs them. No effect has to declare its stencil, so a new implicit effect
// needs nothing here, as long as its stencil does not depend on the state (no upwinding or
// limiter in an implicit effect: check_product() would show a missed entry).
//
// Values. Forward differences with columns grouped by a greedy colouring of the column
// intersection graph (no two columns of a colour share a row; Curtis, Powell & Reid,
// IMA J. Appl. Math. 13, 117 (1974)), one F_I evaluation per colour.
//
// Check. check_product() compares J v with the directional difference
// (F_I(y + e v) - F_I(y)) / e for a random v: a pattern that missed an entry gives an O(1)
// relative difference, a correct one O(sqrt(machine epsilon)) (test_hydro_imex.cpp).

#include <cstdint>
#include <vector>
#include <viscogas/hydro/rhs.hpp>

namespace viscogas::hydro {

class ImplicitJacobian {
 public:
  // Finds the pattern and the colouring for rhs's grid and implicit effects.
  explicit ImplicitJacobian(RightHandSide& rhs, std::uint64_t seed = 12345);

  std::size_t size() const { return start_.size() - 1; }
  std::size_t nonzeros() const { return index_.size(); }
  int colours() const { return colours_; }
  // CSC pattern: column c's entries are positions start()[c] .. start()[c+1] - 1, their
  // rows index()[p], ascending.
  const std::vector<std::int64_t>& start() const { return start_; }  // size() + 1
  const std::vector<std::int64_t>& index() const { return index_; }  // nonzeros()

  // values (nonzeros(), in CSC order) = dF_I/dy at (tau, y); fy = F_I(tau, y).
  void evaluate(RightHandSide& rhs, double tau, const double* y, const double* fy, double* values);

  // max_i |(J v)_i - D_i| / max_i |D_i|, D = (F_I(y + e v) - F_I(y)) / e, v random in
  // [-1, 1] scaled by each variable's typical size; values from evaluate() at (tau, y).
  double check_product(RightHandSide& rhs, double tau, const double* y, const double* values,
                       std::uint64_t seed = 7) const;

 private:
  std::vector<std::int64_t> start_, index_;  // CSC pattern
  std::vector<std::vector<std::int64_t>> columns_of_colour_;
  int colours_ = 0;
  std::vector<double> perturbed_, f_perturbed_;
};

}  // namespace viscogas::hydro
