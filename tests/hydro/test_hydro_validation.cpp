// Hydro against exact solutions and the linear theory (physics.md sections 3, 6; issue 3).
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <viscogas/linear/modes.hpp>

#include "hydro_setup.hpp"

using namespace test_hydro;
using Catch::Matchers::WithinRel;

namespace {
const double kDelta = 0.0577 / 1.1534;  // paper case delta (gamma/C1, T0 = m = 1)
}  // namespace

TEST_CASE("hydro HCS: a uniform gas hotter than T0 follows its own modified Haff law",
          "[validation]") {
  // T0' = 1.5 T0: T(t) = T0' (1 + t/tau0')^(-5/3), 1/tau0' = (24/5) q0 omega(T0') delta(T0')
  // (paper Eqs. 2-3), collisions C(t) = 6 omega(T0') tau0' ((1 + t/tau0')^(1/6) - 1).
  Setup s(4, 4, 100.0, {"cooling"});
  hydro::InitialCondition ic;
  ic.theta0 = 1.5;
  for (const std::string method : {"ssp_rk54", "arkode_erk", "arkode_imex"}) {
    INFO("method " << method);
    // cfl 0.1: |lambda| dt ~ 0.1 per step, so a fourth-order step leaves ~1e-9 relative.
    const auto r = s.run(s.initial(ic), method, 4000.0, 0.1, {}, 1e-10);
    REQUIRE(r.status == "completed");
    physics::Gas hot = s.gas;
    hot.T0 = 1.5;
    const auto law = s.model->hcs(hot);
    for (std::size_t i = 0; i < r.series.size(); i += r.series.size() / 10) {
      const auto& d = r.series[i];
      const double t = d.time;
      const double temperature = s.gas.T0 * d.t_h_ratio * d.mean_theta;
      // Time-integration error only (the state is uniform).
      CHECK_THAT(temperature, WithinRel(1.5 * law->temperature_ratio(t), 1e-7));
      CHECK_THAT(d.collisions, WithinRel(law->collisions_at_time(t), 1e-7));
    }
  }
}

TEST_CASE("hydro HCS: constant restitution follows Haff's law", "[validation]") {
  Setup s(4, 4, 100.0, {"cooling"}, "constant");
  hydro::InitialCondition ic;
  ic.theta0 = 0.7;
  const auto r = s.run(s.initial(ic), "ssp_rk54", 3000.0, 0.1);
  REQUIRE(r.status == "completed");
  physics::Gas cold = s.gas;
  cold.T0 = 0.7;
  const auto law = s.model->hcs(cold);
  const auto& d = r.series.back();
  CHECK_THAT(s.gas.T0 * d.t_h_ratio * d.mean_theta,
             WithinRel(0.7 * law->temperature_ratio(d.time), 1e-7));
  CHECK_THAT(d.collisions, WithinRel(law->collisions_at_time(d.time), 1e-7));
}

TEST_CASE("hydro shear mode follows the closed form of the linear theory (paper Eq. 14)",
          "[validation]") {
  // Linear-analysis effects; one shear mode k = 0.05 < k_perp* grows, peaks, decays.
  const double k = 0.05, lx = 2.0 * std::numbers::pi / k, amp = 1e-4;
  linear::LinearCoefficients c;
  c.delta = kDelta;
  std::vector<double> err;
  for (int nx : {32, 64, 128}) {
    Setup s(nx, 4, lx, kAllEffects, "viscoelastic", linear_analysis_transport());
    hydro::InitialCondition ic;
    ic.kind = "shear_mode";
    ic.amplitude = amp;
    const auto r = s.run(s.initial(ic), "ssp_rk3", 1500.0, 0.8, {1});
    REQUIRE(r.status == "completed");
    double worst = 0.0;
    for (const auto& d : r.series) {
      const double ref = linear::shear_closed_form(c, k, d.tau, amp);
      worst = std::max(worst, std::abs(d.modes[0].w_perp - ref) / ref);
      // The signed parts: w_y = A(tau) sin(k x) stays a sine, its amplitude the norm of both.
      const auto& m = d.modes[0];
      CHECK(m.w_perp_sin > 0.0);
      CHECK(std::abs(m.w_perp_cos) < 1e-12 * amp);
      CHECK_THAT(std::hypot(m.w_perp_cos, m.w_perp_sin), WithinRel(m.w_perp, 1e-12));
    }
    CHECK_THAT(r.series.front().modes[0].w_perp_sin, WithinRel(amp, 1e-12));
    err.push_back(worst);
  }
  INFO("max relative deviation for nx = 32, 64, 128: " << err[0] << ", " << err[1] << ", "
                                                       << err[2]);
  // Spatial error of the discrete Laplacian, -k^2 (1 - (kh)^2/12): second order.
  CHECK(err[2] < 1.5e-3);
  CHECK(err[0] / err[1] > 3.0);
  CHECK(err[1] / err[2] > 3.0);
}

