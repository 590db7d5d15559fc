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
//   thermal_modes  the equilibrium fluctuations of a gas of N disks as a sum of the box's
//                  Fourier modes k = 2 pi (m_x / L_x, m_y / L_y), 0 < |k| <= 2 pi / cutoff:
//                  nu = 1 + sum rho_k e^{i k.r}, Theta = theta0 (1 + sum theta_k e^{i k.r}),
//                  w = sum w_k e^{i k.r} (each component), with independent complex Gaussian
//                  coefficients (a_{-k} = conj(a_k)) of mean squares, times scale^2,
//                    <|rho_k|^2> = S(0)/N   (S(0) = Gas::structure_factor0(), the dense gas's
//                                            long-wavelength structure factor; its k-dependence
//                                            is O((k sigma)^2) and left out),
//                    <|theta_k|^2> = 1/N    (<(dT/T)^2> = 1/(N c_v), c_v = 1 in 2D),
//                    <|w_k|^2> = 1/(2N)     (<|u_k|^2> = T0/(m N) per component, w = u/v_T),
//                  and <rho_k theta_k*> = 0 (equilibrium). Each mode's numbers come from a stream
//                  seeded by (seed, field, m_x, m_y) alone, so one seed gives the same field on
//                  every grid with |m_x| < nx/2 and |m_y| < ny/2 for every mode (else it throws).
//                  Fields are sampled where they live (nu, Theta at centres, w_x on x-faces, w_y
//                  on y-faces); p = (face-mean nu) w, minus a uniform velocity that makes the
//                  total momentum zero. Throws if nu or Theta comes out <= 0 anywhere.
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
  double cutoff = 0.0;            // thermal_modes: shortest wavelength, reduced units
  double disks = 1.0;             // thermal_modes: N, the disks in the box
  double structure_factor = 1.0;  // thermal_modes: S(0)
  std::uint64_t seed = 1;
};

// Fills y (size StateLayout(grid).size()); the clock starts at 0.
void set_initial_state(const Grid& g, const InitialCondition& ic, std::vector<double>& y);

// thermal_modes: the largest |m_x| and |m_y| of the modes within the cutoff, and the number
// of modes (k and -k counted apart). The grid resolves them if m_x < nx/2 and m_y < ny/2.
struct ModeRange {
  int mx = 0, my = 0;
  long count = 0;
};
ModeRange thermal_mode_range(double lx, double ly, double cutoff);

}  // namespace viscogas::hydro
