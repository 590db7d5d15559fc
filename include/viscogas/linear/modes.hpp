#pragma once
// Linearised hydrodynamics about the HCS, in Fourier space (paper Eqs. 9-17; physics.md s.6).
//
// Reduced amplitudes rho_k, theta_k, w_k,par, w_k,perp; time tau in units tau_c(t)/2;
// wavenumber k in units 2/l0.  delta'(tau) = 2^(1/10) delta / (1 + 2 q0 delta tau / 5).
//
//   d w_perp/dtau = [beta delta' - k^2] w_perp                                      (Fmodes1)
//   d rho   /dtau = - i k w_par                                                     (Fmodes2)
//   d theta /dtau = -[4 mu1 k^2 + 2 beta] delta' rho - [4 k^2 + (6 beta/5) delta'] theta
//                   - i k w_par                                                     (Fmodes3)
//   d w_par /dtau = -(i k/2) rho - (i k/2) theta + [beta delta' - k^2] w_par        (Fmodes4)
//
// The 3x3 system is real in Psi = (rho, theta, W) with W = i w_par (so w_par = -i W):
//
//        | 0                            0                        -k               |
//   M =  | -(4 mu1 k^2 + 2 beta) d'     -(4 k^2 + 6 beta d'/5)   -k               |
//        | k/2                          k/2                      beta d' - k^2    |
//
// Symbols: beta = 2^(9/10) q0 (paper, after Eq. 12), mu1 = 1.811 (paper, ibid.),
// delta = (gamma/C1)(T0/m)^(1/10) of the viscoelastic model (delta = 0: elastic limit).
//
// Transport model (linear.transport.model): the equations above are the paper's, `prl2004`.
// `enskog` (the dense Enskog coefficients of disks that the md follows, physics/gas.hpp,
// docs/linear.md) multiplies the shear viscosity's k^2 by F_eta, the longitudinal one's by
// F_eta + F_b (bulk viscosity) and the heat conduction's 4 k^2 by F_kappa, each the Enskog
// coefficient over the paper's at phi_h (F_eta = 1.859, F_b = 0.414, F_kappa = 2.142 at
// phi = 0.2); mu1 and the cooling are unchanged. The closed forms below take
// k^2 -> F_eta k^2 and det M_k the factors; the paper's Eq. (kparal) is of prl2004 only.

#include <Eigen/Dense>

namespace viscogas::linear {

struct LinearCoefficients {
  double delta = 0.0;  // dissipation parameter of the gas (paper Eq. 3)
  double q0 = 0.173;   // paper, after Eq. (3)
  double mu1 = 1.811;  // paper, after Eq. (12)
  // Frozen coefficients: delta' held at its tau = 0 value 2^(1/10) delta.
  bool frozen = false;
  // Transport relative to the paper's (prl2004: 1, 1, 0): F_eta, F_kappa, F_b above, with
  // linear.transport.eta_scale and kappa_scale multiplied into F_eta and F_kappa (run_linear.cpp).
  double eta_factor = 1.0, kappa_factor = 1.0, bulk_factor = 0.0;

  double beta() const;                   // 2^(9/10) q0
  double delta_prime(double tau) const;  // delta'(tau) (or its frozen value)
  double hcs_growth(double tau) const;   // beta delta'(tau): reduced-velocity growth rate
};

using Matrix3 = Eigen::Matrix3d;
using Vector3 = Eigen::Vector3d;

// Growth rate of the shear mode, beta delta'(tau) - F_eta k^2.
double shear_rate(const LinearCoefficients& c, double k, double tau);
// The matrix M_k(tau) of the real 3x3 system above.
Matrix3 mode_matrix(const LinearCoefficients& c, double k, double tau);

// --- closed forms (shear mode; paper Eq. 14 and the text after it) --------------------------
// w_perp(tau) = w_perp(0) [1 + 2 q0 delta tau/5]^5 exp(-F_eta k^2 tau); for frozen
// coefficients w_perp(0) exp((beta delta'(0) - F_eta k^2) tau).
double shear_closed_form(const LinearCoefficients& c, double k, double tau, double w0);
// k_perp* = sqrt(2 q0 delta / F_eta).
double k_perp_star(const LinearCoefficients& c);
// For k < k_perp*: tau* = 5/(F_eta k^2) - 5/(2 q0 delta) and
// w_max = w0 [2 q0 delta / (F_eta k^2 e)]^5 exp(5 F_eta k^2 / (2 q0 delta)).
double shear_tau_star(const LinearCoefficients& c, double k);
double shear_maximum(const LinearCoefficients& c, double k, double w0);

// --- constant-coefficient reference (elastic limit or frozen coefficients) ------------------
// Psi(tau) = exp(M tau) Psi(0); valid only when M does not depend on tau.
Vector3 modes_matrix_exponential(const LinearCoefficients& c, double k, double tau,
                                 const Vector3& psi0);

// --- critical wavenumber of the 3x3 system ---------------------------------------------------
// Root in k > 0 of det M_k(tau) = 0, found numerically by bracketing and bisection on
// det M_k / k^2 (k = 0 is a trivial double root). Returns NaN if delta = 0 (no root).
double k_par_star_root(const LinearCoefficients& c, double tau);
// The paper's closed-form approximation, Eq. (kparal) (of prl2004; the factors ignored):
//   k_par*(tau) ~ (1/(4 sqrt 5)) (2^(1/10) beta delta)^(1/2) [1 + 2 q0 delta tau/5]^(-1/2).
double k_par_star_paper(const LinearCoefficients& c, double tau);
// The determinant of M expanded by hand:
//   det M = -(k^2/2) [4 k^2 (F_kappa - mu1 d') - (4/5) beta d'],
// so k_par*^2 = beta d' / (5 (F_kappa - mu1 d')) (the viscosity does not enter). Used to
// cross-check the numerical root; for prl2004 it differs from the paper's Eq. (kparal) by
// the factor 4 sqrt(1 - mu1 d') (see docs/linear.md).
double k_par_star_expanded(const LinearCoefficients& c, double tau);

}  // namespace viscogas::linear
