// Event-driven MD against kinetic theory (physics.md sections 1-3, 7; issue 4).
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <vector>
#include <viscogas/md/engine.hpp>

using namespace viscogas;
using Catch::Matchers::WithinRel;

namespace {
struct Box {
  physics::Gas gas;  // phi = 0.2 unless given, sigma = m = T0 = 1
  std::size_t n;
  double L;
  explicit Box(std::size_t n_, double phi = 0.2)
      : gas{.phi = phi}, n(n_), L(gas.box_side(static_cast<double>(n_))) {}
  md::Engine engine(const physics::CollisionModel& m, std::uint64_t seed = 1) const {
    return md::Engine(L, 1.0, 1.0, m, md::initial_disks(n, L, 1.0, 1.0, 1.0, seed));
  }
};

// The decay rate of a wave: the least-squares slope of ln a against x, each point weighted
// by a^2 (the thermal noise in a is the same at all times, so the error of ln a grows as 1/a).
class DecayFit {
 public:
  void add(double x, double a) {
    const double w = a * a, y = std::log(a);
    sw_ += w;
    sx_ += w * x;
    sy_ += w * y;
    sxx_ += w * x * x;
    sxy_ += w * x * y;
  }
  double slope() const { return (sw_ * sxy_ - sx_ * sy_) / (sw_ * sxx_ - sx_ * sx_); }

 private:
  double sw_ = 0, sx_ = 0, sy_ = 0, sxx_ = 0, sxy_ = 0;
};
// An elastic box's collision frequency omega and virial pressure P / (n T), measured over 300
// collisions per particle after 50 melting the lattice, against Enskog theory (physics.md
// section 1) to 1%; and the energy, conserved to round-off (~1e-16 per collision).
void check_elastic_rates(md::Engine& e, const Box& b) {
  e.run(50 * b.n / 2);
  const double t0 = e.physical_time(), v0 = e.stats().virial;
  const auto c0 = e.stats().collisions;
  e.run(300 * b.n / 2);
  const double dt = e.physical_time() - t0, T = e.energy_per_particle(), n = b.n / (b.L * b.L);
  const double omega = 2.0 * static_cast<double>(e.stats().collisions - c0) / b.n / dt;
  const double p = n * T + (e.stats().virial - v0) / (2.0 * b.L * b.L * dt);
  CHECK_THAT(omega, WithinRel(b.gas.collision_frequency(T), 0.01));
  CHECK_THAT(p / (n * T), WithinRel(b.gas.compressibility(1.0), 0.01));
  CHECK(std::abs(T - 1.0) < 1e-11);
}
}  // namespace

TEST_CASE("md elastic gas: collision frequency and virial pressure against Enskog theory", "[md]") {
  // phi = 0.2, N = 4000, 300 collisions per particle after 50 of melting the lattice.
  // Statistical error of both means ~ 1/sqrt(6e5 collisions) ~ 0.15%; the Henderson g2 is
  // within ~0.5% of simulations at phi = 0.2 (Henderson, Mol. Phys. 30, 971 (1975)), so
  // 1% is a fair bound for omega = 2 n sigma g2 sqrt(pi T/m) and P/nT = 1 + 2 phi g2.
  const Box b(4000);
  const physics::ElasticModel el;
  auto e = b.engine(el);
  check_elastic_rates(e, b);  // 6.9e5 collisions
}

