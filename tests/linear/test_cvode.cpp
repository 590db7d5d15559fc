// CVODE against every exact reference of the linear module: the deviation falls as rtol is
// tightened and reaches 1e-8 relative at tight tolerance, for BDF and Adams.
#include <catch2/catch.hpp>
#include <viscogas/linear/study.hpp>

using namespace viscogas::linear;

namespace {

StudySettings base(LinearSystem sys, double delta, bool frozen) {
  StudySettings s;
  s.coefficients.delta = delta;
  s.coefficients.frozen = frozen;
  s.system = sys;
  s.samples = 101;
  s.cvode.atol = 1e-30;  // pure relative control: the references are O(1) to O(1e5)
  s.cvode.max_steps = 200000;
  return s;
}

// Max relative deviation over all modes, for each rtol.
std::vector<double> sweep(StudySettings s, const std::vector<double>& rtols) {
  std::vector<double> out;
  for (double rtol : rtols) {
    s.cvode.rtol = rtol;
    double worst = 0.0;
    for (const auto& m : run_study(s).modes) worst = std::max(worst, m.max_relative_deviation);
    out.push_back(worst);
  }
  return out;
}

void check_convergence(const std::vector<double>& dev) {
  for (std::size_t i = 0; i < dev.size(); ++i) INFO("rtol index " << i << ": deviation " << dev[i]);
  // Each 100x tighter rtol lowers the error at least 10x (CVODE's global error is
  // roughly proportional to rtol, with a problem-dependent constant of order 1-100).
  for (std::size_t i = 1; i < dev.size(); ++i) CHECK(dev[i] < 0.1 * dev[i - 1]);
  CHECK(dev.back() < 1e-8);
}

const std::vector<double> kRtols = {1e-4, 1e-6, 1e-8, 1e-11};
const double kPaperDelta = 0.0577 / 1.1534;  // paper case: gamma / C1 (physics.md s.2), T0 = m = 1

}  // namespace

TEST_CASE("CVODE shear mode vs closed form (paper Eq. 14), time-dependent delta'", "[validation]") {
  for (auto method : {CvodeMethod::kBdf, CvodeMethod::kAdams}) {
    INFO("method " << (method == CvodeMethod::kBdf ? "bdf" : "adams"));
    auto s = base(LinearSystem::kShear, kPaperDelta, false);
    s.cvode.method = method;
    // Below/near k_perp* = 0.1316: growth then decay; tau_end past tau* of k = 0.1 (211) and
    // near that of k = 0.05 (1711).
    s.k = {0.05, 0.1, 0.13};
    s.tau_end = 1500.0;
    check_convergence(sweep(s, kRtols));
    // Above k_perp*: pure decay, over a range where |w| stays above 1e-10 so that the
    // deviation is relative (atol = 1e-30) and meaningful.
    s.k = {0.2, 0.3};
    s.tau_end = 200.0;
    check_convergence(sweep(s, kRtols));
  }
}

TEST_CASE("CVODE shear mode vs closed form, transport model enskog", "[validation]") {
  // The closed form with k^2 -> F_eta k^2 (modes.hpp), F_eta = 1.858691 at phi = 0.2.
  auto s = base(LinearSystem::kShear, kPaperDelta, false);
  s.coefficients.eta_factor = 1.858691;
  s.coefficients.kappa_factor = 2.141958;
  s.coefficients.bulk_factor = 0.414129;
  s.k = {0.05, 0.09};
  s.tau_end = 1500.0;
  check_convergence(sweep(s, kRtols));
}

TEST_CASE("CVODE shear mode vs closed form, frozen coefficients", "[validation]") {
  auto s = base(LinearSystem::kShear, kPaperDelta, true);
  s.k = {0.05, 0.2};
  s.tau_end = 300.0;
  check_convergence(sweep(s, kRtols));
}

TEST_CASE("CVODE 3x3 system vs matrix exponential, elastic limit (sound + heat diffusion)",
          "[validation]") {
  for (auto method : {CvodeMethod::kBdf, CvodeMethod::kAdams}) {
    auto s = base(LinearSystem::kModes, 0.0, false);
    s.cvode.method = method;
    s.k = {0.05, 0.3};
    s.psi0 = {1.0, 0.5, 0.2};
    s.tau_end = 60.0;  // several sound periods (2 pi / (k sqrt(1)) ~ 20-120) before heat decay
    check_convergence(sweep(s, kRtols));
  }
}

TEST_CASE("CVODE 3x3 system vs matrix exponential, frozen viscoelastic coefficients",
          "[validation]") {
  auto s = base(LinearSystem::kModes, kPaperDelta, true);
  s.k = {0.03, 0.0619, 0.12};  // below, at and above k_par* = 0.0619
  s.psi0 = {1.0, 0.0, 0.0};
  s.tau_end = 200.0;
  check_convergence(sweep(s, kRtols));
}

TEST_CASE("CVODE statistics are reported and grow as the tolerance tightens", "[validation]") {
  auto s = base(LinearSystem::kShear, kPaperDelta, false);
  s.k = {0.1};
  s.tau_end = 500.0;
  s.cvode.rtol = 1e-4;
  const auto loose = run_study(s).modes[0].trajectory.stats;
  s.cvode.rtol = 1e-10;
  const auto tight = run_study(s).modes[0].trajectory.stats;
  CHECK(loose.steps > 0);
  CHECK(loose.rhs_evals >= loose.steps);
  CHECK(tight.steps > loose.steps);
}
