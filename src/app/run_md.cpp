// Case -> md::Engine, run in chunks of md.series_interval collisions per particle, with
// checkpoints and --resume; outputs summary.json, results.h5 (docs/outputs.md, docs/md.md).
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <fstream>
#include <numbers>
#include <optional>
#include <viscogas/app/interrupt.hpp>
#include <viscogas/app/progress.hpp>
#include <viscogas/app/run.hpp>
#include <viscogas/cases/case_physics.hpp>
#include <viscogas/io/binary.hpp>
#include <viscogas/io/output_dir.hpp>
#include <viscogas/io/xdmf.hpp>
#include <viscogas/md/engine.hpp>

namespace viscogas::app {
namespace {

using io::get, io::get_vec, io::put, io::put_vec;

struct Row {
  double collisions, time, energy, hcs_collisions, hcs_time, pressure, kurtosis, px, py;
  double flow_energy;  // per particle, from the coarse-grained velocity (NaN without a grid)
  // var(nu) over the output.coarse_grain boxes: disks per box over their mean (NaN in rows of
  // a format 3 or 4 checkpoint)
  double density_variance_cg;
  std::vector<double> rho, wpar, wperp;
  // per mode the signed parts a, b of f = a cos(k x) + b sin(k x): rho_k, w_par, w_perp's
  // (6 numbers a mode; NaN in rows of a checkpoint of format 5 or older)
  std::vector<double> signed_parts;
};

struct SnapshotData {
  double collisions, time;
  std::vector<double> x, y, vx, vy;
  std::vector<double> nu, wx, wy, theta;  // coarse-grained, if output.fields_grid is given
};

// Coarse-grained fields on an nx x ny grid: nu = n/n_h, u (mean velocity), T (energy per
// particle of the velocity relative to u; 0 in cells with fewer than 2 disks), and the
// flow energy per particle (1/N) sum_cells N_c m |u_c|^2 / 2 (the rest of E is thermal).
struct CoarseFields {
  std::vector<double> nu, ux, uy, T;
  double flow_energy = 0;
};

CoarseFields coarse_grain(const md::Engine& e, const std::vector<md::Disk>& disks, double mass,
                          int nx, int ny) {
  const auto cells = static_cast<std::size_t>(nx) * ny;
  CoarseFields f;
  std::vector<double> count(cells, 0), sx(cells, 0), sy(cells, 0), s2(cells, 0);
  const double L = e.box_side(), s = e.velocity_scale();
  for (const auto& d : disks) {
    const int i = std::min(nx - 1, static_cast<int>(d.x / L * nx));
    const int j = std::min(ny - 1, static_cast<int>(d.y / L * ny));
    const auto c = static_cast<std::size_t>(j) * nx + i;
    const double vx = s * d.ux, vy = s * d.uy;
    count[c] += 1;
    sx[c] += vx;
    sy[c] += vy;
    s2[c] += vx * vx + vy * vy;
  }
  const double per_cell = static_cast<double>(e.size()) / cells;
  f.nu.resize(cells), f.ux.resize(cells), f.uy.resize(cells), f.T.resize(cells);
  for (std::size_t c = 0; c < cells; ++c) {
    f.nu[c] = count[c] / per_cell;
    f.ux[c] = count[c] > 0 ? sx[c] / count[c] : 0.0;
    f.uy[c] = count[c] > 0 ? sy[c] / count[c] : 0.0;
    const double flow = 0.5 * mass * count[c] * (f.ux[c] * f.ux[c] + f.uy[c] * f.uy[c]);
    f.flow_energy += flow;
    f.T[c] = count[c] > 1 ? (0.5 * mass * s2[c] - flow) / count[c] : 0.0;
  }
  f.flow_energy /= static_cast<double>(e.size());
  return f;
}

// The cluster milestones of the series rows, as hydro's (hydro/simulation.hpp) but at the
// rows only (md.series_interval apart): collisions per particle at which E/E_HCS (by
// collisions) first leaves its initial value by 1% and 10%, the coarse-grained density
// variance first exceeds 10x its equilibrium value (clusters form), peaks, and stays below
// 10% of its peak from there to the end (clusters dissolved). null: never, or not known (rows
// of an older checkpoint without the variance).
nlohmann::json cluster_milestones(const std::vector<Row>& rows, double thermal_variance) {
  double hcs_1pc = NAN, hcs_10pc = NAN, form = NAN, peak = 0.0, peak_at = NAN, dissolved = NAN;
  const double e0 = rows.front().energy / rows.front().hcs_collisions;
  bool known = true;
  for (const auto& r : rows) {
    const double off = std::abs(r.energy / r.hcs_collisions / e0 - 1.0);
    if (std::isnan(hcs_1pc) && off > 0.01) hcs_1pc = r.collisions;
    if (std::isnan(hcs_10pc) && off > 0.10) hcs_10pc = r.collisions;
    const double var = r.density_variance_cg;
    known = known && !std::isnan(var);
    if (std::isnan(form) && var > 10.0 * thermal_variance) form = r.collisions;
    if (var > peak) peak = var, peak_at = r.collisions;
    if (var >= 0.1 * peak)
      dissolved = NAN;
    else if (std::isnan(dissolved))
      dissolved = r.collisions;
  }
  nlohmann::json j = {{"hcs_energy_deviates_1pc", hcs_1pc}, {"hcs_energy_deviates_10pc", hcs_10pc}};
  j["clusters_form"] = known ? form : NAN;
  j["density_variance_peak"] = known ? peak_at : NAN;
  j["density_variance_peak_value"] = known ? peak : NAN;
  j["clusters_dissolved"] = known ? dissolved : NAN;
  return j;
}

// What a checkpoint holds besides the engine: the outputs so far.
struct RunnerState {
  std::vector<Row> rows;
  std::vector<SnapshotData> snapshots;
  double last_virial = 0, last_time = 0;
  double wall_seconds = 0;           // the run's wall time up to this checkpoint, all its parts
  std::vector<double> heat_samples;  // G (x, y interleaved), if output.heat_moment_interval > 0
};

// The keys in which a resumed md run may differ from its checkpoint's case: it is then
// extended (docs/outputs.md, "Extending a run"). All other keys shape the trajectory or the
// outputs so far.
const std::vector<std::string> kExtensionKeys = {"md.end.value", "md.checkpoint_interval",
                                                 "output.snapshots"};

// Format 4 adds wall_seconds to format 3, format 5 the rows' density_variance_cg, format 6
// the modes' signed parts; the older ones are still read (0 s before the resume, NaN
// variances and signed parts).
constexpr char kMagic[8] = {'V', 'G', 'M', 'D', 'C', 'K', 'P', '6'};
constexpr char kMagicFormat5[8] = {'V', 'G', 'M', 'D', 'C', 'K', 'P', '5'};
constexpr char kMagicFormat4[8] = {'V', 'G', 'M', 'D', 'C', 'K', 'P', '4'};
constexpr char kMagicFormat3[8] = {'V', 'G', 'M', 'D', 'C', 'K', 'P', '3'};

void write_checkpoint(const io::OutputDir& od, const std::string& case_text,
                      const md::EngineState& e, const RunnerState& r) {
  save_checkpoint(od, kMagic, case_text, [&](std::ostream& o) {
    put_vec(o, e.disks);
    put_vec(o, e.counts);
    put(o, e.scale);
    put(o, e.time_before);
    put(o, e.energy_ref);
    put(o, e.stats);
    put(o, r.last_virial);
    put(o, r.last_time);
    put(o, r.wall_seconds);
    put<std::uint64_t>(o, r.rows.size());
    for (const auto& row : r.rows) {
      put(o, row.collisions), put(o, row.time), put(o, row.energy), put(o, row.hcs_collisions);
      put(o, row.hcs_time), put(o, row.pressure), put(o, row.kurtosis), put(o, row.px),
          put(o, row.py), put(o, row.flow_energy), put(o, row.density_variance_cg);
      put_vec(o, row.rho), put_vec(o, row.wpar), put_vec(o, row.wperp);
      put_vec(o, row.signed_parts);
    }
    put<std::uint64_t>(o, r.snapshots.size());
    for (const auto& s : r.snapshots) {
      put(o, s.collisions), put(o, s.time);
      put_vec(o, s.x), put_vec(o, s.y), put_vec(o, s.vx), put_vec(o, s.vy);
      put_vec(o, s.nu), put_vec(o, s.wx), put_vec(o, s.wy), put_vec(o, s.theta);
    }
    // Only with output.heat_moment_interval > 0 (a key that must match the checkpoint's case),
    // so the format and every earlier checkpoint stay as they were.
    if (e.heat.interval > 0) {
      put(o, e.heat);
      put_vec(o, r.heat_samples);
    }
    // Likewise only with md.tc > 0.
    if (e.tc > 0) {
      put_vec(o, e.last_collision);
      put(o, e.tc_elastic);
    }
  });
}

// The engine state of a checkpoint, checked before a run continues from it: as many disks as
// the case has, finite, inside the box, not overlapping (when they stand at one time, as a
// checkpoint's do), a finite positive velocity scale and clock. CaseError naming the first
// thing that is wrong.
void check_md_state(const md::EngineState& e, const cases::CaseDocument& c,
                    const std::string& file) {
  auto refuse = [&](const std::string& what) {
    throw cases::CaseError({{file, "", "corrupt checkpoint: " + what}});
  };
  const physics::Gas gas = cases::make_gas(c);
  const auto n = static_cast<std::size_t>(c.get_int("gas.N"));
  const double L = gas.box_side(static_cast<double>(n));
  if (e.disks.size() != n || e.counts.size() != n)
    refuse(fmt::format("{} disks and {} collision counts for gas.N = {}", e.disks.size(),
                       e.counts.size(), n));
  if (!(std::isfinite(e.scale) && e.scale > 0)) refuse(fmt::format("velocity scale {}", e.scale));
  if (!(std::isfinite(e.time_before) && e.time_before >= 0))
    refuse(fmt::format("time {}", e.time_before));
  if (e.tc > 0) {
    if (e.last_collision.size() != n)
      refuse(fmt::format("{} last collision times (TC model) for gas.N = {}",
                         e.last_collision.size(), n));
    for (std::size_t k = 0; k < n; ++k)  // -inf: no collision yet
      if (std::isnan(e.last_collision[k]) || e.last_collision[k] == INFINITY)
        refuse(fmt::format("disk {}: last collision at t = {}", k, e.last_collision[k]));
  }
  bool one_time = true;
  for (std::size_t k = 0; k < n; ++k) {
    const auto& d = e.disks[k];
    if (!(std::isfinite(d.x) && std::isfinite(d.y) && std::isfinite(d.ux) && std::isfinite(d.uy) &&
          std::isfinite(d.t)))
      refuse(fmt::format("disk {}: x = {}, y = {}, u = ({}, {}), t = {}", k, d.x, d.y, d.ux, d.uy,
                         d.t));
    if (d.x < 0 || d.x > L || d.y < 0 || d.y > L)
      refuse(fmt::format("disk {} at ({}, {}), outside the box [0, {:.6g}]", k, d.x, d.y, L));
    one_time = one_time && d.t == e.disks[0].t;
  }
  if (!one_time) return;
  // Overlaps: disks binned in cells at least sigma wide; each against its 3 x 3 cells.
  const int m = std::max(1, static_cast<int>(L / gas.sigma));
  const double w = L / m;
  std::vector<std::vector<std::size_t>> cells(static_cast<std::size_t>(m) * m);
  auto cell = [&](double v) { return std::min(m - 1, static_cast<int>(v / w)); };
  for (std::size_t k = 0; k < n; ++k)
    cells[static_cast<std::size_t>(cell(e.disks[k].y)) * m + cell(e.disks[k].x)].push_back(k);
  const double s2 = gas.sigma * gas.sigma * (1.0 - 1e-9);  // contact within round-off is allowed
  for (std::size_t k = 0; k < n; ++k) {
    const auto& a = e.disks[k];
    const int ci = cell(a.x), cj = cell(a.y);
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        const int i2 = (ci + di + m) % m, j2 = (cj + dj + m) % m;
        for (std::size_t q : cells[static_cast<std::size_t>(j2) * m + i2]) {
          if (q <= k) continue;
          double dx = std::abs(e.disks[q].x - a.x), dy = std::abs(e.disks[q].y - a.y);
          dx = std::min(dx, L - dx), dy = std::min(dy, L - dy);
          if (dx * dx + dy * dy < s2)
            refuse(fmt::format("disks {} and {} overlap (centres {:.6g} sigma apart)", k, q,
                               std::sqrt(dx * dx + dy * dy) / gas.sigma));
        }
      }
  }
}

// `extends`: as for open_checkpoint (the checkpoint's case, if the run extends it).
void read_checkpoint(const std::filesystem::path& file, const cases::CaseDocument& c,
                     md::EngineState& e, RunnerState& r,
                     std::optional<cases::CaseDocument>* extends = nullptr) {
  // Which older format, if any: the last byte of the magic word.
  char word[8] = {};
  std::ifstream(file, std::ios::binary).read(word, 8);
  const char* older = word[7] == '3'   ? kMagicFormat3
                      : word[7] == '4' ? kMagicFormat4
                                       : kMagicFormat5;
  bool is_older = false;
  std::ifstream i =
      open_checkpoint(file, kMagic, "md", c, kExtensionKeys, extends, older, &is_older);
  const int format = is_older ? older[7] - '0' : 6;
  const bool format3 = format == 3;
  get_vec(i, e.disks);
  get_vec(i, e.counts);
  get(i, e.scale), get(i, e.time_before), get(i, e.energy_ref), get(i, e.stats);
  get(i, r.last_virial), get(i, r.last_time);
  r.wall_seconds = 0;
  if (!format3) get(i, r.wall_seconds);
  // Counts bounded by the bytes left (io/binary.hpp): a row holds 10 doubles and 3 lengths at
  // least, a snapshot 2 doubles and 8 lengths.
  std::uint64_t n = io::get_count(i, 13 * sizeof(double));
  r.rows.resize(n);
  for (auto& row : r.rows) {
    get(i, row.collisions), get(i, row.time), get(i, row.energy), get(i, row.hcs_collisions);
    get(i, row.hcs_time), get(i, row.pressure), get(i, row.kurtosis), get(i, row.px),
        get(i, row.py), get(i, row.flow_energy);
    row.density_variance_cg = NAN;
    if (format >= 5) get(i, row.density_variance_cg);
    get_vec(i, row.rho), get_vec(i, row.wpar), get_vec(i, row.wperp);
    if (format >= 6)
      get_vec(i, row.signed_parts);
    else
      row.signed_parts.assign(6 * row.rho.size(), NAN);
  }
  n = io::get_count(i, 10 * sizeof(double));
  r.snapshots.resize(n);
  for (auto& s : r.snapshots) {
    get(i, s.collisions), get(i, s.time);
    get_vec(i, s.x), get_vec(i, s.y), get_vec(i, s.vx), get_vec(i, s.vy);
    get_vec(i, s.nu), get_vec(i, s.wx), get_vec(i, s.wy), get_vec(i, s.theta);
  }
  if (c.get_float("output.heat_moment_interval") > 0) {
    get(i, e.heat);
    get_vec(i, r.heat_samples);
  }
  if (c.get_float("md.tc") > 0) {
    e.tc = c.get_float("md.tc");
    get_vec(i, e.last_collision);
    get(i, e.tc_elastic);
  }
  if (!i) throw cases::CaseError({{file.string(), "", "truncated or corrupt checkpoint"}});
  if (r.rows.empty()) throw cases::CaseError({{file.string(), "", "checkpoint without a row"}});
  check_md_state(e, c, file.string());
}

// summary.json's "resumed" for a run of case c resumed from a checkpoint whose outputs so
// far are rs: where it resumed, and whether it repeats the uninterrupted run of c exactly.
// `extends`: the checkpoint's case if it differs from c (then only in kExtensionKeys: the
// run is extended; check_extension: CaseError for what can no longer be done, and `change`
// receives what the extension changes, for the report on stderr).
nlohmann::json resume_record(const cases::CaseDocument& c,
                             const std::optional<cases::CaseDocument>& extends,
                             const RunnerState& rs, std::string& change) {
  const Row& at = rs.rows.back();
  nlohmann::json j = {{"at_collisions", at.collisions}, {"at_time", at.time}};
  if (!extends) {
    // Every checkpoint is taken where the run of its own case resynchronises, except one that
    // a stop request took within a chunk (RunStop::kInterrupted): at no multiple of
    // md.series_interval.
    const double q = at.collisions / c.get_float("md.series_interval");
    j["exact"] = std::abs(q - std::round(q)) < 1e-9;
    return j;
  }
  const bool by_collisions = c.get_string("md.end.unit") == "collisions";
  const double old_end = extends->get_float("md.end.value");
  const RunPosition pos{.collisions = at.collisions, .tau = NAN, .time = at.time};
  const double done = pos.in(c.get_string("md.end.unit"));
  change = check_extension(c, *extends, "md.end.value", pos, rs.snapshots.size());
  // The run of c resynchronises where the old run did, except at the old end when that
  // cut a chunk of md.series_interval short (an end by time always does) and c goes on.
  const double q = old_end / c.get_float("md.series_interval");
  const bool at_old_end = done >= old_end * (1 - 1e-12);
  j["extended_from_end"] = old_end;
  j["exact"] = !at_old_end || c.get_float("md.end.value") == old_end ||
               (by_collisions && std::abs(q - std::round(q)) < 1e-9);
  return j;
}

// Inelastic collapse (Luding & McNamara 1998): a few disks collide ever faster while the
// clock stands still. Detected over a chunk of dc collisions per particle taking physical
// time dt: collapse if the gas collides kCollapseRate times faster than the Enskog frequency
// omega(E) of its mean energy, or the clock did not advance at all. Measured in md-quick to
// C = 2 000 (clusters and vortices), the ratio of the two stays within [0.43, 1.04] row by row
// (the flow's share of E lowers it); a collapsing chain raises it without bound (md-quick at
// constant eps = 0.1: the clock stands at t = 0.7489 from C = 2 on).
constexpr double kCollapseRate = 1000.0;

std::optional<std::string> collapse_report(const physics::Gas& gas, const Row& row, double dc,
                                           double dt, double tc) {
  if (!(dc > 0)) return std::nullopt;
  const double expected = dc / gas.collision_frequency(row.energy);  // E = T per disk in 2D
  if (dt > expected / kCollapseRate) return std::nullopt;
  return fmt::format(
      "failed: inelastic collapse at C = {:.6g}, t = {:.8g}: {:.4g} collisions per particle in "
      "physical time {:.3g}, {} the Enskog rate of the gas's energy (E/E0 = {:.4g}); "
      "{}",
      row.collisions, row.time, dc, dt,
      dt > 0 ? fmt::format("{:.3g} times", expected / dt) : std::string("infinitely more than"),
      row.energy / gas.T0,
      tc > 0 ? fmt::format("md.tc = {:g} did not prevent it (a larger md.tc does)", tc)
             : std::string("md.tc > 0 (the TC model of Luding & McNamara) prevents it"));
}

}  // namespace

