// Hydro invariants: conservation to round-off, positivity, and per-effect properties that
// every registered effect must have (so a new effect is tested the day it is registered).
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>

#include "hydro_setup.hpp"

using namespace test_hydro;
using Catch::Matchers::WithinRel;

TEST_CASE(
    "every registered effect is documented, conserves mass and momentum, and is at rest in the HCS",
    "[unit]") {
  std::ifstream in(std::string(VISCOGAS_SOURCE_DIR) + "/docs/hydro.md");
  REQUIRE(in);
  std::stringstream doc;
  doc << in.rdbuf();
  for (const auto& entry : hydro::effect_registry())
    for (const auto model : {hydro::TransportModel::kPrl2004, hydro::TransportModel::kEnskog}) {
      INFO("effect " << entry.name << ", transport model " << static_cast<int>(model));
      CHECK(doc.str().find("`" + entry.name + "`") != std::string::npos);
      hydro::TransportParams tp;
      tp.model = model;
      Setup s(16, 12, 300.0, {entry.name}, "viscoelastic", tp);
      const auto& L = s.rhs->layout();
      // A random state: sums of the tendencies of nu and p vanish to round-off.
      auto y = s.initial(noise(10.0, 3));
      for (std::size_t k = 0; k < L.n; ++k) y[L.theta() + k] = 1.0 + 0.3 * std::sin(0.7 * k);
      std::vector<double> f(y.size());
      double dt_fe = 0.0;
      s.rhs->evaluate(10.0, y.data(), f.data(), hydro::Which::kAll, &dt_fe);
      // The registry's limits_step (which the case check relies on) is what the code does:
      // alone, the effect bounds dt_FE or leaves it at the 1e300 of no bound.
      CHECK((dt_fe < 1e100) == entry.limits_step);
      double mass = 0, mom_x = 0, mom_y = 0, scale = 0;
      for (std::size_t k = 0; k < L.n; ++k) {
        mass += f[L.nu() + k];
        mom_x += f[L.px() + k];
        mom_y += f[L.py() + k];
        scale += std::abs(f[L.nu() + k]) + std::abs(f[L.px() + k]) + std::abs(f[L.py() + k]) +
                 std::abs(f[L.theta() + k]);
      }
      // The frame term -(lambda/2) p changes the reduced momentum (cooling only): subtract it.
      if (entry.name == "cooling") {
        const double lambda = s.frame->lambda(10.0);
        for (std::size_t k = 0; k < L.n; ++k) {
          mom_x += 0.5 * lambda * y[L.px() + k];
          mom_y += 0.5 * lambda * y[L.py() + k];
        }
      }
      CHECK(std::abs(mass) <= 1e-13 * scale);
      CHECK(std::abs(mom_x) <= 1e-13 * scale);
      CHECK(std::abs(mom_y) <= 1e-13 * scale);
      // At the HCS (nu = Theta = 1, w = 0) every tendency vanishes (with cooling, because
      // the frame cancels it exactly).
      std::vector<double> hcs;
      hydro::set_initial_state(s.rhs->grid(), {}, hcs);
      s.rhs->evaluate(10.0, hcs.data(), f.data());
      double worst = 0;
      for (std::size_t i = 0; i + 1 < f.size(); ++i) worst = std::max(worst, std::abs(f[i]));
      CHECK(worst <= 1e-15);
    }
}

