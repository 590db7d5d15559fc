#pragma once
// Kinetic quantities of a 2D gas of smooth hard disks (physics.md section 1).
//
//   n     = 4 phi / (pi sigma^2)                     number density
//   g2    = (1 - 7 phi/16) / (1 - phi)^2             contact value of the pair correlation
//                                                    (Henderson; paper, below Eq. 3), or a
//                                                    dense-limit form (PairCorrelation)
//   omega = 2 n sigma g2 sqrt(pi T / m)              Enskog collision frequency per particle
//   l0    = 1 / (sqrt(2 pi) n sigma g2)              mean free path (paper, before Eq. 9)
//   P     = n T [1 + (1 + eps) phi g2]               equation of state (paper, after Eq. 6)
//   v_T   = sqrt(2 T / m)                            thermal speed
//
// Symbols: phi packing fraction, sigma disk diameter, m disk mass, T granular temperature
// (energy per particle E = T in 2D), T0 initial temperature.

namespace viscogas::physics {

// The contact value g2(phi) of the pair correlation: the closure every Enskog quantity uses
// (EOS, collision frequency, transport, cooling). Case key gas.pair_correlation.
//   kHenderson: g2 = (1 - 7 phi/16) / (1 - phi)^2 (D. Henderson, Mol. Phys. 30, 971 (1975); the
//               paper's, below Eq. 3). Finite up to phi = 1, beyond what disks can pack.
//   kTorquato:  Henderson's up to the freezing point phi_f = 0.69, then
//               g2(phi_f) (phi_c - phi_f) / (phi_c - phi), diverging at random close packing
//               phi_c = 0.82 (S. Torquato, Phys. Rev. E 51, 3170 (1995), its 2D form).
enum class PairCorrelation { kHenderson, kTorquato };

double contact_value_g2(double phi, PairCorrelation pc);
double contact_value_g2_derivative(double phi, PairCorrelation pc);  // d g2 / d phi
// The packing fraction at which the closure's g2 diverges, beyond which it describes nothing:
// 1 for kHenderson, random close packing phi_c = 0.82 for kTorquato. Henderson's passes
// hexagonal close packing (kHexagonalClosePacking), which no packing of disks exceeds: the
// paper's 50^2 run packs cells to phi = 0.97 (docs/hydro.md, "Pair correlation").
double packing_limit(PairCorrelation pc);
inline constexpr double kHexagonalClosePacking = 0.906899682117108925;  // pi / (2 sqrt 3)
const char* pair_correlation_name(PairCorrelation pc);

struct Gas {
  double phi = 0.2;
  double sigma = 1.0;
  double mass = 1.0;
  double T0 = 1.0;
  PairCorrelation pair_correlation = PairCorrelation::kHenderson;

  double number_density() const;
  double g2() const;
  double collision_frequency(double T) const;  // omega(T)
  double collision_frequency0() const { return collision_frequency(T0); }
  double mean_free_path() const;         // l0
  double thermal_speed(double T) const;  // v_T
  // P / (n T) for restitution eps (eps = 1: elastic Enskog hard-disk EOS).
  double compressibility(double eps) const;
  // Elastic gas, Z = P/(nT) = 1 + 2 phi g2: the relative density change of a heat mode
  // (uniform pressure) per relative temperature change, -(d ln n / d ln T)_P = 1/(1 + phi Z'/Z),
  // and the heat capacity per disk at constant pressure, c_p = 1 + Z^2 / (Z + phi Z') (2D,
  // c_v = 1, k_B = 1; c_p - c_v = (T/n^2) (dP/dT)_n^2 / (dP/dn)_T).
  double isobaric_density_response() const;
  double heat_capacity_p() const;
  // Static structure factor at long wavelengths (k sigma -> 0) of the elastic hard-disk gas,
  // S(0) = (d(beta P)/dn)_T^(-1) = 1 / (Z + phi Z') (the compressibility equation, Hansen and
  // McDonald, "Theory of Simple Liquids", Sect. 2.4), with Henderson's Z: the
  // variance of the number of disks in a region much larger than sigma is S(0) times its
  // mean. 0.4217 at phi = 0.2.
  double structure_factor0() const;
  // D_T = kappa / (n c_p) at T0, kappa dense Enskog's (enskog_disk_transport): a heat mode
  // of wavenumber k decays at D_T k^2.
  double thermal_diffusivity() const;
  double pressure(double T, double eps) const;
  // Side of the periodic square box holding N disks at packing fraction phi.
  double box_side(double N) const;
};

// Coarse-graining at a physical scale (the cluster milestones of hydro and md): the box of
// side L is divided into b x b square boxes, b = max(1, round(L / length)), so that every
// grid, and the md's disks, are averaged over the same boxes.
int coarse_boxes_per_side(double box_side, double length);

// The dense Enskog transport coefficients of elastic hard disks to first Sonine order, at
// packing fraction phi with g2 = contact_value_g2(phi, pc) (D. M. Gass, J. Chem. Phys. 54, 1898
// (1971); the d = 2, alpha = 1 case of Garzo, Dufty, PRE 59, 5895 (1999)), in units of the
// dilute eta0 = (1/(2 sigma)) sqrt(m T/pi) and kappa0 = (2/sigma) sqrt(T/(pi m)):
//   eta   / eta0   = 1/g2 + 2 phi + (1 + 8/pi) phi^2 g2,
//   kappa / kappa0 = 1/g2 + 3 phi + (9/4 + 4/pi) phi^2 g2,
//   eta_b / eta0   = (16/pi) phi^2 g2   (bulk viscosity).
// The paper's transport model keeps the first terms, 1/g2 (hydro and linear: "prl2004").
struct EnskogDiskTransport {
  double eta, kappa, bulk;
};
EnskogDiskTransport enskog_disk_transport(double phi, PairCorrelation pc);

}  // namespace viscogas::physics
