// Keys every case has: description, module, seed, [gas], [collision], [output]; and the
// transport scale keys that hydro and linear share (add_transport_scale_keys).
#include <fmt/format.h>

#include <viscogas/cases/case.hpp>
#include <viscogas/cases/case_physics.hpp>
#include <viscogas/cases/schema.hpp>
#include <viscogas/physics/gas.hpp>

namespace viscogas::cases {

void add_transport_scale_keys(Schema& s, const std::string& module, const std::string& scope,
                              const std::string& doc) {
  for (const char* coef : {"eta", "kappa"})
    s.keys.push_back({.path = fmt::format("{}.transport.{}_scale", module, coef),
                      .type = ValueType::kFloat,
                      .description = fmt::format("multiplies the transport model's {}{} (1: the "
                                                 "model's own; the md's effective values, {})",
                                                 coef, scope, doc),
                      .default_toml = "1.0",
                      .min = 0.0,
                      .min_exclusive = true,
                      .when = {Condition{"module", {module}}}});
}

void add_common_schema(Schema& s) {
  const Condition viscoelastic{"collision.model", {"viscoelastic"}};
  const Condition constant{"collision.model", {"constant"}};
  auto& k = s.keys;
  k.push_back({.path = "description",
               .type = ValueType::kString,
               .description = "one line saying what the case is (shown by `viscogas list`)"});
  k.push_back({.path = "module",
               .type = ValueType::kString,
               .description = "which method runs the case",
               .choices = {"linear", "hydro", "md"}});
  k.push_back({.path = "seed",
               .type = ValueType::kInteger,
               .description = "seed of every random number the run draws",
               .default_toml = "1",
               .min = 0});

  // Gas (physics.md section 1). The packing fraction of hexagonal close packing is
  // pi / (2 sqrt 3) = 0.9069: no hard-disk gas is denser.
  k.push_back({.path = "gas.phi",
               .type = ValueType::kFloat,
               .description = "packing fraction",
               .default_toml = "0.2",
               .min = 0.0,
               .max = 0.9069,
               .min_exclusive = true,
               .max_exclusive = true});
  // physics::PairCorrelation (gas.hpp): the closure of hydro's and linear's Enskog terms.
  k.push_back({.path = "gas.pair_correlation",
               .type = ValueType::kString,
               .description = "contact value g2 of the pair correlation: henderson (the paper's, "
                              "finite to phi = 1) or torquato (diverges at random close "
                              "packing, phi = 0.82)",
               .default_toml = "\"henderson\"",
               .choices = {"henderson", "torquato"},
               .when = {Condition{"module", {"hydro", "linear"}}}});
  k.push_back({.path = "gas.sigma",
               .type = ValueType::kFloat,
               .description = "disk diameter",
               .default_toml = "1.0",
               .min = 0.0,
               .min_exclusive = true});
  k.push_back({.path = "gas.mass",
               .type = ValueType::kFloat,
               .description = "disk mass",
               .default_toml = "1.0",
               .min = 0.0,
               .min_exclusive = true});
  k.push_back({.path = "gas.T0",
               .type = ValueType::kFloat,
               .description = "initial granular temperature",
               .default_toml = "1.0",
               .min = 0.0,
               .min_exclusive = true});

  // Collision model (physics.md section 2).
  k.push_back({.path = "collision.model",
               .type = ValueType::kString,
               .description = "restitution law eps(g)",
               .default_toml = "\"viscoelastic\"",
               .choices = {"viscoelastic", "constant", "elastic"}});
  k.push_back({.path = "collision.gamma",
               .type = ValueType::kFloat,
               .description = "viscoelastic dissipation constant gamma of Eq. (1) (paper: 0.0577)",
               .default_toml = "0.0577",
               .min = 0.0,
               .when = {viscoelastic}});
  k.push_back({.path = "collision.q0",
               .type = ValueType::kFloat,
               .description = "cooling constant q0 (paper: 0.173)",
               .default_toml = "0.173",
               .min = 0.0,
               .min_exclusive = true,
               .when = {viscoelastic}});
  k.push_back({.path = "collision.C1",
               .type = ValueType::kFloat,
               .description = "first coefficient C1 of the eps(g) series (paper: 1.1534)",
               .default_toml = "1.1534",
               .min = 0.0,
               .min_exclusive = true,
               .when = {viscoelastic}});
  k.push_back({.path = "collision.mu1",
               .type = ValueType::kFloat,
               .description = "coefficient mu1 of the density-gradient heat flux (paper: 1.811)",
               .default_toml = "1.811",
               .when = {viscoelastic}});
  k.push_back({.path = "collision.eps",
               .type = ValueType::kFloat,
               .description = "constant coefficient of restitution eps0",
               .min = 0.0,
               .max = 1.0,
               .max_exclusive = true,
               .when = {constant}});

  // A homogeneous gas at or past the closure's packing limit is no state the model holds.
  s.cross_checks.push_back(
      {.when = {Condition{"module", {"hydro", "linear"}}},
       .check = [](const CaseDocument& c, std::vector<Diagnostic>& d) {
         const auto gas = make_gas(c);
         const double limit = physics::packing_limit(gas.pair_correlation);
         if (gas.phi >= limit)
           d.push_back(c.problem(
               "gas.phi",
               fmt::format("phi = {:g} is at or past the packing limit {:.4g} of "
                           "gas.pair_correlation = \"{}\"",
                           gas.phi, limit, physics::pair_correlation_name(gas.pair_correlation))));
       }});

  // Output.
  k.push_back({.path = "output.hdf5",
               .type = ValueType::kBool,
               .description = "write the full results to results.h5",
               .default_toml = "true"});
}

}  // namespace viscogas::cases
