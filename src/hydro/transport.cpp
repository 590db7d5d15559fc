#include <algorithm>
#include <cmath>
#include <viscogas/hydro/transport.hpp>

namespace viscogas::hydro {

Transport::Transport(const physics::Gas& gas, const physics::CollisionModel& model,
                     TransportParams p)
    : gas_(gas), p_(p), g2h_(gas.g2()), beta_(std::pow(2.0, 0.9) * p.q0) {
  viscoelastic_ = dynamic_cast<const physics::ViscoelasticModel*>(&model) != nullptr;
  cools_ = dynamic_cast<const physics::ElasticModel*>(&model) == nullptr;
  if (const auto* c = dynamic_cast<const physics::ConstantModel*>(&model)) eps0_ = c->eps0();
  if (const auto* v = dynamic_cast<const physics::ViscoelasticModel*>(&model)) c1_ = v->params().C1;
}

double Transport::typical_restitution(double delta_prime_local) const {
  if (!viscoelastic_) return eps0_;
  const double x = std::min(c1_ * delta_prime_local, 5.0 / 6.0);
  return 1.0 - x + 0.6 * x * x;
}

double Transport::g_hat(double nu) const {
  return p_.local_g2 ? physics::contact_value_g2(gas_.phi * nu, gas_.pair_correlation) / g2h_ : 1.0;
}

DensityFactors Transport::density_factors(double nu) const {
  if (p_.model == TransportModel::kPrl2004) {
    const double f = 1.0 / g_hat(nu);
    return {f, f, 0.0};
  }
  // Gas's coefficients (physics::enskog_disk_transport) over eta0/g2h: times g2h.
  const auto e =
      physics::enskog_disk_transport(p_.local_g2 ? gas_.phi * nu : gas_.phi, gas_.pair_correlation);
  return {g2h_ * e.eta, g2h_ * e.kappa, g2h_ * e.bulk};
}

double Transport::compressibility(double nu, double eps_t) const {
  if (p_.eos == Eos::kIdeal) return 1.0;
  const double g2 =
      p_.local_g2 ? physics::contact_value_g2(gas_.phi * nu, gas_.pair_correlation) : g2h_;
  return 1.0 + (1.0 + eps_t) * gas_.phi * nu * g2;
}

double Transport::sound_speed2(double nu, double theta, double eps) const {
  if (p_.eos == Eos::kIdeal) return theta;  // (Theta/2)(1 + 0 + 1)
  // Z = 1 + (1 + eps) phi nu g2(phi nu); dZ/dnu = (1 + eps) phi [g2 + phi nu g2'(phi nu)],
  // g2' = d g2 / d phi of the case's closure (g2 held: g2' = 0).
  const double x = gas_.phi * nu;
  const auto pc = gas_.pair_correlation;
  const double g2 = p_.local_g2 ? physics::contact_value_g2(x, pc) : g2h_;
  const double dg2 = p_.local_g2 ? physics::contact_value_g2_derivative(x, pc) : 0.0;
  const double z = 1.0 + (1.0 + eps) * x * g2;
  const double dz = (1.0 + eps) * gas_.phi * (g2 + x * dg2);
  return 0.5 * theta * (z + nu * dz + z * z);
}

double Transport::cooling_coefficient(double delta_prime_local) const {
  if (viscoelastic_) return 4.0 * beta_ * delta_prime_local * p_.zeta.factor(delta_prime_local);
  return cools_ ? 0.5 * (1.0 - eps0_ * eps0_) : 0.0;
}

}  // namespace viscogas::hydro
