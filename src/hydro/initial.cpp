#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <map>
#include <numbers>
#include <random>
#include <stdexcept>
#include <tuple>
#include <viscogas/hydro/initial.hpp>

namespace viscogas::hydro {
namespace {

// Uniform, Gaussian (Box-Muller) and gamma numbers from one mt19937_64 stream.
class RandomStream {
 public:
  explicit RandomStream(std::uint64_t seed) : eng_(seed) {}
  double gaussian() {  // Box-Muller
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = uniform();
    const double u2 = static_cast<double>(eng_() >> 11) * 0x1.0p-53;
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * std::numbers::pi * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * std::numbers::pi * u2);
  }
  double uniform() { return (static_cast<double>(eng_() >> 11) + 1.0) * 0x1.0p-53; }  // (0, 1]
  // Gamma(shape a, scale 1): Marsaglia and Tsang, "A simple method for generating gamma
  // variables", ACM Trans. Math. Softw. 26, 363 (2000), their Sect. 6 for a < 1.
  double gamma(double a) {
    if (a < 1.0) return gamma(a + 1.0) * std::pow(uniform(), 1.0 / a);
    const double d = a - 1.0 / 3.0, c = 1.0 / std::sqrt(9.0 * d);
    for (;;) {
      const double x = gaussian(), v0 = 1.0 + c * x;
      if (v0 <= 0.0) continue;
      const double v = v0 * v0 * v0;
      if (std::log(uniform()) < 0.5 * x * x + d - d * v + d * std::log(v)) return d * v;
    }
  }

