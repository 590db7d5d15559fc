// The IMEX path (arkode_imex): the sparse Jacobian of the implicit part, conservation,
// accuracy against the linear theory (time_steppers.hpp, implicit_jacobian.hpp).
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <numbers>
#include <tuple>
#include <viscogas/hydro/implicit_jacobian.hpp>
#include <viscogas/hydro/krylov.hpp>
#include <viscogas/linear/modes.hpp>

#include "hydro_setup.hpp"

using namespace test_hydro;

TEST_CASE("the implicit part's coloured sparse Jacobian equals the dense one, column by column",
          "[unit]") {
  // Grids 6 x 5 and 3 x 2: on the second the stencil wraps onto itself (periodic aliasing).
  // Both transport models: enskog's bulk viscosity couples the face velocities through
  // div w, within the same stencil.
  for (const auto model : {hydro::TransportModel::kPrl2004, hydro::TransportModel::kEnskog})
    for (const auto& [nx, ny] : {std::pair{6, 5}, std::pair{3, 2}}) {
      INFO("grid " << nx << " x " << ny << ", transport model " << static_cast<int>(model));
      hydro::TransportParams tp;
      tp.model = model;
      Setup s(nx, ny, 60.0, kAllEffects, "viscoelastic", tp);
      auto y = s.initial(noise(10.0, 3));
      const std::size_t n = y.size();
      hydro::ImplicitJacobian jac(*s.rhs);
      std::vector<double> f0(n), f1(n), values(jac.nonzeros());
      s.rhs->evaluate(3.0, y.data(), f0.data(), hydro::Which::kImplicit);
      jac.evaluate(*s.rhs, 3.0, y.data(), f0.data(), values.data());
      // The dense Jacobian by one forward difference per column, same increments.
      std::vector<double> dense(n * n, 0.0);
      for (std::size_t col = 0; col < n; ++col) {
        auto yp = y;
        const double h = 1e-7 * std::max(std::abs(y[col]), 1e-2);
        yp[col] += h;
        s.rhs->evaluate(3.0, yp.data(), f1.data(), hydro::Which::kImplicit);
        for (std::size_t row = 0; row < n; ++row)
          dense[row * n + col] = (f1[row] - f0[row]) / (yp[col] - y[col]);
      }
      std::vector<double> sparse(n * n, 0.0);
      std::vector<char> stored(n * n, 0);
      for (std::size_t col = 0; col < n; ++col)
        for (auto p = jac.start()[col]; p < jac.start()[col + 1]; ++p) {
          sparse[jac.index()[p] * n + col] = values[p];
          stored[jac.index()[p] * n + col] = 1;
        }
      double scale = 0.0;
      for (double v : dense) scale = std::max(scale, std::abs(v));
      double worst_missing = 0.0, worst_stored = 0.0;
      for (std::size_t i = 0; i < n * n; ++i) {
        if (!stored[i])
          worst_missing = std::max(worst_missing, std::abs(dense[i]));
        else
          worst_stored = std::max(worst_stored, std::abs(dense[i] - sparse[i]));
      }
      for (std::size_t row = 0; row < n; ++row) CHECK(stored[row * n + row]);  // every diagonal
      INFO("max |J|: " << scale << ", largest entry outside the pattern: " << worst_missing
                       << ", largest difference inside: " << worst_stored << ", colours "
                       << jac.colours());
      CHECK(worst_missing == 0.0);  // the pattern holds every structural nonzero
      // Two forward differences with different increments: O(1e-7) relative to max |J|.
      CHECK(worst_stored < 1e-5 * scale);
      CHECK(jac.colours() < static_cast<int>(n));
    }
  // A larger grid: J v against a directional difference (a missed entry would be O(1)).
  Setup s(16, 12, 300.0, kAllEffects);
  auto y = s.initial(noise(10.0, 4));
  hydro::ImplicitJacobian jac(*s.rhs);
  std::vector<double> f0(y.size()), values(jac.nonzeros());
  s.rhs->evaluate(1.0, y.data(), f0.data(), hydro::Which::kImplicit);
  jac.evaluate(*s.rhs, 1.0, y.data(), f0.data(), values.data());
  const double rel = jac.check_product(*s.rhs, 1.0, y.data(), values.data());
  INFO("relative |J v - directional difference| " << rel << ", colours " << jac.colours());
  CHECK(rel < 1e-5);
}