TEST_CASE("md: momentum conserved, no overlaps, energy never increases", "[md]") {
  const Box b(2000);
  const physics::ViscoelasticModel visco(physics::ViscoelasticParams{});
  auto e = b.engine(visco, 5);
  double previous = e.energy_per_particle();
  for (int k = 0; k < 40; ++k) {
    e.run(25 * b.n / 2);  // up to 1000 collisions per particle, through several rescalings
    const double E = e.energy_per_particle();
    CHECK(E <= previous);
    previous = E;
  }
  e.synchronise();
  CHECK(e.min_separation() > 1.0 - 1e-9);  // contact at exactly sigma, overlaps only by round-off
  double px, py;
  e.total_momentum(px, py);
  // Zero initially; each collision changes it by round-off of the velocities (~1e-16 v_T).
  const double vscale = std::sqrt(e.energy_per_particle());
  CHECK(std::abs(px) < 1e-10 * b.n * vscale);
  CHECK(std::abs(py) < 1e-10 * b.n * vscale);
  CHECK(e.stats().rescalings > 3);
  // Velocities stay O(1) in the engine although T fell by orders of magnitude.
  CHECK(e.energy_per_particle() < 1e-4);
  double u2 = 0;
  for (const auto& d : e.disks()) u2 += d.ux * d.ux + d.uy * d.uy;
  CHECK(0.5 * u2 / b.n > 0.2);
  CHECK(0.5 * u2 / b.n <= 1.0);
}

TEST_CASE("md: a run to a physical time with no collision limit stops at that time", "[md]") {
  const Box b(400);
  const physics::ElasticModel elastic;
  auto e = b.engine(elastic);
  e.run(1000);  // a count to add to: the limit must not wrap around
  const double t_end = e.physical_time() + 5.0;
  CHECK(e.run(UINT64_MAX, t_end) == md::RunStop::kTime);
  CHECK(e.physical_time() == t_end);
  CHECK(e.stats().collisions > 1000 + 2 * b.n);  // ~6 collisions per particle in 5 time units
}

TEST_CASE("md: boxes 3 to 7 cells wide, where neighbourhoods wrap: conservation, no overlaps",
          "[md]") {
  // The engine finds the cells around a disk away from the box edges at fixed index
  // offsets and wraps only near the edges; in these boxes (N = 4, 6, 9, 16 at phi = 0.2:
  // 3, 4, 5 and 7 cells per side) almost every disk is near an edge.
  for (const std::size_t n : {4, 6, 9, 16}) {
    const Box b(n);
    const physics::ElasticModel el;
    auto e = b.engine(el, 3);
    e.run(500 * n, 1e4);  // 1000 collisions per disk, or at most t = 1e4 (~1e4 per disk)
    CHECK(e.collisions_per_particle() >= 1000.0);
    e.synchronise();
    CHECK(e.min_separation() > 1.0 - 1e-9);
    CHECK(std::abs(e.energy_per_particle() - 1.0) < 1e-11);  // elastic: round-off only
    double px, py;
    e.total_momentum(px, py);
    CHECK(std::abs(px) + std::abs(py) < 1e-12 * n);
  }
}

TEST_CASE("md dilute gas: wide cells; collision frequency and pressure against Enskog theory",
          "[md]") {
  // phi = 0.01: cells 5.6 sigma wide (cell_width_rule; sigma-wide ones would make a disk
  // cross ~35 cells per free path). N = 4000, 300 collisions per particle after 50; the same
  // 1% bounds as at phi = 0.2 (statistics ~0.15%; g2 = 1.0155 here).
  const Box b(4000, 0.01);
  const physics::ElasticModel el;
  auto e = b.engine(el);
  CHECK(e.cell_width() > 5.0);
  CHECK(e.cell_width() < 6.0);
  check_elastic_rates(e, b);
  // Crossings per collision: ~12 with these cells, against ~70 with sigma-wide ones.
  CHECK(static_cast<double>(e.stats().cell_crossings) / e.stats().collisions < 20.0);
  e.synchronise();
  CHECK(e.min_separation() > 1.0 - 1e-9);
}