TEST_CASE("hydro shear mode with the enskog transport model: eta k^2 times Gass's factor",
          "[validation]") {
  // The closed form of Eq. 14 with k^2 -> F k^2, F = eta_Enskog / (eta0/g2) = 1.85869 at
  // phi = 0.2 (transport.hpp; its unit test): the larger viscosity of the dense gas. g2 held
  // at phi_h, as in the linear analysis; 64 cells, compared with the closed form at the
  // discrete Laplacian's k_h = (2/h) sin(k h/2) (the test above shows its second order).
  const double k = 0.05, lx = 2.0 * std::numbers::pi / k, amp = 1e-4, F = 1.85869;
  const double h = lx / 64, k_h = 2.0 / h * std::sin(0.5 * k * h);
  linear::LinearCoefficients c;
  c.delta = kDelta;
  auto tp = linear_analysis_transport();
  tp.model = hydro::TransportModel::kEnskog;
  Setup s(64, 4, lx, kAllEffects, "viscoelastic", tp);
  hydro::InitialCondition ic;
  ic.kind = "shear_mode";
  ic.amplitude = amp;
  const auto r = s.run(s.initial(ic), "ssp_rk3", 1500.0, 0.8, {1});
  REQUIRE(r.status == "completed");
  double worst = 0.0, worst_paper = 0.0;
  for (const auto& d : r.series) {
    const double ref = linear::shear_closed_form(c, std::sqrt(F) * k_h, d.tau, amp);
    worst = std::max(worst, std::abs(d.modes[0].w_perp - ref) / ref);
    const double paper = linear::shear_closed_form(c, k, d.tau, amp);
    worst_paper = std::max(worst_paper, std::abs(d.modes[0].w_perp - paper) / paper);
  }
  INFO("max relative deviation from F k_h^2: " << worst
                                               << ", from the paper's k^2: " << worst_paper);
  CHECK(worst < 1e-4);  // 1e-5 seen
  CHECK(worst_paper > 0.5);
}

