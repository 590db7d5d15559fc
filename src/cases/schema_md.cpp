// Keys of module "md" (physics.md section 7; docs/md.md). gas.N, output.snapshots and
// output.modes are shared with hydro (schema_hydro.cpp).
#include <fmt/format.h>

#include <cmath>
#include <viscogas/cases/case.hpp>
#include <viscogas/cases/schema.hpp>
#include <viscogas/md/engine.hpp>
#include <viscogas/physics/gas.hpp>

namespace viscogas::cases {

void add_md_schema(Schema& s) {
  const Condition md{"module", {"md"}};
  auto& k = s.keys;
  k.push_back(
      {.path = "md.end.unit",
       .type = ValueType::kString,
       .description = "end in collisions per particle (2 x collisions / N) or physical time",
       .choices = {"collisions", "time"},
       .when = {md}});
  k.push_back({.path = "md.end.value",
               .type = ValueType::kFloat,
               .description = "where the run ends, in md.end.unit",
               .min = 0.0,
               .min_exclusive = true,
               .when = {md}});
  k.push_back(
      {.path = "md.series_interval",
       .type = ValueType::kFloat,
       .description =
           "collisions per particle between rows of the time series (and resynchronisations)",
       .default_toml = "1.0",
       .min = 0.01,
       .when = {md}});
  k.push_back(
      {.path = "md.checkpoint_interval",
       .type = ValueType::kFloat,
       .description =
           "collisions per particle between checkpoints; one is also written at the end and when "
           "interrupted (0: only those)",
       .default_toml = "0.0",
       .min = 0.0,
       .when = {md}});
  k.push_back(
      {.path = "md.tc",
       .type = ValueType::kFloat,
       .description =
           "TC model (Luding & McNamara 1998): a collision is elastic if either disk collided "
           "less than this physical time before (0: off; prevents inelastic collapse)",
       .default_toml = "0.0",
       .min = 0.0,
       .when = {md}});
  const Condition wave{"md.initial.kind",
                       {"shear_mode", "longitudinal_mode", "temperature_mode", "heat_mode"}};
  k.push_back(
      {.path = "md.initial.kind",
       .type = ValueType::kString,
       .description = "initial state: a square lattice (physics.md s.7), with a flow wave for "
                      "shear_mode and longitudinal_mode, a temperature wave for "
                      "temperature_mode (at uniform pressure: heat_mode, the heat mode); "
                      "equilibrated: the lattice melted elastically for md.initial.melt "
                      "collisions per particle, then E = T0 and no momentum, the clock at 0",
       .default_toml = "\"lattice\"",
       .choices = {"lattice", "equilibrated", "shear_mode", "longitudinal_mode",
                   "temperature_mode", "heat_mode"},
       .when = {md}});
  k.push_back({.path = "md.initial.melt",
               .type = ValueType::kFloat,
               .description = "collisions per particle of the elastic melting before an "
                              "equilibrated start",
               .default_toml = "10.0",
               .min = 0.0,
               .min_exclusive = true,
               .when = {md, {"md.initial.kind", {"equilibrated"}}}});
  k.push_back(
      {.path = "md.initial.amplitude",
       .type = ValueType::kFloat,
       .description =
           "flow u_y (shear_mode) or u_x (longitudinal_mode) = amplitude v_T sin(2 pi l x / L), "
           "v_T = sqrt(2 T0/m); T = T0 (1 + amplitude cos(2 pi l x / L)) (temperature_mode; "
           "heat_mode: at uniform pressure, engine.hpp)",
       .min = -1.0,
       .max = 1.0,
       .min_exclusive = true,
       .max_exclusive = true,
       .when = {md, wave}});
  k.push_back({.path = "md.initial.mode_index",
               .type = ValueType::kInteger,
               .description = "wave index l of the wave: k = 2 pi l / L along x",
               .default_toml = "1",
               .min = 1,
               .when = {md, wave}});
  k.push_back(
      {.path = "output.fields_grid",
       .type = ValueType::kIntegerArray,
       .description =
           "[nx, ny]: coarse-grain density, velocity and temperature on this grid (snapshots) and "
           "split E into flow and thermal parts (series); [] for none",
       .default_toml = "[]",
       .min = 1,
       .max = 4096,
       .when = {md}});
  k.push_back(
      {.path = "output.heat_moment_interval",
       .type = ValueType::kFloat,
       .description =
           "physical time between samples of the energy's Helfand moment G (results.h5 "
           "/heat_moment; Green-Kubo heat conductivity: tools/md_green_kubo.py); elastic gas "
           "only; 0: not computed",
       .default_toml = "0.0",
       .min = 0.0,
       .when = {md}});
  s.cross_checks.push_back(
      {.when = {md}, .check = [](const CaseDocument& c, std::vector<Diagnostic>& d) {
         // G's collision jumps assume De_i = -De_j (engine.hpp, HeatMoment).
         if (c.get_float("output.heat_moment_interval") > 0 &&
             c.get_string("collision.model") != "elastic")
           d.push_back(c.problem("output.heat_moment_interval",
                                 "the heat moment needs collisions that conserve energy: "
                                 "collision.model = \"elastic\""));
         const auto g = c.get_int_array("output.fields_grid");
         if (!g.empty() && g.size() != 2)
           d.push_back(
               c.problem("output.fields_grid", "give two cell counts [nx, ny], or [] for none"));
         const auto n = c.get_int("gas.N");
         if (n < 16) {
           d.push_back(c.problem("gas.N", "the md module needs at least 16 disks"));
           return;
         }
         // The initial state is a square lattice filling the box (physics.md s.7).
         const auto disks = static_cast<std::size_t>(n);
         const double phi_max = md::initial_lattice_phi_limit(disks);
         if (c.get_float("gas.phi") >= phi_max) {
           d.push_back(c.problem(
               "gas.phi", fmt::format("the md module starts from a square lattice of {0} x {0} "
                                      "sites, which holds {1} disks only below phi = {2:.4f}",
                                      md::initial_lattice_side(disks), n, phi_max)));
           return;
         }
         // heat_mode compresses the lattice's columns by the density wave (engine.hpp).
         if (c.get_string("md.initial.kind") == "heat_mode") {
           physics::Gas gas;
           gas.phi = c.get_float("gas.phi");
           gas.sigma = c.get_float("gas.sigma");
           const double limit =
               md::heat_wave_density_limit(disks, gas.box_side(static_cast<double>(n)), gas.sigma);
           const double a_n =
               std::abs(c.get_float("md.initial.amplitude")) * gas.isobaric_density_response();
           if (a_n >= limit)
             d.push_back(c.problem(
                 "md.initial.amplitude",
                 fmt::format("the heat mode's density wave ({:.3g}) would push the lattice "
                             "start's columns ({:.3g} sigma apart) closer than sigma; at most "
                             "{:.3g} here",
                             a_n, 1.0 / (1.0 - limit), limit / gas.isobaric_density_response())));
         }
       }});
}

}  // namespace viscogas::cases
