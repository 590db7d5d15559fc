// Hydro checkpoints: a run stopped part way, written to checkpoint.bin, read back and
// continued takes the steps of the uninterrupted run bit for bit (the one-step SSP methods
// and tvd_ms4, whose history the checkpoint keeps); the ARKODE steppers start afresh and
// agree to within their tolerance on a smooth flow. End to end through the command line:
// tests/cli/test_cli.sh.
#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <viscogas/app/run.hpp>
#include <viscogas/hydro/initial.hpp>
#include <viscogas/io/output_dir.hpp>

#include "read_dataset.hpp"

namespace fs = std::filesystem;
using namespace viscogas;

namespace {

struct Parts {
  hydro::RunResult whole, first, rest;
  hydro::RunCheckpoint checkpoint;  // as read back from the file
  bool exact = true;
};

// Runs the case three times: whole; stopped after `stop_after` steps (its checkpoint written
// to and read from a file); and continued from that checkpoint with new objects.
Parts run_in_parts(const cases::CaseDocument& c, long stop_after) {
  Parts p;
  {
    app::HydroProblem hp(c);
    std::vector<double> y;
    hydro::set_initial_state(hp.rhs->grid(), hp.initial, y);
    auto stepper = hydro::make_time_stepper(hp.stepper, y.size());
    p.whole = hydro::run(*hp.rhs, *stepper, y, hp.settings);
  }
  // One directory per method: CTest runs the two test cases below in parallel.
  const fs::path dir = fs::temp_directory_path() /
                       ("viscogas-test-hydro-resume-" + c.get_string("hydro.integrator"));
  const io::OutputDir od(dir, true);
  {
    app::HydroProblem hp(c);
    std::vector<double> y;
    hydro::set_initial_state(hp.rhs->grid(), hp.initial, y);
    auto stepper = hydro::make_time_stepper(hp.stepper, y.size());
    hydro::RunHooks hooks;
    hooks.should_stop = [&] { return stepper->steps() >= stop_after; };
    hooks.checkpoint = [&](const hydro::RunCheckpoint& k) {
      app::write_hydro_checkpoint(od, c.to_toml(), k);
    };
    p.first = hydro::run(*hp.rhs, *stepper, y, hp.settings, hooks);
  }
  p.checkpoint = app::read_hydro_checkpoint(dir, c);
  {
    app::HydroProblem hp(c);
    auto stepper = hydro::make_time_stepper(hp.stepper, p.checkpoint.y.size());
    p.exact = stepper->resumes_exactly();
    p.rest = hydro::run(*hp.rhs, *stepper, {}, hp.settings, {}, &p.checkpoint);
  }
  fs::remove_all(dir);
  return p;
}

}  // namespace