TEST_CASE(
    "the Theta-block GMRES solves the whole Newton system I - gamma J, coupling to nu included",
    "[unit]") {
  // Heat conduction alone implicit, a temperature mode with a density ripple, a stiff gamma
  // (gamma kappa^/h^2 ~ 10). b = (I - gamma J) x_true with J the coloured sparse Jacobian and
  // x_true nonzero on every row, so b_nu != 0 and the Theta rows need the coupling term
  // gamma J_Tnu b_nu. The Theta-block solve must return x_true to the accuracy of the
  // difference quotients, and x = b exactly on the rows nothing implicit moves.
  // 32 x 32 takes PFMG with red-black Gauss-Seidel; on 40 x 30 those cycles do not repeat
  // (krylov.hpp) and the setup falls back to weighted Jacobi.
  for (const auto& [nx, ny, jacobi] : {std::tuple{32, 32, 0L}, std::tuple{40, 30, 1L}}) {
    INFO("grid " << nx << " x " << ny);
    Setup s(nx, ny, 300.0, kAllEffects);
    s.rhs->set_implicit({"heat_conduction"});
    auto y = s.initial(temperature_mode(0.2));
    const hydro::StateLayout& L = s.rhs->layout();
    const std::size_t n = y.size(), T = L.theta(), cells = L.n;
    for (std::size_t k = 0; k < cells; ++k)
      y[L.nu() + k] *= 1.0 + 0.1 * std::sin(0.9 * static_cast<double>(k));
    const double t = 1.0, gamma = 200.0;
    std::vector<double> fy(n);
    s.rhs->evaluate(t, y.data(), fy.data(), hydro::Which::kImplicit);
    hydro::ImplicitJacobian jac(*s.rhs);
    std::vector<double> values(jac.nonzeros());
    jac.evaluate(*s.rhs, t, y.data(), fy.data(), values.data());
    const auto times_j = [&](const std::vector<double>& v) {  // J v from the CSC pattern
      std::vector<double> out(n, 0.0);
      for (std::size_t col = 0; col < n; ++col)
        for (auto p = jac.start()[col]; p < jac.start()[col + 1]; ++p)
          out[jac.index()[p]] += values[p] * v[col];
      return out;
    };
    std::vector<double> x_true(n), ewt(n);  // ewt: ARKODE's weights at rtol 1e-6
    for (std::size_t i = 0; i < n; ++i) {
      ewt[i] = 1.0 / (1e-6 * std::abs(y[i]) + 1e-8);
      x_true[i] = 1e-5 * std::abs(y[i]) * std::sin(0.37 * static_cast<double>(i) + 0.2);
    }
    std::vector<double> b = x_true;
    const auto jx = times_j(x_true);
    for (std::size_t i = 0; i < n; ++i) b[i] -= gamma * jx[i];
    const auto theta_wrms = [&](const std::vector<double>& v) {
      double sum = 0.0;
      for (std::size_t k = T; k < T + cells; ++k) sum += (v[k] * ewt[k]) * (v[k] * ewt[k]);
      return std::sqrt(sum / static_cast<double>(cells));
    };
    // What the coupling moves on the Theta rows: gamma J_To x_o.
    std::vector<double> x_other = x_true;
    std::fill(x_other.begin() + T, x_other.begin() + T + cells, 0.0);
    auto coupling = times_j(x_other);
    for (double& c : coupling) c *= gamma;

    SUNContext ctx = nullptr;
    REQUIRE(SUNContext_Create(nullptr, &ctx) == 0);
    {
      hydro::PfmgPreconditioner pfmg(MPI_COMM_SELF, s.rhs->grid(), s.rhs->owned_global());
      const hydro::Derived& d = s.rhs->derived_at(t, y.data(), hydro::kTransport);
      pfmg.setup(y.data() + L.nu(), d.kappa, s.rhs->neighbours(), s.rhs->block(), s.rhs->owned(),
                 gamma);
      CHECK(pfmg.jacobi_setups() == jacobi);
      hydro::ThetaBlockSolver solver(ctx, *s.rhs, pfmg, [&] {
        return hydro::NewtonPoint{t, y.data(), fy.data(), gamma};
      });
      std::vector<double> x(n, 0.0), rhs_b = b;
      N_Vector xv = N_VMake_Serial(static_cast<sunindextype>(n), x.data(), ctx);
      N_Vector bv = N_VMake_Serial(static_cast<sunindextype>(n), rhs_b.data(), ctx);
      N_Vector wv = N_VMake_Serial(static_cast<sunindextype>(n), ewt.data(), ctx);
      SUNLinearSolver ls = solver.handle();
      REQUIRE(SUNLinSolInitialize(ls) == 0);
      REQUIRE(SUNLinSolSetup(ls, nullptr) == 0);
      REQUIRE(SUNLinSolSetScalingVectors(ls, wv, wv) == 0);
      SUNLinSolSetZeroGuess(ls, SUNTRUE);
      // ARKODE's form of the tolerance: a WRMS bound times sqrt(length), here 1e-7.
      const int flag =
          SUNLinSolSolve(ls, nullptr, xv, bv, 1e-7 * std::sqrt(static_cast<double>(n)));
      std::vector<double> err(n);
      for (std::size_t i = 0; i < n; ++i) err[i] = x[i] - x_true[i];
      const double rel = theta_wrms(err) / theta_wrms(x_true);
      const double coupled = theta_wrms(coupling) / theta_wrms(x_true);
      INFO("flag " << flag << ", GMRES iterations " << SUNLinSolNumIters(ls) << ", products "
                   << solver.products() << ", |x_T - x_true_T| / |x_true_T| " << rel
                   << ", |gamma J_To x_o| / |x_true_T| " << coupled);
      CHECK(flag == SUNLS_SUCCESS);
      CHECK(rel < 1e-5);
      CHECK(coupled > 1e-2);  // leaving the coupling out would err by over 1000 times more
      bool others_exact = true;
      for (std::size_t i = 0; i < n; ++i)
        if ((i < T || i >= T + cells) && x[i] != b[i]) others_exact = false;
      CHECK(others_exact);
      for (N_Vector v : {xv, bv, wv}) N_VDestroy(v);
    }
    SUNContext_Free(&ctx);
  }
}

