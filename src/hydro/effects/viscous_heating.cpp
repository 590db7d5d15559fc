// viscous_heating: the heat produced by viscous dissipation (paper Eq. 6, third term).
//   d Theta/dtau = (2/nu) tau^ : grad w = (2/nu) [ eta^ (d_x w_x - d_y w_y)^2 + eta^_c s^2 ],
// s = d_y w_x + d_x w_y at corners, eta^_c s^2 averaged from the four corners of a cell.
// With a bulk viscosity (enskog) also + (2/nu) eta_b^ (div w)^2 = (2/nu) tb div w.
// Non-negative by construction. The factor 2 is eta_h v_h^2 / (n_h T_h omega_h l0^2 / 2).
#include <viscogas/hydro/effect.hpp>

namespace viscogas::hydro {
namespace {

class ViscousHeating final : public Effect {
 public:
  std::string name() const override { return "viscous_heating"; }
  Part part() const override { return Part::kExplicit; }
  unsigned needs() const override { return kFaceVelocity | kTransport | kViscousStress; }

  void add(const Context& c, const Fields& f, const Derived& d, Tendency& out) const override {
    const auto& nb = c.nb;
    const auto &txx_ = d.txx, &txy_ = d.txy, &shear_ = d.shear;
    const double ihx = 1.0 / c.grid.hx, ihy = 1.0 / c.grid.hy;
    for (std::size_t k = 0; k < c.grid.cells(); ++k) {
      const double a = (d.wx[nb.e[k]] - d.wx[k]) * ihx, b = (d.wy[nb.n[k]] - d.wy[k]) * ihy;
      // Corners of cell k: k (lower left), e[k], n[k], n[e[k]].
      const auto ne = nb.n[nb.e[k]];
      const double corner = 0.25 * (txy_[k] * shear_[k] + txy_[nb.e[k]] * shear_[nb.e[k]] +
                                    txy_[nb.n[k]] * shear_[nb.n[k]] + txy_[ne] * shear_[ne]);
      out.theta[k] += 2.0 / f.nu[k] * (txx_[k] * (a - b) + corner);
    }
    const auto& tb = d.tbulk;
    for (std::size_t k = 0; k < tb.size(); ++k) out.theta[k] += 2.0 / f.nu[k] * tb[k] * d.divw[k];
  }
};

}  // namespace

std::unique_ptr<Effect> make_viscous_heating() {
  return std::make_unique<ViscousHeating>();
}

}  // namespace viscogas::hydro
