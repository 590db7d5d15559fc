#pragma once
// The granular hydrodynamic equations in the rescaled variables of viscogas
// (paper Eqs. 4-6; physics.md sections 4-5). Read this before any file of src/hydro/.
//
// Units and fields. Time tau (dtau = 2 omega_h dt, tau = 2 x collisions per particle of the
// reference HCS), lengths in l0/2, and
//     n = n_h nu,   T = T_h(tau) Theta,   u = v_h(tau) w,   p = nu w   (v_h = sqrt(2 T_h/m)),
// where n_h, T_h(tau) are the homogeneous cooling state of the enabled physics: the
// collision model's HCS law if `cooling` is on, T_h = T0 otherwise. With these units
// v_h / (l0 omega_h) = 1, and the equations become (lambda = d ln T_h / d tau <= 0):
//
//   d nu    /dtau = - div(nu w)                                                  advection
//   d p     /dtau = - div(p w)                                                   advection
//                   - (1/2) grad(nu Theta Z)                                     pressure
//                   + div(eta^ tau^(w)),  tau^_ij = d_i w_j + d_j w_i - delta_ij div w   viscosity
//                   + grad(eta_b^ div w)                    (transport model enskog only)
//                   - (lambda/2) p                                               frame
//   d Theta /dtau = - w . grad Theta                                             advection
//                   - Theta Z div w                                              pressure
//                   + (2 eta^/nu) tau^ : grad w  (+ (2 eta_b^/nu) (div w)^2)      viscous_heating
//                   + (4/nu) div(kappa^ grad Theta)                              heat_conduction
//                   + (4 mu1 delta'_h/nu) div(Theta^1.1 kappa^ nu^-1 grad nu)    density_heat_flux
//                   - (c_zeta(T)/2) nu g^ Theta^1.5                              cooling
//                   - lambda Theta                                               frame
//
// with the dimensionless coefficients of the transport model `prl2004` (physics.md s.4):
//   g^ = g2(phi_h nu) / g2(phi_h)   (1 if hydro.transport.local_g2 = false),
//   eta^ = kappa^ = sqrt(Theta) / g^            (eta / eta_h, kappa / kappa_h),
//   Z = 1 (eos "ideal") or 1 + (1 + eps_T) phi_h nu g2(phi_h nu) (eos "enskog"),
//   c_zeta = zeta / omega = 4 beta delta'(T) (viscoelastic), (1 - eps0^2)/2 (constant).
// Transport model `enskog` (hydro.transport.model; transport.hpp): eta^ and kappa^ are the
// dense Enskog coefficients of disks over eta_h, kappa_h, sqrt(Theta) times
// Transport::density_factors(nu), and eta_b^ is the bulk viscosity (0 in prl2004);
// density_heat_flux keeps the kappa^ of prl2004.
// The numbers 1/2, 2, 4 are eta_h/(m n_h omega_h l0^2) = 1/2 and kappa_h/(n_h omega_h l0^2) = 2
// worked through the rescaling; linearised about nu = Theta = 1, w = 0 with Z = 1 and
// g^ = 1 these equations are exactly the paper's Eqs. (Fmodes1-4).
//
// The frame terms are not an effect: they follow from the choice of T_h. With cooling on
// they cancel the cooling of the HCS exactly (lambda = -c_zeta(T_h)/2), so the HCS is the
// fixed point nu = Theta = 1, w = 0, and every field stays O(1) through 27 decades of T.

namespace viscogas::hydro {}