TEST_CASE("arkode_imex conserves mass and momentum to round-off over a noisy run", "[stability]") {
  // The step's update is y_n + h sum_i (b_i^E F_E(z_i) + b_i^I F_I(z_i)), and every effect is
  // in flux form, so the totals change by round-off only, however well Newton converged.
  Setup s(16, 16, 350.0, kAllEffects);
  const auto r = s.run(s.initial(noise(40.0, 5)), "arkode_imex", 300.0, 0.8, {}, 1e-6);
  REQUIRE(r.status == "completed");
  const auto& first = r.series.front();
  const double bound = 1.1e-15 * static_cast<double>(r.steps) * first.mass;  // 5 ulps per step
  double worst_mass = 0, worst_mom = 0;
  for (const auto& d : r.series) {
    worst_mass = std::max(worst_mass, std::abs(d.mass - first.mass));
    worst_mom = std::max({worst_mom, std::abs(d.momentum_x), std::abs(d.momentum_y)});
  }
  long newton = 0;
  for (const auto& [name, value] : r.stepper_counters)
    if (name == "newton_iterations") newton = value;
  INFO("steps " << r.steps << ", Newton iterations " << newton << ", mass drift " << worst_mass
                << ", momentum " << worst_mom << ", bound " << bound);
  CHECK(worst_mass <= bound);
  CHECK(worst_mom <= bound);
  CHECK(newton > r.steps);  // the implicit part was really solved for
}

