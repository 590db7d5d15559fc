// density_heat_flux: the heat flux driven by density gradients, specific to granular gases
// (paper Eq. 6, fifth term; mu = mu1 delta'(T) (T/n) kappa, physics.md s.4).
//   d Theta/dtau = (4 mu1 delta'_h / nu) div(m^ grad nu),  m^ = Theta^1.1 kappa^ / nu
//                  x (1 + mu_b1 delta' + mu_b2 delta'^2),  m^ on a face = mean of its cells;
//                  kappa^ here is the leading-order one: mu carries its own correction.
// Only for viscoelastic particles (mu = O(delta')); linearised it gives -4 mu1 k^2 delta' rho
// of Eq. (Fmodes3).
#include <cmath>
#include <viscogas/hydro/effect.hpp>

namespace viscogas::hydro {
namespace {

class DensityHeatFlux final : public Effect {
 public:
  std::string name() const override { return "density_heat_flux"; }
  Part part() const override { return Part::kImplicit; }
  unsigned needs() const override { return kTransport | kTemperature; }

  void add(const Context& c, const Fields& f, const Derived& d, Tendency& out) const override {
    const auto& nb = c.nb;
    const auto n = c.grid.cells();
    const auto& corr = c.transport.params().mu;
    m_.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      const double dp = c.delta_prime_h * d.theta01[k];  // delta'(T), delta' ~ T^(1/10)
      m_[k] = f.theta[k] * d.theta01[k] * d.transport[k] / f.nu[k] * corr.factor(dp);
    }
    const double coeff = 4.0 * c.transport.params().mu1 * c.delta_prime_h;
    const double ax = 1.0 / (c.grid.hx * c.grid.hx), ay = 1.0 / (c.grid.hy * c.grid.hy);
    const double* nu = f.nu;
    for (std::size_t k = 0; k < n; ++k) {
      const auto e = nb.e[k], w = nb.w[k], nn = nb.n[k], s = nb.s[k];
      const double div =
          ax * (0.5 * (m_[e] + m_[k]) * (nu[e] - nu[k]) - 0.5 * (m_[k] + m_[w]) * (nu[k] - nu[w])) +
          ay *
              (0.5 * (m_[nn] + m_[k]) * (nu[nn] - nu[k]) - 0.5 * (m_[k] + m_[s]) * (nu[k] - nu[s]));
      out.theta[k] += coeff / nu[k] * div;
    }
  }

 private:
  mutable std::vector<double> m_;
};

}  // namespace

std::unique_ptr<Effect> make_density_heat_flux() {
  return std::make_unique<DensityHeatFlux>();
}

}  // namespace viscogas::hydro