TEST_CASE("viscous heating is non-negative; cooling and heat conduction never create heat overall",
          "[unit]") {
  for (const std::string name : {"viscous_heating", "cooling", "heat_conduction"})
    for (const auto model : {hydro::TransportModel::kPrl2004, hydro::TransportModel::kEnskog}) {
      INFO(name << ", transport model " << static_cast<int>(model));
      hydro::TransportParams tp;
      tp.model = model;
      Setup s(16, 16, 300.0, {name}, "viscoelastic", tp);
      const auto& L = s.rhs->layout();
      auto y = s.initial(noise(5.0, 11));
      for (std::size_t k = 0; k < L.n; ++k) y[L.theta() + k] = 1.0 + 0.5 * std::cos(0.3 * k);
      std::vector<double> f(y.size());
      s.rhs->evaluate(0.0, y.data(), f.data());
      double total = 0;  // d/dtau of sum nu Theta (nu does not change under these effects)
      for (std::size_t k = 0; k < L.n; ++k) {
        if (name == "viscous_heating") CHECK(f[L.theta() + k] >= 0.0);
        total += y[L.nu() + k] * f[L.theta() + k];
      }
      // Cooling includes the frame's +Theta |lambda| in reduced units: check the physical
      // loss instead: d/dtau (T_h sum nu Theta) / T_h = total + lambda sum nu Theta.
      if (name == "cooling") {
        double heat = 0;
        for (std::size_t k = 0; k < L.n; ++k) heat += y[L.nu() + k] * y[L.theta() + k];
        CHECK(total + s.frame->lambda(0.0) * heat < 0.0);
      } else if (name == "viscous_heating") {
        CHECK(total > 0.0);
      } else {
        // Conduction conserves sum nu Theta exactly ((4/nu) div(...) weighted by nu telescopes).
        CHECK(std::abs(total) < 1e-12);
      }
    }
}

TEST_CASE("mass and momentum are conserved to round-off over a long noisy run", "[stability]") {
  Setup s(32, 32, 700.0, kAllEffects);
  auto y = s.initial(noise(40.0, 5));
  const auto r = s.run(y, "ssp_rk3", 3000.0);
  REQUIRE(r.status == "completed");
  const auto& first = r.series.front();
  // Round-off: every step rounds each cell's update once per stage, so the totals may
  // drift by a few ulps per step; allow 5 ulps (1.1e-15) per step, relative to the mass.
  const double bound = 1.1e-15 * static_cast<double>(r.steps) * first.mass;
  double worst_mass = 0, worst_mom = 0;
  for (const auto& d : r.series) {
    worst_mass = std::max(worst_mass, std::abs(d.mass - first.mass));
    // Initial momentum is zero to round-off (noise with its mean removed); it stays so.
    worst_mom = std::max({worst_mom, std::abs(d.momentum_x), std::abs(d.momentum_y)});
  }
  INFO("steps " << r.steps << ", mass drift " << worst_mass << ", momentum " << worst_mom
                << ", bound " << bound);
  CHECK(worst_mass <= bound);
  CHECK(worst_mom <= bound);
  CHECK(r.steps > 500);
}

TEST_CASE("a nonzero total momentum is conserved to round-off without cooling", "[stability]") {
  Setup s(24, 24, 500.0,
          {"advection", "pressure", "viscosity", "viscous_heating", "heat_conduction"}, "elastic");
  auto y = s.initial(noise(20.0, 9));
  const auto& L = s.rhs->layout();
  for (std::size_t k = 0; k < L.n; ++k) {
    const double nu_f =
        0.5 * (y[L.nu() + k] + y[L.nu() + s.rhs->grid().index(static_cast<int>((k % 24 + 23) % 24),
                                                              static_cast<int>(k / 24))]);
    y[L.px() + k] += 0.3 * nu_f;  // a bulk flow w_x = 0.3 on top of the noise
  }
  const auto r = s.run(y, "ssp_rk54", 2000.0);
  REQUIRE(r.status == "completed");
  const double p0 = r.series.front().momentum_x;
  CHECK(std::abs(p0) > 1e3);
  const double bound = 1.1e-15 * static_cast<double>(r.steps) * std::abs(p0);  // as above
  for (const auto& d : r.series) {
    CHECK(std::abs(d.momentum_x - p0) <= bound);
    CHECK(std::abs(d.momentum_y) <= bound);
  }
}

