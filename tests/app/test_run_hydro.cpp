// End to end: the paper's hydro run (prl2004-hd, 50x50 cells to 70 000 collisions per
// particle) stays numerically sound, and clusters form and dissolve (issue 3), with ssp_rk3
// and with ssp_rk54: 60-90 s each. And the same case with the IMEX stepper, briefly. The full
// run with the other steppers is here too, hidden from the default run ("[long]").
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>
#include <viscogas/app/run.hpp>

namespace fs = std::filesystem;
using namespace viscogas;

namespace {

// The full paper run with one stepper: sound, and the clusters' story of the paper.
// `more`: further overrides (the ARKODE steppers' tolerances).
void check_paper_run(const std::string& method, std::vector<std::string> more = {}) {
  const fs::path out = fs::temp_directory_path() / ("viscogas-test-prl2004-hd-" + method);
  fs::remove_all(out);
  more.push_back("hydro.integrator=\"" + method + "\"");
  const auto c = cases::load_case("prl2004-hd", more);
  app::run_case(c, {out, false, true, "test"});
  for (const auto& f : {"summary.json", "results.h5", "fields.xdmf", "case.toml"})
    CHECK(fs::exists(out / f));
  std::ifstream in(out / "summary.json");
  const auto j = nlohmann::json::parse(in);
  CHECK(j["status"] == "completed");  // the run stops with "failed: ..." on NaN or n, T <= 0
  CHECK(j["final"]["collisions"].get<double>() >= 70000.0);
  CHECK(j["extremes_over_run"]["nu_min"].get<double>() > 0.0);
  CHECK(j["extremes_over_run"]["theta_min"].get<double>() > 0.0);
  CHECK(std::abs(j["conservation"]["mass_relative_drift"].get<double>()) < 1e-10);
  const auto& m = j["milestones_collisions"];
  INFO(m.dump(2));
  // Clusters form: the density variance grows from its thermal value 1/N_c = 0.025 past 10x.
  CHECK(m["clusters_form"].is_number());
  CHECK(m["density_variance_peak_value"].get<double>() > 0.25);
  // ... and dissolve before the end: it stays below 10% of its peak.
  CHECK(m["clusters_dissolved"].is_number());
  CHECK(m["clusters_dissolved"].get<double>() < 70000.0);
  CHECK(m["clusters_dissolved"].get<double>() > m["density_variance_peak"].get<double>());
  // The energy leaves the modified Haff law once the HCS ends.
  CHECK(m["hcs_energy_deviates_10pc"].is_number());
  CHECK(m["hcs_energy_deviates_10pc"].get<double>() < m["density_variance_peak"].get<double>());
  fs::remove_all(out);
}

}  // namespace

TEST_CASE("prl2004-hd: no NaN, n and T positive, clusters form and dissolve, E leaves the Haff law",
          "[stability]") {
  check_paper_run("ssp_rk3");  // the case's own stepper
}

TEST_CASE("prl2004-hd with ssp_rk54: the same, at 1.2 dt_FE per step", "[stability]") {
  // ssp_rk54 steps 1.5x further than ssp_rk3 relative to the forward-Euler bound, so it
  // fails first where the bound is wrong: with the cells' own diffusivities in place of the
  // stencils' it blew up at ~750 collisions per particle (docs/hydro.md). A separate test
  // case, so that CTest runs it beside the ssp_rk3 one.
  check_paper_run("ssp_rk54");
}

// The other steppers on the full paper run take 4-10 min each, too long for the default
// suite: hidden ([.]), so neither CTest nor a bare run of the test binary runs them. Run
// them with `build/tests/viscogas_tests "[long]"` (docs/architecture.md, "Tests").
TEST_CASE("prl2004-hd with tvd_ms4: the same, with the four-step SSP multistep method",
          "[.][long]") {
  check_paper_run("tvd_ms4");
}

TEST_CASE("prl2004-hd with arkode_imex: the same, with hydro.implicit's default", "[.][long]") {
  // With all three diffusive effects implicit: at rtol 1e-3 it failed from thermal_modes at
  // C = 594 (ARK_UNREC_RHSFUNC_ERR: a stage with a non-positive state); at 1e-4 it completed,
  // in 635 s (docs/hydro.md). The default is now heat conduction alone.
  check_paper_run("arkode_imex", {"hydro.rtol=1e-4", "hydro.atol=1e-6"});
}

TEST_CASE("prl2004-hd with arkode_erk: the same, with ARKODE's adaptive explicit steps",
          "[.][long]") {
  check_paper_run("arkode_erk", {"hydro.rtol=1e-3", "hydro.atol=1e-5"});
}

