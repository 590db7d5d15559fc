#pragma once
// The semi-discrete right-hand side dy/dtau = F(tau, y) of the reduced equations
// (equations.hpp): the enabled effects, the frame terms, and the collision clock
//   dC/dtau = (1/2) sqrt(<Theta>),  <Theta> = sum nu Theta / sum nu
// (collisions per particle from the average temperature, as the paper counts them).
// F splits into an explicit and an implicit part by each effect's Part (for IMEX);
// the frame and the clock are explicit.

#include <memory>
#include <span>
#include <string>
#include <vector>
#include <viscogas/hydro/effect.hpp>
#include <viscogas/hydro/frame.hpp>

namespace viscogas::hydro {

enum class Which { kAll, kExplicit, kImplicit };

class Decomposition;

class RightHandSide {
 public:
  // Serial without `decomposition`; with one (decomposition.hpp), this rank's part of the
  // right-hand side: y and dy are its compact local state, the effects run on its padded
  // block, and the step bound and the clock are global (the same on every rank).
  RightHandSide(Grid grid, const Transport& transport, const ReferenceFrame& frame, Limiter limiter,
                std::vector<std::unique_ptr<Effect>> effects,
                const Decomposition* decomposition = nullptr);
  // The whole periodic grid, whatever the number of ranks.
  const Grid& grid() const { return grid_; }
  // The grid the effects work on (the whole grid, or this rank's padded block), its
  // neighbour tables, and where its owned cells lie in it.
  const Grid& block() const { return block_; }
  const Neighbours& neighbours() const { return nb_; }
  OwnedCells owned() const { return owned_; }
  // This rank's cells in global indices: i in [i0, i0 + ni), j in [j0, j0 + nj).
  OwnedCells owned_global() const;
  // The layout of y: this rank's owned cells (all cells when serial).
  const StateLayout& layout() const { return layout_; }
  const Decomposition* decomposition() const { return dec_; }
  const std::vector<std::unique_ptr<Effect>>& effects() const { return effects_; }
  // Which part of an IMEX split effect q is in: its own part() unless set_implicit() chose.
  Part part(std::size_t q) const { return parts_[q]; }
  bool has_implicit() const;
  // The effects named here implicit, all others explicit (hydro.implicit).
  void set_implicit(const std::vector<std::string>& names);
  const ReferenceFrame& frame() const { return frame_; }
  const Transport& transport() const { return transport_; }

  // dy = F(tau, y) (the part asked for); counts evaluations. With dt_fe, also the
  // forward-Euler stable step at (tau, y), from the same derived fields.
  void evaluate(double tau, const double* y, double* dy, Which which = Which::kAll,
                double* dt_fe = nullptr);
  long evaluations() const { return evaluations_; }
  // The forward-Euler bound of the last evaluation with dt_fe, split: the advective, sound
  // and source rates alone (hyperbolic) and the diffusivities alone (diffusive), for a
  // stepper that takes the two with different methods (ssp_rk3_rkl2).
  struct StepBounds {
    double hyperbolic = 0.0, diffusive = 0.0;
  };
  StepBounds last_step_bounds() const { return last_bounds_; }
  // The shared derived fields of state y at tau (those `needs` asks for), serial only: for a
  // preconditioner that freezes a coefficient (arkode_imex's PFMG: kappa^).
  const Derived& derived_at(double tau, const double* y, unsigned needs);
  // The fields of y on block(): y's own arrays when serial; with a decomposition, copied into
  // `scratch` and their halos filled from the neighbouring ranks (a collective call).
  Fields block_fields(const double* y, std::vector<double>& scratch) const;
  // Face velocities (w = p / face-mean nu) on block(), for diagnostics.
  void face_velocities(const Fields& f, std::vector<double>& wx, std::vector<double>& wy) const;
  // Whether the collision clock's sums are taken in fixed point (decomposition.hpp): the
  // same bits on any number of ranks, at ~2% of a step's cost. Always with a decomposition;
  // a serial run needs it where the clock's last bits steer it (arkode_erk, whose error norm
  // holds the clock: HydroProblem sets it), so that it is bit for bit the run on P ranks.
  void set_reproducible_sums(bool on) { reproducible_ = on || dec_; }
  bool reproducible_sums() const { return reproducible_; }
  // Global sums, maxima and minima over the ranks, in place (nothing when serial).
  void sum(std::span<double> v) const;
  void max(std::span<double> v) const;
  void min(std::span<double> v) const;

 private:
  Context context(double tau) const;
  void derive(const Context& c, const Fields& f, unsigned needs);
  unsigned stability_needs() const;
  double stable_step(const Context& c, const Fields& f) const;
  double clock_rate(const Context& c, const Fields& f) const;  // dC/dtau

  Grid grid_;
  const Decomposition* dec_;
  Grid block_;
  Neighbours nb_;
  OwnedCells owned_;
  StateLayout layout_;
  const Transport& transport_;
  const ReferenceFrame& frame_;
  Limiter limiter_;
  std::vector<std::unique_ptr<Effect>> effects_;
  std::vector<Part> parts_;  // of each effect
  unsigned needs_all_ = 0;
  Derived derived_;
  std::vector<double> padded_, padded_dy_;  // with a decomposition: y and dy on the block
  long evaluations_ = 0;
  bool reproducible_ = false;
  mutable StepBounds last_bounds_;
};

}  // namespace viscogas::hydro
