#include <cmath>
#include <limits>
#include <numbers>
#include <unsupported/Eigen/MatrixFunctions>
#include <viscogas/linear/modes.hpp>

namespace viscogas::linear {

double LinearCoefficients::beta() const {
  return std::pow(2.0, 0.9) * q0;
}

double LinearCoefficients::delta_prime(double tau) const {
  const double d0 = std::pow(2.0, 0.1) * delta;
  return frozen ? d0 : d0 / (1.0 + 0.4 * q0 * delta * tau);
}

double LinearCoefficients::hcs_growth(double tau) const {
  return beta() * delta_prime(tau);
}

double shear_rate(const LinearCoefficients& c, double k, double tau) {
  return c.hcs_growth(tau) - c.eta_factor * k * k;
}

Matrix3 mode_matrix(const LinearCoefficients& c, double k, double tau) {
  const double d = c.delta_prime(tau);
  const double b = c.beta();
  const double k2 = k * k;
  Matrix3 m;
  m << 0.0, 0.0, -k,                                                                      //
      -(4.0 * c.mu1 * k2 + 2.0 * b) * d, -(4.0 * c.kappa_factor * k2 + 1.2 * b * d), -k,  //
      0.5 * k, 0.5 * k, b * d - (c.eta_factor + c.bulk_factor) * k2;
  return m;
}

double shear_closed_form(const LinearCoefficients& c, double k, double tau, double w0) {
  if (c.frozen) return w0 * std::exp(shear_rate(c, k, 0.0) * tau);
  return w0 * std::pow(1.0 + 0.4 * c.q0 * c.delta * tau, 5.0) *
         std::exp(-c.eta_factor * k * k * tau);
}

double k_perp_star(const LinearCoefficients& c) {
  return std::sqrt(2.0 * c.q0 * c.delta / c.eta_factor);
}

double shear_tau_star(const LinearCoefficients& c, double k) {
  return 5.0 / (c.eta_factor * k * k) - 5.0 / (2.0 * c.q0 * c.delta);
}

double shear_maximum(const LinearCoefficients& c, double k, double w0) {
  const double a = 2.0 * c.q0 * c.delta, k2 = c.eta_factor * k * k;
  return w0 * std::pow(a / (k2 * std::numbers::e), 5.0) * std::exp(5.0 * k2 / a);
}

Vector3 modes_matrix_exponential(const LinearCoefficients& c, double k, double tau,
                                 const Vector3& psi0) {
  const Matrix3 m = mode_matrix(c, k, 0.0);
  return (m * tau).exp() * psi0;
}

double k_par_star_root(const LinearCoefficients& c, double tau) {
  if (c.delta <= 0.0) return std::numeric_limits<double>::quiet_NaN();
  auto f = [&](double k) { return mode_matrix(c, k, tau).determinant() / (k * k); };
  // Near k = 0+, det/k^2 -> +(2/5) beta d' > 0; for large k it is negative.
  double lo = 1e-12, hi = 1e-6;
  while (f(hi) > 0.0) {
    lo = hi;
    hi *= 2.0;
    if (hi > 1e6) return std::numeric_limits<double>::quiet_NaN();
  }
  for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) > 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double k_par_star_paper(const LinearCoefficients& c, double tau) {
  return 1.0 / (4.0 * std::sqrt(5.0)) * std::sqrt(std::pow(2.0, 0.1) * c.beta() * c.delta) /
         std::sqrt(1.0 + 0.4 * c.q0 * c.delta * tau);
}

double k_par_star_expanded(const LinearCoefficients& c, double tau) {
  const double d = c.delta_prime(tau);
  return std::sqrt(c.beta() * d / (5.0 * (c.kappa_factor - c.mu1 * d)));
}

}  // namespace viscogas::linear
