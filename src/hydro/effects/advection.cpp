// advection: the transport of mass, momentum and temperature by the flow.
//   d nu/dtau    = -div(nu w)           mass flux nu_f w_f through each face
//   d p/dtau     = -div(p w)            momentum flux = (mass flux at the momentum CV face)
//                                       x (w reconstructed there), so uniform w is preserved
//   d Theta/dtau = -w.grad Theta = -div(Theta_f w) + Theta div w
// nu_f, Theta_f, w reconstructed upwind-biased with the case's limiter (reconstruct.hpp).
// Flux form throughout: total mass and momentum change only by round-off.
#include <cmath>
#include <viscogas/hydro/effect.hpp>

namespace viscogas::hydro {
namespace {

class Advection final : public Effect {
 public:
  std::string name() const override { return "advection"; }
  Part part() const override { return Part::kExplicit; }
  unsigned needs() const override { return kFaceVelocity; }

  void add(const Context& c, const Fields& f, const Derived& d, Tendency& out) const override {
    const auto& g = c.grid;
    const auto& nb = c.nb;
    const auto n = g.cells();
    const Limiter lim = c.limiter;
    fx_.resize(n);
    fy_.resize(n);
    // Mass and Theta fluxes on x-faces (between w[k] and k) and y-faces (between s[k] and k).
    tfx_.resize(n);
    tfy_.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      const double vx = d.wx[k], vy = d.wy[k];
      const auto w = nb.w[k], s = nb.s[k];
      fx_[k] = vx * face_value(lim, vx, f.nu[nb.ww[k]], f.nu[w], f.nu[k], f.nu[nb.e[k]]);
      fy_[k] = vy * face_value(lim, vy, f.nu[nb.ss[k]], f.nu[s], f.nu[k], f.nu[nb.n[k]]);
      tfx_[k] =
          vx * face_value(lim, vx, f.theta[nb.ww[k]], f.theta[w], f.theta[k], f.theta[nb.e[k]]);
      tfy_[k] =
          vy * face_value(lim, vy, f.theta[nb.ss[k]], f.theta[s], f.theta[k], f.theta[nb.n[k]]);
    }
    const double ihx = 1.0 / g.hx, ihy = 1.0 / g.hy;
    for (std::size_t k = 0; k < n; ++k) {
      out.nu[k] -= (fx_[nb.e[k]] - fx_[k]) * ihx + (fy_[nb.n[k]] - fy_[k]) * ihy;
      out.theta[k] -= (tfx_[nb.e[k]] - tfx_[k]) * ihx + (tfy_[nb.n[k]] - tfy_[k]) * ihy -
                      f.theta[k] * d.divw[k];
    }
    // Momentum p_x on x-face k: CV faces at the cell centre k (east side of x-face k... the
    // centre between x-faces k and e[k]) and at the corners k (south) and n[k] (north).
    //   qxx[k]: flux of p_x through the centre of cell k = (mean mass flux) * w_x upwind in x
    //   qxy[k]: flux of p_x through corner k          = (mean y mass flux) * w_x upwind in y
    qa_.resize(n);
    qb_.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      const double mx = 0.5 * (fx_[k] + fx_[nb.e[k]]);  // x mass flux at centre k
      qa_[k] = mx * face_value(lim, mx, d.wx[nb.w[k]], d.wx[k], d.wx[nb.e[k]], d.wx[nb.ee[k]]);
      const double my =
          0.5 * (fy_[k] + fy_[nb.w[k]]);  // y mass flux at corner k (x-face k, y-face k)
      qb_[k] = my * face_value(lim, my, d.wx[nb.ss[k]], d.wx[nb.s[k]], d.wx[k], d.wx[nb.n[k]]);
    }
    for (std::size_t k = 0; k < n; ++k)
      out.px[k] -= (qa_[k] - qa_[nb.w[k]]) * ihx + (qb_[nb.n[k]] - qb_[k]) * ihy;
    // Momentum p_y on y-face k: through corners k (west) and e[k] (east), and centre k (north).
    for (std::size_t k = 0; k < n; ++k) {
      const double my = 0.5 * (fy_[k] + fy_[nb.n[k]]);  // y mass flux at centre k
      qa_[k] = my * face_value(lim, my, d.wy[nb.s[k]], d.wy[k], d.wy[nb.n[k]], d.wy[nb.nn[k]]);
      const double mx = 0.5 * (fx_[k] + fx_[nb.s[k]]);  // x mass flux at corner k
      qb_[k] = mx * face_value(lim, mx, d.wy[nb.ww[k]], d.wy[nb.w[k]], d.wy[k], d.wy[nb.e[k]]);
    }
    for (std::size_t k = 0; k < n; ++k)
      out.py[k] -= (qb_[nb.e[k]] - qb_[k]) * ihx + (qa_[k] - qa_[nb.s[k]]) * ihy;
  }

  void stability(const Context& c, const Fields&, const Derived& d,
                 StabilityRates& r) const override {
    double m = 0.0;
    for_owned(c, [&](std::size_t k) {
      m = std::max(m, std::abs(d.wx[k]) / c.grid.hx + std::abs(d.wy[k]) / c.grid.hy);
    });
    r.advective = std::max(r.advective, m);
  }

 private:
  // Scratch, reused between evaluations (an Effect is used by one right-hand side).
  mutable std::vector<double> fx_, fy_, tfx_, tfy_, qa_, qb_;
};

}  // namespace

std::unique_ptr<Effect> make_advection() {
  return std::make_unique<Advection>();
}

}  // namespace viscogas::hydro