TEST_CASE("md: the cell width changes the trajectory only by round-off, crowded cells included",
          "[md]") {
  // A dilute box (phi = 0.01, cells 5.7 sigma wide, each can hold 49 centres) with a dense
  // patch: 400 disks on a square lattice of spacing 1.1 sigma in one corner, ~25 to a cell,
  // so that most predictions there see more candidates than the stack arrays hold and take
  // the crowded path (scan_crowded_cells, predict_crowded_pair). The same run with cells
  // sigma wide (set_min_cell_width) must make the same collisions: the cells only choose
  // whom to test, and the disks' positions differ only where a crossing moved one.
  const Box b(2000, 0.01);
  auto disks = md::initial_disks(b.n, b.L, 1.0, 1.0, 1.0, 4);
  for (std::size_t k = 0; k < 400; ++k) {
    disks[k].x = 2.0 + 1.1 * static_cast<double>(k % 20);
    disks[k].y = 2.0 + 1.1 * static_cast<double>(k / 20);
  }
  for (std::size_t k = 400; k < b.n; ++k)  // the lattice's rest, squeezed out of the patch
    disks[k].x = 30.0 + disks[k].x * (b.L - 30.0) / b.L;
  const physics::ElasticModel el;
  md::Engine wide(b.L, 1.0, 1.0, el, disks), narrow(b.L, 1.0, 1.0, el, disks);
  narrow.set_min_cell_width(1.0);
  narrow.resync();
  CHECK(wide.cell_width() > 5.0);
  CHECK(narrow.cell_width() < 1.01);
  // To t = 1: ~10 collisions per disk of the patch (phi = 0.65 there at the start), short
  // enough that the round-off the crossings make (each moves its disk to the present) stays
  // far below what is compared.
  for (int k = 0; k < 10; ++k) {
    const double t = 0.1 * (k + 1);
    wide.run(UINT64_MAX, t);
    narrow.run(UINT64_MAX, t);
    REQUIRE(wide.stats().collisions == narrow.stats().collisions);
    REQUIRE(wide.stats().virial == Approx(narrow.stats().virial).epsilon(1e-10));
  }
  CHECK(wide.stats().collisions > 1000);  // nearly all of them in the patch
  CHECK(wide.stats().cell_crossings < narrow.stats().cell_crossings / 3);
  wide.synchronise();
  narrow.synchronise();
  const auto a = wide.disks(), c = narrow.disks();
  double worst = 0;
  for (std::size_t k = 0; k < b.n; ++k)
    worst = std::max({worst, std::abs(a[k].x - c[k].x), std::abs(a[k].y - c[k].y)});
  CHECK(worst < 1e-8);
  CHECK(wide.min_separation() > 1.0 - 1e-9);
  CHECK(std::abs(wide.energy_per_particle() - 1.0) < 1e-12);
}

TEST_CASE("md constant restitution: Haff's law in the homogeneous cooling state", "[md]") {
  // eps = 0.98, N = 4000: homogeneous for the first ~50 collisions per particle. Haff in
  // collisions: T/T0 = exp(-(1 - eps^2) C / 2) (physics.md s.3, a2 = 0; the Sonine
  // correction 3 a2/16 = -0.002 at eps = 0.98 is below the 1% bound).
  const Box b(4000);
  const physics::ConstantModel m(0.98);
  auto e = b.engine(m, 2);
  const auto law = m.hcs(b.gas);
  for (double c : {10.0, 25.0, 50.0}) {
    while (e.collisions_per_particle() < c) e.run(b.n / 2);
    CHECK_THAT(e.energy_per_particle(),
               WithinRel(law->temperature_ratio_at_tau(2.0 * e.collisions_per_particle()), 0.01));
  }
}