TEST_CASE("arkode_imex: the shear mode follows the closed form of the linear theory (Eq. 14)",
          "[validation]") {
  // As the explicit test in test_hydro_validation.cpp (k = 0.05, 64 cells): the deviation is
  // the spatial error of the grid (2.9e-3 with ssp_rk3) plus the IMEX time error at rtol.
  const double k = 0.05, lx = 2.0 * std::numbers::pi / k, amp = 1e-4;
  linear::LinearCoefficients c;
  c.delta = 0.0577 / 1.1534;  // paper case delta (gamma/C1, T0 = m = 1)
  const hydro::TransportParams tp = linear_analysis_transport();
  double worst[2] = {0.0, 0.0};
  long steps[2] = {0, 0};
  int m = 0;
  for (const std::string method : {"ssp_rk3", "arkode_imex"}) {
    Setup s(64, 4, lx, kAllEffects, "viscoelastic", tp);
    hydro::InitialCondition ic;
    ic.kind = "shear_mode";
    ic.amplitude = amp;
    const auto r = s.run(s.initial(ic), method, 1500.0, 0.8, {1}, 1e-7);
    REQUIRE(r.status == "completed");
    for (const auto& d : r.series) {
      const double ref = linear::shear_closed_form(c, k, d.tau, amp);
      worst[m] = std::max(worst[m], std::abs(d.modes[0].w_perp - ref) / ref);
    }
    steps[m++] = r.steps;
  }
  INFO("max relative deviation ssp_rk3 " << worst[0] << " (" << steps[0] << " steps), arkode_imex "
                                         << worst[1] << " (" << steps[1] << " steps)");
  CHECK(worst[1] < 1.1 * worst[0]);
  CHECK(std::abs(worst[1] - worst[0]) < 1e-4);  // both see the same spatial error
  CHECK(steps[1] < steps[0] / 5);               // diffusion no longer limits the step
}

TEST_CASE("the ARKODE steppers run to a collision count, which has no end time", "[validation]") {
  // A run ending at a collision count passes max_dt = infinity: the first step must not be
  // ARKODE's estimate from the distance to the output time (NaN then; a bug before the IMEX
  // work, when arkode_erk could only end at a time).
  Setup s(8, 8, 100.0, kAllEffects);
  for (const std::string method : {"arkode_erk", "arkode_imex"}) {
    INFO("method " << method);
    hydro::StepperOptions o;
    o.method = method;
    o.rtol = 1e-5;
    o.atol = 1e-8;
    auto y = s.initial(noise(40.0, 6));
    auto st = hydro::make_time_stepper(o, y.size());
    hydro::RunSettings rs;
    rs.end_unit = hydro::RunUnit::kCollisions;
    rs.end_value = 20.0;
    const auto r = hydro::run(*s.rhs, *st, std::move(y), rs);
    CHECK(r.status == "completed");
    CHECK(r.series.back().collisions >= 20.0);
    CHECK(r.series.back().collisions < 21.0);
  }
}