TEST_CASE("hydro run continued from its checkpoint repeats the uninterrupted run bit for bit",
          "[unit]") {
  // The paper's gas on 12 x 12 cells to 2000 collisions per particle (clusters form and
  // peak at ~660, the limiters active): 699-8364 steps (tvd_ms4 with 19 restarts of its
  // history). Stopped after 437 steps, between two recorded rows (series_every = 10), after
  // two snapshots and before the third.
  for (const char* method : {"ssp_rk3", "ssp_rk54", "tvd_ms4"}) {
    INFO(method);
    const auto c = cases::load_case(
        "prl2004-hd", {"hydro.nx=12", "hydro.ny=12", "hydro.initial.cutoff=100.0", "hydro.end.value=2000.0",
                       std::string("hydro.integrator=\"") + method + "\"",
                       "output.snapshots=[0.0, 50.0, 1500.0]", "output.modes=[1, 2]"});
    const Parts p = run_in_parts(c, 437);
    CHECK(p.exact);
    CHECK(p.first.status == "interrupted");
    CHECK(p.checkpoint.step == 437);
    CHECK(p.checkpoint.snapshots.size() == 2);
    // tvd_ms4: stopped with its six-step history full (dt, count, 6 x (u, L(u))).
    if (std::string(method) == "tvd_ms4")
      CHECK(p.checkpoint.stepper.history.size() == 2 + 12 * p.checkpoint.y.size());
    REQUIRE(p.whole.status == "completed");
    REQUIRE(p.rest.status == "completed");
    CHECK(p.rest.final_state == p.whole.final_state);  // every double, exactly
    CHECK(p.rest.steps == p.whole.steps);
    CHECK(p.rest.rhs_evaluations == p.whole.rhs_evaluations);
    CHECK(p.rest.restarts == p.whole.restarts);
    // The milestones, tracked at every step, carried across the checkpoint (NaN: never).
    const auto &ma = p.whole.milestones, &mb = p.rest.milestones;
    for (auto field : {&hydro::Milestones::hcs_1pc, &hydro::Milestones::hcs_10pc,
                       &hydro::Milestones::clusters_form, &hydro::Milestones::variance_peak,
                       &hydro::Milestones::variance_peak_at, &hydro::Milestones::clusters_dissolved,
                       &hydro::Milestones::nu_min, &hydro::Milestones::theta_min})
      CHECK((ma.*field == mb.*field || (std::isnan(ma.*field) && std::isnan(mb.*field))));
    CHECK(std::isfinite(ma.clusters_form));  // the part before the checkpoint saw it
    REQUIRE(p.rest.series.size() == p.whole.series.size());
    for (std::size_t i = 0; i < p.whole.series.size(); ++i) {
      const auto &a = p.whole.series[i], &b = p.rest.series[i];
      CHECK(a.tau == b.tau);
      CHECK(a.energy_hcs == b.energy_hcs);
      CHECK(a.density_variance == b.density_variance);
      REQUIRE(a.modes.size() == b.modes.size());
      for (std::size_t m = 0; m < a.modes.size(); ++m) {
        CHECK(a.modes[m].rho == b.modes[m].rho);
        CHECK(a.modes[m].w_par_sin == b.modes[m].w_par_sin);  // the signed parts too
      }
    }
    REQUIRE(p.rest.snapshots.size() == 3);
    for (std::size_t q = 0; q < 3; ++q) {
      CHECK(p.rest.snapshots[q].tau == p.whole.snapshots[q].tau);
      CHECK(p.rest.snapshots[q].fields.nu == p.whole.snapshots[q].fields.nu);
      CHECK(p.rest.snapshots[q].fields.wy == p.whole.snapshots[q].fields.wy);
    }
  }
}

TEST_CASE("hydro run with an ARKODE stepper continued from its checkpoint agrees to its tolerance",
          "[unit]") {
  // A smooth flow (the Fig. 4 shear mode, k = 0.08, 32 x 4 cells, to tau = 600): the ARKODE
  // integrator starts afresh at the checkpoint, so the continuation differs from the
  // uninterrupted run by the integration error only. Tolerance: 100 rtol of the mode
  // amplitude (rtol = 1e-8; global errors of an adaptive method are a few times the local
  // tolerance over ~100 steps).
  for (const char* method : {"arkode_erk", "arkode_imex"}) {
    INFO(method);
    const auto c =
        cases::load_case("shear-mode-k0.08", {"hydro.nx=32", "hydro.ny=4", "hydro.end.value=600.0",
                                              std::string("hydro.integrator=\"") + method + "\"",
                                              "hydro.rtol=1e-8", "hydro.atol=1e-12"});
    const Parts p = run_in_parts(c, 20);
    CHECK_FALSE(p.exact);
    REQUIRE(p.whole.status == "completed");
    REQUIRE(p.rest.status == "completed");
    CHECK(p.rest.steps > 20);
    const double a = p.whole.series.back().modes.at(0).w_perp;
    const double b = p.rest.series.back().modes.at(0).w_perp;
    INFO("w_perp uninterrupted " << a << ", resumed " << b);
    CHECK(a > 1e-3);  // the mode is still there to compare
    CHECK(std::abs(b - a) < 100 * 1e-8 * std::abs(a));
    CHECK(p.rest.series.back().tau == p.whole.series.back().tau);
  }
}

