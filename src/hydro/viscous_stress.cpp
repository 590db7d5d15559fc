// The discrete viscous stress of the viscosity and viscous_heating effects
// (formulas in src/hydro/effects/viscosity.cpp), computed once per evaluation.
#include <viscogas/hydro/viscous_stress.hpp>

namespace viscogas::hydro {

void viscous_stress(const Context& c, const Derived& d, std::vector<double>& txx,
                    std::vector<double>& txy, std::vector<double>& shear, std::vector<double>& tb) {
  const auto& nb = c.nb;
  const auto n = c.grid.cells();
  txx.resize(n);
  txy.resize(n);
  shear.resize(n);
  const double ihx = 1.0 / c.grid.hx, ihy = 1.0 / c.grid.hy;
  for (std::size_t k = 0; k < n; ++k) {
    const double a = (d.wx[nb.e[k]] - d.wx[k]) * ihx, b = (d.wy[nb.n[k]] - d.wy[k]) * ihy;
    txx[k] = d.eta[k] * (a - b);
    // Corner k: lower-left of cell k; surrounded by cells k, w, s, sw.
    const auto sw = nb.s[nb.w[k]];
    const double eta_c = 0.25 * (d.eta[k] + d.eta[nb.w[k]] + d.eta[nb.s[k]] + d.eta[sw]);
    shear[k] = (d.wx[k] - d.wx[nb.s[k]]) * ihy + (d.wy[k] - d.wy[nb.w[k]]) * ihx;
    txy[k] = eta_c * shear[k];
  }
  tb.resize(d.eta_bulk.size());
  for (std::size_t k = 0; k < tb.size(); ++k) tb[k] = d.eta_bulk[k] * d.divw[k];
}

}  // namespace viscogas::hydro
