// Keys of module "hydro" (physics.md sections 4-5, 8-9; docs/hydro.md).
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <iterator>
#include <viscogas/cases/case.hpp>
#include <viscogas/cases/case_physics.hpp>
#include <viscogas/cases/schema.hpp>
#include <viscogas/hydro/effect.hpp>
#include <viscogas/hydro/initial.hpp>
#include <viscogas/hydro/time_steppers.hpp>

namespace viscogas::cases {

void add_hydro_schema(Schema& s) {
  const Condition hydro{"module", {"hydro"}};
  const Condition viscoelastic{"collision.model", {"viscoelastic"}};
  std::vector<std::string> effects;
  std::string all_effects = "[";
  for (const auto& e : hydro::effect_registry()) {
    effects.push_back(e.name);
    all_effects += (all_effects.size() > 1 ? ", \"" : "\"") + e.name + "\"";
  }
  all_effects += "]";
  const Condition fixed_step{"hydro.integrator", {"ssp_rk3", "ssp_rk54", "tvd_ms4", "ssp_rk3_rkl2"}};
  const Condition adaptive{"hydro.integrator", {"arkode_erk", "arkode_imex"}};
  const Condition modes{"hydro.initial.kind",
                        {"shear_mode", "longitudinal_mode", "density_mode", "temperature_mode"}};
  auto& k = s.keys;
  k.push_back({.path = "hydro.nx",
               .type = ValueType::kInteger,
               .description = "cells along x",
               .default_toml = "50",
               .min = 4,
               .max = 8192,
               .when = {hydro}});
  k.push_back({.path = "hydro.ny",
               .type = ValueType::kInteger,
               .description = "cells along y",
               .default_toml = "50",
               .min = 4,
               .max = 8192,
               .when = {hydro}});
  k.push_back({.path = "hydro.box",
               .type = ValueType::kString,
               .description =
                   "\"from_N\": square box holding gas.N disks (matches an MD case); \"side\": "
                   "hydro.box_side",
               .default_toml = "\"from_N\"",
               .choices = {"from_N", "side"},
               .when = {hydro}});
  k.push_back({.path = "gas.N",
               .type = ValueType::kInteger,
               .description = "number of disks: box side L = sqrt(N pi sigma^2 / (4 phi))",
               .default_toml = "100000",
               .min = 1,
               .when = {hydro, {"hydro.box", {"from_N"}}},
               .or_when = {{"module", {"md"}}}});
  k.push_back({.path = "hydro.box_side",
               .type = ValueType::kFloat,
               .description = "box side L (units sigma)",
               .min = 0.0,
               .min_exclusive = true,
               .when = {hydro, {"hydro.box", {"side"}}}});
  k.push_back({.path = "hydro.effects",
               .type = ValueType::kStringArray,
               .description =
                   "terms of the equations to simulate (docs/hydro.md); absent ones cost nothing",
               .default_toml = all_effects,
               .choices = effects,
               .when = {hydro}});
  k.push_back({.path = "hydro.eos",
               .type = ValueType::kString,
               .description = "\"enskog\": P = nT[1 + (1 + eps_T) phi g2]; \"ideal\": P = nT (the "
                              "paper's linear analysis)",
               .default_toml = "\"enskog\"",
               .choices = {"enskog", "ideal"},
               .when = {hydro}});
  k.push_back({.path = "hydro.transport.model",
               .type = ValueType::kString,
               .description = "\"prl2004\": eta = eta0/g2, kappa = kappa0/g2 (the paper's); "
                              "\"enskog\": the dense Enskog eta, kappa and bulk viscosity of "
                              "disks (transport.hpp)",
               .default_toml = "\"prl2004\"",
               .choices = {"prl2004", "enskog"},
               .when = {hydro}});
  add_transport_scale_keys(s, "hydro", " everywhere",
                           "docs/md-vs-hydro.md, \"Beyond first-order Enskog\"");
  k.push_back({.path = "hydro.transport.local_g2",
               .type = ValueType::kBool,
               .description = "g2 at the local density (true) or held at its homogeneous value "
                              "(false, the linear analysis)",
               .default_toml = "true",
               .when = {hydro}});
  for (const char* coef : {"eta", "kappa", "mu", "zeta"})
    for (const char* order : {"b1", "b2"})
      k.push_back({.path = fmt::format("hydro.transport.{}_{}", coef, order),
                   .type = ValueType::kFloat,
                   .description = fmt::format(
                       "relative correction {} in {} (1 + b1 delta' + b2 delta'^2)", order, coef),
                   .default_toml = "0.0",
                   .when = {hydro, viscoelastic}});
  k.push_back({.path = "hydro.limiter",
               .type = ValueType::kString,
               .description = "advection limiter (reconstruct.hpp)",
               .default_toml = "\"koren\"",
               .choices = {"koren", "van_leer", "minmod", "unlimited", "upwind1"},
               .when = {hydro}});
  k.push_back({.path = "hydro.integrator",
               .type = ValueType::kString,
               .description = "time stepper (time_steppers.hpp)",
               .default_toml = "\"ssp_rk3\"",
               .choices = hydro::time_stepper_names(),
               .when = {hydro}});
  k.push_back({.path = "hydro.cfl",
               .type = ValueType::kFloat,
               .description = "step = cfl x SSP coefficient x forward-Euler stable step",
               .default_toml = "0.8",
               .min = 0.0,
               .max = 1.0,
               .min_exclusive = true,
               .when = {hydro, fixed_step}});
  k.push_back({.path = "hydro.rtol",
               .type = ValueType::kFloat,
               .description = "ARKODE relative tolerance",
               .default_toml = "1e-6",
               .min = 1e-14,
               .max = 1.0,
               .max_exclusive = true,
               .when = {hydro, adaptive}});
  k.push_back({.path = "hydro.atol",
               .type = ValueType::kFloat,
               .description = "ARKODE absolute tolerance",
               .default_toml = "1e-9",
               .min = 0.0,
               .min_exclusive = true,
               .when = {hydro, adaptive}});
  k.push_back({.path = "hydro.order",
               .type = ValueType::kInteger,
               .description = "method order: ARKODE's default table of this order (arkode_imex: "
                              "3-5; time_steppers.hpp)",
               .default_toml = "4",
               .min = 2,
               .max = 5,
               .when = {hydro, adaptive}});
  k.push_back({.path = "hydro.implicit_solver",
               .type = ValueType::kString,
               .description = "arkode_imex's Newton solves: \"klu\", sparse LU of the Jacobian "
                              "(one rank); \"gmres_pfmg\", matrix-free GMRES on the temperature "
                              "rows preconditioned by hypre's PFMG multigrid, also under mpirun "
                              "(hydro.implicit = [\"heat_conduction\"] only; docs/hydro.md)",
               .default_toml = "\"klu\"",
               .choices = {"klu", "gmres_pfmg"},
               .when = {hydro, {"hydro.integrator", {"arkode_imex"}}}});
  k.push_back({.path = "hydro.implicit",
               .type = ValueType::kStringArray,
               .description = "arkode_imex: the effects in ARKODE's implicit part (Newton, KLU); "
                              "the others, the frame terms and the clock explicit (default: the "
                              "fastest split measured, docs/hydro.md)",
               .default_toml = "[\"heat_conduction\"]",
               .choices = effects,
               .when = {hydro, {"hydro.integrator", {"arkode_imex"}}}});
  k.push_back(
      {.path = "hydro.end.unit",
       .type = ValueType::kString,
       .description =
           "end condition in collisions per particle (average temperature), tau, or physical time",
       .choices = {"collisions", "tau", "time"},
       .when = {hydro}});
  k.push_back({.path = "hydro.end.value",
               .type = ValueType::kFloat,
               .description = "where the run ends, in hydro.end.unit",
               .min = 0.0,
               .min_exclusive = true,
               .when = {hydro}});
  k.push_back({.path = "hydro.checkpoint_minutes",
               .type = ValueType::kFloat,
               .description = "wall-clock minutes between checkpoints; one is also written at "
                              "the end and when interrupted (0: only those); viscogas run CASE "
                              "--resume DIR continues",
               .default_toml = "10.0",
               .min = 0.0,
               .when = {hydro}});
  k.push_back({.path = "hydro.max_steps",
               .type = ValueType::kInteger,
               .description = "step limit (the run fails beyond)",
               .default_toml = "100000000",
               .min = 1,
               .when = {hydro}});
  k.push_back({.path = "hydro.min_step_ratio",
               .type = ValueType::kFloat,
               .description = "the run fails when a step in tau falls below this fraction of its "
                              "first step (a stalled run: a cluster packed near the closure's "
                              "limit; 0: never)",
               .default_toml = "1e-5",
               .min = 0.0,
               .max = 1.0,
               .max_exclusive = true,
               .when = {hydro}});
  k.push_back({.path = "hydro.initial.kind",
               .type = ValueType::kString,
               .description = "initial state (initial.hpp)",
               .choices = {"uniform", "thermal_noise", "thermal_modes", "shear_mode",
                           "longitudinal_mode", "density_mode", "temperature_mode"},
               .when = {hydro}});
  k.push_back({.path = "hydro.initial.theta",
               .type = ValueType::kFloat,
               .description = "initial T / T0 everywhere",
               .default_toml = "1.0",
               .min = 0.0,
               .min_exclusive = true,
               .when = {hydro}});
  k.push_back({.path = "hydro.initial.noise_scale",
               .type = ValueType::kFloat,
               .description = "thermal-noise amplitude relative to the equilibrium one (of N/cells "
                              "disks per cell for thermal_noise, of N disks for thermal_modes)",
               .default_toml = "1.0",
               .min = 0.0,
               .min_exclusive = true,
               .when = {hydro, {"hydro.initial.kind", {"thermal_noise", "thermal_modes"}}}});
  k.push_back({.path = "hydro.initial.cutoff",
               .type = ValueType::kFloat,
               .description = "thermal_modes: shortest wavelength of the modes (units l0); the "
                              "same seed gives the same field on every grid that resolves it "
                              "(nx, ny > 2 L / cutoff); 25 l0: every grid of the paper's box "
                              "from 46^2 up",
               .default_toml = "25.0",
               .min = 0.0,
               .min_exclusive = true,
               .when = {hydro, {"hydro.initial.kind", {"thermal_modes"}}}});
  k.push_back({.path = "hydro.initial.density_noise",
               .type = ValueType::kString,
               .description = "distribution of each cell's initial density: gaussian (can draw "
                              "a density <= 0 where cells hold few disks) or gamma (the same mean "
                              "and variance, always positive)",
               .default_toml = "\"gaussian\"",
               .choices = {"gaussian", "gamma"},
               .when = {hydro, {"hydro.initial.kind", {"thermal_noise"}}}});
  k.push_back(
      {.path = "hydro.initial.amplitude",
       .type = ValueType::kFloat,
       .description =
           "mode amplitude (w for velocity modes, rho for the density mode, Theta/theta - 1 for "
           "the temperature mode)",
       .min = -1.0,
       .max = 1.0,
       .min_exclusive = true,
       .max_exclusive = true,
       .when = {hydro, modes}});
  k.push_back({.path = "hydro.initial.mode_index",
               .type = ValueType::kInteger,
               .description = "wave index l: k = 2 pi l / L along x",
               .default_toml = "1",
               .min = 1,
               .when = {hydro, modes}});
  k.push_back({.path = "output.series_every",
               .type = ValueType::kInteger,
               .description = "time-series row every n steps",
               .default_toml = "1",
               .min = 1,
               .when = {hydro}});
  k.push_back({.path = "output.snapshots",
               .type = ValueType::kFloatArray,
               .description = "where fields are saved (increasing), in output.snapshot_unit; each "
                              "at the first step (hydro) or series row (md) at or past it",
               .default_toml = "[]",
               .min = 0.0,
               .when = {{"module", {"hydro", "md"}}}});
  k.push_back({.path = "output.snapshot_unit",
               .type = ValueType::kString,
               .description = "unit of output.snapshots: collisions per particle, tau (hydro "
                              "only) or physical time",
               .default_toml = "\"collisions\"",
               .choices = {"collisions", "tau", "time"},
               .when = {{"module", {"hydro", "md"}}}});
  k.push_back({.path = "output.coarse_grain",
               .type = ValueType::kFloat,
               .description =
                   "side (units l0) of the square boxes that the cluster milestones' density "
                   "variance is coarse-grained to; the box side is divided into the nearest "
                   "whole number of them (summary.json coarse_grain)",
               .default_toml = "25.0",
               .min = 0.0,
               .min_exclusive = true,
               .when = {{"module", {"hydro", "md"}}}});
  k.push_back(
      {.path = "output.modes",
       .type = ValueType::kIntegerArray,
       .description =
           "wave indices l (along x) whose amplitudes rho_k, w_par, w_perp enter the time series",
       .default_toml = "[1, 2]",
       .min = 1,
       .when = {{"module", {"hydro", "md"}}}});

  // output.snapshots is shared by hydro and md: one check for both.
  s.cross_checks.push_back(
      {.when = {{"module", {"hydro", "md"}}},
       .check = [](const CaseDocument& c, std::vector<Diagnostic>& d) {
         const auto snaps = c.get_float_array("output.snapshots");
         if (!std::is_sorted(snaps.begin(), snaps.end()))
           d.push_back(c.problem("output.snapshots", "the snapshots must increase"));
         if (c.get_string("module") == "md" && c.get_string("output.snapshot_unit") == "tau")
           d.push_back(c.problem("output.snapshot_unit",
                                 "the md has no tau (the hydro's reference clock): give the "
                                 "snapshots in \"collisions\" or \"time\""));
       }});
  // A snapshot after an end in the same unit is not an error (a run may be extended to it with
  // --resume, docs/outputs.md), but it is said before the run, not only after it.
  s.advisories.push_back(
      {.when = {{"module", {"hydro", "md"}}},
       .note = [](const CaseDocument& c, std::vector<std::string>& notes) {
         const std::string end = c.get_string("module") + ".end";
         const std::string unit = c.get_string(end + ".unit");
         if (c.get_string("output.snapshot_unit") != unit) return;
         const double last = c.get_float(end + ".value");
         const auto snaps = c.get_float_array("output.snapshots");
         std::vector<double> after;
         std::copy_if(snaps.begin(), snaps.end(), std::back_inserter(after),
                      [&](double s) { return s > last; });
         if (!after.empty())
           notes.push_back(
               fmt::format("output.snapshots: {} = {} after the end ({}.value = {:g} "
                           "{}); not taken unless the run is extended (--resume)",
                           unit_symbol(unit), fmt::join(after, ", "), end, last,
                           unit == "collisions" ? "collisions per particle" : unit));
       }});
  s.cross_checks.push_back(
      {.when = {hydro, {"hydro.integrator", {"arkode_imex"}}},
       .check = [](const CaseDocument& c, std::vector<Diagnostic>& d) {
         const auto eff = c.get_string_array("hydro.effects");
         for (const auto& name : c.get_string_array("hydro.implicit"))
           if (std::find(eff.begin(), eff.end(), name) == eff.end())
             d.push_back(c.problem(
                 "hydro.implicit",
                 fmt::format("{} is not in hydro.effects: an implicit effect must be one the "
                             "case simulates",
                             name)));
         if (c.get_string("hydro.implicit_solver") == "gmres_pfmg" &&
             c.get_string_array("hydro.implicit") != std::vector<std::string>{"heat_conduction"})
           d.push_back(c.problem(
               "hydro.implicit_solver",
               "gmres_pfmg preconditions heat conduction alone: it needs hydro.implicit = "
               "[\"heat_conduction\"] (use klu for other implicit effects)"));
         // SUNDIALS 6.4 has default IMEX pairs of order 3, 4 and 5 only (arkode_arkstep.h);
         // asked for 2 it silently takes 3.
         if (c.get_int("hydro.order") < 3)
           d.push_back(c.problem("hydro.order",
                                 "arkode_imex has ARKODE's IMEX pairs of order 3, 4 and 5 only"));
       }});
  s.cross_checks.push_back(
      {.when = {hydro}, .check = [](const CaseDocument& c, std::vector<Diagnostic>& d) {
         const auto eff = c.get_string_array("hydro.effects");
         auto has = [&](const std::string& e) {
           return std::find(eff.begin(), eff.end(), e) != eff.end();
         };
         const auto model = c.get_string("collision.model");
         if (has("density_heat_flux") && model != "viscoelastic")
           d.push_back(
               c.problem("hydro.effects",
                         "density_heat_flux vanishes unless collision.model = \"viscoelastic\" (mu "
                         "= O(delta')); remove it"));
         if (has("cooling") && model == "elastic")
           d.push_back(
               c.problem("hydro.effects", "cooling vanishes for elastic collisions; remove it"));
         // dt_FE = 1 / (sum of the effects' rates): with none, nothing bounds a step (one
         // step would jump to the end, or to C ~ 1e300 with an end in collisions).
         const auto& registry = hydro::effect_registry();
         if (std::none_of(registry.begin(), registry.end(), [&](const hydro::EffectEntry& e) {
               return e.limits_step && has(e.name);
             })) {
           std::vector<std::string> limiting;
           for (const auto& e : registry)
             if (e.limits_step) limiting.push_back(e.name);
           d.push_back(c.problem(
               "hydro.effects",
               fmt::format("no effect in this list bounds the time step (dt_FE); include one of {}",
                           fmt::join(limiting, ", "))));
         }
         if (has("viscous_heating") && !has("viscosity"))
           d.push_back(c.problem(
               "hydro.effects",
               "viscous_heating is the energy that viscosity dissipates: enable viscosity "
               "with it"));
         const auto modes = c.get_int_array("output.modes");
         for (auto m : modes)
           if (m > c.get_int("hydro.nx") / 2)
             d.push_back(c.problem("output.modes",
                                   fmt::format("wave index {} exceeds nx/2 = {} (not resolved)", m,
                                               c.get_int("hydro.nx") / 2)));
         if (c.has("hydro.initial.cutoff")) {
           // The modes within the cutoff must be resolved: |m| < n/2 (initial.hpp).
           const auto gas = make_gas(c);
           const double side = c.get_string("hydro.box") == "from_N"
                                   ? gas.box_side(static_cast<double>(c.get_int("gas.N")))
                                   : c.get_float("hydro.box_side");
           const double cutoff = c.get_float("hydro.initial.cutoff");
           // In l0: the reduced units' factor 2 cancels.
           const int m = hydro::thermal_mode_range(side / gas.mean_free_path(),
                                                   side / gas.mean_free_path(), cutoff)
                             .mx;
           for (const char* key : {"hydro.nx", "hydro.ny"})
             if (2 * m >= c.get_int(key))
               d.push_back(c.problem(
                   "hydro.initial.cutoff",
                   fmt::format("the thermal modes down to {:g} l0 reach wave index {} in a box of "
                               "{:.4g} l0, which {} = {} does not resolve: {} > {} is needed, or "
                               "a cutoff above {:.4g} l0",
                               cutoff, m, side / gas.mean_free_path(), key, c.get_int(key), key,
                               2 * m, side / gas.mean_free_path() / ((c.get_int(key) - 1) / 2 + 1))));
         }
         if (c.has("hydro.initial.mode_index") &&
             c.get_int("hydro.initial.mode_index") > c.get_int("hydro.nx") / 2)
           d.push_back(
               c.problem("hydro.initial.mode_index", "wave index exceeds nx/2 (not resolved)"));
       }});
}

}  // namespace viscogas::cases
