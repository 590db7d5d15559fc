// md runs end to end: outputs, and a run resumed from a checkpoint repeats the
// uninterrupted one bit for bit (issue 4).
#include <hdf5.h>

#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <viscogas/app/progress.hpp>
#include <viscogas/app/run.hpp>

#include "read_dataset.hpp"

namespace fs = std::filesystem;
using namespace viscogas;

namespace {
using test::read_dataset;
using test::read_series;
// The time series of the runs in directories a and b are the same, every double.
void check_same_series(const fs::path& a, const fs::path& b) {
  for (const char* name : {"E", "collisions", "time", "pressure", "kurtosis"}) {
    INFO(name);
    const auto x = read_series(a / "results.h5", name), y = read_series(b / "results.h5", name);
    REQUIRE(x.size() == y.size());
    for (std::size_t i = 0; i < x.size(); ++i)
      CHECK((x[i] == y[i] || (std::isnan(x[i]) && std::isnan(y[i]))));
  }
}
// Runs case c into a, then the same run again in b rewound to its last checkpoint (a copy of
// a without its outputs) and resumed from there.
void run_and_resume(const cases::CaseDocument& c, const fs::path& a, const fs::path& b) {
  app::run_case(c, {a, false, true, "test"});
  fs::copy(a, b);
  fs::remove(b / "results.h5");
  fs::remove(b / "summary.json");
  app::RunOptions resume{{}, false, true, "test"};
  resume.resume_dir = b;
  app::run_case(c, resume);
}
}  // namespace

