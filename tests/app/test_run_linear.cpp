// End to end: a linear case writes summary.json, results.h5 and case.toml, with provenance,
// leaves no partial file, and refuses to overwrite an existing output without force; the
// transport keys reach the coefficients.
#include <hdf5.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <viscogas/app/run.hpp>
#include <viscogas/io/output_dir.hpp>
#include <viscogas/linear/modes.hpp>

namespace fs = std::filesystem;
using namespace viscogas;

TEST_CASE("run linear-shear end to end", "[validation]") {
  const fs::path out = fs::temp_directory_path() / "viscogas-test-linear-shear";
  fs::remove_all(out);
  const auto c = cases::load_case("linear-shear", {"linear.samples=51", "linear.tau_end=500.0"});
  app::RunOptions opts{out, false, true, "test"};
  app::run_case(c, opts);
  for (const auto& f : {"summary.json", "results.h5", "case.toml"}) CHECK(fs::exists(out / f));
  for (const auto& e : fs::directory_iterator(out)) CHECK(e.path().extension() != ".partial");

  std::ifstream in(out / "summary.json");
  const auto j = nlohmann::json::parse(in);
  CHECK(j["case"] == "linear-shear");
  CHECK(j["seed"] == 1);
  CHECK(j["resolved_case"].get<std::string>().find("tau_end = 500.0") != std::string::npos);
  CHECK(j["modes"].size() == 7);
  for (const auto& m : j["modes"]) {
    CHECK(m["reference"] == "closed_form");
    CHECK(m["max_relative_deviation"].get<double>() < 1e-7);  // rtol = 1e-10 in the case
    CHECK(m["cvode"]["steps"].get<long>() > 0);
  }
  CHECK(std::abs(j["k_perp_star"].get<double>() - 0.13156) < 5e-6);

  // HDF5: trajectories present with the expected shape.
  const hid_t f = H5Fopen((out / "results.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(f >= 0);
  const hid_t d = H5Dopen2(f, "/modes/000/state", H5P_DEFAULT);
  REQUIRE(d >= 0);
  hsize_t dims[2] = {0, 0};
  const hid_t sp = H5Dget_space(d);
  H5Sget_simple_extent_dims(sp, dims, nullptr);
  CHECK(dims[0] == 51);
  CHECK(H5Aexists(f, "resolved_case") > 0);
  H5Sclose(sp);
  H5Dclose(d);
  H5Fclose(f);

  // Not overwritten without force; replaced with it.
  CHECK_THROWS_AS(app::run_case(c, opts), io::OutputError);
  opts.force = true;
  CHECK_NOTHROW(app::run_case(c, opts));
  fs::remove_all(out);
}

namespace {
nlohmann::json run_linear_summary(const char* name, std::vector<std::string> overrides) {
  const fs::path out = fs::temp_directory_path() / "viscogas-test-linear-scales";
  fs::remove_all(out);
  overrides.push_back("output.hdf5=false");
  app::run_case(cases::load_case(name, overrides), app::RunOptions{out, false, true, "test"});
  std::ifstream in(out / "summary.json");
  auto j = nlohmann::json::parse(in);
  fs::remove_all(out);
  return j;
}
}  // namespace

TEST_CASE("linear.transport.eta_scale and kappa_scale reach k_perp* and k_par* in both models",
          "[validation]") {
  for (const std::string model : {"prl2004", "enskog"}) {
    INFO("linear.transport.model = " << model);
    const std::vector<std::string> base = {"linear.transport.model=" + model, "linear.samples=11",
                                           "linear.tau_end=100.0"};
    auto scaled = base;
    scaled.insert(scaled.end(),
                  {"linear.transport.eta_scale=1.09", "linear.transport.kappa_scale=1.07"});
    // Shear mode: eta alone; k_perp* = sqrt(2 q0 delta / F_eta), CVODE still on the closed form.
    const auto s0 = run_linear_summary("linear-shear", base);
    const auto s1 = run_linear_summary("linear-shear", scaled);
    CHECK(s1["parameters"]["eta_scale"] == 1.09);
    CHECK_THAT(s1["parameters"]["eta_factor"].get<double>(),
               Catch::WithinRel(1.09 * s0["parameters"]["eta_factor"].get<double>(), 1e-14));
    CHECK_THAT(s1["parameters"]["bulk_factor"].get<double>(),
               Catch::WithinRel(s0["parameters"]["bulk_factor"].get<double>(), 1e-14));
    CHECK_THAT(s1["k_perp_star"].get<double>(),
               Catch::WithinRel(s0["k_perp_star"].get<double>() / std::sqrt(1.09), 1e-12));
    for (const auto& m : s1["modes"]) CHECK(m["max_relative_deviation"].get<double>() < 1e-7);
    // 3x3 system: k_par*^2 = beta d' / (5 (F_kappa - mu1 d')), kappa alone (modes.hpp).
    const auto m0 = run_linear_summary("linear-modes", base);
    const auto m1 = run_linear_summary("linear-modes", scaled);
    linear::LinearCoefficients c;
    c.delta = m1["parameters"]["delta"].get<double>();
    c.q0 = m1["parameters"]["q0"].get<double>();
    c.mu1 = m1["parameters"]["mu1"].get<double>();
    c.kappa_factor = 1.07 * m0["parameters"]["kappa_factor"].get<double>();
    REQUIRE(m1["k_par_star"].size() == m0["k_par_star"].size());
    for (std::size_t i = 0; i < m1["k_par_star"].size(); ++i) {
      const auto& row = m1["k_par_star"][i];
      INFO("tau = " << row["tau"]);
      CHECK_THAT(row["det_root"].get<double>(),
                 Catch::WithinRel(linear::k_par_star_expanded(c, row["tau"].get<double>()), 1e-12));
      CHECK(row["det_root"].get<double>() < m0["k_par_star"][i]["det_root"].get<double>());
    }
  }
}
