#include <algorithm>
#include <cmath>
#include <viscogas/hydro/decomposition.hpp>
#include <viscogas/hydro/rhs.hpp>
#include <viscogas/hydro/viscous_stress.hpp>

namespace viscogas::hydro {

RightHandSide::RightHandSide(Grid grid, const Transport& transport, const ReferenceFrame& frame,
                             Limiter limiter, std::vector<std::unique_ptr<Effect>> effects,
                             const Decomposition* decomposition)
    : grid_(grid),
      dec_(decomposition),
      block_(dec_ ? dec_->block() : grid_),
      nb_(block_),
      owned_(dec_ ? dec_->owned() : OwnedCells{0, grid_.nx, 0, grid_.ny}),
      layout_(owned_.count()),
      transport_(transport),
      frame_(frame),
      limiter_(limiter),
      effects_(std::move(effects)) {
  for (const auto& e : effects_) {
    needs_all_ |= e->needs();
    parts_.push_back(e->part());
  }
  if (dec_) {
    padded_.resize(4 * block_.cells());
    padded_dy_.resize(4 * block_.cells());
  }
}

bool RightHandSide::has_implicit() const {
  return std::find(parts_.begin(), parts_.end(), Part::kImplicit) != parts_.end();
}

void RightHandSide::set_implicit(const std::vector<std::string>& names) {
  for (std::size_t q = 0; q < effects_.size(); ++q)
    parts_[q] = std::find(names.begin(), names.end(), effects_[q]->name()) != names.end()
                    ? Part::kImplicit
                    : Part::kExplicit;
}

OwnedCells RightHandSide::owned_global() const {
  if (!dec_) return owned_;
  return {dec_->i0(), dec_->i0() + dec_->ni(), dec_->j0(), dec_->j0() + dec_->nj()};
}

Context RightHandSide::context(double tau) const {
  Context c{block_, nb_, owned_, transport_, limiter_};
  c.tau = tau;
  c.t_h = frame_.temperature(tau);
  c.delta_prime_h = frame_.delta_prime(tau);
  return c;
}

Fields RightHandSide::block_fields(const double* y, std::vector<double>& scratch) const {
  const auto n = layout_.n;
  if (!dec_) return {y + layout_.nu(), y + layout_.px(), y + layout_.py(), y + layout_.theta()};
  const auto nb = block_.cells();
  scratch.resize(4 * nb);
  double* f[4] = {scratch.data(), scratch.data() + nb, scratch.data() + 2 * nb,
                  scratch.data() + 3 * nb};
  for (std::size_t q = 0; q < 4; ++q) dec_->to_block(y + q * n, f[q]);
  dec_->exchange(f);
  return {f[0], f[1], f[2], f[3]};
}

void RightHandSide::face_velocities(const Fields& f, std::vector<double>& wx,
                                    std::vector<double>& wy) const {
  const auto n = block_.cells();
  wx.resize(n);
  wy.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    wx[k] = f.px[k] / (0.5 * (f.nu[k] + f.nu[nb_.w[k]]));
    wy[k] = f.py[k] / (0.5 * (f.nu[k] + f.nu[nb_.s[k]]));
  }
}

void RightHandSide::sum(std::span<double> v) const {
  if (dec_) dec_->sum(v);
}
void RightHandSide::max(std::span<double> v) const {
  if (dec_) dec_->max(v);
}
void RightHandSide::min(std::span<double> v) const {
  if (dec_) dec_->min(v);
}

void RightHandSide::derive(const Context& c, const Fields& f, unsigned needs) {
  const auto n = block_.cells();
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
      d.divw[k] = (d.wx[nb_.e[k]] - d.wx[k]) / block_.hx + (d.wy[nb_.n[k]] - d.wy[k]) / block_.hy;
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
  const auto n = layout_.n;
  const Context c = context(tau);
  const Fields f = block_fields(y, padded_);
  // The tendencies on the block: dy itself when serial; else on the padded block, whose
  // owned cells go to dy at the end.
  double* t = dec_ ? padded_dy_.data() : dy;
  const auto nb = block_.cells();
  std::fill(t, t + 4 * nb, 0.0);
  Tendency out{t, t + nb, t + 2 * nb, t + 3 * nb};

  unsigned needs = dt_fe ? stability_needs() : 0u;
  auto take = [&](std::size_t q) {
    return which == Which::kAll || (which == Which::kExplicit) == (parts_[q] == Part::kExplicit);
  };
  for (std::size_t q = 0; q < effects_.size(); ++q)
    if (take(q)) needs |= effects_[q]->needs();
  derive(c, f, needs);
  if (dt_fe) *dt_fe = stable_step(c, f);
  for (std::size_t q = 0; q < effects_.size(); ++q)
    if (take(q)) effects_[q]->add(c, f, derived_, out);
  if (which != Which::kImplicit) {
    // Frame terms: -(lambda/2) p and -lambda Theta (zero if the frame does not cool).
    const double lambda = frame_.lambda(tau);
    if (lambda != 0.0) {
      for (std::size_t k = 0; k < nb; ++k) {
        out.px[k] -= 0.5 * lambda * f.px[k];
        out.py[k] -= 0.5 * lambda * f.py[k];
        out.theta[k] -= lambda * f.theta[k];
      }
    }
  }
  if (dec_)
    for (std::size_t q = 0; q < 4; ++q) dec_->from_block(t + q * nb, dy + q * n);
  dy[layout_.clock()] = 0.0;
  if (which != Which::kImplicit) dy[layout_.clock()] = clock_rate(c, f);
}

