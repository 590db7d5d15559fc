// Research driver (twenty-second session; docs/md.md, "Green-Kubo"): the decay of density waves
// in the elastic md gas without the heat_mode start, for comparison with the heat mode and
// Green-Kubo. Built with the project (target md_density_waves), not part of `viscogas`.
//
//   md_density_waves equilibrium N PHI T_TOTAL DT SEED OUT
//     melts the lattice start for 50 collisions per particle, then samples the density's
//     Fourier amplitudes rho_k = sum_i exp(-i k x_i), k = 2 pi l / L along x and along y for
//     l = 1, 2, every DT for T_TOTAL: rows (l = 1: x re, x im, y re, y im; l = 2: the same).
//   md_density_waves temperature_wave N PHI A MELT T_TOTAL DT SEED OUT
//     puts T = T0 (1 + A cos k x), k = 2 pi / L, at uniform density on the lattice start
//     (MELT = 0, the md's temperature_mode) or on the gas after MELT collisions per particle,
//     and samples 2/N Re rho_k every DT: one value per row.
// OUT: doubles, a header N, PHI, L, DT, then the rows. tools/experiments/fit_density_waves.py
// fits them. Units sigma = m = T0 = 1.
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>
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
}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  const bool eq = mode == "equilibrium", tw = mode == "temperature_wave";
  if (!((eq && argc == 8) || (tw && argc == 10))) {
    std::fprintf(stderr,
                 "usage: md_density_waves equilibrium N PHI T_TOTAL DT SEED OUT\n"
                 "       md_density_waves temperature_wave N PHI A MELT T_TOTAL DT SEED OUT\n");
    return 2;
  }
  const std::size_t n = std::strtoul(argv[2], nullptr, 10);
  physics::Gas gas;
  gas.phi = std::atof(argv[3]);
  const double L = gas.box_side(static_cast<double>(n)), k1 = 2 * std::numbers::pi / L;
  const double t_total = std::atof(argv[eq ? 4 : 6]), dt = std::atof(argv[eq ? 5 : 7]);
  const auto seed = std::strtoull(argv[eq ? 6 : 8], nullptr, 10);
  const physics::ElasticModel elastic;
  md::Engine melt(L, 1.0, 1.0, elastic, md::initial_disks(n, L, 1.0, 1.0, 1.0, seed));
  const double melt_c = eq ? 50.0 : std::atof(argv[5]);
  if (melt_c > 0) melt.run(static_cast<std::uint64_t>(melt_c * n / 2));
  melt.resync();
  auto st = melt.state();
  // T (1 + A cos k x): md.initial.kind = "temperature_mode"'s wave, on this state (elastic: S = 1).
  if (tw) md::add_temperature_wave(st.disks, L, std::atof(argv[4]), 1);
  md::Engine e(L, 1.0, 1.0, elastic, st);
  std::vector<double> out = {static_cast<double>(n), gas.phi, L, dt};
  const auto rows =
      eq ? sample(e, t_total, dt,
                  [&](const std::vector<md::Disk>& d, std::vector<double>& o) {
                    for (int l = 1; l <= 2; ++l) {
                      const auto x = amplitude(d, l * k1, true);
                      const auto y = amplitude(d, l * k1, false);
                      o.insert(o.end(), {x.real(), x.imag(), y.real(), y.imag()});
                    }
                  })
         : sample(e, t_total, dt, [&](const std::vector<md::Disk>& d, std::vector<double>& o) {
             o.push_back(2.0 * amplitude(d, k1, true).real() / n);
           });
  out.insert(out.end(), rows.begin(), rows.end());
  FILE* f = std::fopen(argv[argc - 1], "wb");
  if (!f || std::fwrite(out.data(), sizeof(double), out.size(), f) != out.size()) {
    std::fprintf(stderr, "md_density_waves: cannot write %s\n", argv[argc - 1]);
    return 1;
  }
  std::fclose(f);
  return 0;
}
