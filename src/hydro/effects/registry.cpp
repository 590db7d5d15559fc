// The one table of hydro effects: adding an effect is one file plus one row here.
#include <stdexcept>
#include <viscogas/hydro/effect.hpp>

namespace viscogas::hydro {

const std::vector<EffectEntry>& effect_registry() {
  static const std::vector<EffectEntry> table = {
      {"advection", "-div(nu w), -div(p w), -w.grad Theta", make_advection, true},
      {"pressure", "-(1/2) grad(nu Theta Z), -Theta Z div w", make_pressure, true},
      {"viscosity", "div(eta^ tau^(w))", make_viscosity, true},
      // Bounded by viscosity, which it needs (a cross check of the schema).
      {"viscous_heating", "(2 eta^/nu) tau^ : grad w", make_viscous_heating, false},
      {"heat_conduction", "(4/nu) div(kappa^ grad Theta)", make_heat_conduction, true},
      // Grows Theta from grad nu and reports no rate: alone, a step would be unbounded.
      {"density_heat_flux", "(4 mu1 delta'_h/nu) div(Theta^1.1 kappa^ nu^-1 grad nu)",
       make_density_heat_flux, false},
      {"cooling", "-(c_zeta/2) nu g^ Theta^1.5", make_cooling, true},
  };
  return table;
}

std::unique_ptr<Effect> make_effect(const std::string& name) {
  for (const auto& e : effect_registry())
    if (e.name == name) return e.make();
  throw std::invalid_argument("unknown hydro effect: " + name);
}

}  // namespace viscogas::hydro
