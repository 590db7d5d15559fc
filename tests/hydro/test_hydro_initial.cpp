// The thermal_modes initial state (initial.hpp): one field for every grid that resolves its
// cutoff, the equilibrium amplitudes, exact mass and momentum, clear refusals; and the
// coarse-graining of the cluster milestones (diagnostics.hpp), the same boxes on every grid.
#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>
#include <viscogas/app/run.hpp>
#include <viscogas/hydro/diagnostics.hpp>
#include <viscogas/hydro/initial.hpp>

using namespace viscogas;
namespace fs = std::filesystem;

namespace {

// The paper's box: L = 626.657 sigma = 1140.6 reduced (l0/2) units; cutoff 25 l0 = 50.
constexpr double kSide = 626.657 / (0.5 * 1.098796);
constexpr double kCutoff = 50.0;

hydro::InitialCondition modes_ic(std::uint64_t seed, double disks = 1e5) {
  hydro::InitialCondition ic;
  ic.kind = "thermal_modes";
  ic.cutoff = kCutoff;
  ic.disks = disks;
  ic.structure_factor = 0.421746;  // phi = 0.2 (test_gas.cpp)
  ic.seed = seed;
  return ic;
}

// The coefficient a_k of field f sampled at x = (i + ox) hx, y = (j + oy) hy: (1/n) sum f e^{-ik.r}.
std::complex<double> coefficient(const hydro::Grid& g, const double* f, int mx, int my, double ox,
                                 double oy) {
  std::complex<double> s = 0;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const double ph = 2.0 * std::numbers::pi *
                        (mx * (i + ox) * g.hx / g.lx + my * (j + oy) * g.hy / g.ly);
      s += f[g.index(i, j)] * std::polar(1.0, -ph);
    }
  return s / static_cast<double>(g.cells());
}

// The drawn fields of state y: nu, Theta at centres; w_x = p_x / face-mean nu on x-faces, w_y.
struct Drawn {
  std::vector<double> nu, theta, wx, wy;
};
Drawn drawn(const hydro::Grid& g, const std::vector<double>& y) {
  const hydro::StateLayout L(g);
  const hydro::Neighbours nb(g);
  Drawn d;
  for (std::size_t c = 0; c < g.cells(); ++c) {
    d.nu.push_back(y[L.nu() + c]);
    d.theta.push_back(y[L.theta() + c]);
    d.wx.push_back(y[L.px() + c] / (0.5 * (y[L.nu() + c] + y[L.nu() + nb.w[c]])));
    d.wy.push_back(y[L.py() + c] / (0.5 * (y[L.nu() + c] + y[L.nu() + nb.s[c]])));
  }
  return d;
}

}  // namespace

TEST_CASE("thermal_modes: one seed gives the same modes on 50^2, 64^2 and 100^2", "[unit]") {
  std::vector<hydro::Grid> grids = {hydro::Grid(50, 50, kSide, kSide),
                                    hydro::Grid(64, 64, kSide, kSide),
                                    hydro::Grid(100, 100, kSide, kSide)};
  std::vector<Drawn> fields;
  for (const auto& g : grids) {
    std::vector<double> y;
    hydro::set_initial_state(g, modes_ic(7), y);
    fields.push_back(drawn(g, y));
  }
  // Modes inside the cutoff (|m| <= L / cutoff = 22.8), on both sides of it, and outside it.
  const int probes[][2] = {{1, 0}, {0, 1}, {3, -5}, {-7, 2}, {22, 0}, {15, 16}, {16, 16}, {20, 20}};
  for (const auto& m : probes) {
    const bool inside = std::hypot(m[0], m[1]) <= kSide / kCutoff;
    for (int field = 0; field < 4; ++field) {
      const double ox = field == 3 ? 0.5 : (field == 2 ? 0.0 : 0.5);
      const double oy = field == 2 ? 0.5 : (field == 3 ? 0.0 : 0.5);
      std::complex<double> a[3];
      for (int q = 0; q < 3; ++q) {
        const auto& f = fields[q];
        const double* v = field == 0 ? f.nu.data()
                          : field == 1 ? f.theta.data()
                          : field == 2 ? f.wx.data()
                                       : f.wy.data();
        a[q] = coefficient(grids[q], v, m[0], m[1], ox, oy);
      }
      INFO("mode (" << m[0] << ", " << m[1] << ") field " << field << ": " << a[0] << " "
                    << a[1] << " " << a[2]);
      // Each coefficient has rms sqrt(S/N) ~ 2e-3 (w: 2.2e-3); round-off of the sums ~1e-16.
      if (inside) {
        CHECK(std::abs(a[0]) > 1e-6);
        CHECK(std::abs(a[1] - a[0]) < 1e-13);
        CHECK(std::abs(a[2] - a[0]) < 1e-13);
      } else {
        for (const auto& v : a) CHECK(std::abs(v) < 1e-13);
      }
    }
  }
}

