#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <span>
#include <numbers>
#include <viscogas/hydro/diagnostics.hpp>

namespace viscogas::hydro {

CentredFields centred_fields(const RightHandSide& rhs, const std::vector<double>& y) {
  const Grid& b = rhs.block();
  const Neighbours& nb = rhs.neighbours();
  std::vector<double> scratch, wx, wy;
  const Fields f = rhs.block_fields(y.data(), scratch);
  rhs.face_velocities(f, wx, wy);
  const OwnedCells o = rhs.owned();
  const auto n = o.count();
  CentredFields c;
  c.nu.resize(n);
  c.theta.resize(n);
  c.wx.resize(n);
  c.wy.resize(n);
  std::size_t q = 0;  // owned cells in order: the compact layout
  for (int j = o.j0; j < o.j1; ++j)
    for (int i = o.i0; i < o.i1; ++i, ++q) {
      const auto k = b.index(i, j);
      c.nu[q] = f.nu[k];
      c.theta[q] = f.theta[k];
      c.wx[q] = 0.5 * (wx[k] + wx[nb.e[k]]);
      c.wy[q] = 0.5 * (wy[k] + wy[nb.n[k]]);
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
  return variance(g, OwnedCells{0, g.nx, 0, g.ny}, nu, [](std::span<double>) {});
}

double CoarseGrain::variance(const Grid& g, OwnedCells block, const double* nu,
                             const std::function<void(std::span<double>)>& sum) const {
  const auto ni = static_cast<std::size_t>(block.i1 - block.i0);
  const auto n = block.count();
  if (boxes_ == 0) {
    double mean = 0.0, var = 0.0;
    for (std::size_t k = 0; k < n; ++k) mean += nu[k];
    sum({&mean, 1});
    mean /= static_cast<double>(g.cells());
    for (std::size_t k = 0; k < n; ++k) var += (nu[k] - mean) * (nu[k] - mean);
    sum({&var, 1});
    return var / static_cast<double>(g.cells());
  }
  // Along x within each row, then along y; then the partial boxes of every rank summed.
  const auto b = static_cast<std::size_t>(boxes_);
  std::vector<double> rows(b * static_cast<std::size_t>(g.ny), 0.0), box(b * b, 0.0);
  for (int j = block.j0; j < block.j1; ++j)
    for (const auto& o : x_)
      if (o.cell >= block.i0 && o.cell < block.i1)
        rows[j * b + o.box] += o.weight * nu[(j - block.j0) * ni + (o.cell - block.i0)];
  for (const auto& o : y_)
    if (o.cell >= block.j0 && o.cell < block.j1)
      for (std::size_t q = 0; q < b; ++q) box[o.box * b + q] += o.weight * rows[o.cell * b + q];
  sum(box);
  double mean = 0.0, var = 0.0;
  for (double v : box) mean += v;
  mean /= static_cast<double>(b * b);
  for (double v : box) var += (v - mean) * (v - mean);
  return var / static_cast<double>(b * b);
}

Diagnostics diagnose(const RightHandSide& rhs, double tau, const std::vector<double>& y,
                     const std::vector<int>& mode_indices, const CoarseGrain& coarse) {
  // Every rank's owned cells (all cells when serial), then sums, minima and maxima over the
  // ranks: the same diagnostics on every rank.
  const auto& g = rhs.grid();
  const auto& L = rhs.layout();
  const auto n = L.n;
  const OwnedCells block = rhs.owned_global();
  const CentredFields c = centred_fields(rhs, y);
  Diagnostics d;
  d.tau = tau;
  d.collisions = y[L.clock()];
  d.time = rhs.frame().time(tau);
  d.t_h_ratio = rhs.frame().temperature_ratio(tau);
  double sums[6] = {0, 0, 0, 0, 0, 0};  // mass, heat, energy, p_x, p_y, non-finite cells
  double low[2] = {INFINITY, INFINITY}, high[2] = {-INFINITY, -INFINITY};  // nu, Theta
  for (std::size_t k = 0; k < n; ++k) {
    const double nu = c.nu[k], th = c.theta[k];
    if (!std::isfinite(nu) || !std::isfinite(th) || !std::isfinite(y[L.px() + k]) ||
        !std::isfinite(y[L.py() + k]))
      sums[5] += 1.0;
    sums[0] += nu;
    sums[1] += nu * th;
    sums[2] += nu * (th + c.wx[k] * c.wx[k] + c.wy[k] * c.wy[k]);
    sums[3] += y[L.px() + k];
    sums[4] += y[L.py() + k];
    low[0] = std::min(low[0], nu);
    high[0] = std::max(high[0], nu);
    low[1] = std::min(low[1], th);
    high[1] = std::max(high[1], th);
  }
  rhs.sum(sums);
  rhs.min(low);
  rhs.max(high);
  const double mass = sums[0];
  d.finite = sums[5] == 0.0;
  d.nu_min = low[0], d.theta_min = low[1], d.nu_max = high[0], d.theta_max = high[1];
  const double area = g.cell_area(), cells = static_cast<double>(g.cells());
  d.mass = mass * area;
  const double vscale = std::sqrt(d.t_h_ratio);
  d.momentum_x = vscale * sums[3] * area;
  d.momentum_y = vscale * sums[4] * area;
  d.energy_hcs = sums[2] / mass;
  d.mean_theta = sums[1] / mass;
  // Two passes: mean(nu^2) - mean(nu)^2 loses the digits of a small variance (a shear
  // mode's 6e-9 kept ~7 of them).
  const double mean_nu = mass / cells;
  double var = 0.0;
  for (std::size_t k = 0; k < n; ++k) var += (c.nu[k] - mean_nu) * (c.nu[k] - mean_nu);
  rhs.sum({&var, 1});
  d.density_variance = var / cells;
  d.density_variance_cg = coarse.variance(g, block, y.data() + L.nu(),
                                          [&](std::span<double> v) { rhs.sum(v); });
  if (mode_indices.empty()) return d;
  // Wave vectors along x: sum each (owned part of a) column first, then apply the column's
  // phase; the real and imaginary parts of every mode summed over the ranks.
  const auto ni = static_cast<std::size_t>(block.i1 - block.i0);
  std::vector<double> col_r(ni, 0.0), col_x(col_r), col_y(col_r);
  for (int j = block.j0; j < block.j1; ++j)
    for (std::size_t i = 0; i < ni; ++i) {
      const auto q = static_cast<std::size_t>(j - block.j0) * ni + i;
      col_r[i] += c.nu[q] - 1.0;
      col_x[i] += c.wx[q];
      col_y[i] += c.wy[q];
    }
  std::vector<double> parts;  // per mode: rho, w_par, w_perp, each real and imaginary
  for (int l : mode_indices) {
    const double k = 2.0 * std::numbers::pi * l / g.lx;
    std::complex<double> r = 0, wpar = 0, wperp = 0;
    for (std::size_t i = 0; i < ni; ++i) {
      const auto phase = std::polar(1.0, -k * (static_cast<double>(block.i0 + i) + 0.5) * g.hx);
      r += col_r[i] * phase;
      wpar += col_x[i] * phase;
      wperp += col_y[i] * phase;
    }
    parts.insert(parts.end(), {r.real(), r.imag(), wpar.real(), wpar.imag(), wperp.real(),
                               wperp.imag()});
  }
  rhs.sum(parts);
  for (std::size_t m = 0; m < mode_indices.size(); ++m) {
    const double* p = parts.data() + 6 * m;
    // sum f e^{-i k x} = sum f cos(k x) - i sum f sin(k x): cos part 2 re / N, sin part -2 im / N.
    d.modes.push_back({mode_indices[m], 2.0 * std::abs(std::complex<double>(p[0], p[1])) / cells,
                       2.0 * std::abs(std::complex<double>(p[2], p[3])) / cells,
                       2.0 * std::abs(std::complex<double>(p[4], p[5])) / cells,
                       2.0 * p[0] / cells, -2.0 * p[1] / cells, 2.0 * p[2] / cells,
                       -2.0 * p[3] / cells, 2.0 * p[4] / cells, -2.0 * p[5] / cells});
  }
  return d;
}

}  // namespace viscogas::hydro
