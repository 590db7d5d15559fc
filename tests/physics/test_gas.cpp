// Kinetic quantities of the paper's gas against the numbers of physics.md section 1
// (derived there from the formulas of Brilliantov et al., PRL 2004, for phi = 0.2, T0 = 1).
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <viscogas/physics/gas.hpp>

using Catch::Matchers::WithinRel;
using viscogas::physics::Gas;
using viscogas::physics::PairCorrelation;

TEST_CASE("paper gas: n, g2, omega0, l0, L, P/nT", "[unit]") {
  const Gas g{.phi = 0.2, .sigma = 1.0, .mass = 1.0, .T0 = 1.0};
  // physics.md prints 6-7 significant digits: compare to 2e-6 relative.
  CHECK_THAT(g.number_density(), WithinRel(0.254648, 2e-6));
  CHECK_THAT(g.g2(), WithinRel(1.425781, 2e-6));
  CHECK_THAT(g.collision_frequency0(), WithinRel(1.287057, 2e-6));
  CHECK_THAT(g.mean_free_path(), WithinRel(1.098796, 2e-6));
  CHECK_THAT(g.box_side(1e5), WithinRel(626.657, 2e-6));
  CHECK_THAT(g.compressibility(1.0), WithinRel(1.570313, 2e-6));
  CHECK_THAT(g.thermal_speed(1.0), WithinRel(std::sqrt(2.0), 1e-15));
}

TEST_CASE("collision frequency scales as sqrt(T); EOS is linear in T", "[unit]") {
  const Gas g;
  CHECK_THAT(g.collision_frequency(4.0), WithinRel(2.0 * g.collision_frequency(1.0), 1e-14));
  CHECK_THAT(g.pressure(3.0, 0.9), WithinRel(3.0 * g.pressure(1.0, 0.9), 1e-14));
  // Dilute limit: g2 -> 1, P -> nT.
  const Gas dilute{.phi = 1e-9};
  CHECK_THAT(dilute.g2(), WithinRel(1.0, 1e-8));
  CHECK_THAT(dilute.compressibility(1.0), WithinRel(1.0, 1e-8));
}

TEST_CASE("dense Enskog transport of disks: Gass's coefficients, and the dilute limit", "[unit]") {
  // Gass, J. Chem. Phys. 54, 1898 (1971), evaluated by hand at phi = 0.2 (g2 = 1.4257812):
  // eta/eta0 = 1.30363, kappa/kappa0 = 1.50230, eta_b/eta0 = 0.290458 (gas.hpp).
  const auto e = viscogas::physics::enskog_disk_transport(0.2, PairCorrelation::kHenderson);
  CHECK_THAT(e.eta, WithinRel(1.30363, 1e-5));
  CHECK_THAT(e.kappa, WithinRel(1.50230, 1e-5));
  CHECK_THAT(e.bulk, WithinRel(0.290458, 1e-5));
  // phi -> 0: the dilute gas (eta0, kappa0, no bulk viscosity).
  const auto d = viscogas::physics::enskog_disk_transport(1e-9, PairCorrelation::kHenderson);
  CHECK_THAT(d.eta, WithinRel(1.0, 1e-8));
  CHECK_THAT(d.kappa, WithinRel(1.0, 1e-8));
  CHECK(d.bulk < 1e-17);
}

TEST_CASE("heat mode of the elastic gas: isobaric density response, c_p and D_T", "[unit]") {
  // Ideal gas (phi -> 0): n T uniform, so -(d ln n/d ln T)_P = 1, and c_p = 2 in 2D.
  const Gas dilute{.phi = 1e-9};
  CHECK_THAT(dilute.isobaric_density_response(), WithinRel(1.0, 1e-8));
  CHECK_THAT(dilute.heat_capacity_p(), WithinRel(2.0, 1e-8));
  // phi = 0.2: Z = 1.570313, phi Z' = 0.800781 from a centred difference of Z(phi) by hand;
  // 1/(1 + phi Z'/Z) = 0.662273, c_p = 1 + Z^2/(Z + phi Z') = 2.039976.
  const Gas g{.phi = 0.2};
  CHECK_THAT(g.isobaric_density_response(), WithinRel(0.662273, 1e-5));
  CHECK_THAT(g.heat_capacity_p(), WithinRel(2.039976, 1e-5));
  // D_T = kappa / (n c_p): dense Enskog's 1.50230 kappa0, kappa0 = (2/sigma) sqrt(T/(pi m)),
  // n = 4 phi/(pi sigma^2) = 0.254648: 3.26323; the dilute gas's kappa0 / (2 n) by hand.
  CHECK_THAT(g.thermal_diffusivity(), WithinRel(3.26323, 1e-5));
  CHECK_THAT(dilute.thermal_diffusivity(),
             WithinRel(2.0 / std::sqrt(std::numbers::pi) / (2.0 * dilute.number_density()), 1e-8));
  // It scales as sigma sqrt(T/m) (length^2 / time).
  const Gas hot{.phi = 0.2, .sigma = 2.0, .mass = 1.0, .T0 = 4.0};
  CHECK_THAT(hot.thermal_diffusivity(), WithinRel(2.0 * 2.0 * g.thermal_diffusivity(), 1e-12));
}