TEST_CASE("md viscoelastic: cooling per collision of kinetic theory, first and second order",
          "[md]") {
  // d ln T / dC = -(zeta/omega) with zeta/omega = zeta1 delta' + zeta2 delta'^2 (physics.md
  // s.4, derived: zeta1 = 1.2936, zeta2 = -1.8521); the paper's modified Haff law is the
  // first-order rate (4 beta delta' = 1.2913 delta'). For gamma = 0.0577 the second-order
  // term lowers the rate by 8%, and the MD follows it: within 2% of second order, while the
  // first-order law is off by more than 4% at C = 10. For gamma = 0.005 both agree (1%).
  const Box b(4000);
  auto rate_law = [&](double gamma, bool second, double c_end) {
    physics::ViscoelasticModel m({gamma, 0.173, 1.1534});
    double lnT = 0, C = 0;
    const double h = 1e-3;
    while (C < c_end) {
      const double dp = m.delta_prime(std::exp(lnT), b.gas);
      lnT -= h * (1.2936 * dp + (second ? -1.8521 * dp * dp : 0.0));
      C += h;
    }
    return std::exp(lnT);
  };
  {
    const physics::ViscoelasticModel m({0.0577, 0.173, 1.1534});
    auto e = b.engine(m, 3);
    const auto law = m.hcs(b.gas);
    e.run(10 * b.n / 2);
    const double C = e.collisions_per_particle(), T = e.energy_per_particle();
    INFO("C = " << C << ", T = " << T << ", second order " << rate_law(0.0577, true, C)
                << ", paper " << law->temperature_ratio_at_tau(2 * C));
    CHECK_THAT(T, WithinRel(rate_law(0.0577, true, C), 0.02));
    CHECK(T / law->temperature_ratio_at_tau(2 * C) > 1.04);
  }
  {
    const physics::ViscoelasticModel m({0.005, 0.173, 1.1534});
    auto e = b.engine(m, 4);
    const auto law = m.hcs(b.gas);
    e.run(40 * b.n / 2);
    const double C = e.collisions_per_particle(), T = e.energy_per_particle();
    CHECK_THAT(T, WithinRel(law->temperature_ratio_at_tau(2 * C), 0.01));  // the paper's law
    CHECK_THAT(T, WithinRel(rate_law(0.005, true, C), 0.01));
  }
}

TEST_CASE("md elastic gas: a shear wave decays at the dense Enskog viscosity, not at eta0/g2",
          "[md]") {
  // A shear wave u_y = a sin(k x) solves the Navier-Stokes equations with no advection, and
  // decays as d ln a / dt = -eta(T) k^2 / (m n). Its viscous heat raises T (by A^2/2 at
  // most), and eta grows as sqrt(T): so ln a is fitted against s = int sqrt(T/T0) dt, whose
  // slope is -eta(T0) k^2 / (m n). T is the thermal part, E - m a^2 / 4.
  // Theories at phi = 0.2 (g2 = 1.4258), in units of eta0 = (1/(2 sigma)) sqrt(m T/pi):
  //   dense Enskog (Gass, J. Chem. Phys. 54, 1898 (1971)): 1/g2 + 2 phi + (1 + 8/pi) phi^2 g2
  //     = 1.304 (transport model "enskog" of hydro);
  //   the paper's eta0/g2 = 0.701 (transport model "prl2004").
  // N = 1e4, k = 2 pi 2 / L = 0.063 / sigma (k l0 ~ 0.06), A = 0.5, fitted from C = 5 to
  // s = 1 / (nu_E k^2) (a falls ~e-fold). Over 16 seeds: eta / eta0 = 1.429, scatter 0.065
  // between seeds, so 1.096 +- 0.012 times Enskog (docs/md.md, "Viscosity from a shear
  // wave"). The mean of four seeds (statistical error 2.3%) is asserted within 20% of Enskog
  // and above 1.6 eta0/g2: the two theories differ by 1.86x.
  const Box b(10000);
  const physics::ElasticModel el;
  const double n = b.n / (b.L * b.L), k = 2.0 * std::numbers::pi * 2 / b.L, A = 0.5;
  const double g2 = b.gas.g2(), phi = 0.2, eta0 = 0.5 / std::sqrt(std::numbers::pi);
  const double enskog = 1.0 / g2 + 2 * phi + (1 + 8 / std::numbers::pi) * phi * phi * g2;
  const double s_end = 1.0 / (enskog * eta0 / n * k * k);
  double sum = 0;
  const int seeds = 4;
  for (int seed = 1; seed <= seeds; ++seed) {
    auto disks = md::initial_disks(b.n, b.L, 1.0, 1.0, 1.0, static_cast<std::uint64_t>(seed));
    md::add_velocity_wave(disks, b.L, 1.0, 1.0, md::VelocityWave::kShear, A, 2);
    md::Engine e(b.L, 1.0, 1.0, el, disks);
    DecayFit fit;
    double s = 0, t_prev = 0, root_t_prev = 1;
    e.run(5 * b.n / 2);
    while (s < s_end) {
      e.synchronise();
      double proj = 0;
      for (const auto& d : e.disks()) proj += e.velocity_scale() * d.uy * std::sin(k * d.x);
      const double a = 2.0 * proj / b.n, T = e.energy_per_particle() - 0.25 * a * a;
      const double t = e.physical_time();
      s += 0.5 * (std::sqrt(T) + root_t_prev) * (t - t_prev);  // trapezoid rule
      t_prev = t;
      root_t_prev = std::sqrt(T);
      fit.add(s, a);
      e.run(b.n);  // two collisions per particle
    }
    const double eta = -fit.slope() * n / (k * k);
    INFO("seed " << seed << ": eta / eta0 = " << eta / eta0);
    sum += eta / eta0;
  }
  const double mean = sum / seeds;
  INFO("mean eta / eta0 = " << mean << ", Enskog " << enskog << ", eta0/g2 " << 1 / g2);
  CHECK_THAT(mean, WithinRel(enskog, 0.2));
  CHECK(mean > 1.6 / g2);
}