TEST_CASE("hydro.implicit chooses the IMEX split: the parts add up to F, the Jacobian follows",
          "[unit]") {
  Setup s(12, 10, 120.0, kAllEffects);
  auto y = s.initial(noise(10.0, 5));
  const std::size_t n = y.size();
  const auto L = s.rhs->layout();
  std::vector<double> all(n), ex(n), im(n);
  hydro::ImplicitJacobian with_viscosity(*s.rhs);  // the effects' own parts: viscosity implicit
  s.rhs->set_implicit({"heat_conduction", "density_heat_flux"});
  for (std::size_t q = 0; q < s.rhs->effects().size(); ++q) {
    const auto name = s.rhs->effects()[q]->name();
    CHECK((s.rhs->part(q) == hydro::Part::kImplicit) ==
          (name == "heat_conduction" || name == "density_heat_flux"));
  }
  s.rhs->evaluate(2.0, y.data(), all.data());
  s.rhs->evaluate(2.0, y.data(), ex.data(), hydro::Which::kExplicit);
  s.rhs->evaluate(2.0, y.data(), im.data(), hydro::Which::kImplicit);
  double scale = 0.0, worst = 0.0, momentum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    scale = std::max(scale, std::abs(all[i]));
    worst = std::max(worst, std::abs(ex[i] + im[i] - all[i]));
  }
  for (std::size_t k = 0; k < L.n; ++k)
    momentum = std::max({momentum, std::abs(im[L.px() + k]), std::abs(im[L.py() + k])});
  CHECK(worst <= 1e-13 * scale);  // the same terms summed in another order
  CHECK(momentum == 0.0);         // nothing implicit acts on p with viscosity explicit
  // Without viscosity the implicit part couples Theta to nu and Theta only: fewer nonzeros.
  hydro::ImplicitJacobian without(*s.rhs);
  INFO("nonzeros with viscosity implicit " << with_viscosity.nonzeros() << ", without "
                                           << without.nonzeros());
  CHECK(without.nonzeros() < with_viscosity.nonzeros());
  s.rhs->set_implicit({});
  CHECK_FALSE(s.rhs->has_implicit());
}

TEST_CASE("arkode_imex with GMRES and PFMG agrees with its KLU path, in 1-2 linear iterations per Newton iteration",
          "[validation]") {
  // Heat conduction alone implicit (the only split gmres_pfmg takes). A temperature mode of
  // the ideal gas with g2 held, against the KLU path on the same split (a direct solve of
  // each Newton iteration): both end within the integration tolerance of each other, and the
  // Krylov path needs no more than 2 linear iterations per Newton iteration (PFMG nearly
  // inverts the operator).
  const hydro::TransportParams tp = linear_analysis_transport();
  const double k = 0.05, lx = 2.0 * std::numbers::pi / k;
  hydro::RunResult r[2];
  int m = 0;
  for (const std::string solver : {"klu", "gmres_pfmg"}) {
    Setup s(32, 32, lx, kAllEffects, "viscoelastic", tp);
    s.rhs->set_implicit({"heat_conduction"});
    r[m++] = s.run(s.initial(temperature_mode(1e-3)), "arkode_imex", 300.0, 0.8, {1}, 1e-7,
                   solver);
  }
  REQUIRE(r[0].status == "completed");
  REQUIRE(r[1].status == "completed");
  const auto& a = r[0].series.back();
  const auto& b = r[1].series.back();
  // The mode's amplitude, as Theta_max - 1: decayed by heat conduction, the same on both.
  const double da = a.theta_max - 1.0, db = b.theta_max - 1.0;
  INFO("Theta_max - 1: klu " << da << ", gmres_pfmg " << db << "; steps " << r[0].steps << ", "
                             << r[1].steps);
  CHECK(da < 0.9e-3);
  CHECK(std::abs(da - db) < 1e-3 * da);  // rtol 1e-7 on a state of O(1): 1e-4 of the mode
  long newton = 0, linear = 0;
  for (const auto& [name, value] : r[1].stepper_counters) {
    if (name == "newton_iterations") newton = value;
    if (name == "linear_iterations") linear = value;
  }
  INFO("Newton iterations " << newton << ", linear iterations " << linear);
  CHECK(newton > 0);
  CHECK(linear <= 2 * newton);
}
