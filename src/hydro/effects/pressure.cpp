// pressure: the pressure force and the work it does.
//   d p/dtau     = -(1/2) grad(nu Theta Z)    on faces, a difference of centre values (flux
//                                             form: total momentum is unchanged)
//   d Theta/dtau = -Theta Z div w             at centres
// Z = 1 (eos "ideal", the paper's linear analysis) or the Enskog factor (transport.hpp).
#include <cmath>
#include <viscogas/hydro/effect.hpp>

namespace viscogas::hydro {
namespace {

class Pressure final : public Effect {
 public:
  std::string name() const override { return "pressure"; }
  Part part() const override { return Part::kExplicit; }
  unsigned needs() const override { return kFaceVelocity | kEos | kTemperature; }

  void add(const Context& c, const Fields& f, const Derived& d, Tendency& out) const override {
    const auto n = c.grid.cells();
    pi_.resize(n);
    for (std::size_t k = 0; k < n; ++k) pi_[k] = f.nu[k] * f.theta[k] * d.z[k];
    const double ax = 0.5 / c.grid.hx, ay = 0.5 / c.grid.hy;
    for (std::size_t k = 0; k < n; ++k) {
      out.px[k] -= ax * (pi_[k] - pi_[c.nb.w[k]]);
      out.py[k] -= ay * (pi_[k] - pi_[c.nb.s[k]]);
      out.theta[k] -= f.theta[k] * d.z[k] * d.divw[k];
    }
  }

  void stability(const Context& c, const Fields& f, const Derived& d,
                 StabilityRates& r) const override {
    double m = 0.0;
    for_owned(c, [&](std::size_t k) {
      m = std::max(m, c.transport.sound_speed2(
                          f.nu[k], f.theta[k],
                          c.transport.typical_restitution(c.delta_prime_h * d.theta01[k])));
    });
    r.sound = std::max(r.sound, std::sqrt(m));
  }

 private:
  mutable std::vector<double> pi_;
};

}  // namespace

std::unique_ptr<Effect> make_pressure() {
  return std::make_unique<Pressure>();
}

}  // namespace viscogas::hydro
