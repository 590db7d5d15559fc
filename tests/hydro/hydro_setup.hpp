#pragma once
// A hydro set-up for tests: the paper's gas, a chosen collision model and effects.
#include <memory>
#include <string>
#include <vector>
#include <viscogas/hydro/diagnostics.hpp>
#include <viscogas/hydro/initial.hpp>
#include <viscogas/hydro/simulation.hpp>

namespace test_hydro {

using namespace viscogas;

const std::vector<std::string> kAllEffects = {
    "advection",       "pressure",          "viscosity", "viscous_heating",
    "heat_conduction", "density_heat_flux", "cooling"};

// Thermal noise of N/cells = per_cell disks per cell (initial.hpp), seeded.
inline hydro::InitialCondition noise(double per_cell, std::uint64_t seed) {
  hydro::InitialCondition ic;
  ic.kind = "thermal_noise";
  ic.particles_per_cell = per_cell;
  ic.seed = seed;
  return ic;
}

// The transport of the paper's linear analysis: P = nT, g2 held at its homogeneous value.
inline hydro::TransportParams linear_analysis_transport() {
  hydro::TransportParams tp;
  tp.eos = hydro::Eos::kIdeal;
  tp.local_g2 = false;
  return tp;
}

// A temperature mode of the given amplitude (initial.hpp).
inline hydro::InitialCondition temperature_mode(double amplitude) {
  hydro::InitialCondition ic;
  ic.kind = "temperature_mode";
  ic.amplitude = amplitude;
  return ic;
}

struct Setup {
  physics::Gas gas;
  std::unique_ptr<physics::CollisionModel> model;
  std::unique_ptr<hydro::Transport> transport;
  std::unique_ptr<hydro::ReferenceFrame> frame;
  std::unique_ptr<hydro::RightHandSide> rhs;

  Setup(int nx, int ny, double lx, std::vector<std::string> effects,
        std::string model_name = "viscoelastic", hydro::TransportParams tp = {},
        hydro::Limiter lim = hydro::Limiter::kKoren) {
    if (model_name == "viscoelastic")
      model = std::make_unique<physics::ViscoelasticModel>(physics::ViscoelasticParams{});
    else if (model_name == "constant")
      model = std::make_unique<physics::ConstantModel>(0.9);
    else
      model = std::make_unique<physics::ElasticModel>();
    transport = std::make_unique<hydro::Transport>(gas, *model, tp);
    bool cooling = false;
    std::vector<std::unique_ptr<hydro::Effect>> list;
    for (const auto& e : effects) {
      cooling = cooling || e == "cooling";
      list.push_back(hydro::make_effect(e));
    }
    frame = std::make_unique<hydro::ReferenceFrame>(gas, *model, cooling);
    rhs = std::make_unique<hydro::RightHandSide>(hydro::Grid(nx, ny, lx, lx), *transport, *frame,
                                                 lim, std::move(list));
  }

  std::vector<double> initial(const hydro::InitialCondition& ic) const {
    std::vector<double> y;
    hydro::set_initial_state(rhs->grid(), ic, y);
    return y;
  }

  hydro::RunResult run(std::vector<double> y, const std::string& method, double end_tau,
                       double cfl = 0.8, std::vector<int> modes = {}, double rtol = 1e-8,
                       const std::string& implicit_solver = "klu") {
    hydro::StepperOptions o;
    o.method = method;
    o.implicit_solver = implicit_solver;
    o.cfl = cfl;
    o.rtol = rtol;
    o.atol = rtol * 1e-3;
    auto st = hydro::make_time_stepper(o, y.size());
    hydro::RunSettings s;
    s.end_unit = hydro::RunUnit::kTau;
    s.end_value = end_tau;
    s.mode_indices = std::move(modes);
    return hydro::run(*rhs, *st, std::move(y), s);
  }
};

}  // namespace test_hydro
