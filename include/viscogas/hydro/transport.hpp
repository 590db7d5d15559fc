#pragma once
// Transport model `prl2004` in reduced form (equations.hpp; physics.md section 4), for every
// collision model of the physics core.
//
//   viscoelastic: eta = (1/(2 sigma g2)) sqrt(m T/pi), kappa = (2/(sigma g2)) sqrt(T/(pi m)),
//                 mu = mu1 delta'(T) (T/n) kappa, zeta = 4 beta delta'(T) omega(n, T),
//                 beta = 2^(9/10) q0 (paper, after Eq. 12); each multiplied by
//                 (1 + b1 delta' + b2 delta'^2) with the case's b1, b2 (default 0), the slot
//                 for the next orders of Brilliantov & Poeschel, PRE 67, 061304 (2003).
//   constant eps: the same eta, kappa (their elastic values), mu = 0, and the Haff cooling
//                 zeta = (1 - eps0^2) omega / 2, i.e. the dilute-gas results of Brey, Dufty,
//                 Kim, Santos, PRE 58, 4638 (1998) to lowest order in (1 - eps0^2) and with the
//                 Sonine coefficient a2 = 0 (so that the HCS is exactly Haff's law, physics.md
//                 s.3). The O(1 - eps0^2) corrections to eta, kappa and mu are not included.
//   elastic:      eta, kappa; mu = zeta = 0.
//
// Transport model `enskog` (hydro.transport.model; docs/hydro.md, "Transport models"): the
// same, but eta and kappa of the dense Enskog gas of disks and a bulk viscosity eta_b (the
// stress gains eta_b delta_ij div u), all at their elastic values to first Sonine order
// (physics::enskog_disk_transport, gas.hpp: Gass 1971). `prl2004` keeps only their first
// terms, eta0/g2 and kappa0/g2 (eta_b = 0): at phi = 0.2 eta and kappa are 0.54 and 0.47
// times Enskog's, and the md's shear waves decay at 1.05-1.11 times Enskog's rate (docs/md.md,
// "Viscosity from a shear wave"). mu and zeta are those of prl2004 in both models.

#include <viscogas/physics/collision_model.hpp>
#include <viscogas/physics/gas.hpp>

namespace viscogas::hydro {

enum class Eos { kIdeal, kEnskog };
enum class TransportModel { kPrl2004, kEnskog };

struct Corrections {  // relative: X (1 + b1 delta' + b2 delta'^2)
  double b1 = 0.0, b2 = 0.0;
  double factor(double dp) const { return 1.0 + dp * (b1 + b2 * dp); }
};

struct DensityFactors {
  double eta, kappa, bulk;
};

struct TransportParams {
  TransportModel model = TransportModel::kPrl2004;
  Eos eos = Eos::kEnskog;
  bool local_g2 = true;
  double mu1 = 1.811;  // paper, after Eq. (12)
  double q0 = 0.173;   // paper, after Eq. (3)
  Corrections eta, kappa, mu, zeta;
  // hydro.transport.eta_scale, kappa_scale: multiply the model's eta and kappa (not eta_b, not
  // the mu built on kappa0/g2). At the box scale of N = 1e4 the md's eta and kappa are 1.09 and
  // 1.065 times enskog's (Sonine orders and the 2D long-time tail, docs/md.md); with eta x 1.08
  // hydro's late cooling follows the md's within 5% (docs/md-vs-hydro.md).
  double eta_scale = 1.0, kappa_scale = 1.0;
};

class Transport {
 public:
  Transport(const physics::Gas& gas, const physics::CollisionModel& model, TransportParams p);
  // g^ = g2(phi_h nu)/g2(phi_h), or 1 with local_g2 = false.
  double g_hat(double nu) const;
  // eta, kappa and eta_b over the homogeneous gas's eta_h = eta0/g2(phi_h) of prl2004 (and
  // kappa_h), at the local density nu and T = T_h: the reduced coefficients are these times
  // sqrt(Theta). prl2004: 1/g^, 1/g^, 0. With local_g2 = false, phi and g2 are held at phi_h.
  DensityFactors density_factors(double nu) const;
  bool has_bulk_viscosity() const { return p_.model == TransportModel::kEnskog; }
  // Typical restitution eps_T = eps(v_T(T)) from the local delta'(T): for the viscoelastic
  // model x = gamma v_T^(1/5) = C1 delta'(T), so eps_T = 1 - x + (3/5) x^2 (held at its
  // minimum beyond x = 5/6, as physics::ViscoelasticModel); eps0 or 1 otherwise.
  double typical_restitution(double delta_prime_local) const;
  // Z = P/(n T) at local nu and eps_T.
  double compressibility(double nu, double eps_t) const;
  // Reduced sound speed^2 estimate (Theta/2)(Z + nu dZ/dnu + Z^2), for the time step.
  double sound_speed2(double nu, double theta, double eps_t) const;
  // c_zeta = zeta/omega for the local delta'(T) (ignored unless viscoelastic).
  double cooling_coefficient(double delta_prime_local) const;
  const TransportParams& params() const { return p_; }
  double beta() const { return beta_; }
  double packing_fraction() const { return gas_.phi; }  // phi_h, of nu = 1
  // The closure's packing limit (physics::packing_limit): no local phi_h nu at or past it.
  double packing_limit() const { return physics::packing_limit(gas_.pair_correlation); }
  physics::PairCorrelation pair_correlation() const { return gas_.pair_correlation; }

 private:
  physics::Gas gas_;
  TransportParams p_;
  double g2h_, beta_, eps0_ = 1.0, c1_ = 0.0;
  bool viscoelastic_, cools_;
};

}  // namespace viscogas::hydro
