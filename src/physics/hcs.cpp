#include <cmath>
#include <viscogas/physics/hcs.hpp>

namespace viscogas::physics {

// --- modified Haff law --------------------------------------------------------------------
// With s = 1 + t/tau0:  T/T0 = s^(-5/3);  omega = omega0 s^(-5/6);
// C(t) = 6 omega0 tau0 (s^(1/6) - 1);  tau = 2C;  s^(1/6) = 1 + 2 q0 delta tau / 5.

ModifiedHaffLaw::ModifiedHaffLaw(double omega0, double q0, double delta)
    : omega0_(omega0), q0_(q0), delta_(delta), tau0_(1.0 / (24.0 / 5.0 * q0 * omega0 * delta)) {}

double ModifiedHaffLaw::temperature_ratio(double t) const {
  return std::pow(1.0 + t / tau0_, -5.0 / 3.0);
}
double ModifiedHaffLaw::temperature_ratio_at_tau(double tau) const {
  return std::pow(1.0 + 0.4 * q0_ * delta_ * tau, -10.0);
}
// Written with expm1 and log1p: (1 + x)^a - 1 = expm1(a log1p(x)) keeps every digit as
// delta -> 0 (tau0 -> infinity), where (1 + x)^a - 1 loses them all (gamma = 1e-12 gave
// t = 15.375396 for the elastic 15.374774); at delta = 0 the elastic clock tau = 2 omega0 t.
double ModifiedHaffLaw::tau_at_time(double t) const {
  if (delta_ == 0.0) return 2.0 * omega0_ * t;
  return 12.0 * omega0_ * tau0_ * std::expm1(std::log1p(t / tau0_) / 6.0);
}
double ModifiedHaffLaw::time_at_tau(double tau) const {
  if (delta_ == 0.0) return tau / (2.0 * omega0_);
  return tau0_ * std::expm1(6.0 * std::log1p(tau / (12.0 * omega0_ * tau0_)));
}
double ModifiedHaffLaw::log_cooling_rate_at_tau(double tau) const {
  return -10.0 * 0.4 * q0_ * delta_ / (1.0 + 0.4 * q0_ * delta_ * tau);
}

// --- Haff law ---------------------------------------------------------------------------------
// With s = 1 + t/t0: T/T0 = s^(-2); omega = omega0/s; C = omega0 t0 ln s; tau = 2C.

HaffLaw::HaffLaw(double omega0, double eps0)
    : omega0_(omega0), eps0_(eps0), t0_(4.0 / ((1.0 - eps0 * eps0) * omega0)) {}

double HaffLaw::temperature_ratio(double t) const {
  return std::pow(1.0 + t / t0_, -2.0);
}
double HaffLaw::temperature_ratio_at_tau(double tau) const {
  return std::exp(-(1.0 - eps0_ * eps0_) * tau / 4.0);
}
double HaffLaw::tau_at_time(double t) const {
  return 2.0 * omega0_ * t0_ * std::log1p(t / t0_);
}
double HaffLaw::time_at_tau(double tau) const {
  return t0_ * std::expm1(tau / (2.0 * omega0_ * t0_));
}
double HaffLaw::log_cooling_rate_at_tau(double) const {
  return -(1.0 - eps0_ * eps0_) / 4.0;
}

}  // namespace viscogas::physics
