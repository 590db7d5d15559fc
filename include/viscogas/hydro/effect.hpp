#pragma once
// One term (or a physically inseparable pair of terms) of the reduced hydrodynamic equations
// (equations.hpp) is one Effect, in its own file under src/hydro/effects/, registered in
// src/hydro/effects/registry.cpp under the name used in case files (`hydro.effects`).
// The right-hand side holds only the effects a case enables. An effect declares which
// part of an IMEX split it belongs to and which shared derived fields it reads, so that
// those are computed once per evaluation and only when some enabled effect needs them.

#include <memory>
#include <string>
#include <vector>
#include <viscogas/hydro/grid.hpp>
#include <viscogas/hydro/reconstruct.hpp>
#include <viscogas/hydro/transport.hpp>

namespace viscogas::hydro {

enum class Part { kExplicit, kImplicit };

// Shared derived fields (bit flags of Effect::needs()).
enum Needs : unsigned {
  kFaceVelocity = 1u << 0,   // w_x, w_y on faces (p / face-averaged nu), div w at centres
  kTransport = 1u << 1,      // eta^, kappa^ at centres (sqrt(Theta)/g^, times corrections)
  kEos = 1u << 2,            // Z at centres
  kTemperature = 1u << 3,    // physical T and Theta^0.1 at centres
  kViscousStress = 1u << 4,  // tau^_xx at centres, tau^_xy and the shear rate at corners
};
// Always derived (cheap, used by most effects): g^ at centres.

// What an effect sees: its grid (the whole periodic grid when serial, a rank's block with
// its halo under MPI: the same code either way), the neighbour tables of that grid, and
// which of its cells are owned. add() fills every cell of the grid (those outside `owned`
// are thrown away); a maximum or sum over cells (stability()) takes the owned ones only,
// through for_owned().
struct Context {
  const Grid& grid;
  const Neighbours& nb;
  OwnedCells owned;
  const Transport& transport;
  Limiter limiter;
  double tau = 0.0;
  double t_h = 1.0;          // physical T_h(tau)
  double delta_prime_h = 0;  // delta'(T_h(tau))
};

// Calls f(k) for every owned cell k of c.grid, in index order.
template <class F>
void for_owned(const Context& c, F&& f) {
  for (int j = c.owned.j0; j < c.owned.j1; ++j)
    for (int i = c.owned.i0; i < c.owned.i1; ++i) f(c.grid.index(i, j));
}

struct Fields {  // read-only views of the state
  const double *nu, *px, *py, *theta;
};

struct Derived {
  std::vector<double> wx, wy, divw;  // kFaceVelocity
  // kTransport: `transport` = sqrt(Theta)/g^, which is eta^ = kappa^ of the paper's model
  // (prl2004; mu is built on it in every model); eta^, kappa^ of the case's transport model,
  // times its (1 + b1 delta' + b2 delta'^2) (transport.hpp), equal to `transport` for
  // prl2004 unless hydro.transport.eta_b1, _b2, kappa_b1 or _b2 is set; eta_bulk^, the bulk
  // viscosity (empty unless the model has one: enskog).
  std::vector<double> transport, eta, kappa, eta_bulk;
  std::vector<double> z;                       // kEos
  std::vector<double> g_hat;                   // always: g2(phi_h nu)/g2(phi_h) (1 with g2 held)
  std::vector<double> txx, txy, shear, tbulk;  // kViscousStress (viscous_stress.hpp)
  std::vector<double> temperature;             // kTemperature: T = T_h Theta
  std::vector<double> theta01;  // kTemperature: Theta^0.1, so delta'(T) = delta'_h Theta^0.1
};

struct Tendency {  // where effects add their contributions
  double *nu, *px, *py, *theta;
};

// What limits a forward-Euler step: dt_FE = 1 / (advective + sound (1/hx + 1/hy)
//                                              + 2 diffusivity (1/hx^2 + 1/hy^2)).
struct StabilityRates {
  double advective = 0.0;    // max over faces of |w_x|/hx + |w_y|/hy
  double sound = 0.0;        // max sound speed
  double diffusivity = 0.0;  // max diffusivity
};

class Effect {
 public:
  virtual ~Effect() = default;
  virtual std::string name() const = 0;
  virtual Part part() const = 0;
  virtual unsigned needs() const = 0;
  virtual void add(const Context& c, const Fields& f, const Derived& d, Tendency& out) const = 0;
  virtual void stability(const Context&, const Fields&, const Derived&, StabilityRates&) const {}
};

struct EffectEntry {
  std::string name;
  std::string term;  // the term it adds, as in equations.hpp
  std::unique_ptr<Effect> (*make)();
  // Whether it bounds dt_FE: its stability() reports a rate, or (cooling) it makes the
  // reference frame cool, whose rate bounds the step too. A case needs one such effect.
  bool limits_step;
};

// Every effect, in the order the right-hand side applies them.
const std::vector<EffectEntry>& effect_registry();
std::unique_ptr<Effect> make_effect(const std::string& name);

// Factories, one per file in src/hydro/effects/.
std::unique_ptr<Effect> make_advection();
std::unique_ptr<Effect> make_pressure();
std::unique_ptr<Effect> make_viscosity();
std::unique_ptr<Effect> make_viscous_heating();
std::unique_ptr<Effect> make_heat_conduction();
std::unique_ptr<Effect> make_density_heat_flux();
std::unique_ptr<Effect> make_cooling();

}  // namespace viscogas::hydro
