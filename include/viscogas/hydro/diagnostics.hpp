#pragma once
// Scalar diagnostics of a hydro state (one row of the time series).
//   E/E_HCS = sum nu (Theta + |w|^2) / sum nu    energy per particle over T_h(tau) (physics.md
//             s.4: E = (1/N) int n (T + m u^2/2) dA, and m u^2/2 = T_h |w|^2); E/E0 follows.
//   mass = sum nu hx hy (reduced); momentum = (v_h/v_h(0)) sum p hx hy, the physical momentum
//   in units of n_h v_T(T0) (l0/2)^2 (constant in exact arithmetic whatever T_h does).
//   Fourier amplitude of field f for wave index (l, 0): 2 |(1/N) sum f e^{-i k x}|, so that
//   f = A sin(k x) gives A. w_perp = w_y and w_par = w_x for wave vectors along x. The
//   signed parts: f = a cos(k x) + b sin(k x) gives cos = a and sin = b, i.e.
//   a = (2/N) sum f cos(k x), b = (2/N) sum f sin(k x), and the amplitude is |(a, b)|.
//   density_variance_cg: var(nu) over the b x b boxes of a CoarseGrain (below), the cluster
//   measure at a physical scale (the milestones, simulation.hpp); var(nu) over cells if none.

#include <functional>
#include <span>
#include <vector>
#include <viscogas/hydro/rhs.hpp>

namespace viscogas::hydro {

struct ModeAmplitudes {
  int index;
  double rho, w_par, w_perp;  // amplitudes, 2 |f_k|
  double rho_cos, rho_sin, w_par_cos, w_par_sin, w_perp_cos, w_perp_sin;  // signed parts
};

// Coarse-graining of nu to b x b equal square boxes of the periodic box
// (physics::coarse_boxes_per_side): a box's mean is the exact average over it of the cells'
// piecewise-constant nu (a cell cut by a box edge counts by its overlap), so the boxes mean
// the same length on every grid, and in the md (disks counted per box).
class CoarseGrain {
 public:
  CoarseGrain() = default;  // none: variance() is over the cells
  CoarseGrain(const Grid& g, int boxes_per_side);
  int boxes() const { return boxes_; }
  double variance(const Grid& g, const double* nu) const;
  // The same from a block of g's cells (nu compact, j-major over the block), the boxes'
  // partial sums completed by `sum` (in place, over the ranks).
  double variance(const Grid& g, OwnedCells block, const double* nu,
                  const std::function<void(std::span<double>)>& sum) const;

 private:
  struct Overlap {
    int cell, box;
    double weight;  // overlap length / box side
  };
  static std::vector<Overlap> overlaps(int cells, int boxes);
  int boxes_ = 0;
  std::vector<Overlap> x_, y_;
};

struct Diagnostics {
  double tau = 0, collisions = 0, time = 0, t_h_ratio = 1;
  double energy_hcs = 0;  // E / E_HCS
  double mass = 0, momentum_x = 0, momentum_y = 0;
  double nu_min = 0, nu_max = 0, theta_min = 0, theta_max = 0;
  double density_variance = 0;     // var(nu) over cells
  double density_variance_cg = 0;  // var(nu) over the coarse-graining boxes
  double mean_theta = 0;        // sum nu Theta / sum nu
  bool finite = true;
  std::vector<ModeAmplitudes> modes;
};

Diagnostics diagnose(const RightHandSide& rhs, double tau, const std::vector<double>& y,
                     const std::vector<int>& mode_indices, const CoarseGrain& coarse = {});

// Cell-centred fields for snapshots: nu, Theta, w_x, w_y (face values averaged to centres),
// of the owned cells (all when serial; a collective call with a decomposition).
struct CentredFields {
  std::vector<double> nu, theta, wx, wy;
};
CentredFields centred_fields(const RightHandSide& rhs, const std::vector<double>& y);

}  // namespace viscogas::hydro