double RightHandSide::clock_rate(const Context& c, const Fields& f) const {
  if (reproducible_) {
    // Mass and heat in fixed point (decomposition.hpp), the same bits whatever the number of
    // ranks. First the bounds: max nu, max nu Theta, and -min of both with a sum that is not
    // finite if a value is not (one branch-free pass).
    double top_mass = 0.0, top_heat = 0.0, negative = -INFINITY, all = 0.0;
    for_owned(c, [&](std::size_t k) {
      const double heat = f.nu[k] * f.theta[k];
      top_mass = std::max(top_mass, f.nu[k]);
      top_heat = std::max(top_heat, heat);
      negative = std::max(negative, -std::min(f.nu[k], heat));
      all += heat;
    });
    double bound[4] = {top_mass, top_heat, negative, std::isfinite(all) ? 0.0 : 1.0};
    max(bound);
    if (bound[3] == 0.0 && bound[2] <= 0.0 && bound[0] > 0.0 && bound[1] > 0.0) {
      const double scale_mass = fixed_point_scale(bound[0]),
                   scale_heat = fixed_point_scale(bound[1]);
      FixedPointSum mass = 0, heat = 0;
      for_owned(c, [&](std::size_t k) {
        mass += to_fixed_point(f.nu[k] * scale_mass);
        heat += to_fixed_point(f.nu[k] * f.theta[k] * scale_heat);
      });
      FixedPointSum sums[2] = {mass, heat};
      if (dec_) dec_->sum_fixed(sums);
      return 0.5 * std::sqrt(from_fixed_point(sums[1], scale_heat) /
                             from_fixed_point(sums[0], scale_mass));
    }
    // A state that a step will refuse (a negative or non-finite value): the plain sums below.
  }
  // Plain sums: serial runs that do not ask for reproducible_sums() (the cheapest).
  double sums[2] = {0.0, 0.0};  // mass, heat
  for_owned(c, [&](std::size_t k) {
    sums[0] += f.nu[k];
    sums[1] += f.nu[k] * f.theta[k];
  });
  sum(sums);
  return 0.5 * std::sqrt(std::max(sums[1] / sums[0], 0.0));
}

const Derived& RightHandSide::derived_at(double tau, const double* y, unsigned needs) {
  const Context c = context(tau);
  derive(c, block_fields(y, padded_), needs);
  return derived_;
}

unsigned RightHandSide::stability_needs() const {
  return needs_all_ | kFaceVelocity | kTemperature;
}

double RightHandSide::stable_step(const Context& c, const Fields& f) const {
  const double tau = c.tau;
  StabilityRates r;
  for (const auto& e : effects_) e->stability(c, f, derived_, r);
  double rates[3] = {r.advective, r.sound, r.diffusivity};
  max(rates);
  r = {rates[0], rates[1], rates[2]};
  const double rate =
      r.advective + r.sound * (1.0 / grid_.hx + 1.0 / grid_.hy) +
      2.0 * r.diffusivity * (1.0 / (grid_.hx * grid_.hx) + 1.0 / (grid_.hy * grid_.hy));
  // Stiff source terms (frame and cooling) are O(delta') ~ 0.05 per unit tau; bound them too.
  const double source = std::abs(frame_.lambda(tau)) * 2.0;
  const double diffusive =
      2.0 * r.diffusivity * (1.0 / (grid_.hx * grid_.hx) + 1.0 / (grid_.hy * grid_.hy));
  last_bounds_ = {1.0 / std::max(rate - diffusive + source, 1e-300),
                  1.0 / std::max(diffusive, 1e-300)};
  return 1.0 / std::max(rate + source, 1e-300);
}

}  // namespace viscogas::hydro
