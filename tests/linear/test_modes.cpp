// The linear-mode matrix, closed forms and the critical wavenumbers (paper Eqs. 9-17).
#include <Eigen/Eigenvalues>
#include <catch2/catch.hpp>
#include <complex>
#include <viscogas/linear/modes.hpp>

using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
using namespace viscogas::linear;

namespace {
LinearCoefficients paper() {
  LinearCoefficients c;
  c.delta = 0.0577 / 1.1534;  // paper case: gamma = 0.0577, C1 = 1.1534, T0 = m = 1
  return c;
}
}  // namespace

TEST_CASE("constants: beta = 0.323, k_perp* = 0.13156", "[unit]") {
  const auto c = paper();
  CHECK_THAT(c.beta(), WithinAbs(0.323, 5e-4));          // paper, after Eq. (12): beta ~ 0.323
  CHECK_THAT(k_perp_star(c), WithinAbs(0.13156, 5e-6));  // physics.md s.6
  // The shear growth rate vanishes at k_perp* at tau = 0.
  CHECK_THAT(shear_rate(c, k_perp_star(c), 0.0), WithinAbs(0.0, 1e-15));
}

TEST_CASE("real 3x3 matrix equals the paper's complex Eqs. (Fmodes2-4) under W = i w_par",
          "[unit]") {
  const auto c = paper();
  for (double k : {0.01, 0.06, 0.3}) {
    for (double tau : {0.0, 500.0}) {
      const double d = c.delta_prime(tau), b = c.beta();
      using cd = std::complex<double>;
      const cd I(0.0, 1.0);
      // Paper's right-hand sides for (rho, theta, w_par) = (r, th, wp).
      const cd r = 0.3, th = -0.2, wp = cd(0.0, -0.7);  // real rho, theta; w_par = -i W, W = 0.7
      const cd drho = -I * k * wp;
      const cd dth =
          -(4.0 * c.mu1 * k * k + 2.0 * b) * d * r - (4.0 * k * k + 1.2 * b * d) * th - I * k * wp;
      const cd dwp = -0.5 * I * k * r - 0.5 * I * k * th + (b * d - k * k) * wp;
      const Vector3 y = mode_matrix(c, k, tau) * Vector3(0.3, -0.2, 0.7);
      CHECK_THAT(y(0), WithinAbs(drho.real(), 1e-15));
      CHECK_THAT(y(1), WithinAbs(dth.real(), 1e-15));
      CHECK_THAT(y(2), WithinAbs((I * dwp).real(), 1e-15));  // dW/dtau = i dw_par/dtau
      CHECK(std::abs(drho.imag()) < 1e-15);
      CHECK(std::abs((I * dwp).imag()) < 1e-15);
    }
  }
}

TEST_CASE("shear closed form: maximum and its time", "[unit]") {
  const auto c = paper();
  const double k = 0.05;
  const double ts = shear_tau_star(c, k);
  CHECK(ts > 0.0);
  // The closed form peaks at tau*: derivative zero there, and value w_max.
  const double h = 1e-3 * ts;
  CHECK(shear_closed_form(c, k, ts, 1.0) > shear_closed_form(c, k, ts - h, 1.0));
  CHECK(shear_closed_form(c, k, ts, 1.0) > shear_closed_form(c, k, ts + h, 1.0));
  CHECK_THAT(shear_maximum(c, k, 1.0), WithinRel(shear_closed_form(c, k, ts, 1.0), 1e-12));
}

TEST_CASE("k_par*: det M vanishes at the numerical root, which matches the expanded determinant",
          "[unit]") {
  const auto c = paper();
  for (double tau : {0.0, 1e3, 1e4, 1e5}) {
    const double k = k_par_star_root(c, tau);
    INFO("tau = " << tau);
    CHECK_THAT(k, WithinRel(k_par_star_expanded(c, tau), 1e-12));
    // |det M| at the root, relative to the size of its terms k^2 * 4k^2 at that k.
    CHECK(std::abs(mode_matrix(c, k, tau).determinant()) < 1e-12 * std::pow(k, 4));
    // The paper's Eq. (kparal) is the same law in tau but a factor 4 sqrt(1 - mu1 delta')
    // smaller (docs/linear.md): checked here so that a change in either is noticed.
    const double ratio = k_par_star_paper(c, tau) / k;
    CHECK_THAT(ratio, WithinRel(std::sqrt(1.0 - c.mu1 * c.delta_prime(tau)) / 4.0, 1e-12));
  }
}

