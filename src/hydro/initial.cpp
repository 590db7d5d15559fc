#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <stdexcept>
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

}  // namespace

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
