// `viscogas bench md`: collisions per second and bytes per particle at N = 1e4 and 1e5
// (or the N of --sizes), elastic and viscoelastic, phi = 0.2 (physics.md s.1; --phi for
// others). Prints what it measured.
//
// The speed of a shared machine varies from one minute to the next (here by up to 40%), so
// with --repeat R every configuration is measured R times, the configurations taking turns,
// and the best, median and worst rate are printed.
//
// The line "engine CPU seconds" gives the processor time of the measured engine work
// alone (no setup, no melting of the lattice, no memory probes): tools/md_ab.sh compares
// two builds by it.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <functional>
#include <memory>
#include <random>
#include <span>
#include <string>
#include <viscogas/app/bench.hpp>
#include <viscogas/app/run.hpp>
#include <viscogas/cases/case_physics.hpp>
#include <viscogas/md/engine.hpp>

namespace viscogas::app {

namespace {

// The machine's memory latency now: nanoseconds per load in a chain of dependent loads
// (each address read from the line before) over `bytes` of 64-byte lines in a random cyclic
// order, as the md engine's accesses at large N are (the next disk, its cells, the disks in
// them). On the virtual machines this was developed on, the latency jumps between 4 and
// 8 MB (the share of the last-level cache the machine gets) and the jump moves with the
// neighbours' load; printed with the rates so that rates of different hours can be told
// apart from changes of the engine.
double dependent_load_ns(std::size_t bytes) {
  struct alignas(64) Line {
    std::size_t next;
  };
  const std::size_t n = std::max<std::size_t>(bytes / sizeof(Line), 2);
  std::vector<Line> lines(n);
  // Sattolo's shuffle: a single cycle through all lines.
  std::vector<std::size_t> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = k;
  std::mt19937_64 rng(7);
  for (std::size_t k = n - 1; k > 0; --k)
    std::swap(order[k], order[std::uniform_int_distribution<std::size_t>(0, k - 1)(rng)]);
  for (std::size_t k = 0; k < n; ++k) lines[order[k]].next = order[(k + 1) % n];
  std::size_t at = order[0];
  for (std::size_t k = 0; k < n; ++k) at = lines[at].next;  // touch every line once
  const std::size_t steps = 1'000'000;
  const auto t0 = std::chrono::steady_clock::now();
  for (std::size_t k = 0; k < steps; ++k) at = lines[at].next;
  const double ns =
      std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
  if (at == n) std::abort();  // never: keeps the chain from being optimised away
  return ns / steps;
}

// One line: the latency in 1 MB (where the engine's data at N = 1e4 fit) and 12 MB (N = 1e5).
std::string memory_latency() {
  return fmt::format("dependent loads {:.0f} ns in 1 MB, {:.0f} ns in 12 MB",
                     dependent_load_ns(std::size_t{1} << 20), dependent_load_ns(12u << 20));
}

// Processor time of this process so far, seconds.
double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// What one measurement found.
struct MdSample {
  double rate, bytes_per_particle, stale, crossings;
  double cpu;  // processor seconds of the measured engine work
};

// Collisions per second over `chunks` x 10 collisions per particle from where `parts` are:
// engines (boxes) of equal size, stepped in turns, `visit` collisions each per turn (one box:
// all at once), each resynchronised every 10 of its own collisions per particle, as md runs
// with md.series_interval = 10 are.
MdSample measure(std::span<md::Engine> parts, int chunks, std::uint64_t visit = UINT64_MAX) {
  using clock = std::chrono::steady_clock;
  const auto totals = [&parts] {
    std::array<std::uint64_t, 3> t{};  // collisions, stale events, cell crossings
    for (const auto& e : parts) {
      t[0] += e.stats().collisions;
      t[1] += e.stats().invalid_events;
      t[2] += e.stats().cell_crossings;
    }
    return t;
  };
  const auto before = totals();
  const std::uint64_t resync_every = 10 * parts.front().size() / 2;
  const std::uint64_t per_box = static_cast<std::uint64_t>(chunks) * resync_every;
  const double cpu0 = cpu_seconds();
  const auto t0 = clock::now();
  std::vector<std::uint64_t> box_done(parts.size(), 0);
  while (box_done.front() < per_box) {
    for (std::size_t b = 0; b < parts.size(); ++b) {
      // One visit: `visit` collisions, through this box's own resyncs.
      for (std::uint64_t left = std::min(visit, per_box - box_done[b]); left > 0;) {
        const std::uint64_t k = std::min(left, resync_every - box_done[b] % resync_every);
        parts[b].run(k);
        box_done[b] += k;
        left -= k;
        if (box_done[b] % resync_every == 0) parts[b].resync();
      }
    }
  }
  const double secs = std::chrono::duration<double>(clock::now() - t0).count();
  const double cpu = cpu_seconds() - cpu0;
  const auto after = totals();
  std::size_t n = 0, bytes = 0;
  for (const auto& e : parts) {
    n += e.size();
    bytes += e.memory_bytes();
  }
  const auto done = static_cast<double>(after[0] - before[0]);
  return {done / secs, static_cast<double>(bytes) / static_cast<double>(n),
          static_cast<double>(after[1] - before[1]) / done,
          static_cast<double>(after[2] - before[2]) / done, cpu};
}

// The benches' homogeneous gas: n disks (sigma = m = T0 = 1) from the initial lattice,
// melted by `melt` collisions per particle.
md::Engine melted_gas(const physics::Gas& gas, const physics::CollisionModel& model, std::size_t n,
                      std::uint64_t seed = 1, std::uint64_t melt = 10) {
  const double L = gas.box_side(static_cast<double>(n));
  md::Engine e(L, 1.0, 1.0, model, md::initial_disks(n, L, 1.0, 1.0, 1.0, seed));
  e.run(melt * n / 2);
  return e;
}

// The collision models the homogeneous-gas benches measure: elastic, and viscoelastic with
// the paper's parameters.
const std::array<const physics::CollisionModel*, 2>& bench_models() {
  static const physics::ElasticModel elastic;
  static const physics::ViscoelasticModel visco(physics::ViscoelasticParams{});
  static const std::array<const physics::CollisionModel*, 2> models{&elastic, &visco};
  return models;
}

// The state of an md run's last checkpoint, with its case's gas and collision model.
struct CheckpointedGas {
  physics::Gas gas;
  std::unique_ptr<physics::CollisionModel> model;
  md::EngineState state;
  double box_side() const { return gas.box_side(static_cast<double>(state.disks.size())); }
  double collisions_per_particle() const {
    return 2.0 * static_cast<double>(state.stats.collisions) /
           static_cast<double>(state.disks.size());
  }
};
CheckpointedGas load_checkpointed_gas(const std::string& dir) {
  const auto c = cases::load_case((std::filesystem::path(dir) / "case.toml").string());
  return {cases::make_gas(c), cases::make_collision_model(c), read_md_checkpoint(dir, c)};
}

struct Config {
  std::size_t n;
  std::string model;
  std::function<MdSample()> sample;  // builds a fresh engine and measures it
};

// Measures every configuration `repeat` times, in turns, and prints one row each (with its
// label, if given), then the memory latency after them. Returns the median rates.
std::vector<double> measure_all(const std::vector<Config>& configs, int repeat,
                                const std::vector<std::string>& labels = {}) {
  const auto label = [&](std::size_t c) {
    return labels.empty() ? std::string() : fmt::format(" {:>28}", labels[c]);
  };
  const std::string label_head = labels.empty() ? "" : fmt::format(" {:>28}", "layout");
  if (repeat == 1) {
    fmt::print("{:>8} {:>14}{} {:>16} {:>18} {:>16} {:>18}\n", "N", "model", label_head,
               "collisions/s", "bytes/particle", "stale per coll.", "crossings/coll.");
  } else {
    fmt::print("{:>8} {:>14}{} {:>34} {:>16} {:>16} {:>16}\n", "N", "model", label_head,
               fmt::format("collisions/s best, median, worst ({} runs)", repeat), "bytes/particle",
               "stale per coll.", "crossings/coll.");
  }
  std::fflush(stdout);
  std::vector<std::vector<MdSample>> got(configs.size());
  for (int r = 0; r < repeat; ++r) {
    if (r > 0)  // (the first round starts right after "memory before")
      fmt::print(stderr, "bench md: round {} of {} (memory now: {})\n", r + 1, repeat,
                 memory_latency());
    for (std::size_t c = 0; c < configs.size(); ++c) got[c].push_back(configs[c].sample());
  }
  std::vector<double> medians;
  for (std::size_t c = 0; c < configs.size(); ++c) {
    auto& s = got[c];
    std::sort(s.begin(), s.end(),
              [](const MdSample& a, const MdSample& b) { return a.rate > b.rate; });
    const auto& m = s[s.size() / 2];
    medians.push_back(m.rate);
    const std::string rate =
        repeat == 1 ? fmt::format("{:>16.3e}", s[0].rate)
                    : fmt::format("{:>34}", fmt::format("{:.3e}  {:.3e}  {:.3e}", s.front().rate,
                                                        m.rate, s.back().rate));
    fmt::print("{:>8} {:>14}{} {} {:>{}.0f} {:>16.3f} {:>{}.2f}\n", configs[c].n, configs[c].model,
               label(c), rate, m.bytes_per_particle, repeat == 1 ? 18 : 16, m.stale, m.crossings,
               repeat == 1 ? 18 : 16);
  }
  fmt::print("memory after: {}\n", memory_latency());
  double cpu = 0;
  for (const auto& s : got)
    for (const auto& m : s) cpu += m.cpu;
  fmt::print("engine CPU seconds: {:.3f} (the {} measurements above, without setup and probes)\n",
             cpu, configs.size() * static_cast<std::size_t>(repeat));
  return medians;
}

}  // namespace

int bench_md_split(bool quick, int repeat, const std::vector<std::size_t>& sizes, int split,
                   const std::vector<std::uint64_t>& visits) {
  fmt::print("viscogas {} bench md --split {}: hard disks, one core\n", version(), split);
  fmt::print("memory before: {}\n", memory_latency());
  const int chunks = quick ? 2 : 10;
  const physics::Gas gas;
  fmt::print(
      "homogeneous gas, phi = 0.2, after 10 collisions per particle melting the lattice;\n"
      "N disks in one box, against {} boxes of N/{} disks each (the same data in all), stepped\n"
      "in turns, K collisions per box per turn: the rate a sector engine of that sector size\n"
      "would reach with no cost for its sectors' exchange or rollbacks (docs/md.md):\n",
      split, split);
  std::vector<Config> configs;
  std::vector<std::string> layouts;
  std::vector<std::size_t> one_box;  // for each configuration, the row of its one box
  const auto& ns = sizes.empty() ? std::vector<std::size_t>{100000} : sizes;
  for (const std::size_t n : ns) {
    for (const physics::CollisionModel* m : bench_models()) {
      configs.push_back({n, m->name(), [&gas, m, n, chunks] {
                           auto e = melted_gas(gas, *m, n);
                           return measure({&e, 1}, chunks);
                         }});
      layouts.push_back("one box");
      const std::size_t base = configs.size() - 1;
      one_box.push_back(base);
      for (const std::uint64_t k : visits) {
        configs.push_back(
            {n, m->name(), [&gas, m, n, split, k, chunks] {
               std::vector<md::Engine> parts;
               for (int b = 0; b < split; ++b)
                 parts.push_back(melted_gas(gas, *m, n / split, 1 + static_cast<std::uint64_t>(b)));
               return measure(parts, chunks, k);
             }});
        layouts.push_back(fmt::format("{} x {}, K = {}", split, n / split, k));
        one_box.push_back(base);
      }
    }
  }
  const auto medians = measure_all(configs, repeat, layouts);
  for (std::size_t c = 0; c < configs.size(); ++c)
    if (one_box[c] != c)
      fmt::print("{:>8} {:>14} {:>28}: {:.3f} x the one box (medians)\n", configs[c].n,
                 configs[c].model, layouts[c], medians[c] / medians[one_box[c]]);
  return 0;
}

int bench_md_spread(const std::string& checkpoint_dir, std::size_t n) {
  fmt::print("viscogas {} bench md --spread: how far the disks missing beyond a line reach\n",
             version());
  // The gas: from an md run's checkpoint, or the homogeneous elastic gas of n disks.
  CheckpointedGas g;
  if (!checkpoint_dir.empty()) {
    g = load_checkpointed_gas(checkpoint_dir);
    fmt::print("from the checkpoint in {} at C = {:.6g} collisions per particle ({} disks, {}):\n",
               checkpoint_dir, g.collisions_per_particle(), g.state.disks.size(), g.model->name());
  } else {
    g.model = std::make_unique<physics::ElasticModel>();
    auto e = melted_gas(g.gas, *g.model, n);
    e.resync();  // (an engine state is one right after a resync)
    g.state = e.state();
    fmt::print("homogeneous elastic gas of {} disks, phi = {}, after 10 collisions per particle:\n",
               n, g.gas.phi);
  }
  const auto& gas = g.gas;
  const auto& st = g.state;
  const std::size_t disks = st.disks.size();
  const double L = g.box_side();
  // B: the same state without the disks of the strip [x_edge, x_edge + gap), the "outside" of
  // a sector engine's domain.
  const double gap = 10.0 * gas.sigma, x_edge = 0.5 * L;
  md::EngineState cut = st;
  cut.disks.clear();
  cut.counts.clear();
  std::vector<long> in_cut(disks, -1);  // each disk's index in B, -1 if removed
  for (std::size_t k = 0; k < disks; ++k) {
    if (st.disks[k].x >= x_edge && st.disks[k].x < x_edge + gap) continue;
    in_cut[k] = static_cast<long>(cut.disks.size());
    cut.disks.push_back(st.disks[k]);
    cut.counts.push_back(st.counts[k]);
  }
  // The distance of a disk at x from the strip, in sigma (periodic).
  const auto from_strip = [&](double x) {
    const auto wrap = [L](double d) { return d - L * std::floor(d / L); };
    return std::min(wrap(x_edge - x), wrap(x - x_edge - gap)) / gas.sigma;
  };
  md::Engine a(L, gas.sigma, gas.mass, *g.model, st), b(L, gas.sigma, gas.mass, *g.model, cut);
  fmt::print(
      "box side {:.1f} sigma; B has the disks of the strip x in [{:.1f}, {:.1f}) removed ({} "
      "disks)\nafter each window both stop at the same time; a disk is reached if its positions "
      "in A and B\ndiffer (by more than 1e-9 sigma); its distance from the strip is taken at the "
      "window's start:\n",
      L, x_edge, x_edge + gap, disks - cut.disks.size());
  fmt::print("{:>28} {:>14} {:>32}\n", "window (collisions/particle)", "disks reached",
             "distance median, 99%, max (sigma)");
  const std::uint64_t c0 = a.stats().collisions;
  for (const double w : {0.25, 0.5, 1.0, 2.0, 4.0, 8.0}) {
    a.run(static_cast<std::uint64_t>(w * static_cast<double>(disks) / 2) -
          (a.stats().collisions - c0));
    const double T = a.physical_time();
    b.run(UINT64_MAX, T);  // no collision limit
    // Positions at T from each disk's own time (velocities are not compared: the disks of A's
    // last collision, at T itself, have new velocities that B's, stopped before T, lack yet).
    const auto sa = a.state(), sb = b.state();
    const auto at = [T](const md::EngineState& s, const md::Disk& d, double& x, double& y) {
      const double te = (T - s.time_before) * s.scale;  // T on the epoch clock
      x = d.x + d.ux * (te - d.t);
      y = d.y + d.uy * (te - d.t);
    };
    std::vector<double> reached;
    for (std::size_t k = 0; k < disks; ++k) {
      if (in_cut[k] < 0) continue;
      double xa, ya, xb, yb;
      at(sa, sa.disks[k], xa, ya);
      at(sb, sb.disks[static_cast<std::size_t>(in_cut[k])], xb, yb);
      double dx = std::fabs(xa - xb), dy = std::fabs(ya - yb);
      dx = std::min(dx, L - dx);
      dy = std::min(dy, L - dy);
      if (dx > 1e-9 * gas.sigma || dy > 1e-9 * gas.sigma)
        reached.push_back(from_strip(st.disks[k].x));
    }
    std::sort(reached.begin(), reached.end());
    const auto q = [&](double f) {
      return reached.empty() ? 0.0
                             : reached[std::min(reached.size() - 1,
                                                static_cast<std::size_t>(f * reached.size()))];
    };
    fmt::print("{:>28.3g} {:>14} {:>32}\n",
               2.0 * static_cast<double>(a.stats().collisions - c0) / disks, reached.size(),
               fmt::format("{:.1f}  {:.1f}  {:.1f}", q(0.5), q(0.99), q(1.0)));
  }
  return 0;
}

int bench_md(bool quick, const std::string& checkpoint_dir, int repeat,
             const std::vector<std::size_t>& sizes, double phi,
             const std::vector<double>& cell_widths) {
  fmt::print("viscogas {} bench md: hard disks, one core\n", version());
  fmt::print("memory before: {}\n", memory_latency());
  const int chunks = quick ? 2 : 10;
  if (!checkpoint_dir.empty()) {
    const auto g = load_checkpointed_gas(checkpoint_dir);
    fmt::print("from the checkpoint in {} at C = {:.6g} collisions per particle (phi = {}):\n",
               checkpoint_dir, g.collisions_per_particle(), g.gas.phi);
    measure_all({{g.state.disks.size(), g.model->name(),
                  [&] {
                    md::Engine e(g.box_side(), g.gas.sigma, g.gas.mass, *g.model, g.state);
                    return measure({&e, 1}, chunks);
                  }}},
                repeat);
    return 0;
  }
  const physics::Gas gas{.phi = phi};
  const auto& ns = sizes.empty() ? kBenchMdSizes : sizes;
  fmt::print("homogeneous gas, phi = {}, after 10 collisions per particle melting the lattice\n",
             phi);
  for (const std::size_t n : ns)  // (cells wider than sigma in dilute gases: cell_width_rule)
    fmt::print("  N = {}: the engine's cells {:.3g} sigma wide\n", n,
               melted_gas(gas, *bench_models()[0], n, 1, 0).cell_width());
  std::vector<Config> configs;
  std::vector<std::string> labels;
  // The rule's cells (width 0), or each of cell_widths (set_min_cell_width: at least sigma).
  const std::vector<double> widths = cell_widths.empty() ? std::vector<double>{0.0} : cell_widths;
  for (const std::size_t n : ns) {
    for (const physics::CollisionModel* m : bench_models()) {
      for (const double w : widths) {
        configs.push_back({n, m->name(), [&gas, m, n, chunks, w] {
                             auto e = melted_gas(gas, *m, n);
                             if (w > 0) {
                               e.set_min_cell_width(w);
                               e.resync();
                             }
                             return measure({&e, 1}, chunks);
                           }});
        labels.push_back(w > 0 ? fmt::format("cells >= {:g} sigma", w) : "");
      }
    }
  }
  measure_all(configs, repeat, cell_widths.empty() ? std::vector<std::string>{} : labels);
  fmt::print("target (issue 4): 1.5e6 collisions/s at N = 1e5, at most 256 bytes per particle\n");
  return 0;
}

}  // namespace viscogas::app
