#pragma once
// Initial states, in reduced variables (equations.hpp).
//   uniform        nu = 1, w = 0, Theta = theta0
//   thermal_noise  nu = 1 + rho, w = (w_x, w_y): independent Gaussians per cell with the
//                  spread of the mean of N_c = N/cells disks: rho ~ 1/sqrt(N_c) (Poisson;
//                  the dense-gas structure factor is ignored), each component of u ~
//                  sqrt(T0/m)/sqrt(N_c), i.e. w ~ 1/sqrt(2 N_c); times `scale`. Mean density
//                  fluctuation and total momentum are then removed exactly. Theta = theta0.
//                  `density_noise` = "gaussian": nu = 1 + rho as above; throws if a cell
//                  draws nu <= 0, whose chance is ~ cells x Phi(-sqrt(N_c)/scale): at N = 1e5
//                  0.0016 on 64^2 cells, 0.99 on 96^2, certain on 128^2. "gamma": nu = G/a,
//                  G ~ Gamma(a), a = N_c/scale^2, then divided by its mean: the same mean and
//                  variance, always positive (skewness 2/sqrt(a); a Poisson count's, 1/sqrt(N_c)).
//   shear_mode     w_y = A sin(k x), k = 2 pi l / L_x (the paper's Fig. 4 initial state)
//   longitudinal_mode  w_x = A sin(k x)
//   density_mode   nu = 1 + A cos(k x)
//   temperature_mode  Theta = theta0 (1 + A cos(k x)) at uniform density (the md's start of
//                  that name: docs/md-vs-hydro.md, "Single waves")
// Random numbers: std::mt19937_64(seed), with Box-Muller and Marsaglia-Tsang written here, so a
// seed gives the same state with every standard library.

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
  std::string density_noise = "gaussian";  // thermal_noise: "gaussian" or "gamma"
  std::uint64_t seed = 1;
};

// Fills y (size StateLayout(grid).size()); the clock starts at 0.
void set_initial_state(const Grid& g, const InitialCondition& ic, std::vector<double>& y);

}  // namespace viscogas::hydro
