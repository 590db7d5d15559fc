// Research driver (docs/md.md, "Green-Kubo" and
// "Self-diffusion"): the decay of density waves in the elastic md gas without the heat_mode
// start, for comparison with the heat mode and Green-Kubo, and the disks' own mean squared
// displacement, whose 2D tail tests the mode-coupling machinery on a quantity with a known
// answer. Built with the project (target md_density_waves), not part of `viscogas`.
//
//   md_density_waves equilibrium N PHI T_TOTAL DT SEED OUT
//     melts the lattice start for 50 collisions per particle, then samples the density's
//     Fourier amplitudes rho_k = sum_i exp(-i k x_i), k = 2 pi l / L along x and along y for
//     l = 1, 2, every DT for T_TOTAL: rows (l = 1: x re, x im, y re, y im; l = 2: the same).
//   md_density_waves heat_density N PHI T_TOTAL DT SEED OUT
//     the same run as `equilibrium` (the same seed gives the same trajectory and rho_k), and
//     with rho_k the kinetic energy's amplitudes e_k = sum_i (m v_i^2 / 2) exp(-i k x_i): rows
//     (l = 1: rho_k x re, im, y re, im, e_k x re, im, y re, im; l = 2: the same), and the
//     header has T = E/N (constant: elastic) after DT. From the two, the fit forms the heat
//     density q_k = e_k - h rho_k (h the enthalpy per disk), whose correlation has no sound.
//   md_density_waves temperature_wave N PHI A MELT T_TOTAL DT SEED OUT
//     puts T = T0 (1 + A cos k x), k = 2 pi / L, at uniform density on the lattice start
//     (MELT = 0, the md's temperature_mode) or on the gas after MELT collisions per particle,
//     and samples 2/N Re rho_k every DT: one value per row.
//   md_density_waves self_diffusion N PHI T_TOTAL DT MAXLAG SEED OUT
//     melts as `equilibrium`, then follows every disk's unwrapped position (the minimum image
//     of its step between samples DT apart) and sums |r(t0 + tau) - r(t0)|^2 over the disks
//     for origins t0 one time unit apart (or every DT, if DT > 1) and lags tau = m DT, m = 1,
//     2, ..., then spaced by factors of ~1.05, up to MAXLAG. The sums are kept separately for
//     8 pieces of the run (by t0). After the header: the number of lags J, the lags (J values),
//     then per piece the J sums (over origins, each the mean over disks) and the J origin counts.
// OUT: doubles, a header N, PHI, L, DT, then the rows. tools/experiments/fit_density_waves.py
// fits them. Units sigma = m = T0 = 1.
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>
#include <utility>
#include <vector>
#include <viscogas/md/engine.hpp>
#include <viscogas/physics/gas.hpp>

using namespace viscogas;

