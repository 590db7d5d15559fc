#include <algorithm>
#include <cmath>
#include <viscogas/hydro/rhs.hpp>
#include <viscogas/hydro/viscous_stress.hpp>

namespace viscogas::hydro {

RightHandSide::RightHandSide(Grid grid, const Transport& transport, const ReferenceFrame& frame,
                             Limiter limiter, std::vector<std::unique_ptr<Effect>> effects)
    : grid_(grid),
      nb_(grid_),
      layout_(grid_),
      transport_(transport),
      frame_(frame),
      limiter_(limiter),
      effects_(std::move(effects)) {
  for (const auto& e : effects_) needs_all_ |= e->needs();
}

Context RightHandSide::context(double tau) const {
  Context c{grid_, nb_, transport_, limiter_};
  c.tau = tau;
  c.t_h = frame_.temperature(tau);
  c.delta_prime_h = frame_.delta_prime(tau);
  return c;
}

void RightHandSide::face_velocities(const double* y, std::vector<double>& wx,
                                    std::vector<double>& wy) const {
  const auto n = grid_.cells();
  const double* nu = y + layout_.nu();
  const double* px = y + layout_.px();
  const double* py = y + layout_.py();
  wx.resize(n);
  wy.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    wx[k] = px[k] / (0.5 * (nu[k] + nu[nb_.w[k]]));
    wy[k] = py[k] / (0.5 * (nu[k] + nu[nb_.s[k]]));
  }
}

void RightHandSide::derive(const Context& c, const Fields& f, unsigned needs) {
  const auto n = grid_.cells();
  if (needs & kViscousStress) needs |= kFaceVelocity | kTransport;
  derived_.g_hat.resize(n);
  for (std::size_t k = 0; k < n; ++k) derived_.g_hat[k] = transport_.g_hat(f.nu[k]);
  if (needs & kFaceVelocity) {
    auto& d = derived_;
    d.wx.resize(n);
    d.wy.resize(n);
    d.divw.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      d.wx[k] = f.px[k] / (0.5 * (f.nu[k] + f.nu[nb_.w[k]]));
      d.wy[k] = f.py[k] / (0.5 * (f.nu[k] + f.nu[nb_.s[k]]));
    }
    for (std::size_t k = 0; k < n; ++k)
      d.divw[k] = (d.wx[nb_.e[k]] - d.wx[k]) / grid_.hx + (d.wy[nb_.n[k]] - d.wy[k]) / grid_.hy;
  }
  if (needs & (kTemperature | kEos)) {
    derived_.temperature.resize(n);
    derived_.theta01.resize(n);
    const double th = c.t_h;
    for (std::size_t k = 0; k < n; ++k) {
      derived_.temperature[k] = th * f.theta[k];
      derived_.theta01[k] = std::pow(f.theta[k], 0.1);
    }
  }
  if (needs & kTransport) {
    auto& d = derived_;
    d.transport.resize(n);
    d.eta.resize(n);
    d.kappa.resize(n);
    const bool bulk = transport_.has_bulk_viscosity();
    d.eta_bulk.resize(bulk ? n : 0);
    const auto& p = transport_.params();
    const bool corrected =
        p.eta.b1 != 0.0 || p.eta.b2 != 0.0 || p.kappa.b1 != 0.0 || p.kappa.b2 != 0.0;
    const bool prl2004 = p.model == TransportModel::kPrl2004;
    for (std::size_t k = 0; k < n; ++k) {
      const double s = std::sqrt(f.theta[k]);
      const double base = s / d.g_hat[k];  // the paper's eta^ = kappa^
      d.transport[k] = d.eta[k] = d.kappa[k] = base;
      if (!prl2004) {
        const auto m = transport_.density_factors(f.nu[k]);
        d.eta[k] = s * m.eta;
        d.kappa[k] = s * m.kappa;
        d.eta_bulk[k] = s * m.bulk;
      }
      d.eta[k] *= p.eta_scale;
      d.kappa[k] *= p.kappa_scale;
      if (!corrected) continue;
      const double dp = c.delta_prime_h * std::pow(f.theta[k], 0.1);  // delta'(T)
      d.eta[k] *= p.eta.factor(dp);
      d.kappa[k] *= p.kappa.factor(dp);
    }
  }
  if (needs & kEos) {
    derived_.z.resize(n);
    for (std::size_t k = 0; k < n; ++k)
      derived_.z[k] = transport_.compressibility(
          f.nu[k], transport_.typical_restitution(c.delta_prime_h * derived_.theta01[k]));
  }
  if (needs & kViscousStress)
    viscous_stress(c, derived_, derived_.txx, derived_.txy, derived_.shear, derived_.tbulk);
}

void RightHandSide::evaluate(double tau, const double* y, double* dy, Which which, double* dt_fe) {
  ++evaluations_;
  const auto n = grid_.cells();
  std::fill(dy, dy + layout_.size(), 0.0);
  const Context c = context(tau);
  const Fields f{y + layout_.nu(), y + layout_.px(), y + layout_.py(), y + layout_.theta()};
  Tendency out{dy + layout_.nu(), dy + layout_.px(), dy + layout_.py(), dy + layout_.theta()};

  unsigned needs = dt_fe ? stability_needs() : 0u;
  for (const auto& e : effects_) {
    const bool take =
        which == Which::kAll || (which == Which::kExplicit) == (e->part() == Part::kExplicit);
    if (take) needs |= e->needs();
  }
  derive(c, f, needs);
  if (dt_fe) *dt_fe = stable_step(c, f);
  for (const auto& e : effects_) {
    const bool take =
        which == Which::kAll || (which == Which::kExplicit) == (e->part() == Part::kExplicit);
    if (take) e->add(c, f, derived_, out);
  }
  if (which != Which::kImplicit) {
    // Frame terms: -(lambda/2) p and -lambda Theta (zero if the frame does not cool).
    const double lambda = frame_.lambda(tau);
    if (lambda != 0.0) {
      for (std::size_t k = 0; k < n; ++k) {
        out.px[k] -= 0.5 * lambda * f.px[k];
        out.py[k] -= 0.5 * lambda * f.py[k];
        out.theta[k] -= lambda * f.theta[k];
      }
    }
    // Collision clock.
    double mass = 0.0, heat = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      mass += f.nu[k];
      heat += f.nu[k] * f.theta[k];
    }
    dy[layout_.clock()] = 0.5 * std::sqrt(std::max(heat / mass, 0.0));
  }
}

unsigned RightHandSide::stability_needs() const {
  return needs_all_ | kFaceVelocity | kTemperature;
}

double RightHandSide::stable_step(const Context& c, const Fields& f) const {
  const double tau = c.tau;
  StabilityRates r;
  for (const auto& e : effects_) e->stability(c, f, derived_, r);
  const double rate =
      r.advective + r.sound * (1.0 / grid_.hx + 1.0 / grid_.hy) +
      2.0 * r.diffusivity * (1.0 / (grid_.hx * grid_.hx) + 1.0 / (grid_.hy * grid_.hy));
  // Stiff source terms (frame and cooling) are O(delta') ~ 0.05 per unit tau; bound them too.
  const double source = std::abs(frame_.lambda(tau)) * 2.0;
  return 1.0 / std::max(rate + source, 1e-300);
}

}  // namespace viscogas::hydro
