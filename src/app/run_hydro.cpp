// Case -> hydro objects, run, checkpoints and --resume, and the outputs summary.json,
// results.h5, fields.xdmf and fields-time.xdmf (layout in docs/outputs.md).
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <optional>
#include <viscogas/app/interrupt.hpp>
#include <viscogas/app/progress.hpp>
#include <viscogas/app/run.hpp>
#include <viscogas/cases/case_physics.hpp>
#include <viscogas/app/mpi_session.hpp>
#include <viscogas/hydro/decomposition.hpp>
#include <viscogas/hydro/initial.hpp>
#include <viscogas/hydro/simulation.hpp>
#include <viscogas/io/binary.hpp>
#include <viscogas/io/output_dir.hpp>
#include <viscogas/io/xdmf.hpp>

namespace viscogas::app {
namespace {

hydro::Limiter limiter_of(const std::string& s) {
  if (s == "koren") return hydro::Limiter::kKoren;
  if (s == "van_leer") return hydro::Limiter::kVanLeer;
  if (s == "minmod") return hydro::Limiter::kMinmod;
  if (s == "unlimited") return hydro::Limiter::kUnlimited;
  return hydro::Limiter::kUpwind1;
}

using io::get, io::get_vec, io::get_string, io::put, io::put_vec, io::put_string;

// Format 3 adds the coarse-grained density variance to the series rows and the milestones.
// Format 4 adds the modes' signed parts to format 3, which is still read (NaN parts); format
// 2 is refused.
constexpr char kMagic[8] = {'V', 'G', 'H', 'D', 'C', 'K', 'P', '4'};
constexpr char kMagicFormat3[8] = {'V', 'G', 'H', 'D', 'C', 'K', 'P', '3'};
constexpr char kMagicFormat2[8] = {'V', 'G', 'H', 'D', 'C', 'K', 'P', '2'};

// The keys in which a resumed hydro run may differ from its checkpoint's case: it is then
// extended (docs/outputs.md, "Extending a run"). All other keys shape the trajectory or the
// outputs so far.
const std::vector<std::string> kExtensionKeys = {"hydro.end.value", "hydro.checkpoint_minutes",
                                                 "output.snapshots"};

// An extension: the checkpoint's end (NaN: the run is not extended), and whether that end
// shortened the step that reached it (then the run cannot repeat the longer one's steps).
struct Extension {
  double from_end = NAN;
  bool cut_short = false;
};

// The scalar fields of a time-series row, in checkpoint order: one list for both directions.
constexpr double hydro::Diagnostics::*kRowFields[] = {&hydro::Diagnostics::tau,
                                                      &hydro::Diagnostics::collisions,
                                                      &hydro::Diagnostics::time,
                                                      &hydro::Diagnostics::t_h_ratio,
                                                      &hydro::Diagnostics::energy_hcs,
                                                      &hydro::Diagnostics::mass,
                                                      &hydro::Diagnostics::momentum_x,
                                                      &hydro::Diagnostics::momentum_y,
                                                      &hydro::Diagnostics::nu_min,
                                                      &hydro::Diagnostics::nu_max,
                                                      &hydro::Diagnostics::theta_min,
                                                      &hydro::Diagnostics::theta_max,
                                                      &hydro::Diagnostics::density_variance,
                                                      &hydro::Diagnostics::density_variance_cg,
                                                      &hydro::Diagnostics::mean_theta};

// ModeAmplitudes is {int, 4 bytes of padding, 9 doubles}. Written field by field, the
// padding as zeros: written whole, the vector put 4 uninitialised bytes per mode into the
// file (tools/memcheck.sh). Read back whole by get_vec: the layout is the same. Format 3's
// modes are {int, padding, 3 doubles}: read as such, the signed parts NaN.
static_assert(sizeof(hydro::ModeAmplitudes) == 80 && offsetof(hydro::ModeAmplitudes, rho) == 8 &&
              sizeof(hydro::ModeAmplitudes::index) == 4);
void put_modes(std::ostream& o, const std::vector<hydro::ModeAmplitudes>& modes) {
  put<std::uint64_t>(o, modes.size());
  for (const auto& m : modes)
    put<std::int32_t>(o, m.index), put<std::int32_t>(o, 0), put(o, m.rho), put(o, m.w_par),
        put(o, m.w_perp), put(o, m.rho_cos), put(o, m.rho_sin), put(o, m.w_par_cos),
        put(o, m.w_par_sin), put(o, m.w_perp_cos), put(o, m.w_perp_sin);
}
struct ModeAmplitudesFormat3 {
  int index;
  double rho, w_par, w_perp;
};
static_assert(sizeof(ModeAmplitudesFormat3) == 32);

void put_diagnostics(std::ostream& o, const hydro::Diagnostics& d) {
  for (auto field : kRowFields) put(o, d.*field);
  put(o, d.finite);
  put_modes(o, d.modes);
}

void get_diagnostics(std::istream& i, hydro::Diagnostics& d, bool format3) {
  for (auto field : kRowFields) get(i, d.*field);
  get(i, d.finite);
  if (!format3) {
    get_vec(i, d.modes);
    return;
  }
  std::vector<ModeAmplitudesFormat3> old;
  get_vec(i, old);
  d.modes.clear();
  for (const auto& m : old)
    d.modes.push_back({m.index, m.rho, m.w_par, m.w_perp, NAN, NAN, NAN, NAN, NAN, NAN});
}

}  // namespace

void write_hydro_checkpoint(const io::OutputDir& od, const std::string& case_text,
                            const hydro::RunCheckpoint& k) {
  save_checkpoint(od, kMagic, case_text, [&](std::ostream& o) {
    put(o, k.tau), put(o, k.step), put(o, k.rhs_evaluations), put(o, k.wall_seconds);
    put_vec(o, k.y);
    put(o, k.milestones);
    put(o, k.stepper.steps), put(o, k.stepper.restarts), put(o, k.stepper.failed);
    put<std::uint64_t>(o, k.stepper.counters.size());
    for (const auto& [name, value] : k.stepper.counters) put_string(o, name), put(o, value);
    put_vec(o, k.stepper.history);
    put<std::uint64_t>(o, k.series.size());
    for (const auto& d : k.series) put_diagnostics(o, d);
    put<std::uint64_t>(o, k.snapshots.size());
    for (const auto& sn : k.snapshots) {
      put(o, sn.tau), put(o, sn.collisions);
      put_vec(o, sn.fields.nu), put_vec(o, sn.fields.theta), put_vec(o, sn.fields.wx),
          put_vec(o, sn.fields.wy);
    }
  });
}

hydro::RunCheckpoint read_hydro_checkpoint(const std::filesystem::path& dir,
                                           const cases::CaseDocument& c,
                                           std::optional<cases::CaseDocument>* extends) {
  const auto file = dir / "checkpoint.bin";
  // Which older format, if any: the last byte of the magic word.
  char word[8] = {};
  std::ifstream(file, std::ios::binary).read(word, 8);
  const char* older = word[7] == '2' ? kMagicFormat2 : kMagicFormat3;
  bool is_older = false;
  std::ifstream i =
      open_checkpoint(file, kMagic, "hydro", c, kExtensionKeys, extends, older, &is_older);
  const bool format2 = is_older && older == kMagicFormat2, format3 = is_older && !format2;
  if (format2)
    throw cases::CaseError({{file.string(), "",
                             "a hydro checkpoint of format 2, written before the coarse-grained "
                             "milestones (output.coarse_grain): this version cannot continue it; "
                             "run the case afresh"}});
  hydro::RunCheckpoint k;
  get(i, k.tau), get(i, k.step), get(i, k.rhs_evaluations), get(i, k.wall_seconds);
  get_vec(i, k.y);
  get(i, k.milestones);
  get(i, k.stepper.steps), get(i, k.stepper.restarts), get(i, k.stepper.failed);
  // Counts bounded by the bytes left (io/binary.hpp): a name's length and a value, 16 bytes
  // at least; a row, its scalars; a snapshot, its two times and four lengths.
  std::uint64_t n = io::get_count(i, 16);
  for (std::uint64_t q = 0; q < n && i; ++q) {
    std::string name = get_string(i);
    long value = 0;
    get(i, value);
    k.stepper.counters.emplace_back(std::move(name), value);
  }
  get_vec(i, k.stepper.history);
  n = io::get_count(i, sizeof(kRowFields) / sizeof(kRowFields[0]) * sizeof(double));
  k.series.resize(n);
  for (auto& d : k.series) get_diagnostics(i, d, format3);
  n = io::get_count(i, 6 * sizeof(double));
  k.snapshots.resize(n);
  for (auto& sn : k.snapshots) {
    get(i, sn.tau), get(i, sn.collisions);
    get_vec(i, sn.fields.nu), get_vec(i, sn.fields.theta), get_vec(i, sn.fields.wx),
        get_vec(i, sn.fields.wy);
  }
  if (!i) throw cases::CaseError({{file.string(), "", "truncated or corrupt checkpoint"}});
  if (k.series.empty())
    throw cases::CaseError({{file.string(), "", "corrupt checkpoint: no time-series row"}});
  return k;
}

namespace {
// The state and clock of a checkpoint, checked before a run continues from it: CaseError
// naming the first thing that is wrong.
void check_hydro_checkpoint(const hydro::RunCheckpoint& k, const hydro::StateLayout& L,
                            const std::string& file) {
  auto refuse = [&](const std::string& what) {
    throw cases::CaseError({{file, "", "corrupt checkpoint: " + what}});
  };
  if (!std::isfinite(k.tau) || k.tau < 0) refuse(fmt::format("tau = {}", k.tau));
  if (k.step < 0) refuse(fmt::format("step = {}", k.step));
  const double clock = k.y[L.clock()];
  if (!std::isfinite(clock) || clock < 0) refuse(fmt::format("collisions per particle C = {}", clock));
  if (k.tau < k.series.back().tau || clock < k.series.back().collisions)
    refuse(fmt::format("the state (tau = {}, C = {}) lies before its last series row (tau = {}, "
                       "C = {})",
                       k.tau, clock, k.series.back().tau, k.series.back().collisions));
  if (const auto bad = hydro::first_bad_value(L, k.y.data()))
    refuse(fmt::format("{} = {} in cell {} of {}", bad->field, bad->value, bad->cell, L.n));
}
}  // namespace

HydroProblem::~HydroProblem() = default;

HydroProblem::HydroProblem(const cases::CaseDocument& c, ProcessGrid ranks) {
  gas = cases::make_gas(c);
  model = cases::make_collision_model(c);
  hydro::TransportParams tp;
  tp.model = c.get_string("hydro.transport.model") == "enskog" ? hydro::TransportModel::kEnskog
                                                               : hydro::TransportModel::kPrl2004;
  tp.eos = c.get_string("hydro.eos") == "ideal" ? hydro::Eos::kIdeal : hydro::Eos::kEnskog;
  tp.local_g2 = c.get_bool("hydro.transport.local_g2");
  tp.eta_scale = c.get_float("hydro.transport.eta_scale");
  tp.kappa_scale = c.get_float("hydro.transport.kappa_scale");
  if (c.has("collision.mu1")) tp.mu1 = c.get_float("collision.mu1");
  if (c.has("collision.q0")) tp.q0 = c.get_float("collision.q0");
  if (c.has("hydro.transport.eta_b1")) {
    tp.eta = {c.get_float("hydro.transport.eta_b1"), c.get_float("hydro.transport.eta_b2")};
    tp.kappa = {c.get_float("hydro.transport.kappa_b1"), c.get_float("hydro.transport.kappa_b2")};
    tp.mu = {c.get_float("hydro.transport.mu_b1"), c.get_float("hydro.transport.mu_b2")};
    tp.zeta = {c.get_float("hydro.transport.zeta_b1"), c.get_float("hydro.transport.zeta_b2")};
  }
  transport = std::make_unique<hydro::Transport>(gas, *model, tp);
  effects = c.get_string_array("hydro.effects");
  const bool cooling = std::find(effects.begin(), effects.end(), "cooling") != effects.end();
  frame = std::make_unique<hydro::ReferenceFrame>(gas, *model, cooling);
  box_side = c.get_string("hydro.box") == "from_N"
                 ? gas.box_side(static_cast<double>(c.get_int("gas.N")))
                 : c.get_float("hydro.box_side");
  const double unit = 0.5 * gas.mean_free_path();  // reduced length unit l0/2
  const int nx = static_cast<int>(c.get_int("hydro.nx")),
            ny = static_cast<int>(c.get_int("hydro.ny"));
  std::vector<std::unique_ptr<hydro::Effect>> list;
  for (const auto& e : effects) list.push_back(hydro::make_effect(e));
  const hydro::Grid grid(nx, ny, box_side / unit, box_side / unit);
  if (MpiSession::size() > 1) {
    if (c.get_string("hydro.integrator") == "arkode_imex" &&
        c.get_string("hydro.implicit_solver") == "klu")
      throw cases::CaseError(
          {{c.source().string(), "hydro.implicit_solver",
            fmt::format("arkode_imex solves its implicit part with KLU, a serial direct "
                        "solver, and this is a run on {} ranks: set hydro.implicit_solver = "
                        "\"gmres_pfmg\" (GMRES preconditioned by hypre's PFMG, over the ranks), "
                        "run it on one rank, or choose an explicit integrator",
                        MpiSession::size())}});
    try {
      decomposition = std::make_unique<hydro::Decomposition>(MPI_COMM_WORLD, grid, ranks.px,
                                                             ranks.py, hydro::kHaloCells);
    } catch (const std::invalid_argument& e) {
      throw cases::CaseError({{c.source().string(), "hydro.nx", e.what()}});
    }
  } else if (ranks.px * ranks.py > 1) {
    throw cases::CaseError({{"--process-grid", "",
                             fmt::format("{} x {} ranks asked, and this run has one (start it "
                                         "with mpirun -np {})",
                                         ranks.px, ranks.py, ranks.px * ranks.py)}});
  }
  rhs = std::make_unique<hydro::RightHandSide>(grid, *transport, *frame,
                                               limiter_of(c.get_string("hydro.limiter")),
                                               std::move(list), decomposition.get());
  if (c.get_string("hydro.integrator") == "arkode_imex")
    rhs->set_implicit(c.get_string_array("hydro.implicit"));
  // arkode_erk's error norm holds the clock: its last bits must not depend on the ranks.
  rhs->set_reproducible_sums(c.get_string("hydro.integrator") == "arkode_erk");
  initial.kind = c.get_string("hydro.initial.kind");
  initial.theta0 = c.get_float("hydro.initial.theta");
  if (c.has("hydro.initial.amplitude")) {
    initial.amplitude = c.get_float("hydro.initial.amplitude");
    initial.mode_index = static_cast<int>(c.get_int("hydro.initial.mode_index"));
  }
  if (c.has("hydro.initial.noise_scale")) initial.scale = c.get_float("hydro.initial.noise_scale");
  if (c.has("hydro.initial.density_noise"))
    initial.density_noise = c.get_string("hydro.initial.density_noise");
  initial.particles_per_cell =
      gas.number_density() * box_side * box_side / (static_cast<double>(nx) * ny);
  initial.disks = gas.number_density() * box_side * box_side;
  if (c.has("hydro.initial.cutoff")) initial.cutoff = c.get_float("hydro.initial.cutoff") / 0.5;
  // The equilibrium density fluctuations of the case's EOS: S(0) = 1 for the ideal gas.
  initial.structure_factor = tp.eos == hydro::Eos::kIdeal ? 1.0 : gas.structure_factor0();
  initial.seed = static_cast<std::uint64_t>(c.get_int("seed"));
  stepper.method = c.get_string("hydro.integrator");
  if (c.has("hydro.cfl")) stepper.cfl = c.get_float("hydro.cfl");
  if (c.has("hydro.rtol")) {
    stepper.rtol = c.get_float("hydro.rtol");
    stepper.atol = c.get_float("hydro.atol");
    stepper.order = static_cast<int>(c.get_int("hydro.order"));
  }
  if (c.has("hydro.implicit_solver")) stepper.implicit_solver = c.get_string("hydro.implicit_solver");
  settings.end_unit = hydro::run_unit(c.get_string("hydro.end.unit"));
  settings.end_value = c.get_float("hydro.end.value");
  settings.series_every = static_cast<int>(c.get_int("output.series_every"));
  settings.snapshot_unit = hydro::run_unit(c.get_string("output.snapshot_unit"));
  settings.snapshots = c.get_float_array("output.snapshots");
  for (auto m : c.get_int_array("output.modes"))
    settings.mode_indices.push_back(static_cast<int>(m));
  settings.max_steps = c.get_int("hydro.max_steps");
  settings.min_step_ratio = c.get_float("hydro.min_step_ratio");
  settings.coarse_boxes = physics::coarse_boxes_per_side(
      box_side, c.get_float("output.coarse_grain") * gas.mean_free_path());
  settings.coarse_thermal_variance = initial.structure_factor * settings.coarse_boxes *
                                     settings.coarse_boxes / initial.disks;
}

void run_hydro(const cases::CaseDocument& c, const RunOptions& opts, const io::OutputDir& od) {
  HydroProblem p(c, opts.ranks);
  const bool root = MpiSession::root();  // under mpirun rank 0 alone writes
  const std::string case_text = c.to_toml();
  std::optional<hydro::RunCheckpoint> from;
  std::optional<cases::CaseDocument> extends;  // the checkpoint's case, if the run extends it
  if (!opts.resume_dir.empty()) from = read_hydro_checkpoint(od.path(), c, &extends);
  const std::size_t size = hydro::StateLayout(p.rhs->grid()).size();  // the whole grid's
  if (from && from->y.size() != size)
    throw cases::CaseError({{od.final_path("checkpoint.bin").string(), "",
                             "the checkpoint's state does not fit the case's grid"}});
  if (from)
    check_hydro_checkpoint(*from, hydro::StateLayout(p.rhs->grid()),
                           od.final_path("checkpoint.bin").string());
  // A checkpoint of a case that differs in kExtensionKeys: the run is extended.
  Extension ext;
  std::string change;  // what the extension changes, for the report on stderr
  if (extends) {
    const auto unit = c.get_string("hydro.end.unit");
    const RunPosition at{.collisions = from->y.back(),  // the clock
                         .tau = from->tau,
                         .time = p.rhs->frame().time(from->tau)};
    const double done = at.in(unit);
    change = check_extension(c, *extends, "hydro.end.value", at, from->snapshots.size());
    ext.from_end = extends->get_float("hydro.end.value");
    // An end in tau or time shortened the last step to land on it (which matters if the
    // run goes on); one in collisions did not (the run stops after the step that passes it).
    ext.cut_short = unit != "collisions" && done >= ext.from_end * (1 - 1e-12) &&
                    c.get_float("hydro.end.value") != ext.from_end;
  }
  std::vector<double> y;  // the initial state, unless the run continues a checkpoint
  if (!from) {
    hydro::set_initial_state(p.rhs->grid(), p.initial, y);
    // A state the model cannot hold, packed at or past the closure's limit in some cell, is
    // refused before the run (the run loop's packing guard would stop it at once).
    const std::size_t n = hydro::StateLayout(p.rhs->grid()).n;
    const auto densest = std::max_element(y.begin(), y.begin() + static_cast<std::ptrdiff_t>(n));
    const double phi = *densest * p.gas.phi, limit = physics::packing_limit(p.gas.pair_correlation);
    if (phi >= limit) {
      const auto cell = static_cast<std::size_t>(densest - y.begin());
      const auto nx = static_cast<std::size_t>(p.rhs->grid().nx);
      throw cases::CaseError(
          {{c.source().string(), "gas.phi",
            fmt::format("the initial state packs cell ({}, {}) to phi = {:.4g}, at or past the "
                        "packing limit {:.4g} of gas.pair_correlation = \"{}\": lower gas.phi "
                        "or the initial noise (hydro.initial.noise_scale)",
                        cell % nx, cell / nx, phi, limit,
                        physics::pair_correlation_name(p.gas.pair_correlation))}});
    }
  }
  auto stepper = hydro::make_time_stepper(p.stepper, p.rhs->layout().size());
  hydro::RunHooks hooks;
  hooks.should_stop = stop_requested;
  // Checkpoints every hydro.checkpoint_minutes of wall time and when interrupted. Any step
  // will do: the steppers keep what their next step depends on (time_steppers.hpp).
  using clock = std::chrono::steady_clock;
  const double every = 60.0 * c.get_float("hydro.checkpoint_minutes");
  auto last_checkpoint = clock::now();
  if (every > 0)
    hooks.checkpoint_due = [&] {
      if (std::chrono::duration<double>(clock::now() - last_checkpoint).count() < every)
        return false;
      last_checkpoint = clock::now();
      return true;
    };
  hooks.checkpoint = [&](const hydro::RunCheckpoint& k) {
    write_hydro_checkpoint(od, case_text, k);
  };
  Progress progress(opts.quiet);
  const auto t0 = std::chrono::steady_clock::now();
  const long steps0 = from ? from->step : 0;
  if (!opts.quiet) {
    // Asked after every step, so the diagnostics are computed only for the reports that are
    // printed (a line a second on a terminal, a line a minute in a log).
    hooks.progress_due = [&] { return progress.due(); };
    hooks.progress_start = [&](double fraction) { progress.start_at(fraction); };
    hooks.progress = [&](const hydro::Diagnostics& d, double fraction) {
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      progress.report(fmt::format("hydro {}: C = {:.6g} collisions/particle, tau = {:.6g}, "
                                  "E/E_HCS = {:.4f}, {:.0f} steps/s",
                                  c.name(), d.collisions, d.tau, d.energy_hcs,
                                  static_cast<double>(stepper->steps() - steps0) / wall),
                      fraction);
    };
  }
  const bool exact = stepper->resumes_exactly() && !ext.cut_short;
  if (from && !opts.quiet)
    fmt::print(stderr, "hydro {}: resuming at C = {:.6g}, tau = {:.6g} after {} steps{}{}\n",
               c.name(), from->y.back(), from->tau, from->step, change,
               !stepper->resumes_exactly()
                   ? " (the ARKODE integrator starts afresh: from here the run differs from an "
                     "uninterrupted one by about the integration error, amplified by the flow)"
               : ext.cut_short ? " (not bit for bit an uninterrupted run to the new end: the "
                                 "old end shortened the last step)"
                               : "");
  const hydro::RunResult r =
      hydro::run(*p.rhs, *stepper, y, p.settings, hooks, from ? &*from : nullptr);
  progress.finish();
  if (root) write_hydro_outputs(c, opts, od, p, r, from ? &*from : nullptr, exact, ext.from_end);
  if (!opts.quiet) {
    const auto& f = r.series.back();
    fmt::print(
        stderr,
        "hydro {}: {} after {} steps ({} RHS evaluations) in {:.2f} s; C = {:.6g}, tau = {:.6g}, "
        "E/E_HCS = {:.4f}, nu in [{:.3g}, {:.3g}], Theta in [{:.3g}, {:.3g}]\n",
        c.name(), r.status, r.steps, r.rhs_evaluations, r.wall_seconds, f.collisions, f.tau,
        f.energy_hcs, f.nu_min, f.nu_max, f.theta_min, f.theta_max);
  }
  if (r.status == "interrupted") throw Interrupted();
  if (r.status != "completed")
    throw RunFailed("hydro run " + r.status + " (outputs written)");
}

void write_hydro_outputs(const cases::CaseDocument& c, const RunOptions& opts,
                         const io::OutputDir& od, const HydroProblem& p, const hydro::RunResult& r,
                         const hydro::RunCheckpoint* resumed_from, bool resumed_exactly,
                         double extended_from_end) {
  const auto& g = p.rhs->grid();
  const auto& s = r.series;
  const double e0 = s.front().energy_hcs;
  auto column = [&](auto get) {
    std::vector<double> v;
    v.reserve(s.size());
    for (const auto& d : s) v.push_back(get(d));
    return v;
  };
  const hydro::Milestones& m = r.milestones;  // tracked at every step (simulation.hpp)

  nlohmann::json j = provenance(c, opts);
  j["module"] = "hydro";
  j["status"] = r.status;
  j["grid"] = {{"nx", g.nx},
               {"ny", g.ny},
               {"box_side_sigma", p.box_side},
               {"box_side_reduced", g.lx},
               {"cell_reduced", g.hx},
               {"particles_per_cell", p.initial.particles_per_cell}};
  const int boxes = p.settings.coarse_boxes;
  j["coarse_grain"] = {{"boxes_per_side", boxes},
                       {"box_l0", p.box_side / boxes / p.gas.mean_free_path()},
                       {"disks_per_box", p.initial.disks / (boxes * boxes)},
                       {"thermal_variance", p.settings.coarse_thermal_variance}};
  j["effects"] = p.effects;
  j["integrator"] = {{"method", p.stepper.method},
                     {"steps", r.steps},
                     {"rhs_evaluations", r.rhs_evaluations},
                     {"multistep_restarts", r.restarts},
                     {"error_test_failures", r.failed_steps}};
  for (const auto& [name, value] : r.stepper_counters) j["integrator"][name] = value;
  j["wall_time_s"] = r.wall_seconds;  // all parts of a resumed run
  if (const auto* dec = p.decomposition.get())  // rank 0's communication time
    j["parallel"] = {{"ranks", dec->size()},
                     {"process_grid", {dec->px(), dec->py()}},
                     {"halo_cells", dec->halo()},
                     {"communication_s", dec->communication_seconds()},
                     {"halo_bytes_sent", dec->halo_bytes_sent()},
                     {"messages_sent", dec->messages_sent()},
                     {"collectives", dec->collectives()}};
  else
    j["parallel"] = {{"ranks", 1}};
  if (resumed_from) {
    j["resumed"] = {
        {"at_tau", resumed_from->tau}, {"at_step", resumed_from->step}, {"exact", resumed_exactly}};
    if (!std::isnan(extended_from_end)) j["resumed"]["extended_from_end"] = extended_from_end;
  }
  const auto& f = s.back();
  j["final"] = {{"tau", f.tau},
                {"collisions", f.collisions},
                {"time", f.time},
                {"T_h_over_T0", f.t_h_ratio},
                {"E_over_E_HCS", f.energy_hcs},
                {"E_over_E0", f.energy_hcs * f.t_h_ratio / e0},
                {"mass", f.mass},
                {"momentum", {f.momentum_x, f.momentum_y}},
                {"density_variance", f.density_variance},
                {"density_variance_cg", f.density_variance_cg}};
  j["extremes_over_run"] = {{"nu_min", m.nu_min}, {"nu_max", m.nu_max}, {"theta_min", m.theta_min}};
  // The densest local packing against the closure's limit and hexagonal close packing
  // (physics::packing_limit): the paper's Henderson g2 lets clusters pass the latter.
  const double phi_max = m.nu_max * p.gas.phi;
  j["packing"] = {{"pair_correlation", physics::pair_correlation_name(p.gas.pair_correlation)},
                  {"limit", physics::packing_limit(p.gas.pair_correlation)},
                  {"phi_max_over_run", phi_max},
                  {"past_hexagonal_close_packing", phi_max > physics::kHexagonalClosePacking}};
  j["conservation"] = {{"mass_relative_drift", (f.mass - s.front().mass) / s.front().mass},
                       {"momentum_final", {f.momentum_x, f.momentum_y}}};
  j["milestones_collisions"] = {
      // NaN (never) is written as null
      {"hcs_energy_deviates_1pc", m.hcs_1pc},
      {"hcs_energy_deviates_10pc", m.hcs_10pc},
      // of the coarse-grained variance: above 10x its equilibrium value (coarse_grain)
      {"clusters_form", m.clusters_form},
      {"density_variance_peak", m.variance_peak_at},
      {"density_variance_peak_value", m.variance_peak},
      // below 10% of its peak from here to the end of the run
      {"clusters_dissolved", m.clusters_dissolved}};
  nlohmann::json snaps = nlohmann::json::array();
  for (const auto& sn : r.snapshots)
    snaps.push_back(
        {{"tau", sn.tau}, {"collisions", sn.collisions}, {"time", p.frame->time(sn.tau)}});
  j["snapshots"] = snaps;
  j["snapshots_not_reached"] =
      snapshots_not_reached(c, r.snapshots.size(), r.status,
                            {.collisions = f.collisions, .tau = f.tau, .time = f.time}, opts);

  // summary.json goes first and comes back last: a run killed between the two leaves no
  // summary that contradicts results.h5 (a resumed run's old "interrupted" beside a new
  // "completed"), only its checkpoint, from which --resume writes both again.
  std::filesystem::remove(od.final_path("summary.json"));
  if (c.get_bool("output.hdf5")) {
    {
      io::Hdf5File h5(od.partial("results.h5"));
      write_provenance(h5, c, opts);
      h5.attribute("/", "module", std::string("hydro"));
      h5.attribute("/", "status", r.status);
      h5.attribute("/", "nx", static_cast<long long>(g.nx));
      h5.attribute("/", "ny", static_cast<long long>(g.ny));
      h5.attribute("/", "box_side_reduced", g.lx);
      h5.attribute("/", "box_side_sigma", p.box_side);
      h5.attribute("/", "delta", p.model->delta(p.gas));
      h5.attribute("/", "q0", p.transport->params().q0);
      h5.attribute("/", "collision_model", p.model->name());
      h5.create_group("/series");
      h5.write("/series/tau", column([](const auto& d) { return d.tau; }));
      h5.write("/series/collisions", column([](const auto& d) { return d.collisions; }));
      h5.write("/series/time", column([](const auto& d) { return d.time; }));
      h5.write("/series/T_h_over_T0", column([](const auto& d) { return d.t_h_ratio; }));
      h5.write("/series/E_over_E_HCS", column([](const auto& d) { return d.energy_hcs; }));
      h5.write("/series/E_over_E0",
               column([&](const auto& d) { return d.energy_hcs * d.t_h_ratio / e0; }));
      h5.write("/series/mass", column([](const auto& d) { return d.mass; }));
      h5.write("/series/momentum_x", column([](const auto& d) { return d.momentum_x; }));
      h5.write("/series/momentum_y", column([](const auto& d) { return d.momentum_y; }));
      h5.write("/series/nu_min", column([](const auto& d) { return d.nu_min; }));
      h5.write("/series/nu_max", column([](const auto& d) { return d.nu_max; }));
      h5.write("/series/theta_min", column([](const auto& d) { return d.theta_min; }));
      h5.write("/series/theta_max", column([](const auto& d) { return d.theta_max; }));
      h5.write("/series/density_variance",
               column([](const auto& d) { return d.density_variance; }));
      h5.write("/series/density_variance_cg",
               column([](const auto& d) { return d.density_variance_cg; }));
      h5.write("/series/mean_theta", column([](const auto& d) { return d.mean_theta; }));
      const auto nm = p.settings.mode_indices.size();
      if (nm) {
        std::vector<double> idx(p.settings.mode_indices.begin(), p.settings.mode_indices.end()),
            rho, wpar, wperp;
        for (const auto& d : s)
          for (const auto& m : d.modes) {
            rho.push_back(m.rho);
            wpar.push_back(m.w_par);
            wperp.push_back(m.w_perp);
          }
        h5.write("/series/mode_index", idx);
        h5.write("/series/rho_k", rho, s.size(), nm);
        h5.write("/series/w_par", wpar, s.size(), nm);
        h5.write("/series/w_perp", wperp, s.size(), nm);
        // The signed parts (diagnostics.hpp): f = a cos(k x) + b sin(k x).
        for (auto [name, part] :
             {std::pair{"rho_k_cos", &hydro::ModeAmplitudes::rho_cos},
              {"rho_k_sin", &hydro::ModeAmplitudes::rho_sin},
              {"w_par_cos", &hydro::ModeAmplitudes::w_par_cos},
              {"w_par_sin", &hydro::ModeAmplitudes::w_par_sin},
              {"w_perp_cos", &hydro::ModeAmplitudes::w_perp_cos},
              {"w_perp_sin", &hydro::ModeAmplitudes::w_perp_sin}}) {
          std::vector<double> v;
          for (const auto& d : s)
            for (const auto& m : d.modes) v.push_back(m.*part);
          h5.write(std::string("/series/") + name, v, s.size(), nm);
        }
      }
      // A snapshot's group: its tau and C, and the centred fields of shape (ny, nx).
      const auto ny = static_cast<std::size_t>(g.ny), nx = static_cast<std::size_t>(g.nx);
      auto write_snapshot = [&](const std::string& grp, const hydro::Snapshot& sn) {
        h5.create_group(grp);
        h5.attribute(grp, "tau", sn.tau);
        h5.attribute(grp, "collisions", sn.collisions);
        h5.write(grp + "/nu", sn.fields.nu, ny, nx);
        h5.write(grp + "/theta", sn.fields.theta, ny, nx);
        h5.write(grp + "/wx", sn.fields.wx, ny, nx);
        h5.write(grp + "/wy", sn.fields.wy, ny, nx);
      };
      h5.create_group("/snapshots");
      for (std::size_t q = 0; q < r.snapshots.size(); ++q) {
        const auto& sn = r.snapshots[q];
        const std::string grp = fmt::format("/snapshots/{:03d}", q);
        write_snapshot(grp, sn);
        h5.attribute(grp, "T_h_over_T0", p.frame->temperature_ratio(sn.tau));
        h5.write_vectors(grp + "/w", sn.fields.wx, sn.fields.wy, {ny, nx});  // for ParaView
      }
      if (r.kept) {  // a failed run's last sound state (simulation.hpp, RunResult::kept)
        write_snapshot("/failure", *r.kept);
        h5.attribute("/failure", "status", r.status);
      }
      h5.close();
    }
    od.commit("results.h5");
    // XDMF beside it (io/xdmf.hpp): ParaView opens the snapshots as a time series in the x-y
    // plane, lengths in sigma, w = (wx, wy) a vector; fields.xdmf by collisions per particle,
    // fields-time.xdmf by physical time.
    const double sigma_per_length = p.box_side / g.lx;  // the reduced length is l0/2
    for (const bool by_time : {false, true}) {
      io::Xdmf x("results.h5", "sigma",
                 by_time ? "physical time t" : "collisions per particle C");
      for (std::size_t q = 0; q < r.snapshots.size(); ++q) {
        const auto& sn = r.snapshots[q];
        const double t = p.frame->time(sn.tau);
        x.add_cells(fmt::format("/snapshots/{:03d}", q), by_time ? t : sn.collisions,
                    {{"collisions", sn.collisions}, {"tau", sn.tau}, {"time", t}}, g.nx, g.ny,
                    g.hx * sigma_per_length, g.hy * sigma_per_length,
                    {"nu", "theta", "wx", "wy"}, {"w"});
      }
      od.write_text(by_time ? "fields-time.xdmf" : "fields.xdmf", x.text());
    }
  }
  // A resumed run's case (an extended run's: the new one) replaces case.toml, before
  // summary.json (written last: a completed run is one whose case.toml and summary.json say so).
  if (resumed_from) od.write_text("case.toml", c.to_toml());
  od.write_text("summary.json", j.dump(2) + "\n");
}

const std::vector<std::string>& hydro_extension_keys() {
  return kExtensionKeys;
}

}  // namespace viscogas::app
