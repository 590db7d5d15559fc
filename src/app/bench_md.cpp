// `viscogas bench md`: collisions per second and bytes per particle at N = 1e4 and 1e5,
// elastic and viscoelastic, phi = 0.2 (physics.md s.1). Prints what it measured.
#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <viscogas/app/bench.hpp>
#include <viscogas/app/run.hpp>
#include <viscogas/cases/case_physics.hpp>
#include <viscogas/md/engine.hpp>

namespace viscogas::app {

int bench_md(bool quick, const std::string& checkpoint_dir) {
  using clock = std::chrono::steady_clock;
  fmt::print("viscogas {} bench md: hard disks, one core\n", version());
  auto header = [] {
    fmt::print("{:>8} {:>14} {:>16} {:>18} {:>16} {:>18}\n", "N", "model", "collisions/s",
               "bytes/particle", "stale fraction", "crossings/coll.");
  };
  physics::Gas gas;
  const physics::ElasticModel elastic;
  const physics::ViscoelasticModel visco(physics::ViscoelasticParams{});
  // Collisions per second over `chunks` x 10 collisions per particle from where e is,
  // resynchronised every 10 as md runs with md.series_interval = 10 are.
  auto measure = [&](md::Engine& e, int chunks, const std::string& what) {
    const auto n = e.size();
    const auto c0 = e.stats().collisions, s0 = e.stats().invalid_events,
               x0 = e.stats().cell_crossings;
    const auto t0 = clock::now();
    for (int k = 0; k < chunks; ++k) {
      e.run(10 * n / 2);
      e.resync();
    }
    const double secs = std::chrono::duration<double>(clock::now() - t0).count();
    const auto done = static_cast<double>(e.stats().collisions - c0);
    fmt::print("{:>8} {:>14} {:>16.3e} {:>18.0f} {:>16.3f} {:>18.2f}\n", n, what, done / secs,
               static_cast<double>(e.memory_bytes()) / n,
               static_cast<double>(e.stats().invalid_events - s0) / done,
               static_cast<double>(e.stats().cell_crossings - x0) / done);
  };
  if (!checkpoint_dir.empty()) {
    const auto c = cases::load_case((std::filesystem::path(checkpoint_dir) / "case.toml").string());
    const auto case_gas = cases::make_gas(c);
    const auto model = cases::make_collision_model(c);
    const auto st = read_md_checkpoint(checkpoint_dir, c);
    md::Engine e(case_gas.box_side(static_cast<double>(st.disks.size())), case_gas.sigma,
                 case_gas.mass, *model, st);
    fmt::print("from the checkpoint in {} at C = {:.6g} collisions per particle (phi = {}):\n",
               checkpoint_dir, e.collisions_per_particle(), case_gas.phi);
    header();
    measure(e, quick ? 2 : 10, model->name());
    return 0;
  }
  fmt::print("homogeneous gas, phi = 0.2, after 10 collisions per particle melting the lattice:\n");
  header();
  for (std::size_t n : {std::size_t{10000}, std::size_t{100000}}) {
    for (const physics::CollisionModel* m : {static_cast<const physics::CollisionModel*>(&elastic),
                                             static_cast<const physics::CollisionModel*>(&visco)}) {
      const double L = gas.box_side(static_cast<double>(n));
      md::Engine e(L, 1.0, 1.0, *m, md::initial_disks(n, L, 1.0, 1.0, 1.0, 1));
      e.run(5 * n);  // melt the lattice: 10 collisions per particle
      measure(e, quick ? 2 : 10, m->name());
    }
  }
  fmt::print("target (issue 4): 1.5e6 collisions/s at N = 1e5, at most 256 bytes per particle\n");
  return 0;
}

}  // namespace viscogas::app
