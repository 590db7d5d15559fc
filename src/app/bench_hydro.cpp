// `viscogas bench hydro`: right-hand-side throughput on grids from 50^2 to 512^2 (the
// prl2004-hd case's physics, thermal noise), and the wall time of the full prl2004-hd run.
// Prints what it measured; asserts nothing.
#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <viscogas/app/bench.hpp>
#include <viscogas/app/run.hpp>
#include <viscogas/hydro/initial.hpp>

namespace viscogas::app {

int bench_hydro(bool quick) {
  using clock = std::chrono::steady_clock;
  fmt::print(
      "viscogas {} bench hydro: case prl2004-hd (all effects, Enskog EOS, Koren limiter), 0.05 x "
      "thermal noise\n",
      version());
  fmt::print("{:>8} {:>10} {:>14} {:>16} {:>14}\n", "grid", "cells", "RHS evals/s", "cells/s",
             "ns/cell/eval");
  for (int n : {50, 128, 256, 512}) {
    // Thermal fluctuations scaled to 0.05 (throughput does not depend on them; with the
    // cell-by-cell noise, at 512^2 a cell holds 0.4 disks, and full noise would draw
    // negative densities).
    const auto c = cases::load_case("prl2004-hd",
                                    {fmt::format("hydro.nx={}", n), fmt::format("hydro.ny={}", n),
                                     "hydro.initial.noise_scale=0.05"});
    HydroProblem p(c);
    std::vector<double> y, f;
    hydro::set_initial_state(p.rhs->grid(), p.initial, y);
    f.resize(y.size());
    p.rhs->evaluate(0.0, y.data(), f.data());  // warm up
    long evals = 0;
    const auto t0 = clock::now();
    double secs = 0;
    while (secs < (quick ? 0.2 : 1.0)) {
      p.rhs->evaluate(1.0, y.data(), f.data());
      ++evals;
      secs = std::chrono::duration<double>(clock::now() - t0).count();
    }
    const double cells = static_cast<double>(p.rhs->grid().cells());
    fmt::print("{:>8} {:>10.0f} {:>14.1f} {:>16.3e} {:>14.1f}\n", fmt::format("{}^2", n), cells,
               evals / secs, cells * evals / secs, 1e9 * secs / (evals * cells));
  }
  if (quick) {
    fmt::print("(--quick: the full prl2004-hd run is skipped)\n");
    return 0;
  }
  const auto out = std::filesystem::temp_directory_path() / "viscogas-bench-prl2004-hd";
  const auto c = cases::load_case("prl2004-hd");
  RunOptions opts{out, true, true, "viscogas bench hydro"};
  const auto t0 = clock::now();
  run_case(c, opts);
  const double wall = std::chrono::duration<double>(clock::now() - t0).count();
  fmt::print(
      "full prl2004-hd run (50^2 cells to 70000 collisions per particle): {:.1f} s wall, outputs "
      "in {}\n",
      wall, out.string());
  return 0;
}

}  // namespace viscogas::app
