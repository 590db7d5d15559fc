#pragma once
// Benchmarks: print what they measure, assert nothing.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>
namespace viscogas::app {
int bench_hydro(bool quick);
// Error against wall time of every hydro time stepper and setting (src/app/bench_work_precision.cpp
// says which) on `problem`: "density_mode" (smooth, to tau = 50) or "cluster" (the paper's gas
// from thermal_modes into its cluster phase, to tau = 1000, C ~ 500), on the grids n^2 of
// `grids` (none: 32 and 64, or 32 with quick; cluster: 50); least time over `repeat` runs (0:
// 3, or 1 with quick).
int bench_work_precision(bool quick, int repeat = 0, const std::vector<int>& grids = {},
                         const std::string& problem = "density_mode");
// The numbers of disks bench_md measures when given no sizes.
inline const std::vector<std::size_t> kBenchMdSizes{10000, 100000};
// Homogeneous gas at N = each of `sizes` (none given: kBenchMdSizes); with a checkpoint
// directory (of a `viscogas run` of an md case) instead, the speed from that state on (e.g.
// the paper run's vortex phase). repeat: measurements of each configuration (taking turns);
// best, median and worst printed. phi: the homogeneous gas's packing fraction; cell_widths:
// each measured with cells at least that wide (in sigma; none: md::cell_width_rule's).
int bench_md(bool quick, const std::string& checkpoint_dir = "", int repeat = 1,
             const std::vector<std::size_t>& sizes = {}, double phi = 0.2,
             const std::vector<double>& cell_widths = {});
// The ceiling of a sector engine (docs/md-performance-log.md, "sector engine"): the homogeneous
// gas of N disks (each of `sizes`, default 1e5) in one box, against `split` boxes of N / split
// disks stepped in turns, each of `visits` collisions per box per turn; rates and their ratios.
int bench_md_split(bool quick, int repeat, const std::vector<std::size_t>& sizes, int split,
                   const std::vector<std::uint64_t>& visits);
// How far the absence of the disks in a strip 10 sigma wide reaches into the gas within
// windows of 0.25-8 collisions per particle (docs/md-performance-log.md, "sector engine"): the
// margin a sector engine's domains would need. From an md run's checkpoint, or the homogeneous
// elastic gas of n disks.
int bench_md_spread(const std::string& checkpoint_dir, std::size_t n);
}  // namespace viscogas::app