TEST_CASE("density and temperature stay positive next to near-vacuum", "[stability]") {
  // A density mode with a minimum of 1e-3 collapses and rebounds; with the TVD limiters
  // every cell stays positive (the run stops with a failure status if one does not): every
  // limiter with ssp_rk3, every time stepper with Koren's (the ARKODE ones at rtol 1e-6).
  for (auto lim : {hydro::Limiter::kKoren, hydro::Limiter::kVanLeer, hydro::Limiter::kMinmod})
    for (const auto& method : hydro::time_stepper_names()) {
      if (lim != hydro::Limiter::kKoren && method != "ssp_rk3") continue;
      Setup s(64, 4, 300.0, kAllEffects, "viscoelastic", {}, lim);
      hydro::InitialCondition ic;
      ic.kind = "density_mode";
      ic.amplitude = 0.999;
      const auto r = s.run(s.initial(ic), method, 600.0, 0.8, {}, 1e-6);
      INFO(method << ", limiter " << static_cast<int>(lim) << ": status " << r.status);
      CHECK(r.status == "completed");
      double nu_min = 1, th_min = 1;
      for (const auto& d : r.series) {
        nu_min = std::min(nu_min, d.nu_min);
        th_min = std::min(th_min, d.theta_min);
      }
      CHECK(nu_min > 0.0);
      CHECK(th_min > 0.0);
      CHECK(nu_min < 0.01);  // the test does reach near-vacuum
    }
}

TEST_CASE("a forward-Euler step of dt_FE makes no new extremum through the diffusive stencils",
          "[stability]") {
  // The SSP step sizes rest on dt_FE (time_steppers.hpp): ssp_rk54 steps 1.2 dt_FE at cfl 0.8.
  // Whatever the state, a forward-Euler step of the dt_FE the effect reports must keep each
  // new value within the old values of its 5-point stencil: heat conduction for Theta;
  // viscosity for w_x when w_y = 0 (then w_x's update is a pure 5-point diffusion). The
  // hardest states put dilute cells beside hot dense ones (the face kappa^ then is large
  // for the dilute cell's small nu), here a checkerboard of the two with random values.
  // With the cells' own kappa^/nu in place of the face values, dt_FE was too long on such
  // states, and prl2004-hd with ssp_rk54 blew up at ~750 collisions per particle.
  const int nx = 16, ny = 12;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto log_uniform = [&](double lo, double hi) { return lo * std::pow(hi / lo, u(rng)); };
  auto at = [&](int i, int j) {
    return static_cast<std::size_t>((j + ny) % ny) * nx + static_cast<std::size_t>((i + nx) % nx);
  };
  for (const char* effect : {"heat_conduction", "viscosity"})
    for (const auto model : {hydro::TransportModel::kPrl2004, hydro::TransportModel::kEnskog}) {
      // enskog: larger eta, kappa and a bulk viscosity (with w_y = 0 still a 5-point stencil).
      INFO(effect << ", transport model " << static_cast<int>(model));
      hydro::TransportParams tp;
      tp.model = model;
      Setup s(nx, ny, 30.0, {effect}, "viscoelastic", tp);
      const auto& L = s.rhs->layout();
      std::vector<double> y(L.size(), 0.0), f(L.size());
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const bool dense = (i + j) % 2 == 0;
          y[L.nu() + at(i, j)] = dense ? log_uniform(1.0, 4.0) : log_uniform(0.005, 0.05);
          y[L.theta() + at(i, j)] = dense ? log_uniform(10.0, 100.0) : log_uniform(1e-3, 1e-2);
        }
      std::vector<double> wx(L.n);  // w_x on x-faces: face (i, j) between cells (i-1, j), (i, j)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          wx[at(i, j)] = u(rng) - 0.5;
          y[L.px() + at(i, j)] =
              wx[at(i, j)] * 0.5 * (y[L.nu() + at(i, j)] + y[L.nu() + at(i - 1, j)]);
        }
      double dt_fe = 0.0;
      s.rhs->evaluate(0.0, y.data(), f.data(), hydro::Which::kAll, &dt_fe);
      REQUIRE(dt_fe > 0.0);
      int violations = 0;
      double worst = 0.0;  // largest step out of the stencil's range, relative to the range
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const auto k = at(i, j);
          const bool heat = std::string(effect) == "heat_conduction";
          const std::size_t off = heat ? L.theta() : L.px();
          auto value = [&](std::size_t q) { return heat ? y[L.theta() + q] : wx[q]; };
          const double nu_face = heat ? 1.0 : 0.5 * (y[L.nu() + k] + y[L.nu() + at(i - 1, j)]);
          const double next = value(k) + dt_fe * f[off + k] / nu_face;
          double lo = value(k), hi = value(k);
          for (auto q : {at(i + 1, j), at(i - 1, j), at(i, j + 1), at(i, j - 1)}) {
            lo = std::min(lo, value(q));
            hi = std::max(hi, value(q));
          }
          const double out = std::max(lo - next, next - hi) / (hi - lo);
          if (out > 1e-12) ++violations;
          worst = std::max(worst, out);
        }
      INFO("dt_FE " << dt_fe << ", worst excursion " << worst << " of the stencil's range");
      CHECK(violations == 0);
    }
}