TEST_CASE("linearised discrete right-hand side at the HCS reproduces the paper's M_k",
          "[validation]") {
  const double k = 0.05, lx = 2.0 * std::numbers::pi / k;
  const int nx = 128;
  Setup s(nx, 2, lx, kAllEffects, "viscoelastic", linear_analysis_transport());
  const auto& g = s.rhs->grid();
  const auto& L = s.rhs->layout();
  std::vector<double> base;
  hydro::set_initial_state(g, {}, base);
  linear::LinearCoefficients c;
  c.delta = kDelta;
  const linear::Matrix3 m = linear::mode_matrix(c, k, 0.0);
  // Column q: perturb (rho, theta, W) by +-eps in its Fourier shape, project the response.
  const double eps = 1e-6;
  linear::Matrix3 got;
  for (int q = 0; q < 3; ++q) {
    std::vector<double> plus = base, minus = base, fp(base.size()), fm(base.size());
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const auto cell = g.index(i, j);
        const double xc = (i + 0.5) * g.hx, xf = i * g.hx;
        const std::size_t slot = q == 0 ? L.nu() : q == 1 ? L.theta() : L.px();
        const double shape = q == 2 ? std::sin(k * xf) : std::cos(k * xc);  // W: w_x = W sin(kx)
        plus[slot + cell] += eps * shape;
        minus[slot + cell] -= eps * shape;
      }
    s.rhs->evaluate(0.0, plus.data(), fp.data());
    s.rhs->evaluate(0.0, minus.data(), fm.data());
    double pr = 0, pt = 0, pw = 0;
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const auto cell = g.index(i, j);
        const double xc = (i + 0.5) * g.hx, xf = i * g.hx;
        pr += (fp[L.nu() + cell] - fm[L.nu() + cell]) * std::cos(k * xc);
        pt += (fp[L.theta() + cell] - fm[L.theta() + cell]) * std::cos(k * xc);
        pw += (fp[L.px() + cell] - fm[L.px() + cell]) * std::sin(k * xf);
      }
    const double norm = 2.0 / static_cast<double>(g.cells()) / (2.0 * eps);
    got(0, q) = pr * norm;
    got(1, q) = pt * norm;
    got(2, q) = pw * norm;
  }
  INFO("discrete:\n" << got << "\npaper M_k:\n" << m);
  // Differences are O((k h)^2) = O(2.4e-3) relative for centred second differences and
  // first differences on the staggered grid (h = lx/128, kh = 0.049).
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      CHECK(std::abs(got(a, b) - m(a, b)) <= 1e-3 * std::abs(m(a, b)) + 1e-10);
}

TEST_CASE("second-order convergence under grid refinement on a smooth nonlinear flow",
          "[validation]") {
  // All effects, Enskog EOS, a 2D smooth state with 10% density, temperature and velocity
  // variations; error of the cell averages against the finest grid (block averages).
  const double lx = 200.0;
  auto smooth = [&](Setup& s) {
    const auto& g = s.rhs->grid();
    const auto& L = s.rhs->layout();
    std::vector<double> y(L.size(), 0.0);
    const double k = 2.0 * std::numbers::pi / lx;
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const auto c = g.index(i, j);
        // Exact cell averages of cos(kx)cos(ky) etc. keep the comparison second order.
        const double xc = (i + 0.5) * g.hx, yc = (j + 0.5) * g.hy;
        const double ax = std::sin(k * g.hx / 2) / (k * g.hx / 2),
                     ay = std::sin(k * g.hy / 2) / (k * g.hy / 2);
        y[L.nu() + c] = 1.0 + 0.1 * ax * ay * std::cos(k * xc) * std::cos(k * yc);
        y[L.theta() + c] = 1.0 + 0.1 * ax * std::sin(k * xc);
        y[L.px() + c] = 0.1 * ay * std::sin(k * (j + 0.5) * g.hy);
        y[L.py() + c] = 0.1 * ax * std::cos(k * xc);
      }
    return y;
  };
  std::vector<std::vector<double>> nu;
  const std::vector<int> sizes = {16, 32, 64, 128};
  for (int n : sizes) {
    Setup s(n, n, lx, kAllEffects);
    const auto r = s.run(smooth(s), "ssp_rk54", 40.0, 0.4);
    REQUIRE(r.status == "completed");
    nu.emplace_back(r.final_state.begin(),
                    r.final_state.begin() + static_cast<long>(s.rhs->grid().cells()));
  }
  auto restrict_to = [&](const std::vector<double>& fine, int nf, int nc) {
    std::vector<double> out(static_cast<std::size_t>(nc) * nc, 0.0);
    const int r = nf / nc;
    for (int j = 0; j < nf; ++j)
      for (int i = 0; i < nf; ++i) out[(j / r) * nc + i / r] += fine[j * nf + i] / (r * r);
    return out;
  };
  std::vector<double> err;
  for (std::size_t q = 0; q + 1 < sizes.size(); ++q) {
    const auto ref = restrict_to(nu.back(), sizes.back(), sizes[q]);
    double e = 0;
    for (std::size_t c = 0; c < ref.size(); ++c) e += std::abs(nu[q][c] - ref[c]);
    err.push_back(e / ref.size());
  }
  INFO("L1 density errors vs 128^2: " << err[0] << ", " << err[1] << ", " << err[2]);
  // Against a reference of twice the finest resolution, the last ratio is biased low by
  // the reference's own error (order 2: (1 - 1/4)/(1/4 - 1/16) ... ~ 5 instead of 4).
  const double order01 = std::log2(err[0] / err[1]);
  INFO("observed order 16->32: " << order01);
  CHECK(order01 > 1.8);
  CHECK(std::log2(err[1] / err[2]) > 1.8);
}

