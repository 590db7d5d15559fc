// HCS laws and the collision clock (physics.md section 3; paper Eqs. 2-3).
#include <catch2/catch.hpp>
#include <cmath>
#include <viscogas/physics/collision_model.hpp>

using Catch::Matchers::WithinRel;
using namespace viscogas::physics;

namespace {
// C(t) = integral_0^t omega(T_h(t')) dt' by composite Simpson in s = ln(1 + t) (smooth).
double clock_by_quadrature(const HcsLaw& h, const Gas& g, double t) {
  const int n = 20000;
  const double smax = std::log1p(t);
  double sum = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double s = smax * i / n, tt = std::expm1(s);
    const double f = g.collision_frequency(g.T0 * h.temperature_ratio(tt)) * std::exp(s);
    sum += f * (i == 0 || i == n ? 1.0 : (i % 2 ? 4.0 : 2.0));
  }
  return sum * smax / (3.0 * n);
}
}  // namespace

TEST_CASE("modified Haff law: tau0 of the paper case", "[unit]") {
  const Gas gas;
  const ViscoelasticModel m(ViscoelasticParams{});
  const auto h = m.hcs(gas);
  const auto& mh = dynamic_cast<const ModifiedHaffLaw&>(*h);
  CHECK_THAT(mh.tau0(), WithinRel(18.703, 5e-5));  // physics.md s.3: tau0 = 18.703
  CHECK_THAT(h->temperature_ratio(mh.tau0()), WithinRel(std::pow(2.0, -5.0 / 3.0), 1e-14));
}

TEST_CASE("HCS laws: T(t) and T(tau) agree through the clock; clock integrates omega", "[unit]") {
  const Gas gas;
  const ViscoelasticModel v(ViscoelasticParams{});
  const ConstantModel c(0.8);
  const ElasticModel e;
  for (const CollisionModel* m :
       {static_cast<const CollisionModel*>(&v), static_cast<const CollisionModel*>(&c),
        static_cast<const CollisionModel*>(&e)}) {
    const auto h = m->hcs(gas);
    INFO("model " << m->name());
    for (double t : {0.1, 10.0, 1e3, 1e6}) {
      const double tau = h->tau_at_time(t);
      CHECK_THAT(h->temperature_ratio_at_tau(tau), WithinRel(h->temperature_ratio(t), 1e-12));
      CHECK_THAT(h->time_at_tau(tau), WithinRel(t, 1e-12));
      // Simpson with 2e4 intervals in ln(1+t): better than 1e-9 relative for these smooth laws.
      CHECK_THAT(h->collisions_at_time(t), WithinRel(clock_by_quadrature(*h, gas, t), 1e-9));
      // d ln T / d tau by central difference (step 1e-4 tau: error ~1e-8 relative).
      const double dtau = 1e-4 * (1.0 + tau);
      const double num = (std::log(h->temperature_ratio_at_tau(tau + dtau)) -
                          std::log(h->temperature_ratio_at_tau(std::max(0.0, tau - dtau)))) /
                         (tau + dtau - std::max(0.0, tau - dtau));
      CHECK(std::abs(num - h->log_cooling_rate_at_tau(tau)) <=
            1e-7 * std::abs(h->log_cooling_rate_at_tau(tau)) + 1e-15);
    }
  }
}

TEST_CASE("70 000 collisions per particle: T falls by ~27 decades (physics.md s.3)", "[unit]") {
  const Gas gas;
  const ViscoelasticModel v(ViscoelasticParams{});
  const auto h = v.hcs(gas);
  const double tau = 2.0 * 70000.0;
  const double ratio = h->temperature_ratio_at_tau(tau);
  CHECK(std::log10(ratio) < -26.0);
  CHECK(std::log10(ratio) > -28.0);
  const double t = h->time_at_tau(tau);
  CHECK(std::log10(t) > 16.5);  // physics.md: t ~ 1e17
  CHECK(std::log10(t) < 17.5);
}

TEST_CASE("Haff law: 1/t0 = (1 - eps^2) omega0 / 4, exponential in tau", "[unit]") {
  const Gas gas;
  const ConstantModel c(0.9);
  const auto h = c.hcs(gas);
  const double t0 = 4.0 / ((1.0 - 0.81) * gas.collision_frequency0());
  CHECK_THAT(h->temperature_ratio(t0), WithinRel(0.25, 1e-14));
  CHECK_THAT(h->temperature_ratio_at_tau(100.0), WithinRel(std::exp(-0.19 * 25.0), 1e-14));
}

TEST_CASE("modified Haff law: the clock is exact in the elastic limit", "[unit]") {
  // delta -> 0: t(tau) -> tau / (2 omega0) to every digit (the cancellation in
  // (1 + x)^6 - 1 gave 4e-5 relative at delta = 1e-12), and delta = 0 is the elastic clock.
  const double omega0 = Gas{}.collision_frequency0();
  for (double delta : {0.0, 1e-300, 1e-12, 1e-6}) {
    const ModifiedHaffLaw h(omega0, 0.173, delta);
    INFO("delta = " << delta);
    // The first correction is relative 5 q0 delta tau / 2 ... of order delta tau.
    const double tol = std::max(1e-15, 10.0 * delta * 30.0);
    CHECK_THAT(h.time_at_tau(30.0), WithinRel(30.0 / (2.0 * omega0), tol));
    CHECK_THAT(h.tau_at_time(h.time_at_tau(30.0)), WithinRel(30.0, 1e-14));
  }
}