TEST_CASE("md initial waves: the flow and temperature profiles asked for, no net momentum",
          "[md]") {
  // add_velocity_wave, add_temperature_wave and add_heat_wave on the lattice start of 10 000 disks:
  // the projections 2/N sum f(x) sin/cos(k x) give the amplitudes (to the thermal noise, ~sqrt(2/N)
  // = 0.014 of v_T), and the total momentum is zero to round-off.
  const Box b(10000);
  const double k = 2.0 * std::numbers::pi * 3 / b.L, vt = std::sqrt(2.0);
  auto base = [&] { return md::initial_disks(b.n, b.L, 1.0, 1.0, 1.0, 4); };
  auto momentum = [](const std::vector<md::Disk>& d) {
    double px = 0, py = 0;
    for (const auto& x : d) {
      px += x.ux;
      py += x.uy;
    }
    return std::abs(px) + std::abs(py);
  };
  for (const auto wave : {md::VelocityWave::kShear, md::VelocityWave::kLongitudinal}) {
    auto d = base();
    md::add_velocity_wave(d, b.L, 1.0, 1.0, wave, 0.2, 3);
    double proj = 0;
    for (const auto& x : d)
      proj += (wave == md::VelocityWave::kShear ? x.uy : x.ux) * std::sin(k * x.x);
    CHECK(std::abs(2.0 * proj / b.n / vt - 0.2) < 0.03);
    CHECK(momentum(d) < 1e-10 * b.n);
  }
  auto d = base();
  md::add_temperature_wave(d, b.L, 0.3, 3);
  double proj = 0, mean = 0;
  for (const auto& x : d) {
    const double T = 0.5 * (x.ux * x.ux + x.uy * x.uy);  // m = 1: (1/2) m v^2 per disk, 2D
    proj += T * std::cos(k * x.x);
    mean += T;
  }
  // The kinetic temperature of a disk has spread T (exponential in 2D): noise 2/sqrt(N).
  CHECK(std::abs(2.0 * proj / mean - 0.3) < 0.06);
  CHECK(std::abs(mean / b.n - 1.0) < 0.03);
  CHECK(momentum(d) < 1e-10 * b.n);
  // add_heat_wave: the columns moved to x = X + (a_n/k) sin(k X) give 2/N sum cos(k x) =
  // -2 J1(a_n) = -0.1990 for a_n = 0.2 (Jacobi-Anger; the lattice leaves no noise to speak
  // of), and the mode's flow u_x = -D_T k a_n sin(k x) (D_T chosen here to make it 0.2 v_T,
  // above the noise).
  d = base();
  md::add_heat_wave(d, b.L, 1.0, 0.3, 0.2, 0.2 * vt / (k * 0.2), 3);
  double rho = 0, flow = 0;
  for (const auto& x : d) {
    rho += std::cos(k * x.x);
    flow += x.ux * std::sin(k * x.x);
  }
  CHECK(std::abs(2.0 * rho / b.n + 0.1990) < 2e-3);
  CHECK(std::abs(2.0 * flow / b.n / vt + 0.2) < 0.03);
  CHECK(momentum(d) < 1e-10 * b.n);
}

