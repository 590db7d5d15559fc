// Keys of module "linear" (physics.md section 6; paper Eqs. 9-17).
#include <fmt/format.h>

#include <viscogas/cases/case.hpp>
#include <viscogas/cases/schema.hpp>

namespace viscogas::cases {

void add_linear_schema(Schema& s) {
  const Condition linear{"module", {"linear"}};
  auto& k = s.keys;
  k.push_back({.path = "linear.system",
               .type = ValueType::kString,
               .description = "\"shear\": the shear mode w_perp (Eq. Fmodes1); \"modes\": the 3x3 "
                              "system (rho, theta, W = i w_par) (Eqs. Fmodes2-4)",
               .choices = {"shear", "modes"},
               .when = {linear}});
  k.push_back({.path = "linear.k",
               .type = ValueType::kFloatArray,
               .description = "reduced wavenumbers (units 2/l0)",
               .default_toml = "[]",
               .min = 0.0,
               .min_exclusive = true,
               .when = {linear}});
  k.push_back({.path = "linear.box_sides",
               .type = ValueType::kFloatArray,
               .description = "box sides L (units sigma); each adds the mode k = 2 pi/L, i.e. "
                              "reduced k = pi l0 / L",
               .default_toml = "[]",
               .min = 0.0,
               .min_exclusive = true,
               .when = {linear}});
  k.push_back({.path = "linear.coefficients",
               .type = ValueType::kString,
               .description = "\"time_dependent\": delta'(tau) of the HCS; \"frozen\": delta' held "
                              "at its tau = 0 value (exact matrix-exponential reference)",
               .default_toml = "\"time_dependent\"",
               .choices = {"time_dependent", "frozen"},
               .when = {linear}});
  k.push_back({.path = "linear.transport.model",
               .type = ValueType::kString,
               .description =
                   "\"prl2004\": the paper's equations; \"enskog\": the dense Enskog "
                   "viscosity, bulk viscosity and heat conductivity of disks (modes.hpp)",
               .default_toml = "\"prl2004\"",
               .choices = {"prl2004", "enskog"},
               .when = {linear}});
  // The same keys as hydro's (schema_common.cpp), on the factors of modes.hpp.
  add_transport_scale_keys(s, "linear", "", "docs/linear.md, \"The md's coefficients\"");
  k.push_back({.path = "linear.tau_end",
               .type = ValueType::kFloat,
               .description = "final dimensionless time tau",
               .min = 0.0,
               .min_exclusive = true,
               .when = {linear}});
  k.push_back({.path = "linear.samples",
               .type = ValueType::kInteger,
               .description = "output times (uniform in tau, including 0 and tau_end)",
               .default_toml = "401",
               .min = 2,
               .max = 10000000,
               .when = {linear}});
  k.push_back({.path = "linear.initial.w_perp",
               .type = ValueType::kFloat,
               .description = "initial reduced shear amplitude",
               .default_toml = "1.0",
               .when = {linear, {"linear.system", {"shear"}}}});
  k.push_back({.path = "linear.initial.rho",
               .type = ValueType::kFloat,
               .description = "initial density amplitude rho_k",
               .default_toml = "0.0",
               .when = {linear, {"linear.system", {"modes"}}}});
  k.push_back({.path = "linear.initial.theta",
               .type = ValueType::kFloat,
               .description = "initial temperature amplitude theta_k",
               .default_toml = "0.0",
               .when = {linear, {"linear.system", {"modes"}}}});
  k.push_back({.path = "linear.initial.W",
               .type = ValueType::kFloat,
               .description = "initial longitudinal amplitude W = i w_par (real form)",
               .default_toml = "0.0",
               .when = {linear, {"linear.system", {"modes"}}}});
  k.push_back({.path = "linear.integrator",
               .type = ValueType::kString,
               .description = "CVODE linear multistep family",
               .default_toml = "\"bdf\"",
               .choices = {"bdf", "adams"},
               .when = {linear}});
  k.push_back({.path = "linear.rtol",
               .type = ValueType::kFloat,
               .description = "CVODE relative tolerance",
               .default_toml = "1e-8",
               .min = 1e-15,
               .max = 1.0,
               .max_exclusive = true,
               .when = {linear}});
  k.push_back({.path = "linear.atol",
               .type = ValueType::kFloat,
               .description = "CVODE absolute tolerance",
               .default_toml = "1e-14",
               .min = 0.0,
               .min_exclusive = true,
               .when = {linear}});
  k.push_back({.path = "linear.max_steps",
               .type = ValueType::kInteger,
               .description = "CVODE step limit per output interval",
               .default_toml = "100000",
               .min = 1,
               .when = {linear}});
  k.push_back({.path = "linear.k_par_tau",
               .type = ValueType::kFloatArray,
               .description = "times tau at which k_par*(tau) is reported",
               .default_toml = "[0.0, 1000.0, 10000.0, 100000.0]",
               .min = 0.0,
               .when = {linear}});

  s.cross_checks.push_back(
      {.when = {linear}, .check = [](const CaseDocument& c, std::vector<Diagnostic>& d) {
         if (c.get_float_array("linear.k").empty() && c.get_float_array("linear.box_sides").empty())
           d.push_back(c.problem(
               "linear.k",
               "give at least one wavenumber in linear.k or one box side in linear.box_sides"));
         if (c.get_string("collision.model") == "constant")
           d.push_back(c.problem(
               "collision.model",
               "the linear module solves the paper's Eqs. (Fmodes1-4) for viscoelastic particles; "
               "use collision.model = \"viscoelastic\" or \"elastic\" (the limit delta = 0)"));
       }});
}

}  // namespace viscogas::cases