TEST_CASE("md run resumed from a checkpoint reproduces the uninterrupted run exactly", "[md]") {
  const fs::path a = fs::temp_directory_path() / "viscogas-test-md-a";
  const fs::path b = fs::temp_directory_path() / "viscogas-test-md-b";
  fs::remove_all(a);
  fs::remove_all(b);
  const std::vector<std::string> set = {"gas.N=1000", "md.end.value=300.0",
                                        "md.checkpoint_interval=200.0",
                                        "output.snapshots=[0.0, 250.0]"};
  const auto c = cases::load_case("md-quick", set);
  run_and_resume(c, a, b);  // b resumed from its checkpoint at C = 200
  check_same_series(a, b);
  std::ifstream ia(a / "summary.json"), ib(b / "summary.json");
  const auto ja = nlohmann::json::parse(ia), jb = nlohmann::json::parse(ib);
  CHECK(ja["final"] == jb["final"]);
  CHECK(ja["status"] == "completed");
  // The resumed run's wall time counts a's up to the checkpoint too.
  CHECK(ja["wall_time_s"] == ja["wall_time_this_session_s"]);
  CHECK(jb["wall_time_s"].get<double>() > jb["wall_time_this_session_s"].get<double>());
  // Resuming a completed run does nothing: no file is rewritten.
  const auto written = fs::last_write_time(a / "summary.json");
  app::RunOptions resume_a{{}, false, true, "test"};
  resume_a.resume_dir = a;
  CHECK(app::run_case(c, resume_a) == a);
  CHECK(fs::last_write_time(a / "summary.json") == written);
  // A different case (other than a later end: see the next test) cannot resume this
  // checkpoint.
  const auto other = cases::load_case(
      "md-quick", {"gas.N=1000", "seed=2", "md.end.value=300.0", "md.checkpoint_interval=200.0",
                   "output.snapshots=[0.0, 250.0]"});
  app::RunOptions resume_b{{}, false, true, "test"};
  resume_b.resume_dir = b;
  CHECK_THROWS_WITH(app::run_case(other, resume_b), Catch::Contains("(seed differs)"));
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST_CASE("md heat moment: one sample per interval from t = 0, resumed runs repeat it exactly",
          "[md]") {
  const fs::path a = fs::temp_directory_path() / "viscogas-test-md-heat-a";
  const fs::path b = fs::temp_directory_path() / "viscogas-test-md-heat-b";
  fs::remove_all(a);
  fs::remove_all(b);
  const std::vector<std::string> set = {"gas.N=1000", "md.end.value=100.0",
                                        "md.checkpoint_interval=40.0", "md.series_interval=5.0",
                                        "output.heat_moment_interval=0.5"};
  const auto c = cases::load_case("md-elastic", set);
  run_and_resume(c, a, b);  // b resumed from its checkpoint at C = 80
  const auto ga = read_dataset(a / "results.h5", "/heat_moment/G");
  const auto gb = read_dataset(b / "results.h5", "/heat_moment/G");
  const auto t = read_series(a / "results.h5", "time");
  // Samples at 0, 0.5, ... up to the end (x and y of each).
  REQUIRE(ga.size() == 2 * (static_cast<std::size_t>(std::floor(t.back() / 0.5)) + 1));
  CHECK(ga[0] == 0.0);
  CHECK(ga[1] == 0.0);
  REQUIRE(ga.size() == gb.size());
  std::size_t same = 0;
  for (std::size_t i = 0; i < ga.size(); ++i) same += ga[i] == gb[i];
  CHECK(same == ga.size());
  std::ifstream ia(a / "summary.json");
  CHECK(nlohmann::json::parse(ia)["heat_moment"]["samples"] == ga.size() / 2);
  // Not asked for: not computed, no group.
  fs::remove_all(a);
  app::run_case(cases::load_case("md-elastic", {"gas.N=1000", "md.end.value=10.0"}),
                {a, false, true, "test"});
  const hid_t f = H5Fopen((a / "results.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  CHECK(H5Lexists(f, "/heat_moment", H5P_DEFAULT) == 0);
  H5Fclose(f);
  // Only for collisions that conserve energy.
  CHECK_THROWS_WITH(cases::load_case("md-constant-eps", {"output.heat_moment_interval=0.5"}),
                    Catch::Contains("collision.model = \"elastic\""));
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST_CASE("md run extended by --resume with a later end repeats the longer run exactly", "[md]") {
  const fs::path a = fs::temp_directory_path() / "viscogas-test-md-extend-a";
  const fs::path b = fs::temp_directory_path() / "viscogas-test-md-extend-b";
  fs::remove_all(a);
  fs::remove_all(b);
  auto md_quick = [](const char* end, const char* snapshots) {
    return cases::load_case("md-quick", {"gas.N=1000", std::string("md.end.value=") + end,
                                         std::string("output.snapshots=") + snapshots});
  };
  // a: to C = 300 (a multiple of md-quick's series interval, 2), then extended to 500 with a
  // snapshot added; b: straight to 500. A completed run leaves its last checkpoint.
  app::run_case(md_quick("300.0", "[0.0, 250.0]"), {a, false, true, "test"});
  REQUIRE(fs::exists(a / "checkpoint.bin"));
  const auto longer = md_quick("500.0", "[0.0, 250.0, 400.0]");
  app::run_case(longer, {b, false, true, "test"});
  app::RunOptions resume{{}, false, true, "test"};
  resume.resume_dir = a;
  app::run_case(longer, resume);
  check_same_series(a, b);
  CHECK(read_dataset(a / "results.h5", "/snapshots/002/x") ==
        read_dataset(b / "results.h5", "/snapshots/002/x"));
  auto summary = [](const fs::path& dir) {
    std::ifstream i(dir / "summary.json");
    return nlohmann::json::parse(i);
  };
  const auto ja = summary(a);
  CHECK(ja["final"] == summary(b)["final"]);
  CHECK(ja["resumed"]["extended_from_end"] == 300.0);
  CHECK(ja["resumed"]["at_collisions"] == 300.0);
  CHECK(ja["resumed"]["exact"] == true);
  // The extended run's case replaces the old one: resuming it again does nothing.
  std::ifstream case_file(a / "case.toml");
  CHECK(std::string(std::istreambuf_iterator<char>(case_file), {}) == longer.to_toml());
  const auto written = fs::last_write_time(a / "summary.json");
  app::run_case(longer, resume);
  CHECK(fs::last_write_time(a / "summary.json") == written);

  // Only the checkpoint schedule changed, at the end already: nothing more to run, and the
  // run (its trajectory that of the case's) is exact.
  app::run_case(cases::load_case("md-quick", {"gas.N=1000", "md.end.value=500.0",
                                              "output.snapshots=[0.0, 250.0, 400.0]",
                                              "md.checkpoint_interval=50.0"}),
                resume);
  CHECK(summary(a)["resumed"]["exact"] == true);
  CHECK(summary(a)["final"] == summary(b)["final"]);
  // What can no longer be done is refused, naming the key: an earlier end, a snapshot taken
  // left out, a new one before the checkpoint (at C = 500).
  CHECK_THROWS_WITH(app::run_case(md_quick("450.0", "[0.0, 250.0, 400.0]"), resume),
                    Catch::Contains("md.end.value: 450 is before the checkpoint, at C = 500"));
  CHECK_THROWS_WITH(app::run_case(md_quick("600.0", "[0.0, 400.0]"), resume),
                    Catch::Contains("the list must begin with them"));
  CHECK_THROWS_WITH(app::run_case(md_quick("600.0", "[0.0, 250.0, 400.0, 480.0]"), resume),
                    Catch::Contains("C = 480 is not after the checkpoint's C = 500"));
  // An end inside a series interval (501) cuts it short; extended from there, the run
  // resynchronises elsewhere than the uninterrupted one, and says so.
  app::run_case(md_quick("501.0", "[0.0, 250.0, 400.0]"), resume);
  CHECK(summary(a)["resumed"]["exact"] == true);  // from 500, a multiple of 2
  app::run_case(md_quick("600.0", "[0.0, 250.0, 400.0]"), resume);
  CHECK(summary(a)["resumed"]["at_collisions"] == 501.0);
  CHECK(summary(a)["resumed"]["exact"] == false);
  CHECK(summary(a)["final"]["collisions_per_particle"] == 600.0);
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST_CASE("md run ending by physical time stops at that time exactly", "[md]") {
  const fs::path a = fs::temp_directory_path() / "viscogas-test-md-time";
  fs::remove_all(a);
  // t = 3 (units of sigma sqrt(m/T0)) is ~ 5 collisions per particle at phi = 0.2: the end
  // falls between two series rows and between two events.
  const auto c = cases::load_case("md-quick", {"gas.N=1000", "md.end.unit=\"time\"",
                                               "md.end.value=3.0", "output.snapshots=[0.0]"});
  app::run_case(c, {a, false, true, "test"});
  const auto t = read_series(a / "results.h5", "time");
  REQUIRE(t.size() >= 2);
  CHECK_THAT(t.back(), Catch::Matchers::WithinRel(3.0, 1e-12));
  CHECK(t[t.size() - 2] < 3.0);
  std::ifstream ia(a / "summary.json");
  CHECK(nlohmann::json::parse(ia)["status"] == "completed");
  fs::remove_all(a);
}

TEST_CASE("md snapshots by physical time: each at the first series row at or past it", "[md]") {
  const fs::path a = fs::temp_directory_path() / "viscogas-test-md-snap-time";
  fs::remove_all(a);
  const auto c = cases::load_case(
      "md-quick", {"gas.N=1000", "md.end.unit=\"time\"", "md.end.value=3.0",
                   "output.snapshot_unit=\"time\"", "output.snapshots=[0.0, 1.5, 2.5, 4.0]"});
  app::run_case(c, {a, false, true, "test"});
  const auto t = read_series(a / "results.h5", "time");
  std::ifstream ia(a / "summary.json");
  const auto j = nlohmann::json::parse(ia);
  REQUIRE(j["snapshots"].size() == 3);
  CHECK(j["snapshots_not_reached"] == nlohmann::json::array({4.0}));
  for (std::size_t q = 0; q < 3; ++q)
    test::check_taken_at_first_row(t, std::array{0.0, 1.5, 2.5}[q],
                                   j["snapshots"][q]["time"].get<double>());
  fs::remove_all(a);
}

TEST_CASE("md coarse-grained fields: density averages to 1, flow plus thermal energy is E",
          "[md]") {
  const fs::path a = fs::temp_directory_path() / "viscogas-test-md-fields";
  fs::remove_all(a);
  const auto c =
      cases::load_case("md-quick", {"gas.N=2000", "md.end.value=40.0", "output.fields_grid=[5, 4]",
                                    "output.snapshots=[0.0, 40.0]"});
  app::run_case(c, {a, false, true, "test"});
  const auto nu = read_dataset(a / "results.h5", "/snapshots/001/nu");
  const auto T = read_dataset(a / "results.h5", "/snapshots/001/T");
  REQUIRE(nu.size() == 20);
  double mean = 0, thermal = 0;
  for (std::size_t q = 0; q < nu.size(); ++q) {
    mean += nu[q] / nu.size();
    thermal += nu[q] * T[q] / nu.size();  // N_c T_c / N with N_c = nu N / cells
  }
  CHECK(std::abs(mean - 1.0) < 1e-12);
  const auto E = read_series(a / "results.h5", "E"),
             flow = read_series(a / "results.h5", "flow_energy");
  CHECK(flow.back() >= 0.0);
  CHECK(std::abs(thermal + flow.back() - E.back()) < 1e-12 * E.back());
  // 100 disks per cell: the flow part of thermal noise is ~1/100 of E in an uncorrelated gas.
  CHECK(flow.front() / E.front() < 0.05);
  fs::remove_all(a);
}

TEST_CASE("progress reports: the time left of a resumed run counts only its own progress",
          "[unit]") {
  // A run resumed at half way that reached 60% 10 s later has 40 s left (0.4 at 0.01/s);
  // counted from 0 it would seem to have made 0.6 in 10 s and to have 6.7 s left.
  app::Progress resumed(true);
  resumed.start_at(0.5);
  CHECK(resumed.time_left(0.6, 10.0) == Approx(40.0));
  app::Progress fresh(true);
  CHECK(fresh.time_left(0.1, 10.0) == Approx(90.0));
  // A later report takes the power g ~ t^p between half its time and now: 0.1 at 10 s and
  // 0.2 at 30 s give p = ln 2 / ln 3, and the end at 30 s x 0.2^(-1/p).
  const double p = std::log(2.0) / std::log(3.0);
  CHECK(fresh.time_left(0.2, 20.0) == Approx(30.0 * (std::pow(0.2, -1.0 / p) - 1.0)));
  // Progress at a constant rate (p = 1): the plain rate's time left at every report.
  app::Progress steady(true);
  for (int k = 1; k <= 9; ++k) CHECK(steady.time_left(0.1 * k, 5.0) == Approx(5.0 * (10 - k)));
  CHECK(app::duration_text(40.0) == "40s");
  CHECK(app::duration_text(187.0) == "3m07s");
  CHECK(app::duration_text(8100.0) == "2h15m");
}

TEST_CASE("progress reports: on a recorded trace of prl2004-hd the predicted end converges",
          "[unit]") {
  // tests/data/progress/prl2004-hd.tsv: wall seconds and fraction done, one report a second,
  // of the 51 s run (its progress in collisions speeds up ~t^2 as the gas cools).
  std::ifstream in(fs::path(VISCOGAS_SOURCE_DIR) / "tests/data/progress/prl2004-hd.tsv");
  std::vector<std::pair<double, double>> trace;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream row(line);
    double t, f;
    row >> t >> f;
    trace.emplace_back(t, f);
  }
  REQUIRE(trace.size() > 40);
  const double end = trace.back().first;
  app::Progress progress(true);
  double previous = 0.0, worst_after_25 = 0.0, worst_after_35 = 0.0;
  for (std::size_t k = 0; k + 1 < trace.size(); ++k) {
    const auto [t, f] = trace[k];
    const double error = std::abs(t + progress.time_left(f, t - previous) - end) / end;
    previous = t;
    if (t > 0.25 * end) worst_after_25 = std::max(worst_after_25, error);
    if (t > 0.35 * end) worst_after_35 = std::max(worst_after_35, error);
  }
  // The rate-based estimate it replaces was 100% off at a third of the run, 41% at 43%.
  // Before a quarter the run's early, slower phase misleads any estimate (1 300 s at 12%).
  CHECK(worst_after_25 < 0.25);
  CHECK(worst_after_35 < 0.10);
}

TEST_CASE("md TC model: collapse prevented, resumed runs repeat it exactly; without it, detected",
          "[md]") {
  const fs::path a = fs::temp_directory_path() / "viscogas-test-md-tc-a";
  const fs::path b = fs::temp_directory_path() / "viscogas-test-md-tc-b";
  fs::remove_all(a);
  fs::remove_all(b);
  // eps = 0.1 collapses within ~2 collisions per particle (docs/md.md, "Inelastic collapse").
  const std::vector<std::string> base = {"gas.N=1000", "collision.model=\"constant\"",
                                         "collision.eps=0.1", "md.end.value=60.0",
                                         "md.checkpoint_interval=30.0", "output.snapshots=[]"};
  auto with = base;
  with.push_back("md.tc=1e-3");
  const auto c = cases::load_case("md-quick", with);
  run_and_resume(c, a, b);  // b resumed at C = 30: last collision times from the checkpoint
  check_same_series(a, b);
  std::ifstream ia(a / "summary.json"), ib(b / "summary.json");
  const auto ja = nlohmann::json::parse(ia), jb = nlohmann::json::parse(ib);
  CHECK(ja["status"] == "completed");
  CHECK(ja["tc_model"] == jb["tc_model"]);
  CHECK(ja["tc_model"]["elastic_collisions"].get<double>() > 0);
  CHECK(ja["final"]["time"].get<double>() > 10.0);  // the clock runs on
  fs::remove_all(a);
  // Without the TC model: "failed: inelastic collapse", the outputs written up to there.
  const auto off = cases::load_case("md-quick", base);
  CHECK_THROWS_WITH(app::run_case(off, {a, false, true, "test"}),
                    Catch::Contains("failed: inelastic collapse at C = "));
  std::ifstream io(a / "summary.json");
  const auto jo = nlohmann::json::parse(io);
  CHECK(jo["status"].get<std::string>().rfind("failed: inelastic collapse", 0) == 0);
  CHECK(jo["final"]["collisions_per_particle"].get<double>() < 10.0);
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST_CASE("md series: the modes' signed parts follow a shear wave's sine, the amplitude their norm",
          "[md]") {
  const fs::path a = fs::temp_directory_path() / "viscogas-test-md-signed";
  fs::remove_all(a);
  // u_y = 0.5 v_T sin(k x) at the wave index of the case (md-shear-wave.toml).
  const auto c = cases::load_case("md-shear-wave", {"md.end.value=2.0"});
  app::run_case(c, {a, false, true, "test"});
  const auto idx = read_series(a / "results.h5", "mode_index");
  const auto sin_part = read_series(a / "results.h5", "w_perp_sin");
  const auto cos_part = read_series(a / "results.h5", "w_perp_cos");
  const auto amp = read_series(a / "results.h5", "w_perp");
  const auto wave = static_cast<double>(c.get_int("md.initial.mode_index"));
  for (std::size_t m = 0; m < idx.size(); ++m) {
    CHECK(std::hypot(sin_part[m], cos_part[m]) == Approx(amp[m]).epsilon(1e-12));
    if (idx[m] == wave) {
      CHECK(sin_part[m] > 0.4);               // the wave, as a sine
      CHECK(std::abs(cos_part[m]) < 0.02);  // thermal noise only (~1/sqrt(N))
    }
  }
  fs::remove_all(a);
}