TEST_CASE("md elastic gas: the heat mode decays at the dense Enskog heat conductivity", "[md]") {
  // A temperature wave at uniform pressure with its flow (add_heat_wave: T = T0 (1 + A cos k x),
  // n = n0 (1 - a_n cos k x), a_n = A x 0.66227, u_x = -D_T k a_n sin(k x)) is the elastic
  // gas's heat mode. Its density amplitude decays as d ln a / dt = -kappa k^2 / (n c_p),
  // c_p = 2.03998 per disk (physics::Gas::heat_capacity_p; T stays T0 in the elastic gas). The
  // start also leaves a sound wave at the same k (3% of the amplitude; 11% without the flow),
  // which the straight line below takes in (docs/md.md, "Heat conductivity from the heat mode").
  // Theories at phi = 0.2, in units of kappa0 = (2/sigma) sqrt(T/(pi m)):
  //   dense Enskog (Gass, J. Chem. Phys. 54, 1898 (1971)): 1/g2 + 3 phi + (9/4 + 4/pi) phi^2 g2
  //     = 1.5023 (hydro's "enskog");  the paper's kappa0/g2 = 0.7014 ("prl2004").
  // N = 1e4, k = 2 pi 2 / L, A = 0.3: the signed projection 2/N sum cos(k x) (a < 0: dense
  // where cold) fitted from C = 5 until it has fallen by e, weighted by a^2. Over 64 seeds
  // tools/md_transport.py's straight line (through |rho_k|) gives 1.507, scatter 0.15, and its
  // fit with the sound 1.527 +- 0.021 (1.02 x Enskog; measured 2026-12-17).
  // The mean of four (statistical error ~5%) is asserted within 25% of Enskog, and above
  // 1.6 kappa0/g2: the two theories differ by 2.14x.
  const Box b(10000);
  const physics::ElasticModel el;
  const double n = b.n / (b.L * b.L), k = 2.0 * std::numbers::pi * 2 / b.L, A = 0.3;
  const double g2 = b.gas.g2(), phi = 0.2, kappa0 = 2.0 / std::sqrt(std::numbers::pi);
  const double enskog = 1.0 / g2 + 3 * phi + (2.25 + 4 / std::numbers::pi) * phi * phi * g2;
  const double cp = b.gas.heat_capacity_p();
  double sum = 0;
  const int seeds = 4;
  for (int seed = 1; seed <= seeds; ++seed) {
    auto disks = md::initial_disks(b.n, b.L, 1.0, 1.0, 1.0, static_cast<std::uint64_t>(seed));
    md::add_heat_wave(disks, b.L, 1.0, A, A * b.gas.isobaric_density_response(),
                      b.gas.thermal_diffusivity(), 2);
    md::Engine e(b.L, 1.0, 1.0, el, disks);
    e.run(5 * b.n / 2);
    DecayFit fit;
    double first = 0;
    for (;;) {
      e.synchronise();
      double proj = 0;
      for (const auto& d : e.disks()) proj += std::cos(k * d.x);
      const double a = -2.0 * proj / b.n, t = e.physical_time();
      if (first == 0) first = a;
      if (a < first / std::numbers::e) break;
      fit.add(t, a);
      e.run(b.n / 2);  // one collision per particle
    }
    sum += -fit.slope() * n * cp / (k * k) / kappa0;
  }
  const double mean = sum / seeds;
  INFO("mean kappa / kappa0 = " << mean << ", Enskog " << enskog << ", kappa0/g2 " << 1 / g2);
  CHECK_THAT(mean, WithinRel(enskog, 0.25));
  CHECK(mean > 1.6 / g2);
}

