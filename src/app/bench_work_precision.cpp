// `viscogas bench work-precision`: error against wall time for every hydro time stepper
// and setting (physics.md section 9, in the manner of DiffEqDevTools' WorkPrecisionSet).
//
// Problems (--problem), both with the prl2004-hd physics (all seven effects, Enskog EOS, Koren
// limiter):
// - density_mode (the default): from a density mode of amplitude 0.99 (nu from 0.01 to 1.99:
//   the dilute half is where diffusion is fastest), to tau = 50, on 32^2 and 64^2 cells
//   (--grids). Smooth and deterministic, so that errors against a reference mean something.
// - cluster: the paper's gas from its thermal_modes start (the same field on every grid) to
//   tau = 1000 (~500 collisions per particle): the clusters form (C ~ 140) and grow towards
//   their peak (C ~ 600-900). The flow is chaotic later on; to C ~ 500 the methods still
//   converge to the reference as their tolerance shrinks (the rows show it). On 50^2 by
//   default; --grids 128,256 for the fine grids where IMEX is meant to pay.
// Methods: the fixed-step ones, ssp_rk3_rkl2 at three cfl, arkode_erk, arkode_imex with heat
// conduction implicit (KLU; GMRES + PFMG) and with all three diffusive effects (KLU).
// Reference: arkode_erk at rtol 1e-11 on the same grid: what is measured is the time
// integration error only. Error: max over nu, p, Theta of the RMS difference over cells
// relative to the RMS of the reference field; "final" at tau = 50, "trajectory" the largest
// over the 10 times tau = 5, 10, ..., 50 where every method lands exactly. Time: the
// least wall time over --repeat runs (default 3; with --quick 1 run, and 32^2 only).
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <viscogas/app/bench.hpp>
#include <viscogas/app/run.hpp>
#include <viscogas/hydro/initial.hpp>

