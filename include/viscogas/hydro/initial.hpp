#pragma once
// Initial states, in reduced variables (equations.hpp).
//   uniform        nu = 1, w = 0, Theta = theta0
//   thermal_noise  nu = 1 + rho, w = (w_x, w_y): independent Gaussians per cell with the
//                  spread of the mean of N_c = N/cells disks: rho ~ 1/sqrt(N_c) (Poisson;
//                  the dense-gas structure factor is ignored), each component of u ~
//                  sqrt(T0/m)/sqrt(N_c), i.e. w ~ 1/sqrt(2 N_c); times `scale`. Mean density
//                  fluctuation and total momentum are then removed exactly. Theta = theta0.
//   shear_mode     w_y = A sin(k x), k = 2 pi l / L_x (the paper's Fig. 4 initial state)
//   longitudinal_mode  w_x = A sin(k x)
//   density_mode   nu = 1 + A cos(k x)
//   temperature_mode  Theta = theta0 (1 + A cos(k x)) at uniform density (the md's start of
//                  that name: docs/md-vs-hydro.md, "Single waves")
// Random numbers: std::mt19937_64(seed) and Box-Muller written here, so a seed gives the
// same state with every standard library.

#include <cstdint>
#include <string>
#include <vector>
#include <viscogas/hydro/grid.hpp>

namespace viscogas::hydro {

struct InitialCondition {
  std::string kind = "uniform";
  double theta0 = 1.0;
  double amplitude = 0.0;
  int mode_index = 1;
  double particles_per_cell = 40.0;  // thermal_noise: N / cells
  double scale = 1.0;
  std::uint64_t seed = 1;
};

// Fills y (size StateLayout(grid).size()); the clock starts at 0.
void set_initial_state(const Grid& g, const InitialCondition& ic, std::vector<double>& y);

}  // namespace viscogas::hydro
