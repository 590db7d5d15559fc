// Case -> linear::StudySettings, run, and the outputs summary.json and results.h5
// (layout documented in docs/outputs.md).
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <numbers>
#include <viscogas/app/run.hpp>
#include <viscogas/cases/case_physics.hpp>
#include <viscogas/io/output_dir.hpp>
#include <viscogas/linear/study.hpp>
#include <viscogas/physics/gas.hpp>

namespace viscogas::app {

void run_linear(const cases::CaseDocument& c, const RunOptions& opts, const io::OutputDir& od) {
  const auto start = std::chrono::steady_clock::now();
  const physics::Gas gas = cases::make_gas(c);
  const auto model = cases::make_collision_model(c);

  linear::StudySettings s;
  s.coefficients.delta = model->delta(gas);
  if (c.has("collision.q0")) s.coefficients.q0 = c.get_float("collision.q0");
  if (c.has("collision.mu1")) s.coefficients.mu1 = c.get_float("collision.mu1");
  s.coefficients.frozen = c.get_string("linear.coefficients") == "frozen";
  if (c.get_string("linear.transport.model") == "enskog") {
    // The Enskog coefficients over the paper's eta0/g2, kappa0/g2 (modes.hpp).
    const auto e = physics::enskog_disk_transport(gas.phi, gas.pair_correlation);
    s.coefficients.eta_factor = gas.g2() * e.eta;
    s.coefficients.kappa_factor = gas.g2() * e.kappa;
    s.coefficients.bulk_factor = gas.g2() * e.bulk;
  }
  // linear.transport.eta_scale, kappa_scale: on either model's eta and kappa (not the bulk
  // viscosity), as hydro's keys of the same names.
  s.coefficients.eta_factor *= c.get_float("linear.transport.eta_scale");
  s.coefficients.kappa_factor *= c.get_float("linear.transport.kappa_scale");
  s.system = c.get_string("linear.system") == "shear" ? linear::LinearSystem::kShear
                                                      : linear::LinearSystem::kModes;

  // Wavenumbers: given ones, then one per box side (k = 2 pi / L in units 2/l0).
  const double l0 = gas.mean_free_path();
  std::vector<double> box_side_of_k;
  for (double k : c.get_float_array("linear.k")) {
    s.k.push_back(k);
    box_side_of_k.push_back(std::numbers::pi * l0 / k);
  }
  for (double L : c.get_float_array("linear.box_sides")) {
    s.k.push_back(std::numbers::pi * l0 / L);
    box_side_of_k.push_back(L);
  }
  if (s.system == linear::LinearSystem::kShear) {
    s.w_perp0 = c.get_float("linear.initial.w_perp");
  } else {
    s.psi0 = {c.get_float("linear.initial.rho"), c.get_float("linear.initial.theta"),
              c.get_float("linear.initial.W")};
  }
  s.tau_end = c.get_float("linear.tau_end");
  s.samples = static_cast<int>(c.get_int("linear.samples"));
  s.cvode.method = c.get_string("linear.integrator") == "bdf" ? linear::CvodeMethod::kBdf
                                                              : linear::CvodeMethod::kAdams;
  s.cvode.rtol = c.get_float("linear.rtol");
  s.cvode.atol = c.get_float("linear.atol");
  s.cvode.max_steps = c.get_int("linear.max_steps");
  s.k_par_tau = c.get_float_array("linear.k_par_tau");

  const linear::StudyResult r = linear::run_study(s);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // --- summary.json ---
  nlohmann::json j = provenance(c, opts);
  j["module"] = "linear";
  j["status"] = "completed";  // a linear run that fails (CVODE) throws and writes no summary
  j["system"] = c.get_string("linear.system");
  j["parameters"] = {{"n", gas.number_density()},
                     {"g2", gas.g2()},
                     {"omega0", gas.collision_frequency0()},
                     {"l0", l0},
                     {"delta", s.coefficients.delta},
                     {"delta_prime0", s.coefficients.delta_prime(0.0)},
                     {"q0", s.coefficients.q0},
                     {"beta", s.coefficients.beta()},
                     {"mu1", s.coefficients.mu1},
                     {"frozen", s.coefficients.frozen},
                     {"transport_model", c.get_string("linear.transport.model")},
                     {"eta_scale", c.get_float("linear.transport.eta_scale")},
                     {"kappa_scale", c.get_float("linear.transport.kappa_scale")},
                     {"eta_factor", s.coefficients.eta_factor},
                     {"kappa_factor", s.coefficients.kappa_factor},
                     {"bulk_factor", s.coefficients.bulk_factor}};
  j["k_perp_star"] = r.k_perp_star;
  const std::vector<std::string> names = s.system == linear::LinearSystem::kShear
                                             ? std::vector<std::string>{"w_perp"}
                                             : std::vector<std::string>{"rho", "theta", "W"};
  nlohmann::json modes = nlohmann::json::array();
  for (std::size_t m = 0; m < r.modes.size(); ++m) {
    const auto& mr = r.modes[m];
    nlohmann::json jm = {{"k", mr.k},
                         {"box_side", box_side_of_k[m]},
                         {"reference", mr.reference_kind},
                         {"max_relative_deviation", mr.max_relative_deviation},
                         {"sampled_max_amplitude", mr.sampled_max}};
    nlohmann::json fin, ref;
    for (std::size_t i = 0; i < names.size(); ++i) {
      fin[names[i]] = mr.trajectory.state.back()(static_cast<Eigen::Index>(i));
      if (!mr.reference.empty()) ref[names[i]] = mr.reference.back()(static_cast<Eigen::Index>(i));
    }
    jm["final"] = fin;
    if (!mr.reference.empty()) jm["final_reference"] = ref;
    if (s.system == linear::LinearSystem::kShear) {
      jm["grows_initially"] = mr.grows;
      if (mr.grows && !s.coefficients.frozen)
        jm["closed_form_maximum"] = {{"tau_star", mr.tau_star}, {"w_max", mr.w_max}};
    }
    const auto& st = mr.trajectory.stats;
    jm["cvode"] = {{"steps", st.steps},
                   {"rhs_evals", st.rhs_evals},
                   {"jac_evals", st.jac_evals},
                   {"error_test_failures", st.error_test_failures},
                   {"nonlinear_iterations", st.nonlinear_iterations},
                   {"nonlinear_convergence_failures", st.nonlinear_convergence_failures}};
    modes.push_back(jm);
  }
  j["modes"] = modes;
  nlohmann::json kp = nlohmann::json::array();
  // The paper's Eq. (kparal) approximates the root of its own model (prl2004): compared with
  // the root of another model's determinant, the ratio would say nothing (null).
  const bool paper_model = c.get_string("linear.transport.model") == "prl2004";
  for (const auto& row : r.k_par)
    kp.push_back({{"tau", row.tau},
                  {"det_root", row.root},
                  {"expanded_det_root", row.expanded},
                  {"paper_eq_kparal", row.paper},
                  {"paper_over_root",
                   paper_model ? nlohmann::json(row.paper / row.root) : nlohmann::json()}});
  j["k_par_star"] = kp;
  j["cvode_settings"] = {{"integrator", c.get_string("linear.integrator")},
                         {"rtol", s.cvode.rtol},
                         {"atol", s.cvode.atol}};
  j["wall_time_s"] = wall;

  // --- results.h5 ---
  if (c.get_bool("output.hdf5")) {
    {
      io::Hdf5File h5(od.partial("results.h5"));
      write_provenance(h5, c, opts);
      h5.attribute("/", "module", std::string("linear"));
      h5.attribute("/", "system", c.get_string("linear.system"));
      h5.attribute("/", "k_perp_star", r.k_perp_star);
      h5.attribute("/", "delta", s.coefficients.delta);
      h5.create_group("/modes");
      for (std::size_t m = 0; m < r.modes.size(); ++m) {
        const auto& mr = r.modes[m];
        const std::string g = fmt::format("/modes/{:03d}", m);
        h5.create_group(g);
        h5.attribute(g, "k", mr.k);
        h5.attribute(g, "box_side", box_side_of_k[m]);
        h5.attribute(g, "reference_kind", mr.reference_kind);
        h5.attribute(g, "components", fmt::format("{}", fmt::join(names, ",")));
        h5.write(g + "/tau", mr.trajectory.tau);
        const std::size_t rows = mr.trajectory.tau.size(), cols = names.size();
        std::vector<double> st, rf;
        for (std::size_t i = 0; i < rows; ++i)
          for (std::size_t q = 0; q < cols; ++q) {
            st.push_back(mr.trajectory.state[i](static_cast<Eigen::Index>(q)));
            if (!mr.reference.empty()) rf.push_back(mr.reference[i](static_cast<Eigen::Index>(q)));
          }
        h5.write(g + "/state", st, rows, cols);
        if (!rf.empty()) h5.write(g + "/reference", rf, rows, cols);
      }
      std::vector<double> kt, kr, kpaper;
      for (const auto& row : r.k_par) {
        kt.push_back(row.tau);
        kr.push_back(row.root);
        kpaper.push_back(row.paper);
      }
      h5.create_group("/k_par_star");
      h5.write("/k_par_star/tau", kt);
      h5.write("/k_par_star/det_root", kr);
      h5.write("/k_par_star/paper_eq_kparal", kpaper);
      h5.close();
    }
    od.commit("results.h5");
  }
  od.write_text("summary.json", j.dump(2) + "\n");

  if (!opts.quiet) {
    fmt::print(stderr, "linear {}: {} wavenumbers, k_perp* = {:.6g}, wall {:.3f} s\n",
               c.get_string("linear.system"), r.modes.size(), r.k_perp_star, wall);
    for (const auto& mr : r.modes)
      fmt::print(stderr, "  k = {:.6g}: {} steps, max rel. deviation from {} = {:.3g}\n", mr.k,
                 mr.trajectory.stats.steps, mr.reference_kind, mr.max_relative_deviation);
  }
}

}  // namespace viscogas::app
