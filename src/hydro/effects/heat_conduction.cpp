// heat_conduction: Fourier heat flux (paper Eq. 6, fourth term).
//   d Theta/dtau = (4/nu) div(kappa^ grad Theta),  kappa^ on a face = mean of its two cells.
// The factor 4 is kappa_h / (n_h omega_h l0^2 / 2) = 2 x 2. kappa^ includes the case's
// kappa_b1, kappa_b2 corrections (Derived::kappa).
#include <viscogas/hydro/effect.hpp>

namespace viscogas::hydro {
namespace {

class HeatConduction final : public Effect {
 public:
  std::string name() const override { return "heat_conduction"; }
  Part part() const override { return Part::kImplicit; }
  unsigned needs() const override { return kTransport; }

  void add(const Context& c, const Fields& f, const Derived& d, Tendency& out) const override {
    const auto& nb = c.nb;
    const double ax = 1.0 / (c.grid.hx * c.grid.hx), ay = 1.0 / (c.grid.hy * c.grid.hy);
    const auto& kap = d.kappa;
    const double* th = f.theta;
    for (std::size_t k = 0; k < c.grid.cells(); ++k) {
      const auto e = nb.e[k], w = nb.w[k], n = nb.n[k], s = nb.s[k];
      const double div = ax * (0.5 * (kap[e] + kap[k]) * (th[e] - th[k]) -
                               0.5 * (kap[k] + kap[w]) * (th[k] - th[w])) +
                         ay * (0.5 * (kap[n] + kap[k]) * (th[n] - th[k]) -
                               0.5 * (kap[k] + kap[s]) * (th[k] - th[s]));
      out.theta[k] += 4.0 / f.nu[k] * div;
    }
  }

  // The forward-Euler bound of this stencil: Theta_k's own coefficient in add(), the face
  // kappa^ (means) over the cell's nu, reported as the diffusivity D for which
  // 2 D (1/hx^2 + 1/hy^2) equals it. (A cell's own 4 kappa^_k / nu_k is not a bound: a dilute
  // cell beside a hot or dense one sees a face kappa^ up to ~half its neighbour's.)
  void stability(const Context& c, const Fields& f, const Derived& d,
                 StabilityRates& r) const override {
    const auto& nb = c.nb;
    const auto& kap = d.kappa;
    const double ax = 1.0 / (c.grid.hx * c.grid.hx), ay = 1.0 / (c.grid.hy * c.grid.hy);
    double m = 0.0;
    for_owned(c, [&](std::size_t k) {
      const double own = ax * (0.5 * (kap[nb.e[k]] + kap[nb.w[k]]) + kap[k]) +
                         ay * (0.5 * (kap[nb.n[k]] + kap[nb.s[k]]) + kap[k]);
      m = std::max(m, 4.0 * own / f.nu[k]);
    });
    r.diffusivity = std::max(r.diffusivity, m / (2.0 * (ax + ay)));
  }
};

}  // namespace

std::unique_ptr<Effect> make_heat_conduction() {
  return std::make_unique<HeatConduction>();
}

}  // namespace viscogas::hydro