TEST_CASE("thermal_modes: the equilibrium spectrum, exact mass and momentum", "[unit]") {
  const hydro::Grid g(50, 50, kSide, kSide);
  const hydro::StateLayout L(g);
  const double N = 1e5, S0 = 0.421746;
  const double expected[4] = {S0 / N, 1.0 / N, 0.5 / N, 0.5 / N};  // rho, theta, w_x, w_y
  double sum[4] = {0, 0, 0, 0};
  long samples = 0;
  const int seeds = 6;
  const auto range = hydro::thermal_mode_range(g.lx, g.ly, kCutoff);
  for (int seed = 1; seed <= seeds; ++seed) {
    std::vector<double> y;
    hydro::set_initial_state(g, modes_ic(static_cast<std::uint64_t>(seed)), y);
    double mass = 0, px = 0, py = 0;
    for (std::size_t c = 0; c < g.cells(); ++c) {
      mass += y[L.nu() + c];
      px += y[L.px() + c];
      py += y[L.py() + c];
    }
    CHECK(std::abs(mass / static_cast<double>(g.cells()) - 1.0) < 1e-14);
    CHECK(std::abs(px) < 1e-14 * static_cast<double>(g.cells()));
    CHECK(std::abs(py) < 1e-14 * static_cast<double>(g.cells()));
    const Drawn f = drawn(g, y);
    std::vector<double> theta_rel(f.theta);
    for (auto& t : theta_rel) t -= 1.0;  // theta0 = 1
    // One of each pair k, -k: m_y > 0, or m_y = 0 and m_x > 0.
    for (int my = 0; my <= range.my; ++my)
      for (int mx = -range.mx; mx <= range.mx; ++mx) {
        if ((my == 0 && mx <= 0) || std::hypot(mx, my) > g.lx / kCutoff) continue;
        const std::complex<double> a[4] = {coefficient(g, f.nu.data(), mx, my, 0.5, 0.5),
                                           coefficient(g, theta_rel.data(), mx, my, 0.5, 0.5),
                                           coefficient(g, f.wx.data(), mx, my, 0.0, 0.5),
                                           coefficient(g, f.wy.data(), mx, my, 0.5, 0.0)};
        for (int q = 0; q < 4; ++q) sum[q] += std::norm(a[q]);
        ++samples;
      }
  }
  CHECK(2 * samples == range.count * seeds);
  // |a_k|^2 of a complex Gaussian is exponential: its mean over M samples has a relative
  // standard error 1/sqrt(M) (M = 6 x 816 here: 1.4%); four standard errors allowed.
  const double tolerance = 4.0 / std::sqrt(static_cast<double>(samples));
  for (int q = 0; q < 4; ++q) {
    INFO("field " << q << ": mean |a|^2 " << sum[q] / samples << ", expected " << expected[q]);
    CHECK(std::abs(sum[q] / samples / expected[q] - 1.0) < tolerance);
  }
}

