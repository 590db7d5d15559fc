#include <viscogas/cases/case_physics.hpp>

namespace viscogas::cases {

physics::Gas make_gas(const CaseDocument& c) {
  physics::Gas g;
  g.phi = c.get_float("gas.phi");
  g.sigma = c.get_float("gas.sigma");
  g.mass = c.get_float("gas.mass");
  g.T0 = c.get_float("gas.T0");
  if (c.has("gas.pair_correlation") && c.get_string("gas.pair_correlation") == "torquato")
    g.pair_correlation = physics::PairCorrelation::kTorquato;
  return g;
}

std::unique_ptr<physics::CollisionModel> make_collision_model(const CaseDocument& c) {
  const auto model = c.get_string("collision.model");
  if (model == "viscoelastic") {
    physics::ViscoelasticParams p;
    p.gamma = c.get_float("collision.gamma");
    p.q0 = c.get_float("collision.q0");
    p.C1 = c.get_float("collision.C1");
    return std::make_unique<physics::ViscoelasticModel>(p);
  }
  if (model == "constant")
    return std::make_unique<physics::ConstantModel>(c.get_float("collision.eps"));
  return std::make_unique<physics::ElasticModel>();
}

}  // namespace viscogas::cases