TEST_CASE("thermal noise: gamma-distributed densities stay positive where Gaussian ones cannot",
          "[unit]") {
  // 2 and 0.5 disks per cell on 64^2 cells: a Gaussian density of spread 1/sqrt(2) or
  // sqrt(2) draws nu <= 0 in hundreds of cells; Gamma(a = N_c)/a has the same mean and
  // variance and skewness 2/sqrt(a). Tolerances: 5 standard errors of the sample variance
  // and skewness over 4096 cells (their scatter over 2000 numpy samples: 0.013 and 0.087 at
  // a = 2, 0.078 and 0.22 at a = 0.5).
  Setup s(64, 64, 400.0, {"pressure"});
  const auto& L = s.rhs->layout();
  for (const auto& [per_cell, var_tol, skew_tol] :
       std::vector<std::array<double, 3>>{{2.0, 0.07, 0.44}, {0.5, 0.4, 1.1}}) {
    INFO(per_cell << " disks per cell");
    auto ic = noise(per_cell, 3);
    CHECK_THROWS_WITH(s.initial(ic), Catch::Contains("hydro.initial.density_noise = \"gamma\""));
    ic.density_noise = "gamma";
    const auto y = s.initial(ic);
    double mean = 0, var = 0, skew = 0, px = 0, py = 0, nu_min = INFINITY;
    for (std::size_t k = 0; k < L.n; ++k) {
      mean += y[L.nu() + k];
      nu_min = std::min(nu_min, y[L.nu() + k]);
      px += y[L.px() + k];
      py += y[L.py() + k];
    }
    mean /= L.n;
    for (std::size_t k = 0; k < L.n; ++k) {
      const double d = y[L.nu() + k] - mean;
      var += d * d / L.n;
      skew += d * d * d / L.n;
    }
    skew /= std::pow(var, 1.5);
    CHECK(nu_min > 0.0);
    CHECK(std::abs(mean - 1.0) < 1e-14);
    CHECK(std::abs(px) < 1e-12);
    CHECK(std::abs(py) < 1e-12);
    CHECK(std::abs(var - 1.0 / per_cell) < var_tol);
    CHECK(std::abs(skew - 2.0 / std::sqrt(per_cell)) < skew_tol);
    // The velocities keep their spread, 1/sqrt(2 N_c) per component.
    double w2 = 0;
    for (std::size_t k = 0; k < L.n; ++k) w2 += y[L.px() + k] * y[L.px() + k] / L.n;
    CHECK(std::abs(w2 * 2.0 * per_cell - 1.0) < 0.11);  // 5 standard errors, sqrt(2/4096)
  }
  // So few disks per cell that Gamma(a) draws underflow to 0 (a = 1e-3: P(G < 1e-300) ~
  // 0.5): refused, not passed on as a vacuum.
  auto sparse = noise(1e-3, 3);
  sparse.density_noise = "gamma";
  CHECK_THROWS_WITH(s.initial(sparse), Catch::Contains("gamma draws this small underflow"));
}

TEST_CASE("hydro's eps_T from delta' equals the collision model's eps(v_T(T))", "[unit]") {
  // x = gamma v_T^(1/5) = C1 delta'(T) (physics.md s.2), so no pow is needed per cell.
  Setup s(4, 4, 10.0, {"pressure"});
  for (double T : {1e-27, 1e-10, 0.3, 1.0, 7.0, 1e20, 1e40}) {
    INFO("T = " << T);
    const double dp = s.model->delta_prime(T, s.gas);
    CHECK(std::abs(s.transport->typical_restitution(dp) -
                   s.model->typical_restitution(T, s.gas.mass)) < 1e-14);
  }
}