TEST_CASE("thermal_modes: grids that miss the cutoff and draws below zero are refused",
          "[unit]") {
  std::vector<double> y;
  const hydro::Grid coarse(40, 40, kSide, kSide);  // needs nx > 44
  try {
    hydro::set_initial_state(coarse, modes_ic(1), y);
    FAIL("no error");
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()).find("hydro.initial.cutoff") != std::string::npos);
  }
  // 30 disks in the paper's box: each mode carries 1/30 of the variance.
  try {
    hydro::set_initial_state(hydro::Grid(50, 50, kSide, kSide), modes_ic(1, 30.0), y);
    FAIL("no error");
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()).find("hydro.initial.noise_scale") != std::string::npos);
  }
}

TEST_CASE("coarse-graining: the same boxes on every grid", "[unit]") {
  // A field that both grids hold exactly: nu = 1.3 for x < L/2 and y < L/4, 0.9 elsewhere
  // (cell edges fall on L/2 and L/4 on 52 and 104 cells). Averaged over 23 x 23 boxes, whose
  // edges cut cells, the two grids give the same boxes, so the same variance.
  double var[2];
  int q = 0;
  for (int n : {52, 104}) {
    const hydro::Grid g(n, n, kSide, kSide);
    std::vector<double> nu(g.cells());
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) nu[g.index(i, j)] = (2 * i < n && 4 * j < n) ? 1.3 : 0.9;
    const hydro::CoarseGrain cg(g, 23);
    var[q++] = cg.variance(g, nu.data());
    // Without boxes: the variance over the cells, 0.4^2 x (1/8)(7/8).
    CHECK_THAT(hydro::CoarseGrain().variance(g, nu.data()),
               Catch::Matchers::WithinRel(0.16 * 7.0 / 64.0, 1e-12));
  }
  CHECK(var[0] > 0.0);
  CHECK_THAT(var[1], Catch::Matchers::WithinRel(var[0], 1e-12));
  // A uniform field has none; boxes as wide as the box, none either.
  const hydro::Grid g(50, 50, kSide, kSide);
  std::vector<double> one(g.cells(), 1.0);
  CHECK(hydro::CoarseGrain(g, 23).variance(g, one.data()) < 1e-28);
}

namespace {
// The paper's case from thermal_modes to C = 200 on an n x n grid: completes, n and T > 0.
void check_starts_and_runs(int n) {
  const fs::path out = fs::temp_directory_path() / ("viscogas-test-modes-" + std::to_string(n));
  fs::remove_all(out);
  const auto c = cases::load_case(
      "prl2004-hd", {"hydro.nx=" + std::to_string(n), "hydro.ny=" + std::to_string(n),
                     "hydro.initial.kind=\"thermal_modes\"", "hydro.end.value=200.0",
                     "output.snapshots=[]", "hydro.checkpoint_minutes=0.0"});
  app::run_case(c, {out, false, true, "test"});
  std::ifstream in(out / "summary.json");
  const auto j = nlohmann::json::parse(in);
  INFO(j["status"] << " " << j["extremes_over_run"].dump());
  CHECK(j["status"] == "completed");
  CHECK(j["extremes_over_run"]["nu_min"].get<double>() > 0.0);
  CHECK(j["extremes_over_run"]["theta_min"].get<double>() > 0.0);
  CHECK(std::abs(j["conservation"]["mass_relative_drift"].get<double>()) < 1e-10);
  fs::remove_all(out);
}
}  // namespace

TEST_CASE("thermal_modes: the paper's run starts and runs 200 collisions on 50^2 to 128^2",
          "[stability]") {
  for (int n : {50, 64, 100, 128}) check_starts_and_runs(n);  // ~6 s in all
}

// 256^2: ~1 min, 512^2: several minutes on one core.
TEST_CASE("thermal_modes: the paper's run starts and runs 200 collisions on 256^2 and 512^2",
          "[.][long]") {
  for (int n : {256, 512}) check_starts_and_runs(n);
}
