// The md against hydro on one elastic gas: a longitudinal wave (sound, damped by the
// longitudinal viscosity eta + eta_b, and the heat mode, by kappa), docs/md-vs-hydro.md.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>
#include <viscogas/md/engine.hpp>

#include "../hydro/hydro_setup.hpp"

using namespace viscogas;

TEST_CASE("a longitudinal wave in the elastic gas: the md follows hydro's enskog transport",
          "[validation]") {
  // u_x = A v_T sin(k x), A = 0.3, in 10 000 disks at phi = 0.2 (box 198 sigma), k = 2 pi 2 / L,
  // to t = 230 (~300 collisions per particle; the wave falls ~20x meanwhile). The md:
  // |rho_k| and |u_k| (2/N |sum exp(-i k x)|, 2/N |sum u_x exp(-i k x)|), averaged over four
  // seeds. hydro: 64 x 4 cells, the elastic gas's effects, transport models prl2004 and
  // enskog. Measured (2026-12-17): rms(hydro - md) / rms(md) over the 93 times
  //   enskog: rho 0.11, u 0.09;   prl2004: rho 0.30, u 0.29
  // (one seed alone: 0.08-0.25 against enskog, docs/md-vs-hydro.md). Asserted: enskog below
  // 0.15, and prl2004 at least twice enskog's, in both.
  const physics::Gas gas;
  const std::size_t n = 10000;
  const double L = gas.box_side(static_cast<double>(n)), k = 2.0 * std::numbers::pi * 2 / L;
  const double A = 0.3, omega0 = gas.collision_frequency0();
  const int samples = 93;
  auto t_at = [](int j) { return 2.5 * j; };
  std::vector<double> md_rho(samples, 0.0), md_u(samples, 0.0);
  const physics::ElasticModel el;
  const int seeds = 4;
  for (int seed = 1; seed <= seeds; ++seed) {
    auto disks = md::initial_disks(n, L, 1.0, 1.0, 1.0, static_cast<std::uint64_t>(seed));
    md::add_velocity_wave(disks, L, 1.0, 1.0, md::VelocityWave::kLongitudinal, A, 2);
    md::Engine e(L, 1.0, 1.0, el, disks);
    for (int j = 0; j < samples; ++j) {
      if (j > 0) e.run(UINT64_MAX, t_at(j));
      e.synchronise();
      std::complex<double> r = 0, u = 0;
      for (const auto& d : e.disks()) {
        const auto ph = std::polar(1.0, -k * d.x);
        r += ph;
        u += e.velocity_scale() * d.ux * ph;
      }
      md_rho[j] += 2.0 * std::abs(r) / n / seeds;
      md_u[j] += 2.0 * std::abs(u) / n / seeds;
    }
  }
  // hydro in reduced units: lengths l0/2, tau = 2 omega0 t (T_h = T0 without cooling),
  // w = u / v_T with v_T = sqrt(2 T0/m).
  auto deviation = [&](hydro::TransportModel model, double& rho_dev, double& u_dev) {
    hydro::TransportParams tp;
    tp.model = model;
    test_hydro::Setup s(
        64, 4, L / (0.5 * gas.mean_free_path()),
        {"advection", "pressure", "viscosity", "viscous_heating", "heat_conduction"}, "elastic",
        tp);
    hydro::InitialCondition ic;
    ic.kind = "longitudinal_mode";
    ic.amplitude = A;
    ic.mode_index = 2;  // the same box and wave as the md's
    const auto r = s.run(s.initial(ic), "ssp_rk3", 2.0 * omega0 * t_at(samples - 1), 0.8, {2});
    REQUIRE(r.status == "completed");
    std::vector<double> tau, rho, u;
    for (const auto& d : r.series) {
      tau.push_back(d.tau);
      rho.push_back(d.modes[0].rho);
      u.push_back(d.modes[0].w_par * std::sqrt(2.0));
    }
    auto at = [&](const std::vector<double>& v, double x) {
      const auto i = std::min<std::size_t>(
          std::upper_bound(tau.begin(), tau.end(), x) - tau.begin(), tau.size() - 1);
      if (i == 0) return v[0];
      const double f = (x - tau[i - 1]) / (tau[i] - tau[i - 1]);
      return v[i - 1] + f * (v[i] - v[i - 1]);
    };
    double dr = 0, du = 0, nr = 0, nu = 0;
    for (int j = 0; j < samples; ++j) {
      const double x = 2.0 * omega0 * t_at(j);
      dr += std::pow(at(rho, x) - md_rho[j], 2);
      du += std::pow(at(u, x) - md_u[j], 2);
      nr += md_rho[j] * md_rho[j];
      nu += md_u[j] * md_u[j];
    }
    rho_dev = std::sqrt(dr / nr);
    u_dev = std::sqrt(du / nu);
  };
  double er, eu, pr, pu;
  deviation(hydro::TransportModel::kEnskog, er, eu);
  deviation(hydro::TransportModel::kPrl2004, pr, pu);
  INFO("rms deviation from the md: enskog rho " << er << ", u " << eu << "; prl2004 rho " << pr
                                                << ", u " << pu);
  CHECK(er < 0.15);
  CHECK(eu < 0.15);
  CHECK(pr > 2.0 * er);
  CHECK(pu > 2.0 * eu);
}