TEST_CASE("the transport corrections (1 + b1 delta' + b2 delta'^2) and scales reach their effects",
          "[unit]") {
  // Each of eta, kappa, mu (and zeta) is multiplied by its own factor (transport.hpp). On a
  // state where the factor is the same in every cell (Theta = 1, so delta' = delta'_h), the
  // effect's tendency is the uncorrected one times that factor. Theta nearly uniform for
  // heat conduction, which needs a gradient of Theta: O(1e-7) off. The same for
  // hydro.transport.eta_scale and kappa_scale, in both transport models.
  const double b1 = 3.0, b2 = -20.0;
  auto tendency = [&](const std::string& effect, const hydro::TransportParams& tp) {
    Setup s(12, 10, 60.0, {effect}, "viscoelastic", tp);
    const auto& L = s.rhs->layout();
    const auto& g = s.rhs->grid();
    std::vector<double> y(L.size(), 0.0);
    for (std::size_t k = 0; k < L.n; ++k) {
      const double x = 2.0 * std::numbers::pi * static_cast<double>(k % g.nx) / g.nx;
      const double z = 2.0 * std::numbers::pi * static_cast<double>(k / g.nx) / g.ny;
      y[L.nu() + k] = effect == "density_heat_flux" ? 1.0 + 0.2 * std::sin(x) * std::cos(z) : 1.0;
      y[L.px() + k] = 0.1 * std::sin(z);
      y[L.py() + k] = 0.1 * std::cos(x);
      y[L.theta() + k] = effect == "heat_conduction" ? 1.0 + 1e-7 * std::sin(x + z) : 1.0;
    }
    std::vector<double> f(y.size());
    s.rhs->evaluate(0.0, y.data(), f.data(), hydro::Which::kAll);
    return std::make_pair(f, s.frame->delta_prime(0.0));
  };
  // The least-squares ratio of the tendencies of p (momentum) or of Theta, with and without.
  auto ratio = [](const std::vector<double>& with, const std::vector<double>& base, bool momentum) {
    const hydro::StateLayout L(hydro::Grid(12, 10, 60.0, 60.0));
    const std::size_t from = momentum ? L.px() : L.theta();
    double num = 0.0, den = 0.0, biggest = 0.0;
    for (std::size_t k = from; k < from + L.n; ++k) {
      num += with[k] * base[k];
      den += base[k] * base[k];
      biggest = std::max(biggest, std::abs(base[k]));
    }
    REQUIRE(biggest > 0.0);
    return num / den;
  };
  struct Case {
    std::string effect;
    hydro::Corrections hydro::TransportParams::*which;
    bool momentum;  // the tendency compared: of p (viscosity) or of Theta
  };
  for (const Case& t : {Case{"viscosity", &hydro::TransportParams::eta, true},
                        Case{"heat_conduction", &hydro::TransportParams::kappa, false},
                        Case{"density_heat_flux", &hydro::TransportParams::mu, false}}) {
    INFO("effect " << t.effect);
    hydro::TransportParams corrected;
    (corrected.*t.which) = {b1, b2};
    const auto [base, dp] = tendency(t.effect, {});
    const auto with = tendency(t.effect, corrected).first;
    REQUIRE(dp > 0.0);
    const double factor = 1.0 + b1 * dp + b2 * dp * dp;
    CHECK(std::abs(factor - 1.0) > 0.05);  // a factor that a missing correction would show
    CHECK_THAT(ratio(with, base, t.momentum), Catch::Matchers::WithinRel(factor, 1e-5));
  }
  struct Scale {
    std::string effect;
    double hydro::TransportParams::*which;
    bool momentum;
  };
  for (const auto model : {hydro::TransportModel::kPrl2004, hydro::TransportModel::kEnskog})
    for (const Scale& t : {Scale{"viscosity", &hydro::TransportParams::eta_scale, true},
                           Scale{"heat_conduction", &hydro::TransportParams::kappa_scale, false}}) {
      INFO("effect " << t.effect << ", enskog " << (model == hydro::TransportModel::kEnskog));
      hydro::TransportParams plain, scaled;
      plain.model = scaled.model = model;
      scaled.*t.which = 1.37;
      const auto base = tendency(t.effect, plain).first;
      const auto with = tendency(t.effect, scaled).first;
      CHECK_THAT(ratio(with, base, t.momentum), Catch::Matchers::WithinRel(1.37, 1e-5));
    }
  hydro::TransportParams z;
  z.zeta = {b1, b2};
  Setup plain(4, 4, 10.0, {"cooling"}), zeta(4, 4, 10.0, {"cooling"}, "viscoelastic", z);
  const double dp = 0.04;
  CHECK_THAT(zeta.transport->cooling_coefficient(dp) / plain.transport->cooling_coefficient(dp),
             Catch::Matchers::WithinRel(1.0 + b1 * dp + b2 * dp * dp, 1e-14));
}