TEST_CASE("hydro milestones follow every step, whatever output.series_every", "[unit]") {
  // The paper's gas on 16 x 16 cells to 1500 collisions per particle (clusters form, peak,
  // and E leaves the Haff law): the summary's milestones and extremes are tracked at every
  // step, so recording every step or every 50th gives the same numbers, to the last digit.
  nlohmann::json milestones[2], extremes[2];
  int q = 0;
  for (const char* every : {"1", "50"}) {
    const fs::path out = fs::temp_directory_path() / (std::string("viscogas-test-every-") + every);
    fs::remove_all(out);
    const auto c = cases::load_case(
        "prl2004-hd", {"hydro.nx=16", "hydro.ny=16", "hydro.initial.cutoff=100.0", "hydro.end.value=1500.0",
                       std::string("output.series_every=") + every, "output.snapshots=[]"});
    app::run_case(c, {out, false, true, "test"});
    std::ifstream in(out / "summary.json");
    const auto j = nlohmann::json::parse(in);
    milestones[q] = j["milestones_collisions"];
    extremes[q++] = j["extremes_over_run"];
    fs::remove_all(out);
  }
  INFO(milestones[0].dump(2) << "\n" << milestones[1].dump(2));
  CHECK(milestones[0]["clusters_form"].is_number());
  CHECK(milestones[0]["hcs_energy_deviates_10pc"].is_number());
  CHECK(milestones[0] == milestones[1]);
  CHECK(extremes[0] == extremes[1]);
}

TEST_CASE("prl2004-hd with arkode_imex: runs end to end and reports its Newton and KLU work",
          "[stability]") {
  // The paper's case with the IMEX stepper, to 200 collisions per particle (clusters are
  // forming). The file's hydro.cfl is set aside (a note), as the override makes it moot, and
  // the file's snapshots after C = 200 are announced as not taken (a second note).
  const fs::path out = fs::temp_directory_path() / "viscogas-test-prl2004-hd-imex";
  fs::remove_all(out);
  const auto c =
      cases::load_case("prl2004-hd", {"hydro.integrator=\"arkode_imex\"", "hydro.end.value=200.0",
                                      "hydro.rtol=1e-3", "hydro.atol=1e-5"});
  REQUIRE(c.notes().size() == 2);
  CHECK(c.notes()[0].find("hydro.cfl set aside") != std::string::npos);
  CHECK(c.notes()[1].find("output.snapshots: C = ") != std::string::npos);
  CHECK_FALSE(c.has("hydro.cfl"));
  app::run_case(c, {out, false, true, "test"});
  std::ifstream in(out / "summary.json");
  const auto j = nlohmann::json::parse(in);
  INFO(j["integrator"].dump(2));
  CHECK(j["status"] == "completed");
  CHECK(j["final"]["collisions"].get<double>() >= 200.0);
  CHECK(j["extremes_over_run"]["nu_min"].get<double>() > 0.0);
  CHECK(j["extremes_over_run"]["theta_min"].get<double>() > 0.0);
  CHECK(std::abs(j["conservation"]["mass_relative_drift"].get<double>()) < 1e-12);
  const auto& i = j["integrator"];
  CHECK(i["method"] == "arkode_imex");
  CHECK(i["newton_iterations"].get<long>() >= i["steps"].get<long>());
  CHECK(i["jacobian_evaluations"].get<long>() > 0);
  CHECK(i["jacobian_colours"].get<long>() > 0);
  CHECK(i["lu_nonzeros"].get<long>() >= i["jacobian_nonzeros"].get<long>());
  fs::remove_all(out);
}

TEST_CASE("arkode_imex: GMRES + PFMG and KLU follow one trajectory over 500 collisions of prl2004-hd",
          "[stability]") {
  // The clustering run from thermal_modes to tau = 1000 (C ~ 597; clusters form near
  // C = 143), both ending at that tau exactly: the two Newton solvers differ by the Newton
  // and Krylov tolerances only (rtol 1e-6), so the milestones and the final state agree to
  // within the integration error itself (3.3e-4 at rtol 1e-6 on this problem, bench
  // work-precision --problem cluster; measured here: E/E_HCS 17.6795 and 17.6789, 3.4e-5
  // apart; clusters at C = 143.35 and 143.38). ~40 s.
  nlohmann::json j[2];
  int m = 0;
  for (const std::string solver : {"klu", "gmres_pfmg"}) {
    const fs::path out = fs::temp_directory_path() / ("viscogas-test-imex-solver-" + solver);
    fs::remove_all(out);
    const auto c = cases::load_case(
        "prl2004-hd", {"hydro.integrator=\"arkode_imex\"", "hydro.implicit_solver=\"" + solver + "\"",
                       "hydro.end.unit=\"tau\"", "hydro.end.value=1000.0", "output.snapshots=[]"});
    app::run_case(c, {out, false, true, "test"});
    std::ifstream in(out / "summary.json");
    j[m++] = nlohmann::json::parse(in);
    fs::remove_all(out);
  }
  for (const auto& r : j) {
    REQUIRE(r["status"] == "completed");
    CHECK(std::abs(r["conservation"]["mass_relative_drift"].get<double>()) < 1e-12);
  }
  const double e0 = j[0]["final"]["E_over_E_HCS"], e1 = j[1]["final"]["E_over_E_HCS"];
  const double c0 = j[0]["milestones_collisions"]["clusters_form"];
  const double c1 = j[1]["milestones_collisions"]["clusters_form"];
  INFO("E/E_HCS " << e0 << " and " << e1 << "; clusters form at C = " << c0 << " and " << c1);
  CHECK(std::abs(e1 - e0) < 2e-4 * e0);
  CHECK(std::abs(c1 - c0) < 1.0);
  CHECK(j[1]["final"]["collisions"].get<double>() > 500.0);
  CHECK(j[1]["integrator"]["linear_iterations"].get<long>() <=
        2 * j[1]["integrator"]["newton_iterations"].get<long>());
}