TEST_CASE("time steppers reach their design order on the hydro right-hand side", "[validation]") {
  // 8x8 noisy state, all effects, to tau = 300 (tens of steps: the asymptotic regime);
  // error against ssp_rk54 at cfl/16. The
  // unlimited kappa = 1/3 reconstruction keeps the right-hand side smooth (a limiter's
  // min/max switches would cap the observed order of any time stepper).
  // A bulk flow w = (0.5, 0.4) on top of the noise keeps every face velocity away from 0,
  // where the upwind switch makes the fluxes continuous but not differentiable.
  auto init = [](Setup& s) {
    hydro::InitialCondition ic;
    ic.kind = "thermal_noise";
    ic.particles_per_cell = 400.0;
    ic.seed = 7;
    auto y = s.initial(ic);
    const auto& L = s.rhs->layout();
    const hydro::Neighbours nb(s.rhs->grid());
    for (std::size_t k = 0; k < L.n; ++k) {
      y[L.px() + k] += 0.5 * 0.5 * (y[L.nu() + k] + y[L.nu() + nb.w[k]]);
      y[L.py() + k] += 0.4 * 0.5 * (y[L.nu() + k] + y[L.nu() + nb.s[k]]);
    }
    return y;
  };
  const auto lim = hydro::Limiter::kUnlimited;
  Setup ref_s(8, 8, 400.0, kAllEffects, "viscoelastic", {}, lim);
  const auto ref = ref_s.run(init(ref_s), "ssp_rk54", 300.0, 0.00625).final_state;
  // cfl pairs giving steps of similar size (dt = cfl x SSP coefficient x dt_FE).
  struct Case {
    std::string method;
    double order, cfl;
  };
  for (const auto& [method, order, cfl0] :
       std::vector<Case>{{"ssp_rk3", 3.0, 0.1}, {"ssp_rk54", 4.0, 0.1}, {"tvd_ms4", 4.0, 0.8}}) {
    std::vector<double> err;
    for (double cfl : {cfl0, cfl0 / 2}) {
      Setup s(8, 8, 400.0, kAllEffects, "viscoelastic", {}, lim);
      const auto y = s.run(init(s), method, 300.0, cfl).final_state;
      double e = 0;
      for (std::size_t i = 0; i < y.size(); ++i) e = std::max(e, std::abs(y[i] - ref[i]));
      err.push_back(e);
    }
    INFO(method << ": errors " << err[0] << ", " << err[1] << ", observed order "
                << std::log2(err[0] / err[1]));
    CHECK(std::log2(err[0] / err[1]) > order - 0.4);
  }
}

TEST_CASE("hydro run ending at a physical time lands on it", "[validation]") {
  Setup s(4, 4, 100.0, {"cooling"});
  hydro::StepperOptions o;
  o.method = "ssp_rk3";
  auto st = hydro::make_time_stepper(o, s.rhs->layout().size());
  hydro::RunSettings rs;
  rs.end_unit = hydro::RunUnit::kTime;
  rs.end_value = 1234.5;  // physical time (t0 = 18.7 for this gas: well into the cooling)
  const auto r = hydro::run(*s.rhs, *st, s.initial({}), rs);
  REQUIRE(r.status == "completed");
  CHECK_THAT(r.series.back().time, WithinRel(1234.5, 1e-12));
}