TEST_CASE("k_par*: with frozen coefficients modes below it grow, above it all decay", "[unit]") {
  auto c = paper();
  c.frozen = true;
  const double ks = k_par_star_root(c, 0.0);
  auto eig = [&](double k) {
    Eigen::EigenSolver<Matrix3> es(mode_matrix(c, k, 0.0));
    return es.eigenvalues();
  };
  auto max_real = [&](double k) { return eig(k).real().maxCoeff(); };
  // Just below: one real eigenvalue (the heat mode) is positive.
  CHECK(max_real(0.99 * ks) > 0.0);
  // Just above: every eigenvalue has a negative real part.
  CHECK(max_real(1.01 * ks) < 0.0);
  CHECK(max_real(2.0 * ks) < 0.0);
  // The growing mode below is real (heat mode), the other two are a damped sound pair.
  const auto ev = eig(0.99 * ks);
  int real_positive = 0;
  for (int i = 0; i < 3; ++i)
    if (std::abs(ev(i).imag()) < 1e-14 && ev(i).real() > 0.0) ++real_positive;
  CHECK(real_positive == 1);
}

TEST_CASE("elastic limit: no critical wavenumber, every mode decays or oscillates", "[unit]") {
  LinearCoefficients c;
  c.delta = 0.0;
  CHECK(std::isnan(k_par_star_root(c, 0.0)));
  CHECK(k_perp_star(c) == 0.0);
  for (double k : {0.01, 0.1, 1.0}) {
    Eigen::EigenSolver<Matrix3> es(mode_matrix(c, k, 0.0));
    CHECK(es.eigenvalues().real().maxCoeff() <= 1e-15);
  }
}

TEST_CASE("transport model enskog: k_perp* and k_par* of the dense Enskog coefficients", "[unit]") {
  // F_eta = 1.858691, F_kappa = 2.141958, F_b = 0.414129 at phi = 0.2 (physics/gas.hpp,
  // Gass 1971, times g2 = 1.4257812). k_perp* = sqrt(2 q0 delta / F_eta) = 0.13156 / 1.36334;
  // k_par*^2 = beta d' / (5 (F_kappa - mu1 d')), and det M vanishes there.
  auto c = paper();
  const double k_paper = k_perp_star(c);
  c.eta_factor = 1.858691;
  c.kappa_factor = 2.141958;
  c.bulk_factor = 0.414129;
  CHECK_THAT(k_perp_star(c), WithinRel(k_paper / std::sqrt(1.858691), 1e-12));
  CHECK_THAT(k_perp_star(c), WithinAbs(0.09650, 5e-5));
  CHECK_THAT(shear_rate(c, k_perp_star(c), 0.0), WithinAbs(0.0, 1e-15));
  const double k = 0.05, ts = shear_tau_star(c, k), h = 1e-3 * ts;
  CHECK(shear_closed_form(c, k, ts, 1.0) > shear_closed_form(c, k, ts - h, 1.0));
  CHECK(shear_closed_form(c, k, ts, 1.0) > shear_closed_form(c, k, ts + h, 1.0));
  CHECK_THAT(shear_maximum(c, k, 1.0), WithinRel(shear_closed_form(c, k, ts, 1.0), 1e-12));
  for (double tau : {0.0, 1e3, 1e5}) {
    INFO("tau = " << tau);
    const double kp = k_par_star_root(c, tau);
    CHECK_THAT(kp, WithinRel(k_par_star_expanded(c, tau), 1e-12));
    CHECK(std::abs(mode_matrix(c, kp, tau).determinant()) < 1e-12 * std::pow(kp, 4));
    const double d = c.delta_prime(tau);
    CHECK_THAT(kp, WithinRel(std::sqrt(c.beta() * d / (5.0 * (2.141958 - c.mu1 * d))), 1e-12));
  }
  // The longitudinal viscosity is eta + eta_b: the (W, W) entry.
  CHECK_THAT(mode_matrix(c, 0.1, 0.0)(2, 2),
             WithinRel(c.hcs_growth(0.0) - (1.858691 + 0.414129) * 0.01, 1e-14));
}
