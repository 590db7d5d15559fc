// viscosity: the divergence of the traceless viscous stress (paper Eq. 5, eta_ijkl).
//   d p/dtau = div(eta^ tau^),  tau^_xx = -tau^_yy = eta^ (d_x w_x - d_y w_y)   at centres,
//                               tau^_xy = eta^_c (d_y w_x + d_x w_y)          at corners,
// eta^_c the mean of the four cells around a corner. Flux form: total momentum unchanged.
// eta^ includes the case's eta_b1, eta_b2 corrections (Derived::eta). A transport model with
// a bulk viscosity (enskog) adds the isotropic stress tb = eta_b^ div w at centres:
//   d p_x/dtau += d_x tb,  d p_y/dtau += d_y tb.
// The stress is a shared derived field (kViscousStress, src/hydro/viscous_stress.cpp):
// computed once per evaluation for this effect and viscous_heating.
#include <cmath>
#include <viscogas/hydro/effect.hpp>

namespace viscogas::hydro {

namespace {

class Viscosity final : public Effect {
 public:
  std::string name() const override { return "viscosity"; }
  Part part() const override { return Part::kImplicit; }
  unsigned needs() const override { return kFaceVelocity | kTransport | kViscousStress; }

  void add(const Context& c, const Fields&, const Derived& d, Tendency& out) const override {
    const auto& nb = c.nb;
    const auto &txx_ = d.txx, &txy_ = d.txy;
    const double ihx = 1.0 / c.grid.hx, ihy = 1.0 / c.grid.hy;
    for (std::size_t k = 0; k < c.grid.cells(); ++k) {
      // x-face k between cells w[k] and k; its corners are k (south) and n[k] (north).
      out.px[k] += (txx_[k] - txx_[nb.w[k]]) * ihx + (txy_[nb.n[k]] - txy_[k]) * ihy;
      // y-face k between cells s[k] and k; its corners are k (west) and e[k] (east).
      out.py[k] += (txy_[nb.e[k]] - txy_[k]) * ihx - (txx_[k] - txx_[nb.s[k]]) * ihy;
    }
    const auto& tb = d.tbulk;
    for (std::size_t k = 0; k < tb.size(); ++k) {
      out.px[k] += (tb[k] - tb[nb.w[k]]) * ihx;
      out.py[k] += (tb[k] - tb[nb.s[k]]) * ihy;
    }
  }

  // The forward-Euler bound of this stencil: a face velocity's own coefficient in add()
  // (through tau^_xx at the two cells beside the face and tau^_xy at its two corners) over
  // the face's nu, reported as the diffusivity D for which 2 D (1/hx^2 + 1/hy^2) equals it.
  void stability(const Context& c, const Fields& f, const Derived& d,
                 StabilityRates& r) const override {
    const auto& nb = c.nb;
    const auto& eta = d.eta;
    const auto& eb = d.eta_bulk;
    auto bulk = [&](std::size_t k) { return eb.empty() ? 0.0 : eb[k]; };
    const double ax = 1.0 / (c.grid.hx * c.grid.hx), ay = 1.0 / (c.grid.hy * c.grid.hy);
    auto corner = [&](std::size_t k) {  // eta^ at the lower-left corner of cell k
      return 0.25 * (eta[k] + eta[nb.w[k]] + eta[nb.s[k]] + eta[nb.s[nb.w[k]]]);
    };
    double m = 0.0;
    for_owned(c, [&](std::size_t k) {
      const double ck = corner(k);
      const double x_face =
          (ax * (eta[k] + eta[nb.w[k]] + bulk(k) + bulk(nb.w[k])) + ay * (corner(nb.n[k]) + ck)) /
          (0.5 * (f.nu[k] + f.nu[nb.w[k]]));
      const double y_face =
          (ay * (eta[k] + eta[nb.s[k]] + bulk(k) + bulk(nb.s[k])) + ax * (corner(nb.e[k]) + ck)) /
          (0.5 * (f.nu[k] + f.nu[nb.s[k]]));
      m = std::max(m, std::max(x_face, y_face));
    });
    r.diffusivity = std::max(r.diffusivity, m / (2.0 * (ax + ay)));
  }
};

}  // namespace

std::unique_ptr<Effect> make_viscosity() {
  return std::make_unique<Viscosity>();
}

}  // namespace viscogas::hydro