namespace viscogas::app {
namespace {

constexpr int kLandings = 10;

struct Trajectory {
  std::vector<std::vector<double>> states;  // at tau = end k / kLandings, k = 1..kLandings
  long steps = 0, evaluations = 0;
  double seconds = 0.0;
  std::string failure;
};

// arkode_imex with `implicit` (hydro.implicit) as its implicit part.
Trajectory integrate(const cases::CaseDocument& c, double end, const hydro::StepperOptions& o,
                     const std::vector<std::string>& implicit = {"heat_conduction"}) {
  HydroProblem p(c);
  if (o.method == "arkode_imex") p.rhs->set_implicit(implicit);
  std::vector<double> y;
  hydro::set_initial_state(p.rhs->grid(), p.initial, y);
  Trajectory t;
  const auto start = std::chrono::steady_clock::now();
  try {
    auto stepper = hydro::make_time_stepper(o, y.size());
    double tau = 0.0;
    for (int k = 1; k <= kLandings; ++k) {
      const double target = end * k / kLandings;
      while (tau < target * (1.0 - 1e-14)) {
        tau += stepper->step(*p.rhs, tau, y, target - tau);
        if (++t.steps > 10000000) throw std::runtime_error("step limit");
      }
      tau = target;
      t.states.push_back(y);
    }
  } catch (const std::exception& e) {
    t.failure = e.what();
  }
  t.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  t.evaluations = p.rhs->evaluations();
  return t;
}

// max over the fields nu, p (both components together), Theta of RMS(y - ref) / RMS(ref).
double field_error(const std::vector<double>& y, const std::vector<double>& ref, std::size_t n) {
  double worst = 0.0;
  const std::size_t ranges[3][2] = {{0, n}, {n, 3 * n}, {3 * n, 4 * n}};
  for (const auto& r : ranges) {
    double diff = 0.0, size = 0.0;
    for (std::size_t i = r[0]; i < r[1]; ++i) {
      diff += (y[i] - ref[i]) * (y[i] - ref[i]);
      size += ref[i] * ref[i];
    }
    worst = std::max(worst, std::sqrt(diff / std::max(size, 1e-300)));
  }
  return worst;
}

}  // namespace

int bench_work_precision(bool quick, int repeat, const std::vector<int>& grids,
                         const std::string& problem) {
  if (repeat <= 0) repeat = quick ? 1 : 3;
  const bool cluster = problem == "cluster";
  const double end = cluster ? 1000.0 : 50.0;
  // The reference: density_mode, arkode_erk at rtol 1e-11; cluster, ssp_rk54 at cfl 0.05, as
  // arkode_erk at rtol 1e-9 took 360 s there at 50^2 and would take hours on the fine grids.
  // Against that rtol 1e-9 run (50^2, 2026-12-22) ssp_rk54 is 7.6e-5 off at cfl 0.05 and
  // 3.9e-4 at 0.1 (the limiters hold its order near 2.3): the reference's error is about a
  // fifth of the ssp_rk54 cfl 0.1 row's, and rows below ~3e-4 are reference-limited.
  hydro::StepperOptions ro;
  ro.method = cluster ? "ssp_rk54" : "arkode_erk";
  ro.cfl = 0.05;
  ro.rtol = 1e-11;
  ro.atol = 1e-14;
  const std::string ref_setting = cluster ? "cfl 0.05" : "rtol 1e-11";
  fmt::print(
      "viscogas {} bench work-precision: prl2004-hd physics {} to tau = {}; reference "
      "{} {}; least wall time of {} run(s)\n",
      version(),
      cluster ? "from thermal_modes (the cluster phase)" : "from a density mode (amplitude 0.99)",
      end, ro.method, ref_setting, repeat);
  // arkode_imex: heat conduction implicit (hydro.implicit's default) with KLU and with
  // GMRES + PFMG, and once with all three diffusive effects implicit (the effects' own split).
  const std::vector<std::string> all_diffusive = {"viscosity", "heat_conduction",
                                                  "density_heat_flux"};
  struct Setting {
    std::string method;
    double cfl = 0.8, rtol = 0.0;
    std::string solver = "klu";
    std::vector<std::string> implicit = {"heat_conduction"};
  };
  std::vector<Setting> settings = {{"ssp_rk3"}, {"ssp_rk54"}, {"tvd_ms4"}};
  if (cluster) {  // the tolerances that matter there, and no three-effect split (4x slower)
    settings.push_back({"ssp_rk3", 0.4});
    settings.push_back({"ssp_rk54", 0.1});  // the reference's error: ~1/5 of this row's
    for (double cfl : {0.8, 0.2}) settings.push_back({"ssp_rk3_rkl2", cfl});
    for (double rtol : {1e-4, 1e-6}) settings.push_back({"arkode_erk", 0.0, rtol});
    for (double rtol : {1e-4, 1e-5, 1e-6}) settings.push_back({"arkode_imex", 0.0, rtol});
    for (double rtol : {1e-4, 1e-6}) settings.push_back({"arkode_imex", 0.0, rtol, "gmres_pfmg"});
  } else {
    // RKL2's step is set by sound alone: its Strang splitting error needs smaller cfl.
    for (double cfl : {0.8, 0.2, 0.05}) settings.push_back({"ssp_rk3_rkl2", cfl});
    for (double rtol : {1e-4, 1e-6, 1e-8}) settings.push_back({"arkode_erk", 0.0, rtol});
    for (double rtol : {1e-3, 1e-4, 1e-6, 1e-8}) settings.push_back({"arkode_imex", 0.0, rtol});
    for (double rtol : {1e-4, 1e-6}) settings.push_back({"arkode_imex", 0.0, rtol, "gmres_pfmg"});
    settings.push_back({"arkode_imex", 0.0, 1e-6, "klu", all_diffusive});
  }
  fmt::print("{:>6} {:>16} {:>10} {:>8} {:>9} {:>12} {:>12} {:>10}\n", "grid", "method",
             "setting", "steps", "F evals", "final err", "traj err", "wall s");
  const std::vector<int> sizes = !grids.empty() ? grids
                                 : cluster      ? std::vector<int>{50}
                                 : quick        ? std::vector<int>{32}
                                                : std::vector<int>{32, 64};
  for (int n : sizes) {
    std::vector<std::string> overrides = {fmt::format("hydro.nx={}", n),
                                          fmt::format("hydro.ny={}", n)};
    if (!cluster)
      overrides.insert(overrides.end(),
                       {"hydro.initial.kind=\"density_mode\"", "hydro.initial.amplitude=0.99",
                        "hydro.initial.mode_index=1"});
    const auto c = cases::load_case("prl2004-hd", overrides);
    const Trajectory ref = integrate(c, end, ro);
    fmt::print("{:>6} {:>16} {:>10} {:>8} {:>9} {:>12} {:>12} {:>10.3f}\n", fmt::format("{}^2", n),
               "reference", ref_setting, ref.steps, ref.evaluations, "", "", ref.seconds);
    if (!ref.failure.empty()) {
      fmt::print("{:>6} reference failed: {}\n", fmt::format("{}^2", n), ref.failure);
      continue;
    }
    const std::size_t cells = static_cast<std::size_t>(n) * n;
    for (const auto& s : settings) {
      hydro::StepperOptions o;
      o.method = s.method;
      o.cfl = s.cfl;
      o.implicit_solver = s.solver;
      if (s.rtol > 0) {
        o.rtol = s.rtol;
        o.atol = s.rtol * 1e-3;
      }
      Trajectory best;
      for (int r = 0; r < repeat; ++r) {
        Trajectory t = integrate(c, end, o, s.implicit);
        if (r == 0 || t.seconds < best.seconds) best = std::move(t);
      }
      const std::string setting =
          s.rtol > 0 ? fmt::format("rtol {:.0e}", s.rtol) : fmt::format("cfl {}", s.cfl);
      // arkode_imex: heat conduction implicit, KLU; the variants named apart (one curve each
      // in tools/plot_work_precision.py).
      const std::string method = s.method != "arkode_imex" ? s.method
                                 : s.implicit == all_diffusive ? "imex_3_implicit"
                                 : s.solver == "gmres_pfmg"    ? "imex_gmres_pfmg"
                                                               : "arkode_imex";
      if (!best.failure.empty()) {
        fmt::print("{:>6} {:>16} {:>10} failed: {}\n", fmt::format("{}^2", n), method, setting,
                   best.failure);
        continue;
      }
      double traj = 0.0;
      for (int k = 0; k < kLandings; ++k)
        traj = std::max(traj, field_error(best.states[k], ref.states[k], cells));
      const double final_err = field_error(best.states.back(), ref.states.back(), cells);
      fmt::print("{:>6} {:>16} {:>10} {:>8} {:>9} {:>12.2e} {:>12.2e} {:>10.3f}\n",
                 fmt::format("{}^2", n), method, setting, best.steps, best.evaluations, final_err,
                 traj, best.seconds);
      std::fflush(stdout);  // a row as soon as it is measured
    }
  }
  fmt::print(
      "(F evals: every evaluation of the right-hand side or of one part of it, including the "
      "Jacobian's finite differences; errors are of the time integration only; arkode_imex: "
      "heat conduction implicit, KLU; imex_gmres_pfmg: the same by GMRES + PFMG; "
      "imex_3_implicit: viscosity, heat conduction and density_heat_flux implicit, KLU)\n");
  return 0;
}

}  // namespace viscogas::app
