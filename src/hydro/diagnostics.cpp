#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <viscogas/hydro/diagnostics.hpp>

namespace viscogas::hydro {

CentredFields centred_fields(const RightHandSide& rhs, const std::vector<double>& y) {
  const auto& g = rhs.grid();
  const auto& L = rhs.layout();
  const Neighbours& nb = rhs.neighbours();
  std::vector<double> wx, wy;
  rhs.face_velocities(y.data(), wx, wy);
  CentredFields c;
  const auto n = g.cells();
  c.nu.assign(y.begin() + L.nu(), y.begin() + L.nu() + n);
  c.theta.assign(y.begin() + L.theta(), y.begin() + L.theta() + n);
  c.wx.resize(n);
  c.wy.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    c.wx[k] = 0.5 * (wx[k] + wx[nb.e[k]]);
    c.wy[k] = 0.5 * (wy[k] + wy[nb.n[k]]);
  }
  return c;
}

std::vector<CoarseGrain::Overlap> CoarseGrain::overlaps(int cells, int boxes) {
  // In units of the box side: cell i is [i/cells, (i+1)/cells], box b [b/boxes, (b+1)/boxes].
  std::vector<Overlap> out;
  for (int i = 0; i < cells; ++i) {
    const double a = static_cast<double>(i) / cells, b = static_cast<double>(i + 1) / cells;
    for (int q = static_cast<int>(std::floor(a * boxes)); q < boxes && q < b * boxes; ++q) {
      const double lo = std::max(a, static_cast<double>(q) / boxes);
      const double hi = std::min(b, static_cast<double>(q + 1) / boxes);
      if (hi > lo) out.push_back({i, q, (hi - lo) * boxes});
    }
  }
  return out;
}

CoarseGrain::CoarseGrain(const Grid& g, int boxes_per_side)
    : boxes_(boxes_per_side), x_(overlaps(g.nx, boxes_)), y_(overlaps(g.ny, boxes_)) {}

double CoarseGrain::variance(const Grid& g, const double* nu) const {
  const auto n = g.cells();
  if (boxes_ == 0) {
    double mean = 0.0, var = 0.0;
    for (std::size_t k = 0; k < n; ++k) mean += nu[k];
    mean /= static_cast<double>(n);
    for (std::size_t k = 0; k < n; ++k) var += (nu[k] - mean) * (nu[k] - mean);
    return var / static_cast<double>(n);
  }
  // Along x within each row, then along y.
  const auto b = static_cast<std::size_t>(boxes_);
  std::vector<double> rows(b * static_cast<std::size_t>(g.ny), 0.0), box(b * b, 0.0);
  for (int j = 0; j < g.ny; ++j)
    for (const auto& o : x_) rows[j * b + o.box] += o.weight * nu[g.index(o.cell, j)];
  for (const auto& o : y_)
    for (std::size_t q = 0; q < b; ++q) box[o.box * b + q] += o.weight * rows[o.cell * b + q];
  double mean = 0.0, var = 0.0;
  for (double v : box) mean += v;
  mean /= static_cast<double>(b * b);
  for (double v : box) var += (v - mean) * (v - mean);
  return var / static_cast<double>(b * b);
}

Diagnostics diagnose(const RightHandSide& rhs, double tau, const std::vector<double>& y,
                     const std::vector<int>& mode_indices, const CoarseGrain& coarse) {
  const auto& g = rhs.grid();
  const auto& L = rhs.layout();
  const auto n = g.cells();
  const CentredFields c = centred_fields(rhs, y);
  Diagnostics d;
  d.tau = tau;
  d.collisions = y[L.clock()];
  d.time = rhs.frame().time(tau);
  d.t_h_ratio = rhs.frame().temperature_ratio(tau);
  double mass = 0, heat = 0, energy = 0, px = 0, py = 0;
  d.nu_min = d.theta_min = INFINITY;
  d.nu_max = d.theta_max = -INFINITY;
  for (std::size_t k = 0; k < n; ++k) {
    const double nu = c.nu[k], th = c.theta[k];
    if (!std::isfinite(nu) || !std::isfinite(th) || !std::isfinite(y[L.px() + k]) ||
        !std::isfinite(y[L.py() + k]))
      d.finite = false;
    mass += nu;
    heat += nu * th;
    energy += nu * (th + c.wx[k] * c.wx[k] + c.wy[k] * c.wy[k]);
    px += y[L.px() + k];
    py += y[L.py() + k];
    d.nu_min = std::min(d.nu_min, nu);
    d.nu_max = std::max(d.nu_max, nu);
    d.theta_min = std::min(d.theta_min, th);
    d.theta_max = std::max(d.theta_max, th);
  }
  const double area = g.cell_area(), cells = static_cast<double>(n);
  d.mass = mass * area;
  const double vscale = std::sqrt(d.t_h_ratio);
  d.momentum_x = vscale * px * area;
  d.momentum_y = vscale * py * area;
  d.energy_hcs = energy / mass;
  d.mean_theta = heat / mass;
  // Two passes: mean(nu^2) - mean(nu)^2 loses the digits of a small variance (a shear
  // mode's 6e-9 kept ~7 of them).
  const double mean_nu = mass / cells;
  double var = 0.0;
  for (std::size_t k = 0; k < n; ++k) var += (c.nu[k] - mean_nu) * (c.nu[k] - mean_nu);
  d.density_variance = var / cells;
  d.density_variance_cg = coarse.variance(g, y.data() + L.nu());
  // Wave vectors along x: sum each column first, then apply the column's phase.
  std::vector<double> col_r(static_cast<std::size_t>(g.nx), 0.0), col_x(col_r), col_y(col_r);
  if (!mode_indices.empty())
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const auto q = g.index(i, j);
        col_r[i] += c.nu[q] - 1.0;
        col_x[i] += c.wx[q];
        col_y[i] += c.wy[q];
      }
  for (int l : mode_indices) {
    const double k = 2.0 * std::numbers::pi * l / g.lx;
    std::complex<double> r = 0, wpar = 0, wperp = 0;
    for (int i = 0; i < g.nx; ++i) {
      const auto phase = std::polar(1.0, -k * (i + 0.5) * g.hx);
      r += col_r[i] * phase;
      wpar += col_x[i] * phase;
      wperp += col_y[i] * phase;
    }
    d.modes.push_back({l, 2.0 * std::abs(r) / cells, 2.0 * std::abs(wpar) / cells,
                       2.0 * std::abs(wperp) / cells});
  }
  return d;
}

}  // namespace viscogas::hydro