TEST_CASE("transport model enskog: the dense Enskog eta, kappa and bulk viscosity of disks",
          "[unit]") {
  // Gass, J. Chem. Phys. 54, 1898 (1971), at phi = 0.2 with Henderson's g2 = 1.42578, in
  // units of eta0 = (1/(2 sigma)) sqrt(m T/pi) and kappa0 (transport.hpp), evaluated by hand:
  //   eta / eta0 = 1/g2 + 2 phi + (1 + 8/pi) phi^2 g2 = 1.30363,
  //   kappa / kappa0 = 1/g2 + 3 phi + (9/4 + 4/pi) phi^2 g2 = 1.50230,
  //   eta_b / eta0 = (16/pi) phi^2 g2 = 0.290458.
  // The factors are relative to the paper's eta0/g2: times g2 = 1.42578.
  const double g2 = 1.42578125;
  hydro::TransportParams enskog;
  enskog.model = hydro::TransportModel::kEnskog;
  Setup s(12, 10, 60.0, {"viscosity"}, "viscoelastic", enskog), paper(12, 10, 60.0, {"viscosity"});
  const auto f = s.transport->density_factors(1.0);
  CHECK_THAT(f.eta, WithinRel(1.30363 * g2, 1e-5));
  CHECK_THAT(f.kappa, WithinRel(1.50230 * g2, 1e-5));
  CHECK_THAT(f.bulk, WithinRel(0.290458 * g2, 1e-5));
  // prl2004 keeps 1/g^ and no bulk viscosity; at phi = 0.4 (nu = 2) Enskog's eta grows again.
  const auto p2 = paper.transport->density_factors(2.0);
  CHECK_THAT(p2.eta, WithinRel(1.0 / paper.transport->g_hat(2.0), 1e-14));
  CHECK(p2.bulk == 0.0);
  CHECK(s.transport->density_factors(2.0).eta > f.eta);
  // The factors reach the viscosity effect: at nu = Theta = 1 a transverse wave
  // (w_y = sin x, div w = 0) feels eta only, a longitudinal one (w_x = sin x) eta + eta_b.
  const auto& L = s.rhs->layout();
  const auto& g = s.rhs->grid();
  for (const bool longitudinal : {false, true}) {
    INFO((longitudinal ? "longitudinal" : "transverse"));
    std::vector<double> y(L.size(), 0.0), a(y.size()), b(y.size());
    for (std::size_t k = 0; k < L.n; ++k) {
      const double x = 2.0 * std::numbers::pi * static_cast<double>(k % g.nx) / g.nx;
      y[L.nu() + k] = y[L.theta() + k] = 1.0;
      y[(longitudinal ? L.px() : L.py()) + k] = 0.1 * std::sin(x);
    }
    s.rhs->evaluate(0.0, y.data(), a.data(), hydro::Which::kAll);
    paper.rhs->evaluate(0.0, y.data(), b.data(), hydro::Which::kAll);
    const std::size_t from = longitudinal ? L.px() : L.py();
    double num = 0.0, den = 0.0;
    for (std::size_t k = from; k < from + L.n; ++k) {
      num += a[k] * b[k];
      den += b[k] * b[k];
    }
    REQUIRE(den > 0.0);
    CHECK_THAT(num / den, WithinRel(longitudinal ? f.eta + f.bulk : f.eta, 1e-12));
  }
}