TEST_CASE("structure factor S(0) of the elastic gas and the coarse-graining boxes", "[unit]") {
  // S(0) = 1 / (d(phi Z)/d phi): 1 for the ideal gas; at phi = 0.2, Z + phi Z' = 1.570313 +
  // 0.800781 (the centred difference above), S(0) = 0.421746 (issue 37 quotes 0.42).
  CHECK_THAT((Gas{.phi = 1e-9}.structure_factor0()), WithinRel(1.0, 1e-8));
  CHECK_THAT((Gas{.phi = 0.2}.structure_factor0()), WithinRel(0.421746, 1e-5));
  // b = max(1, round(L / length)).
  CHECK(viscogas::physics::coarse_boxes_per_side(626.657, 27.47) == 23);
  CHECK(viscogas::physics::coarse_boxes_per_side(100.0, 500.0) == 1);
  CHECK(viscogas::physics::coarse_boxes_per_side(100.0, 10.0) == 10);
}

TEST_CASE("pair correlation: Torquato's form is Henderson's to freezing, continuous, diverges at 0.82",
          "[unit]") {
  using viscogas::physics::contact_value_g2;
  using viscogas::physics::contact_value_g2_derivative;
  using viscogas::physics::packing_limit;
  using PC = PairCorrelation;
  // Torquato, PRE 51, 3170 (1995), disks: freezing phi_f = 0.69, random close packing 0.82.
  for (double phi : {0.0, 0.2, 0.5, 0.69})
    CHECK(contact_value_g2(phi, PC::kTorquato) == contact_value_g2(phi, PC::kHenderson));
  const double below = contact_value_g2(0.69, PC::kTorquato);
  CHECK_THAT(contact_value_g2(0.69 + 1e-12, PC::kTorquato), WithinRel(below, 1e-10));
  CHECK_THAT(contact_value_g2(0.81, PC::kTorquato), WithinRel(below * 0.13 / 0.01, 1e-12));
  CHECK(contact_value_g2(0.82 - 1e-12, PC::kTorquato) > 1e10);
  CHECK(packing_limit(PC::kTorquato) == 0.82);
  CHECK(packing_limit(PC::kHenderson) == 1.0);
  // The derivative (the sound speed's) against central differences, on both branches.
  for (auto pc : {PC::kHenderson, PC::kTorquato})
    for (double phi : {0.2, 0.6, 0.75, 0.8}) {
      const double h = 1e-6;
      const double fd =
          (contact_value_g2(phi + h, pc) - contact_value_g2(phi - h, pc)) / (2.0 * h);
      CHECK_THAT(contact_value_g2_derivative(phi, pc), WithinRel(fd, 1e-7));
    }
  // The paper's gas: the same g2, S(0) and Enskog transport with either closure.
  const Gas h{.phi = 0.2};
  const Gas t{.phi = 0.2, .pair_correlation = PC::kTorquato};
  CHECK(h.g2() == t.g2());
  CHECK(h.structure_factor0() == t.structure_factor0());
  // A dense gas past freezing: Torquato's g2 and its compressibility are larger.
  const Gas hd{.phi = 0.75}, td{.phi = 0.75, .pair_correlation = PC::kTorquato};
  CHECK(td.g2() > 1.2 * hd.g2());  // 13.49 against 10.75
  CHECK(td.structure_factor0() < hd.structure_factor0());
}