TEST_CASE("ssp_rk3_rkl2: a temperature mode decays as ssp_rk3 has it, in far fewer steps",
          "[validation]") {
  // k = 0.05 on 64 cells (h = 1.96): heat conduction bounds ssp_rk3's step ~8x below the
  // sound bound, which alone sets ssp_rk3_rkl2's (diffusion by RKL2 super-steps).
  const hydro::TransportParams tp = linear_analysis_transport();
  const double k = 0.05, lx = 2.0 * std::numbers::pi / k;
  double amplitude[2] = {0, 0};
  long steps[2] = {0, 0}, evaluations[2] = {0, 0};
  double mass_drift = 0.0;
  int m = 0;
  for (const std::string method : {"ssp_rk3", "ssp_rk3_rkl2"}) {
    Setup s(64, 4, lx, kAllEffects, "viscoelastic", tp);
    const auto r = s.run(s.initial(temperature_mode(1e-3)), method, 400.0, 0.8);
    REQUIRE(r.status == "completed");
    amplitude[m] = r.series.back().theta_max - 1.0;
    steps[m] = r.steps;
    evaluations[m++] = r.rhs_evaluations;
    mass_drift = std::abs(r.series.back().mass / r.series.front().mass - 1.0);
  }
  INFO("Theta_max - 1 at tau = 400: ssp_rk3 " << amplitude[0] << " (" << steps[0] << " steps, "
                                              << evaluations[0] << " evaluations), ssp_rk3_rkl2 "
                                              << amplitude[1] << " (" << steps[1] << ", "
                                              << evaluations[1] << ")");
  CHECK(amplitude[1] < 0.6e-3);  // decayed by heat conduction from 1e-3
  CHECK(std::abs(amplitude[1] - amplitude[0]) < 1e-2 * amplitude[0]);
  CHECK(steps[1] * 4 < steps[0]);
  CHECK(evaluations[1] < evaluations[0]);
  CHECK(mass_drift < 1e-13);  // every RKL2 stage is a combination of flux-form updates
}

TEST_CASE("ssp_rk3_rkl2 converges at second order on heat conduction alone", "[validation]") {
  // Only heat_conduction: nothing bounds the hyperbolic step, so each call of step() takes
  // the step it is given, of 2 RKL2 half-steps with the stages stability asks for. A
  // temperature mode (amplitude 0.1: kappa^ = sqrt(Theta) makes it nonlinear) to tau = 40
  // in 16, 32, 64 steps, against 1024 steps: RKL2 is second order, so each halving of the
  // step divides the error by ~4 (measured 4.04 and 4.03; at 2-8 steps, 3.8 and 3.3, before
  // the asymptotic range).
  const hydro::TransportParams tp = linear_analysis_transport();
  const double lx = 2.0 * std::numbers::pi / 0.05;
  auto solve = [&](int steps) {
    Setup s(32, 4, lx, {"heat_conduction"}, "viscoelastic", tp);
    auto y = s.initial(temperature_mode(0.1));
    hydro::StepperOptions o;
    o.method = "ssp_rk3_rkl2";
    auto st = hydro::make_time_stepper(o, y.size());
    const double dt = 40.0 / steps;
    double tau = 0.0;
    for (int k = 0; k < steps; ++k) tau += st->step(*s.rhs, tau, y, dt);
    CHECK(std::abs(tau - 40.0) < 1e-12);
    return y;
  };
  const auto ref = solve(1024);
  double err[3];
  int q = 0;
  for (int steps : {16, 32, 64}) {
    const auto y = solve(steps);
    double e = 0.0;  // over Theta (the clock, split from it, has its own splitting error)
    const std::size_t n = (y.size() - 1) / 4;
    for (std::size_t i = 3 * n; i < 4 * n; ++i) e = std::max(e, std::abs(y[i] - ref[i]));
    err[q++] = e;
  }
  INFO("max errors at 16, 32, 64 steps: " << err[0] << ", " << err[1] << ", " << err[2]);
  CHECK(err[0] / err[1] > 3.6);  // order 2: 4; order 1 would give 2
  CHECK(err[1] / err[2] > 3.6);
  CHECK(err[2] < 1e-7);
}