TEST_CASE("md heat moment: G is sum x_i e_i's change for a cluster that never meets the walls",
          "[md]") {
  // 196 disks on a 14 x 14 lattice 1.3 sigma apart in the middle of a box 200 sigma wide, with
  // speeds below 0.75: the cluster expands and collides but stays far from the edges, so the
  // positions need no unwrapping and the Helfand moment of the energy, which the engine keeps
  // from the currents and the collisions' jumps, must equal sum_i x_i e_i (t) - the same at 0.
  const double L = 200.0;
  std::vector<md::Disk> disks;
  std::uint64_t r = 12345;
  auto uniform = [&r] {  // (a fixed LCG: the test's own numbers, the same on every library)
    r = r * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(r >> 11) * 0x1.0p-53 - 0.5;
  };
  for (int i = 0; i < 14; ++i)
    for (int j = 0; j < 14; ++j)
      disks.push_back({91.55 + 1.3 * i, 91.55 + 1.3 * j, uniform(), uniform(), 0.0});
  const physics::ElasticModel el;
  md::Engine e(L, 1.0, 1.0, el, disks);
  auto moment = [&](double& gx, double& gy, double& scale) {
    e.synchronise();
    gx = gy = scale = 0;
    for (const auto& d : e.disks()) {
      const double en = 0.5 * (d.ux * d.ux + d.uy * d.uy);  // S = 1: elastic, no rescaling
      gx += d.x * en;
      gy += d.y * en;
      scale += std::abs(d.x * en) + std::abs(d.y * en);
    }
  };
  double gx0, gy0, scale0;
  moment(gx0, gy0, scale0);
  e.enable_heat_moment(0.5);
  std::vector<double> samples;
  double worst = 0, xmin = L, xmax = 0;
  for (int k = 1; k <= 80; ++k) {
    e.run(UINT64_MAX, 0.5 * k);
    const auto s = e.take_heat_moment_samples();
    samples.insert(samples.end(), s.begin(), s.end());
    REQUIRE(samples.size() == 2u * (k + 1));  // G = 0 at t = 0, then one each 0.5
    double gx, gy, scale;
    moment(gx, gy, scale);
    worst = std::max(
        worst, (std::abs(samples[2 * k] - (gx - gx0)) + std::abs(samples[2 * k + 1] - (gy - gy0))) /
                   scale);
    for (const auto& d : e.disks())
      xmin = std::min({xmin, d.x, d.y}), xmax = std::max({xmax, d.x, d.y});
  }
  INFO("collisions " << e.stats().collisions << ", cluster within [" << xmin << ", " << xmax
                     << "]");
  REQUIRE(xmin > 5.0);  // never near a wall: no wrapping
  REQUIRE(xmax < L - 5.0);
  CHECK(e.stats().collisions > 300);
  CHECK(samples[0] == 0.0);
  CHECK(samples[1] == 0.0);
  CHECK(worst < 1e-12);
}