TEST_CASE("hydro run extended by --resume with a later end repeats the longer run's steps",
          "[unit]") {
  const fs::path a = fs::temp_directory_path() / "viscogas-test-hydro-extend-a";
  const fs::path b = fs::temp_directory_path() / "viscogas-test-hydro-extend-b";
  fs::remove_all(a);
  fs::remove_all(b);
  auto paper = [](const char* unit, const char* end, const char* snapshots) {
    return cases::load_case(
        "prl2004-hd",
        {"hydro.nx=12", "hydro.ny=12", "hydro.initial.cutoff=100.0",
         std::string("hydro.end.unit=\"") + unit + "\"",
         std::string("hydro.end.value=") + end, std::string("output.snapshots=") + snapshots});
  };
  auto summary = [](const fs::path& dir) {
    std::ifstream i(dir / "summary.json");
    return nlohmann::json::parse(i);
  };
  // An end in collisions: the run stops after the step that passes it, so the extension
  // continues with the longer run's own steps (ssp_rk3), with a snapshot added.
  app::run_case(paper("collisions", "300.0", "[0.0, 50.0]"), {a, false, true, "test"});
  REQUIRE(fs::exists(a / "checkpoint.bin"));  // a completed run leaves its last checkpoint
  const auto longer = paper("collisions", "600.0", "[0.0, 50.0, 500.0]");
  app::run_case(longer, {b, false, true, "test"});
  app::RunOptions resume{{}, false, true, "test"};
  resume.resume_dir = a;
  app::run_case(longer, resume);
  const auto ja = summary(a), jb = summary(b);
  CHECK(ja["final"] == jb["final"]);
  CHECK(ja["integrator"]["steps"] == jb["integrator"]["steps"]);
  CHECK(ja["milestones_collisions"] == jb["milestones_collisions"]);
  CHECK(ja["snapshots"].size() == 3);
  CHECK(ja["resumed"]["extended_from_end"] == 300.0);
  CHECK(ja["resumed"]["exact"] == true);
  // Refused: an earlier end; another grid.
  CHECK_THROWS_WITH(app::run_case(paper("collisions", "500.0", "[0.0, 50.0, 500.0]"), resume),
                    Catch::Contains("hydro.end.value: 500 is before the checkpoint, at C = 600.6"));
  auto other =
      cases::load_case("prl2004-hd", {"hydro.nx=16", "hydro.ny=12", "hydro.initial.cutoff=100.0",
                                      "hydro.end.value=900.0",
                                      "output.snapshots=[0.0, 50.0, 500.0]"});
  CHECK_THROWS_WITH(app::run_case(other, resume), Catch::Contains("(hydro.nx differs)"));
  // An end in tau shortens the last step to land on it: extended from there, the steps are
  // no longer the longer run's, and the run says so.
  fs::remove_all(a);
  app::run_case(paper("tau", "300.0", "[0.0]"), {a, false, true, "test"});
  app::run_case(paper("tau", "600.0", "[0.0]"), resume);
  CHECK(summary(a)["resumed"]["exact"] == false);
  CHECK(summary(a)["final"]["tau"] == 600.0);
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST_CASE("hydro snapshots by tau: at the first step at or past each, kept by an extension",
          "[unit]") {
  const fs::path a = fs::temp_directory_path() / "viscogas-test-hydro-snap-tau";
  fs::remove_all(a);
  auto paper = [](const char* end, const char* snapshots) {
    return cases::load_case(
        "prl2004-hd",
        {"hydro.nx=12", "hydro.ny=12", "hydro.initial.cutoff=100.0", "hydro.end.unit=\"tau\"",
         std::string("hydro.end.value=") + end, "output.snapshot_unit=\"tau\"",
         std::string("output.snapshots=") + snapshots, "output.series_every=1"});
  };
  auto summary = [](const fs::path& dir) {
    std::ifstream i(dir / "summary.json");
    return nlohmann::json::parse(i);
  };
  app::run_case(paper("300.0", "[0.0, 100.0, 250.0]"), {a, false, true, "test"});
  const auto tau = test::read_series(a / "results.h5", "tau");
  const auto j = summary(a);
  REQUIRE(j["snapshots"].size() == 3);
  for (std::size_t q = 0; q < 3; ++q)  // output.series_every = 1: every step is a row
    test::check_taken_at_first_row(tau, std::array{0.0, 100.0, 250.0}[q],
                                   j["snapshots"][q]["tau"].get<double>());
  // Extended to tau = 600 with one more; one before the checkpoint's tau = 300 is refused.
  app::RunOptions resume{{}, false, true, "test"};
  resume.resume_dir = a;
  CHECK_THROWS_WITH(app::run_case(paper("600.0", "[0.0, 100.0, 250.0, 280.0]"), resume),
                    Catch::Contains("tau = 280 is not after the checkpoint's tau = 300"));
  app::run_case(paper("600.0", "[0.0, 100.0, 250.0, 500.0]"), resume);
  const auto k = summary(a);
  REQUIRE(k["snapshots"].size() == 4);
  CHECK(k["snapshots"][2] == j["snapshots"][2]);
  CHECK(k["snapshots"][3]["tau"].get<double>() >= 500.0);
  fs::remove_all(a);
}
