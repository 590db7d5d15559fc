#pragma once
// Discrete viscous stress, the derived field kViscousStress shared by the viscosity and
// viscous_heating effects (needs the face velocities and eta^).
#include <vector>
#include <viscogas/hydro/effect.hpp>

namespace viscogas::hydro {

// txx at centres (tau^_xx = -tau^_yy of the traceless stress), txy and the shear rate
// d_y w_x + d_x w_y at corners; with a bulk viscosity (Derived::eta_bulk not empty) also the
// isotropic stress tb = eta_b^ div w at centres (else tb is left empty).
void viscous_stress(const Context& c, const Derived& d, std::vector<double>& txx,
                    std::vector<double>& txy, std::vector<double>& shear, std::vector<double>& tb);

}  // namespace viscogas::hydro