TEST_CASE("md elastic gas: Green-Kubo heat conductivity from the heat moment against Enskog",
          "[md]") {
  // N = 2000, phi = 0.2, after 50 collisions per particle of melting: G sampled every 0.05
  // over 6 000 collisions per particle. Helfand: kappa_H(tau) = <dG_x^2 + dG_y^2> / (4 A T^2 tau)
  // (engine.hpp, HeatMoment; tools/md_green_kubo.py). Two checks (docs/md.md, "Green-Kubo"):
  //  - tau -> 0: only the collisions' jumps, whose rate gives Enskog's collisional part
  //    (4/pi) phi^2 g2 kappa0 = 0.07261 kappa0 exactly under molecular chaos (Gass, J. Chem.
  //    Phys. 54, 1898 (1971); a Monte Carlo over Maxwellian collisions gave 0.07269). From the
  //    lags 1, 2, 3 (quadratic through them); asserted within 3%.
  //  - the running integral between 10 and 20 mean free times (the MSD's slope there):
  //    ~1.61 kappa0 over 64 000 collisions per particle (docs/md.md), 1.04 x Enskog with the
  //    converged Sonine factor (1.5448); asserted within 15% of that (statistical error ~4%
  //    here), and above 1.6 x the paper's kappa0/g2 (0.70).
  const Box b(2000);
  const physics::ElasticModel el;
  auto e = b.engine(el, 7);
  e.run(50 * b.n / 2);
  const double dt = 0.05;
  e.enable_heat_moment(dt);
  e.run(6000 * b.n / 2);
  const auto g = e.take_heat_moment_samples();
  const std::size_t m = g.size() / 2;
  REQUIRE(m > 80000);
  const double area = b.L * b.L, T = e.energy_per_particle(),
               kappa0 = 2.0 / std::sqrt(std::numbers::pi);
  auto msd = [&](std::size_t lag) {  // <dG_x^2 + dG_y^2> / 2 over all origins
    double s = 0;
    for (std::size_t i = 0; i + lag < m; ++i) {
      const double dx = g[2 * (i + lag)] - g[2 * i], dy = g[2 * (i + lag) + 1] - g[2 * i + 1];
      s += dx * dx + dy * dy;
    }
    return 0.5 * s / static_cast<double>(m - lag);
  };
  auto kappa_h = [&](std::size_t lag) { return msd(lag) / (2 * area * T * T * lag * dt) / kappa0; };
  const double k1 = kappa_h(1), k2 = kappa_h(2), k3 = kappa_h(3);
  const double at_zero = 3 * k1 - 3 * k2 + k3;  // the quadratic through the three, at 0
  const double g2 = b.gas.g2(), phi = 0.2;
  INFO("kappa_H at 0: " << at_zero << " (lags 1-3: " << k1 << " " << k2 << " " << k3 << ")");
  CHECK_THAT(at_zero, WithinRel(4 / std::numbers::pi * phi * phi * g2, 0.03));
  const double t_mf = 1.0 / b.gas.collision_frequency(T);
  const auto l1 = static_cast<std::size_t>(std::lround(10 * t_mf / dt));
  const auto l2 = static_cast<std::size_t>(std::lround(20 * t_mf / dt));
  const double running =
      (msd(l2) - msd(l1)) / (2 * area * T * T * static_cast<double>(l2 - l1) * dt) / kappa0;
  // Enskog with Boltzmann's converged Sonine factor (tools/md_transport.py, theory()).
  const double sonine = 1.5448;
  INFO("running integral over 10-20 mean free times: " << running << " kappa0");
  CHECK_THAT(running, WithinRel(sonine, 0.15));
  CHECK(running > 1.6 / g2);
}

TEST_CASE("md equilibrated start: melted elastically, E = T0, no momentum, no overlaps, off the lattice",
          "[md]") {
  const Box b(2000);
  const auto lattice = md::initial_disks(b.n, b.L, 1.0, 1.0, 1.0, 3);
  const auto d = md::equilibrated_disks(lattice, b.L, 1.0, 1.0, 1.0, 10.0);
  REQUIRE(d.size() == b.n);
  double px = 0, py = 0, u2 = 0, moved = 0;
  for (std::size_t k = 0; k < b.n; ++k) {
    CHECK(d[k].t == 0.0);
    px += d[k].ux;
    py += d[k].uy;
    u2 += d[k].ux * d[k].ux + d[k].uy * d[k].uy;
    double dx = std::abs(d[k].x - lattice[k].x), dy = std::abs(d[k].y - lattice[k].y);
    dx = std::min(dx, b.L - dx), dy = std::min(dy, b.L - dy);
    moved += std::sqrt(dx * dx + dy * dy) / b.n;
  }
  CHECK_THAT(0.5 * u2 / b.n, WithinRel(1.0, 1e-14));  // E = T0 exactly
  CHECK(std::abs(px) < 1e-12 * b.n);
  CHECK(std::abs(py) < 1e-12 * b.n);
  // 10 collisions per particle of mean free path l0 = 1.1 sigma: a disk has diffused away
  // from its site by several sigma (a random walk of ~10 steps of l0: ~3.5 sigma).
  CHECK(moved > 2.0);
  const physics::ElasticModel elastic;
  md::Engine e(b.L, 1.0, 1.0, elastic, d);
  CHECK(e.min_separation() > 1.0 - 1e-9);
  CHECK(e.physical_time() == 0.0);
  CHECK(e.stats().collisions == 0);
}