 private:
  std::mt19937_64 eng_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

void remove_mean(std::vector<double>& y, std::size_t offset, std::size_t n, double target) {
  double m = 0.0;
  for (std::size_t k = 0; k < n; ++k) m += y[offset + k];
  m = m / static_cast<double>(n) - target;
  for (std::size_t k = 0; k < n; ++k) y[offset + k] -= m;
}

// splitmix64's finaliser (Steele, Lea, Flood, OOPSLA 2014): a well-mixed 64-bit hash.
std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// The random numbers of one mode of one field depend on (seed, field, m_x, m_y) alone.
RandomStream mode_stream(std::uint64_t seed, int field, int mx, int my) {
  std::uint64_t h = mix(seed);
  for (std::int64_t v : {std::int64_t{field}, std::int64_t{mx}, std::int64_t{my}})
    h = mix(h ^ static_cast<std::uint64_t>(v));
  return RandomStream(h);
}

// Whether mode (m_x, m_y) of an lx x ly box has |k| <= 2 pi / cutoff: |m/L|^2 <= 1/cutoff^2.
bool within_cutoff(int mx, int my, double lx, double ly, double cutoff) {
  const double qx = mx / lx, qy = my / ly;
  return qx * qx + qy * qy <= 1.0 / (cutoff * cutoff);
}

struct Mode {
  int mx, my;
  std::complex<double> a;
};

// f(x_i, y_j) = Re sum a e^{i (kx x_i + ky y_j)} at x_i = (i + ox) hx, y_j = (j + oy) hy:
// summed over m_y for each m_x and row first, then over m_x.
std::vector<double> sample(const Grid& g, const std::vector<Mode>& modes, double ox, double oy) {
  std::map<int, std::vector<const Mode*>> by_mx;
  for (const auto& m : modes) by_mx[m.mx].push_back(&m);
  const double two_pi = 2.0 * std::numbers::pi;
  std::vector<double> f(g.cells(), 0.0);
  std::vector<std::complex<double>> row(static_cast<std::size_t>(g.ny));
  for (const auto& [mx, list] : by_mx) {
    std::fill(row.begin(), row.end(), 0.0);
    for (int j = 0; j < g.ny; ++j) {
      const double y = (j + oy) * g.hy;
      for (const Mode* m : list) row[j] += m->a * std::polar(1.0, two_pi * m->my * y / g.ly);
    }
    for (int i = 0; i < g.nx; ++i) {
      const auto phase = std::polar(1.0, two_pi * mx * (i + ox) * g.hx / g.lx);
      for (int j = 0; j < g.ny; ++j) f[g.index(i, j)] += (row[j] * phase).real();
    }
  }
  return f;
}

void thermal_modes(const Grid& g, const InitialCondition& ic, std::vector<double>& y) {
  const StateLayout L(g);
  const auto n = g.cells();
  const ModeRange range = thermal_mode_range(g.lx, g.ly, ic.cutoff);
  if (2 * range.mx >= g.nx || 2 * range.my >= g.ny) {
    char what[400];
    std::snprintf(what, sizeof what,
                  "the thermal modes reach wave index %d along x and %d along y, which %d x %d "
                  "cells do not resolve (it needs nx > %d, ny > %d): raise hydro.initial.cutoff "
                  "or hydro.nx, hydro.ny",
                  range.mx, range.my, g.nx, g.ny, 2 * range.mx, 2 * range.my);
    throw std::invalid_argument(what);
  }
  const double s2 = ic.scale * ic.scale / ic.disks;
  // Fields: 0 density, 1 temperature, 2 w_x, 3 w_y; mean squares of their coefficients.
  const double mean_square[4] = {s2 * ic.structure_factor, s2, 0.5 * s2, 0.5 * s2};
  std::vector<Mode> modes[4];
  for (int my = 0; my <= range.my; ++my)
    for (int mx = -range.mx; mx <= range.mx; ++mx) {
      if ((my == 0 && mx <= 0) || !within_cutoff(mx, my, g.lx, g.ly, ic.cutoff))
        continue;  // one of k, -k
      for (int field = 0; field < 4; ++field) {
        RandomStream r = mode_stream(ic.seed, field, mx, my);
        const double sd = std::sqrt(0.5 * mean_square[field]);
        const std::complex<double> a(sd * r.gaussian(), sd * r.gaussian());
        modes[field].push_back({mx, my, a});
        modes[field].push_back({-mx, -my, std::conj(a)});
      }
    }
  const auto rho = sample(g, modes[0], 0.5, 0.5), theta = sample(g, modes[1], 0.5, 0.5),
             wx = sample(g, modes[2], 0.0, 0.5), wy = sample(g, modes[3], 0.5, 0.0);
  double nu_min = INFINITY, theta_min = INFINITY;
  for (std::size_t c = 0; c < n; ++c) {
    y[L.nu() + c] = 1.0 + rho[c];
    y[L.theta() + c] = ic.theta0 * (1.0 + theta[c]);
    nu_min = std::min(nu_min, y[L.nu() + c]);
    theta_min = std::min(theta_min, y[L.theta() + c]);
  }
  if (!(nu_min > 0.0) || !(theta_min > 0.0)) {
    char what[400];
    std::snprintf(what, sizeof what,
                  "the thermal modes of %.4g disks drew nu = %.3g, Theta / theta0 = %.3g at their "
                  "lowest (%ld modes, each with 1/N of the variance): lower "
                  "hydro.initial.noise_scale, or raise hydro.initial.cutoff (fewer modes) or gas.N",
                  ic.disks, nu_min, theta_min / ic.theta0, range.count);
    throw std::invalid_argument(what);
  }
  // No k = 0 mode: the mean density is 1 up to round-off, which goes too.
  remove_mean(y, L.nu(), n, 1.0);
  // p = (face-mean nu) w, as the right-hand side reads w = p / (face-mean nu), then a uniform
  // velocity -P / M on every face so that the total momentum is zero: that changes no mode.
  const Neighbours nb(g);
  for (auto [p, w, side] : {std::tuple{L.px(), &wx, &nb.w}, std::tuple{L.py(), &wy, &nb.s}}) {
    double mom = 0.0, mass = 0.0;
    for (std::size_t c = 0; c < n; ++c) {
      const double nf = 0.5 * (y[L.nu() + c] + y[L.nu() + (*side)[c]]);
      mom += nf * (*w)[c];
      mass += nf;
    }
    const double shift = mom / mass;
    for (std::size_t c = 0; c < n; ++c)
      y[p + c] = 0.5 * (y[L.nu() + c] + y[L.nu() + (*side)[c]]) * ((*w)[c] - shift);
  }
}

}  // namespace

ModeRange thermal_mode_range(double lx, double ly, double cutoff) {
  ModeRange r;
  r.mx = static_cast<int>(std::floor(lx / cutoff));
  r.my = static_cast<int>(std::floor(ly / cutoff));
  for (int my = -r.my; my <= r.my; ++my)
    for (int mx = -r.mx; mx <= r.mx; ++mx)
      r.count += (mx != 0 || my != 0) && within_cutoff(mx, my, lx, ly, cutoff);
  return r;
}

void set_initial_state(const Grid& g, const InitialCondition& ic, std::vector<double>& y) {
  const StateLayout L(g);
  const auto n = g.cells();
  y.assign(L.size(), 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    y[L.nu() + k] = 1.0;
    y[L.theta() + k] = ic.theta0;
  }
  const double k = 2.0 * std::numbers::pi * ic.mode_index / g.lx;
  if (ic.kind == "uniform") {
  } else if (ic.kind == "thermal_noise") {
    RandomStream random(ic.seed);
    const double s_rho = ic.scale / std::sqrt(ic.particles_per_cell);
    const double s_w = ic.scale / std::sqrt(2.0 * ic.particles_per_cell);
    const bool use_gamma = ic.density_noise == "gamma";
    if (use_gamma) {  // mean 1, variance s_rho^2, positive (unless a draw underflows to 0)
      const double shape = 1.0 / (s_rho * s_rho);
      for (std::size_t c = 0; c < n; ++c) y[L.nu() + c] = random.gamma(shape) / shape;
      double mean = 0.0;
      for (std::size_t c = 0; c < n; ++c) mean += y[L.nu() + c];
      mean /= static_cast<double>(n);
      for (std::size_t c = 0; c < n; ++c) y[L.nu() + c] /= mean;
    } else if (ic.density_noise == "gaussian") {
      for (std::size_t c = 0; c < n; ++c) y[L.nu() + c] = 1.0 + s_rho * random.gaussian();
      remove_mean(y, L.nu(), n, 1.0);
    } else {
      throw std::invalid_argument("unknown density noise: " + ic.density_noise);
    }
    std::size_t bad = 0;
    for (std::size_t c = 0; c < n; ++c) bad += !(y[L.nu() + c] > 0.0);
    if (bad > 0) {
      char what[320];
      std::snprintf(what, sizeof what,
                    "thermal noise drew a non-positive density in %zu of %zu cells: at %.3g "
                    "disks per cell its spread is %.3g; %s",
                    bad, n, ic.particles_per_cell, s_rho,
                    use_gamma ? "gamma draws this small underflow: use fewer cells or lower "
                                "hydro.initial.noise_scale"
                              : "set hydro.initial.density_noise = \"gamma\" (the same mean and "
                                "variance, always positive) or lower hydro.initial.noise_scale");
      throw std::invalid_argument(what);
    }
    for (std::size_t c = 0; c < n; ++c) y[L.px() + c] = s_w * random.gaussian();
    for (std::size_t c = 0; c < n; ++c) y[L.py() + c] = s_w * random.gaussian();
    remove_mean(y, L.px(), n, 0.0);
    remove_mean(y, L.py(), n, 0.0);
    // p = nu w on faces: the drawn numbers are taken as the face momenta directly.
  } else if (ic.kind == "thermal_modes") {
    thermal_modes(g, ic, y);
  } else if (ic.kind == "shear_mode" || ic.kind == "longitudinal_mode" ||
             ic.kind == "density_mode" || ic.kind == "temperature_mode") {
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const auto c = g.index(i, j);
        if (ic.kind == "shear_mode") {  // w_y on y-faces at x = (i + 1/2) hx; nu = 1 there
          y[L.py() + c] = ic.amplitude * std::sin(k * (i + 0.5) * g.hx);
        } else if (ic.kind == "longitudinal_mode") {  // w_x on x-faces at x = i hx
          y[L.px() + c] = ic.amplitude * std::sin(k * i * g.hx);
        } else if (ic.kind == "temperature_mode") {
          y[L.theta() + c] = ic.theta0 * (1.0 + ic.amplitude * std::cos(k * (i + 0.5) * g.hx));
        } else {
          y[L.nu() + c] = 1.0 + ic.amplitude * std::cos(k * (i + 0.5) * g.hx);
        }
      }
  } else {
    throw std::invalid_argument("unknown initial condition: " + ic.kind);
  }
}

}  // namespace viscogas::hydro