namespace {
std::complex<double> amplitude(const std::vector<md::Disk>& disks, double k, bool along_x) {
  std::complex<double> r = 0;
  for (const auto& d : disks) r += std::polar(1.0, -k * (along_x ? d.x : d.y));
  return r;
}

// rho_k and e_k = sum_i (m S^2 u_i^2 / 2) exp(-i k x_i) (S: the engine's velocity scale).
std::pair<std::complex<double>, std::complex<double>> density_and_energy(
    const std::vector<md::Disk>& disks, double k, bool along_x, double mass, double scale) {
  std::complex<double> rho = 0, energy = 0;
  const double half_ms2 = 0.5 * mass * scale * scale;
  for (const auto& d : disks) {
    const auto phase = std::polar(1.0, -k * (along_x ? d.x : d.y));
    rho += phase;
    energy += half_ms2 * (d.ux * d.ux + d.uy * d.uy) * phase;
  }
  return {rho, energy};
}

// Samples every dt from now for t_total; `row` appends one sample's values.
template <class Row>
std::vector<double> sample(md::Engine& e, double t_total, double dt, Row row) {
  std::vector<double> out;
  const double t0 = e.physical_time();
  for (int s = 0; s * dt <= t_total; ++s) {
    e.run(UINT64_MAX, t0 + s * dt);
    e.synchronise();
    row(e.disks(), out);
    if (s % 200 == 199) e.resync();  // keeps the epoch clock O(1), as run_md's chunks do
  }
  return out;
}

// self_diffusion's sums (the header comment); `out` gets J, the lags, then the pieces' sums and
// counts. Needs DT <= MAXLAG.
void mean_squared_displacement(md::Engine& e, double t_total, double dt, double max_lag,
                               std::vector<double>& out) {
  constexpr int kPieces = 8;
  const double L = e.box_side();
  std::vector<long> lags;  // in samples
  for (long m = 1; m * dt <= max_lag; m = std::max(m + 1, std::lround(m * 1.05))) lags.push_back(m);
  const long stride = std::max(1L, std::lround(1.0 / dt));  // samples between origins
  const long samples = std::lround(t_total / dt);
  const long ring = lags.back() / stride + 2;  // origins kept: those within the largest lag
  const auto start = e.disks();
  const std::size_t n = start.size();
  std::vector<double> x(n), y(n), px(n), py(n);  // unwrapped now; wrapped at the last sample
  for (std::size_t i = 0; i < n; ++i) x[i] = px[i] = start[i].x, y[i] = py[i] = start[i].y;
  std::vector<std::vector<double>> origin(ring);  // x, y interleaved, of origin s / stride
  std::vector<double> sum(kPieces * lags.size()), count(kPieces * lags.size());
  long s = 0;  // the sample
  sample(e, samples * dt, dt, [&](const std::vector<md::Disk>& d, std::vector<double>&) {
    for (std::size_t i = 0; i < n; ++i) {
      const double sx = d[i].x - px[i], sy = d[i].y - py[i];
      x[i] += sx - L * std::round(sx / L);
      y[i] += sy - L * std::round(sy / L);
      px[i] = d[i].x;
      py[i] = d[i].y;
    }
    for (std::size_t j = 0; j < lags.size(); ++j) {
      const long o = s - lags[j];  // the origin's sample
      if (o < 0 || o % stride != 0) continue;
      const auto& r = origin[(o / stride) % ring];
      double q = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const double ax = x[i] - r[2 * i], ay = y[i] - r[2 * i + 1];
        q += ax * ax + ay * ay;
      }
      const auto piece = std::min<long>(kPieces - 1, o * kPieces / (samples + 1));
      sum[piece * lags.size() + j] += q / n;
      count[piece * lags.size() + j] += 1;
    }
    if (s % stride == 0) {
      auto& r = origin[(s / stride) % ring];
      r.resize(2 * n);
      for (std::size_t i = 0; i < n; ++i) r[2 * i] = x[i], r[2 * i + 1] = y[i];
    }
    ++s;
  });
  out.push_back(static_cast<double>(lags.size()));
  for (long m : lags) out.push_back(m * dt);
  for (int p = 0; p < kPieces; ++p) {
    out.insert(out.end(), sum.begin() + p * lags.size(), sum.begin() + (p + 1) * lags.size());
    out.insert(out.end(), count.begin() + p * lags.size(), count.begin() + (p + 1) * lags.size());
  }
}
}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  const bool eq = mode == "equilibrium", hd = mode == "heat_density",
             tw = mode == "temperature_wave", sd = mode == "self_diffusion";
  if (!(((eq || hd) && argc == 8) || (tw && argc == 10) || (sd && argc == 9))) {
    std::fprintf(stderr,
                 "usage: md_density_waves equilibrium N PHI T_TOTAL DT SEED OUT\n"
                 "       md_density_waves heat_density N PHI T_TOTAL DT SEED OUT\n"
                 "       md_density_waves temperature_wave N PHI A MELT T_TOTAL DT SEED OUT\n"
                 "       md_density_waves self_diffusion N PHI T_TOTAL DT MAXLAG SEED OUT\n");
    return 2;
  }
  const std::size_t n = std::strtoul(argv[2], nullptr, 10);
  physics::Gas gas;
  gas.phi = std::atof(argv[3]);
  const double L = gas.box_side(static_cast<double>(n)), k1 = 2 * std::numbers::pi / L;
  const int a = tw ? 6 : 4;  // where T_TOTAL is
  const double t_total = std::atof(argv[a]), dt = std::atof(argv[a + 1]);
  const auto seed = std::strtoull(argv[argc - 2], nullptr, 10);
  const physics::ElasticModel elastic;
  md::Engine melt(L, 1.0, 1.0, elastic, md::initial_disks(n, L, 1.0, 1.0, 1.0, seed));
  const double melt_c = tw ? std::atof(argv[5]) : 50.0;
  if (melt_c > 0) melt.run(static_cast<std::uint64_t>(melt_c * n / 2));
  melt.resync();
  auto st = melt.state();
  // T (1 + A cos k x): md.initial.kind = "temperature_mode"'s wave, on this state (elastic: S = 1).
  if (tw) md::add_temperature_wave(st.disks, L, std::atof(argv[4]), 1);
  md::Engine e(L, 1.0, 1.0, elastic, st);
  std::vector<double> out = {static_cast<double>(n), gas.phi, L, dt};
  if (sd) {
    const double max_lag = std::atof(argv[6]);
    if (!(dt > 0 && max_lag >= dt && max_lag <= t_total)) {
      std::fprintf(stderr, "md_density_waves: self_diffusion needs 0 < DT <= MAXLAG <= T_TOTAL\n");
      return 2;
    }
    mean_squared_displacement(e, t_total, dt, max_lag, out);
  } else if (eq) {
    const auto rows =
        sample(e, t_total, dt, [&](const std::vector<md::Disk>& d, std::vector<double>& o) {
          for (int l = 1; l <= 2; ++l) {
            const auto x = amplitude(d, l * k1, true);
            const auto y = amplitude(d, l * k1, false);
            o.insert(o.end(), {x.real(), x.imag(), y.real(), y.imag()});
          }
        });
    out.insert(out.end(), rows.begin(), rows.end());
  } else if (hd) {
    out.push_back(e.energy_per_particle());  // T (m = 1, two dimensions: E/N = T)
    const auto rows =
        sample(e, t_total, dt, [&](const std::vector<md::Disk>& d, std::vector<double>& o) {
          for (int l = 1; l <= 2; ++l) {
            const auto [rx, ex] = density_and_energy(d, l * k1, true, 1.0, e.velocity_scale());
            const auto [ry, ey] = density_and_energy(d, l * k1, false, 1.0, e.velocity_scale());
            o.insert(o.end(), {rx.real(), rx.imag(), ry.real(), ry.imag(), ex.real(), ex.imag(),
                               ey.real(), ey.imag()});
          }
        });
    out.insert(out.end(), rows.begin(), rows.end());
  } else {
    const auto rows =
        sample(e, t_total, dt, [&](const std::vector<md::Disk>& d, std::vector<double>& o) {
          o.push_back(2.0 * amplitude(d, k1, true).real() / n);
        });
    out.insert(out.end(), rows.begin(), rows.end());
  }
  FILE* f = std::fopen(argv[argc - 1], "wb");
  if (!f || std::fwrite(out.data(), sizeof(double), out.size(), f) != out.size()) {
    std::fprintf(stderr, "md_density_waves: cannot write %s\n", argv[argc - 1]);
    return 1;
  }
  std::fclose(f);
  return 0;
}