md::EngineState read_md_checkpoint(const std::filesystem::path& dir, const cases::CaseDocument& c) {
  md::EngineState st;
  RunnerState rs;
  read_checkpoint(dir / "checkpoint.bin", c, st, rs);
  return st;
}

void run_md(const cases::CaseDocument& c, const RunOptions& opts, const io::OutputDir& od) {
  const auto wall0 = std::chrono::steady_clock::now();
  const physics::Gas gas = cases::make_gas(c);
  const auto model = cases::make_collision_model(c);
  const auto hcs = model->hcs(gas);
  const auto n = static_cast<std::size_t>(c.get_int("gas.N"));
  const double L = gas.box_side(static_cast<double>(n)), area = L * L, density = n / area;
  const std::string case_text = c.to_toml();
  const bool by_collisions = c.get_string("md.end.unit") == "collisions";
  const double end = c.get_float("md.end.value");
  const double interval = c.get_float("md.series_interval");
  const double ckpt_interval = c.get_float("md.checkpoint_interval");
  const auto snap_at = c.get_float_array("output.snapshots");
  const bool snap_by_time = c.get_string("output.snapshot_unit") == "time";  // or collisions
  std::vector<int> modes;
  for (auto m : c.get_int_array("output.modes")) modes.push_back(static_cast<int>(m));
  const auto grid = c.get_int_array("output.fields_grid");
  const int gx = grid.empty() ? 0 : static_cast<int>(grid[0]);
  const int gy = grid.empty() ? 0 : static_cast<int>(grid[1]);
  const int boxes = physics::coarse_boxes_per_side(
      L, c.get_float("output.coarse_grain") * gas.mean_free_path());
  const double thermal_variance = gas.structure_factor0() * boxes * boxes / static_cast<double>(n);
  const double heat_interval = c.get_float("output.heat_moment_interval");

  RunnerState rs;
  std::unique_ptr<md::Engine> engine;
  nlohmann::json resumed;  // summary.json's "resumed" (null: not resumed)
  if (!opts.resume_dir.empty()) {
    md::EngineState st;
    std::optional<cases::CaseDocument> extends;
    read_checkpoint(od.final_path("checkpoint.bin"), c, st, rs, &extends);
    std::string change;
    resumed = resume_record(c, extends, rs, change);
    engine = std::make_unique<md::Engine>(L, gas.sigma, gas.mass, *model, st);
    if (!opts.quiet)
      fmt::print(stderr, "md {}: resuming at C = {:.6g}{}\n", c.name(),
                 resumed["at_collisions"].get<double>(),
                 !extends
                     ? std::string()
                     : fmt::format("{} ({})", change,
                                   resumed["exact"].get<bool>()
                                       ? "the same as an uninterrupted run of the new case"
                                       : "not bit for bit an uninterrupted run to the new end: "
                                         "the old end cut a series interval short"));
  } else {
    auto disks = md::initial_disks(n, L, gas.sigma, gas.T0, gas.mass,
                                   static_cast<std::uint64_t>(c.get_int("seed")));
    if (const auto kind = c.get_string("md.initial.kind"); kind == "equilibrated")
      disks = md::equilibrated_disks(disks, L, gas.sigma, gas.T0, gas.mass,
                                     c.get_float("md.initial.melt"));
    else if (kind == "temperature_mode")
      md::add_temperature_wave(disks, L, c.get_float("md.initial.amplitude"),
                               static_cast<int>(c.get_int("md.initial.mode_index")));
    else if (kind == "heat_mode")
      md::add_heat_wave(disks, L, gas.sigma, c.get_float("md.initial.amplitude"),
                        c.get_float("md.initial.amplitude") * gas.isobaric_density_response(),
                        gas.thermal_diffusivity(),
                        static_cast<int>(c.get_int("md.initial.mode_index")));
    else if (kind != "lattice")
      md::add_velocity_wave(
          disks, L, gas.T0, gas.mass,
          kind == "shear_mode" ? md::VelocityWave::kShear : md::VelocityWave::kLongitudinal,
          c.get_float("md.initial.amplitude"),
          static_cast<int>(c.get_int("md.initial.mode_index")));
    engine = std::make_unique<md::Engine>(L, gas.sigma, gas.mass, *model, disks);
    if (heat_interval > 0) engine->enable_heat_moment(heat_interval);
    if (const double tc = c.get_float("md.tc"); tc > 0) engine->enable_tc_model(tc);
  }
  auto& e = *engine;
  e.set_stop_check(&stop_requested);  // a long chunk stops within ~0.1 s of a SIGTERM
  // Wall time: of the earlier parts (from the checkpoint) and of this one.
  const double wall_before = rs.wall_seconds;
  auto wall_this_part = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  };
  // C of the checkpoint on disk (an extension's holds the old case: it is written anew).
  double checkpoint_at = resumed.is_null() || resumed.contains("extended_from_end")
                             ? -1.0
                             : e.collisions_per_particle();
  auto checkpoint = [&] {
    rs.wall_seconds = wall_before + wall_this_part();
    write_checkpoint(od, case_text, e.state(), rs);
    checkpoint_at = e.collisions_per_particle();
  };
  auto record = [&] {
    if (heat_interval > 0) {
      const auto g = e.take_heat_moment_samples();
      rs.heat_samples.insert(rs.heat_samples.end(), g.begin(), g.end());
    }
    const std::vector<md::Disk> disks = e.disks();  // id order, all at the current time
    Row row{};
    row.collisions = e.collisions_per_particle();
    row.time = e.physical_time();
    row.energy = e.energy_per_particle();
    row.hcs_collisions = gas.T0 * hcs->temperature_ratio_at_tau(2.0 * row.collisions);
    row.hcs_time = gas.T0 * hcs->temperature_ratio(row.time);
    const double dt = row.time - rs.last_time;
    row.pressure =
        dt > 0 ? density * row.energy + (e.stats().virial - rs.last_virial) / (2.0 * area * dt)
               : NAN;
    rs.last_virial = e.stats().virial;
    rs.last_time = row.time;
    double v2 = 0, v4 = 0;
    const double s = e.velocity_scale();
    for (const auto& d : disks) {
      const double q = s * s * (d.ux * d.ux + d.uy * d.uy);
      v2 += q;
      v4 += q * q;
    }
    row.kurtosis = v4 * n / (v2 * v2);
    e.total_momentum(row.px, row.py);
    std::optional<CoarseFields> cg;
    if (gx > 0) cg = coarse_grain(e, disks, gas.mass, gx, gy);
    row.flow_energy = cg ? cg->flow_energy : NAN;
    {  // var(nu) over the coarse-graining boxes (the fields grid's, if it is the same)
      std::optional<CoarseFields> boxed;
      if (!(cg && gx == boxes && gy == boxes)) boxed = coarse_grain(e, disks, gas.mass, boxes, boxes);
      const auto& nu = boxed ? boxed->nu : cg->nu;
      double var = 0.0;
      for (double v : nu) var += (v - 1.0) * (v - 1.0);
      row.density_variance_cg = var / static_cast<double>(nu.size());
    }
    const double vt = std::sqrt(2.0 * row.energy / gas.mass);  // thermal speed: reduced w = u / v_T
    for (int l : modes) {
      const double k = 2.0 * std::numbers::pi * l / L;
      std::complex<double> r = 0, wx = 0, wy = 0;
      for (const auto& d : disks) {
        const auto ph = std::polar(1.0, -k * d.x);
        r += ph;
        wx += s * d.ux / vt * ph;
        wy += s * d.uy / vt * ph;
      }
      // sum e^{-i k x} = sum cos(k x) - i sum sin(k x): cos part 2 re / N, sin part -2 im / N.
      for (const auto& z : {r, wx, wy})
        row.signed_parts.insert(row.signed_parts.end(), {2.0 * z.real() / n, -2.0 * z.imag() / n});
      row.rho.push_back(2.0 * std::abs(r) / n);
      row.wpar.push_back(2.0 * std::abs(wx) / n);
      row.wperp.push_back(2.0 * std::abs(wy) / n);
    }
    const double row_energy = row.energy;
    rs.rows.push_back(std::move(row));
    while (rs.snapshots.size() < snap_at.size() &&
           (snap_by_time ? rs.rows.back().time : rs.rows.back().collisions) >=
               snap_at[rs.snapshots.size()]) {
      SnapshotData sn{
          e.collisions_per_particle(), e.physical_time(), {}, {}, {}, {}, {}, {}, {}, {}};
      if (cg) {  // reduced velocity w = u / v_T as in hydro; T per particle
        const double vt = std::sqrt(2.0 * row_energy / gas.mass);
        sn.nu = cg->nu;
        sn.theta = cg->T;
        for (std::size_t q = 0; q < cg->ux.size(); ++q) {
          sn.wx.push_back(cg->ux[q] / vt);
          sn.wy.push_back(cg->uy[q] / vt);
        }
      }
      for (const auto& d : disks) {
        sn.x.push_back(d.x);
        sn.y.push_back(d.y);
        sn.vx.push_back(s * d.ux);
        sn.vy.push_back(s * d.uy);
      }
      rs.snapshots.push_back(std::move(sn));
    }
  };
  if (rs.rows.empty()) {
    e.resync();
    record();
  }
  Progress reporter(opts.quiet);
  auto coll_report = e.stats().collisions;  // at the previous progress report
  const auto coll0 = e.stats().collisions;
  double next_ckpt =
      ckpt_interval > 0
          ? (std::floor(e.collisions_per_particle() / ckpt_interval) + 1) * ckpt_interval
          : INFINITY;
  std::string status = "completed";
  auto progress = [&] {
    return by_collisions ? e.collisions_per_particle() / end : e.physical_time() / end;
  };
  reporter.start_at(std::min(1.0, progress()));  // a resumed run's earlier parts
  while (progress() < 1.0) {
    if (stop_requested()) {
      status = "interrupted";
      break;
    }
    // One chunk: the collisions to the next multiple of the interval (or the end).
    const double c_now = e.collisions_per_particle();
    double c_next = (std::floor(c_now / interval + 1e-9) + 1) * interval;
    if (by_collisions) c_next = std::min(c_next, end);
    const auto todo = static_cast<std::uint64_t>(std::llround((c_next - c_now) * n / 2.0));
    const double t_now = e.physical_time();
    const auto stop = e.run(std::max<std::uint64_t>(todo, 1), by_collisions ? INFINITY : end);
    if (stop == md::RunStop::kNoEvents) {
      status = "failed: no events left";
      break;
    }
    e.resync();
    record();
    if (stop == md::RunStop::kInterrupted) {  // within the chunk: the loop's check says so
      status = "interrupted";
      break;
    }
    if (stop == md::RunStop::kTime) break;  // at t_end exactly
    if (const auto collapse =
            collapse_report(gas, rs.rows.back(), e.collisions_per_particle() - c_now,
                            e.physical_time() - t_now, c.get_float("md.tc"))) {
      status = *collapse;
      break;
    }
    if (e.collisions_per_particle() >= next_ckpt) {
      checkpoint();
      next_ckpt += ckpt_interval;
    }
    if (reporter.due()) {
      const double rate =
          static_cast<double>(e.stats().collisions - coll_report) / reporter.seconds_since_report();
      reporter.report(fmt::format("md {}: C = {:.6g} collisions/particle, E/E0 = {:.4g}, "
                                  "{:.3g} collisions/s",
                                  c.name(), e.collisions_per_particle(),
                                  e.energy_per_particle() / gas.T0, rate),
                      std::min(1.0, progress()));
      coll_report = e.stats().collisions;
    }
  }
  reporter.finish();
  // The last checkpoint: of an interrupted run, to resume it; of a completed one, to extend it.
  if ((status == "interrupted" || status == "completed") &&
      e.collisions_per_particle() != checkpoint_at)
    checkpoint();
  const double wall = wall_this_part();

  // --- outputs ---
  const auto& st = e.stats();
  nlohmann::json j = provenance(c, opts);
  j["module"] = "md";
  j["status"] = status;
  j["N"] = n;
  j["box_side_sigma"] = L;
  j["cells"] = {{"per_side", e.cells_per_side()}, {"width_sigma", e.cell_width() / gas.sigma}};
  j["coarse_grain"] = {{"boxes_per_side", boxes},
                       {"box_l0", L / boxes / gas.mean_free_path()},
                       {"disks_per_box", static_cast<double>(n) / (boxes * boxes)},
                       {"thermal_variance", thermal_variance}};
  j["milestones_collisions"] = cluster_milestones(rs.rows, thermal_variance);
  j["final"] = {{"collisions_per_particle", e.collisions_per_particle()},
                {"time", e.physical_time()},
                {"E_over_E0", e.energy_per_particle() / gas.T0},
                {"E_over_E_HCS_collisions", rs.rows.back().energy / rs.rows.back().hcs_collisions},
                {"momentum", {rs.rows.back().px, rs.rows.back().py}},
                {"velocity_scale", e.velocity_scale()}};
  j["events"] = {{"collisions", st.collisions},
                 {"cell_crossings", st.cell_crossings},
                 {"stale_predictions", st.invalid_events},
                 {"rescalings", st.rescalings}};
  if (const double tc = c.get_float("md.tc"); tc > 0)
    j["tc_model"] = {{"tc", tc}, {"elastic_collisions", e.tc_elastic_collisions()}};
  nlohmann::json snaps = nlohmann::json::array();
  for (const auto& sn : rs.snapshots)
    snaps.push_back({{"collisions", sn.collisions}, {"time", sn.time}});
  j["snapshots"] = snaps;
  j["snapshots_not_reached"] = snapshots_not_reached(
      c, rs.snapshots.size(), status,
      {.collisions = e.collisions_per_particle(), .tau = NAN, .time = e.physical_time()}, opts);
  j["wall_time_s"] = wall_before + wall;  // all parts of a resumed run
  j["wall_time_this_session_s"] = wall;
  if (!resumed.is_null()) j["resumed"] = resumed;
  j["collisions_per_second_this_session"] = (st.collisions - coll0) / wall;
  e.synchronise();
  j["min_separation_over_sigma"] = e.min_separation();
  if (heat_interval > 0)
    j["heat_moment"] = {{"interval", heat_interval}, {"samples", rs.heat_samples.size() / 2}};
  // summary.json goes first and comes back last: a run killed between the two leaves no
  // summary that contradicts results.h5 (a resumed run's old "interrupted" beside a new
  // "completed"), only its checkpoint, from which --resume writes both again.
  std::filesystem::remove(od.final_path("summary.json"));
  if (c.get_bool("output.hdf5")) {
    {
      io::Hdf5File h5(od.partial("results.h5"));
      write_provenance(h5, c, opts);
      h5.attribute("/", "module", std::string("md"));
      h5.attribute("/", "status", status);
      h5.attribute("/", "N", static_cast<long long>(n));
      h5.attribute("/", "box_side_sigma", L);
      h5.attribute("/", "collision_model", model->name());
      h5.attribute("/", "delta", model->delta(gas));
      h5.attribute("/", "q0", c.has("collision.q0") ? c.get_float("collision.q0") : 0.0);
      h5.create_group("/series");
      auto col = [&](auto get) {
        std::vector<double> v;
        for (const auto& r : rs.rows) v.push_back(get(r));
        return v;
      };
      h5.write("/series/collisions", col([](const Row& r) { return r.collisions; }));
      h5.write("/series/time", col([](const Row& r) { return r.time; }));
      h5.write("/series/E", col([](const Row& r) { return r.energy; }));
      h5.write("/series/E_HCS_at_collisions", col([](const Row& r) { return r.hcs_collisions; }));
      h5.write("/series/E_HCS_at_time", col([](const Row& r) { return r.hcs_time; }));
      h5.write("/series/pressure", col([](const Row& r) { return r.pressure; }));
      h5.write("/series/kurtosis", col([](const Row& r) { return r.kurtosis; }));
      h5.write("/series/momentum_x", col([](const Row& r) { return r.px; }));
      h5.write("/series/momentum_y", col([](const Row& r) { return r.py; }));
      h5.write("/series/density_variance_cg",
               col([](const Row& r) { return r.density_variance_cg; }));
      if (gx > 0) h5.write("/series/flow_energy", col([](const Row& r) { return r.flow_energy; }));
      if (!modes.empty()) {
        std::vector<double> idx(modes.begin(), modes.end()), rho, wpar, wperp;
        for (const auto& r : rs.rows) {
          rho.insert(rho.end(), r.rho.begin(), r.rho.end());
          wpar.insert(wpar.end(), r.wpar.begin(), r.wpar.end());
          wperp.insert(wperp.end(), r.wperp.begin(), r.wperp.end());
        }
        h5.write("/series/mode_index", idx);
        h5.write("/series/rho_k", rho, rs.rows.size(), modes.size());
        h5.write("/series/w_par", wpar, rs.rows.size(), modes.size());
        h5.write("/series/w_perp", wperp, rs.rows.size(), modes.size());
        // The signed parts: f = a cos(k x) + b sin(k x), as hydro's.
        const char* names[] = {"rho_k_cos", "rho_k_sin", "w_par_cos",
                               "w_par_sin", "w_perp_cos", "w_perp_sin"};
        for (std::size_t q = 0; q < 6; ++q) {
          std::vector<double> v;
          for (const auto& r : rs.rows)
            for (std::size_t m = 0; m < modes.size(); ++m) v.push_back(r.signed_parts[6 * m + q]);
          h5.write(std::string("/series/") + names[q], v, rs.rows.size(), modes.size());
        }
      }
      if (heat_interval > 0) {
        // Sample k at time t0 + k interval; t0 = 0 (the run's start: G = 0 there).
        h5.create_group("/heat_moment");
        h5.attribute("/heat_moment", "interval", heat_interval);
        h5.attribute("/heat_moment", "t0", 0.0);
        h5.attribute("/heat_moment", "area", area);
        h5.write("/heat_moment/G", rs.heat_samples, rs.heat_samples.size() / 2, 2);
      }
      h5.create_group("/snapshots");
      h5.write_indices("/particle_vertices", n);  // the disks as points (particles.xdmf)
      for (std::size_t q = 0; q < rs.snapshots.size(); ++q) {
        const auto& sn = rs.snapshots[q];
        const std::string g = fmt::format("/snapshots/{:03d}", q);
        h5.create_group(g);
        h5.attribute(g, "collisions", sn.collisions);
        h5.attribute(g, "time", sn.time);
        h5.write(g + "/x", sn.x);
        h5.write(g + "/y", sn.y);
        h5.write(g + "/vx", sn.vx);
        h5.write(g + "/vy", sn.vy);
        // The same as 3-vectors, for ParaView (particles.xdmf, fields.xdmf).
        h5.write_vectors(g + "/position", sn.x, sn.y, {sn.x.size()});
        h5.write_vectors(g + "/v", sn.vx, sn.vy, {sn.x.size()});
        if (!sn.nu.empty()) {
          const auto rows = static_cast<std::size_t>(gy), cols = static_cast<std::size_t>(gx);
          h5.write(g + "/nu", sn.nu, rows, cols);
          h5.write(g + "/wx", sn.wx, rows, cols);
          h5.write(g + "/wy", sn.wy, rows, cols);
          h5.write(g + "/T", sn.theta, rows, cols);
          h5.write_vectors(g + "/w", sn.wx, sn.wy, {rows, cols});
        }
      }
      h5.close();
    }
    od.commit("results.h5");
    // XDMF beside it (io/xdmf.hpp), Time = collisions per particle: the disks as points with
    // their velocity, and (with output.fields_grid) the coarse-grained fields as cells.
    io::Xdmf points("results.h5", "sigma", "collisions per particle C");
    io::Xdmf fields("results.h5", "sigma", "collisions per particle C");
    for (std::size_t q = 0; q < rs.snapshots.size(); ++q) {
      const auto& sn = rs.snapshots[q];
      const std::string g = fmt::format("/snapshots/{:03d}", q);
      const io::Xdmf::Info info = {{"collisions", sn.collisions}, {"time", sn.time}};
      points.add_points(g, sn.collisions, info, sn.x.size(), "/particle_vertices", "position",
                        {"vx", "vy"}, {"v"});
      if (!sn.nu.empty())
        fields.add_cells(g, sn.collisions, info, gx, gy, L / gx, L / gy, {"nu", "T", "wx", "wy"},
                         {"w"});
    }
    od.write_text("particles.xdmf", points.text());
    if (gx > 0) od.write_text("fields.xdmf", fields.text());
  }
  // A resumed run's case (an extended run's: the new one) replaces case.toml, before
  // summary.json (written last: a completed run is one whose case.toml and summary.json say so).
  if (!resumed.is_null()) od.write_text("case.toml", case_text);
  od.write_text("summary.json", j.dump(2) + "\n");
  if (!opts.quiet)
    fmt::print(stderr,
               "md {}: {} at C = {:.6g} collisions per particle, E/E0 = {:.4g}, {} collisions in "
               "{:.1f} s\n",
               c.name(), status, e.collisions_per_particle(), e.energy_per_particle() / gas.T0,
               st.collisions - coll0, wall);
  if (status == "interrupted") throw Interrupted();
  if (status != "completed") throw std::runtime_error("md run " + status + " (outputs written)");
}

const std::vector<std::string>& md_extension_keys() {
  return kExtensionKeys;
}

}  // namespace viscogas::app
