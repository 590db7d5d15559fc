// viscogas command line: list | show | check | run | bench | keys | version.
// Exit status: 0 success, 1 failure during a run, 2 bad input (case, options, output dir).
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <viscogas/app/bench.hpp>
#include <viscogas/app/interrupt.hpp>
#include <viscogas/app/mpi_session.hpp>
#include <viscogas/app/run.hpp>
#include <viscogas/cases/case.hpp>
#include <viscogas/cases/schema.hpp>
#include <viscogas/io/output_dir.hpp>

namespace {

using viscogas::cases::CaseError;

int report(const CaseError& e) {
  for (const auto& d : e.diagnostics()) fmt::print(stderr, "error: {}\n", d.format());
  fmt::print(stderr, "{} problem{} found; nothing was run.\n", e.diagnostics().size(),
             e.diagnostics().size() == 1 ? "" : "s");
  return 2;
}

void print_notes(const viscogas::cases::CaseDocument& c) {
  for (const auto& n : c.notes()) fmt::print(stderr, "note: {}\n", n);
}

}  // namespace

int main(int argc, char** argv) {
  // Under mpirun (hydro runs on many ranks): rank 0 alone prints (mpi_session.hpp).
  viscogas::app::MpiSession mpi(argc, argv);
  if (!viscogas::app::MpiSession::root()) {
    std::freopen("/dev/null", "w", stdout);
    std::freopen("/dev/null", "w", stderr);
  }
  CLI::App app{"viscogas: granular gases of viscoelastic particles (hydro, linear, md)"};
  app.require_subcommand(1);
  std::string case_name;
  std::vector<std::string> overrides;
  std::string out_dir;
  bool force = false, quiet = false, all = false;

  app.add_subcommand("list", "list the named cases in cases/ with their descriptions");
  auto* show =
      app.add_subcommand("show", "print the resolved case (defaults filled in, overrides applied)");
  auto* check = app.add_subcommand("check", "validate a case without running it");
  auto* run = app.add_subcommand("run", "run a case");
  app.add_subcommand("version", "print the version");
  auto* bench = app.add_subcommand("bench", "benchmarks that print measured figures");
  std::string bench_what;
  bool bench_quick = false;
  bench->add_option("WHAT", bench_what, "what to benchmark")
      ->required()
      ->check(CLI::IsMember({"hydro", "md", "work-precision"}));
  bench->add_flag("--quick", bench_quick, "short measurements, skip full runs");
  int bench_repeat = 0;  // 0: not given
  bench
      ->add_option("--repeat", bench_repeat,
                   "md: measure each configuration this many times, in turns, and print the "
                   "best, median and worst rate; work-precision: runs per setting, the least "
                   "wall time printed (default 3, with --quick 1)")
      ->check(CLI::Range(1, 1000));
  std::vector<int> bench_grids;
  bench
      ->add_option("--grids", bench_grids,
                   "work-precision: the grids n x n, e.g. 32,64,128,256 (default 32,64; "
                   "--problem cluster: 50)")
      ->delimiter(',')
      ->check(CLI::Range(8, 4096));
  std::string bench_problem;
  bench
      ->add_option("--problem", bench_problem,
                   "work-precision: density_mode (smooth, to tau = 50; the default) or cluster "
                   "(the paper's gas from thermal_modes to tau = 1000, C ~ 500)")
      ->check(CLI::IsMember({"density_mode", "cluster"}));
  std::string bench_checkpoint;
  bench->add_option("--checkpoint", bench_checkpoint,
                    "md: measure from the checkpoint in this run directory instead");
  std::vector<std::size_t> bench_sizes;
  bench
      ->add_option("--sizes", bench_sizes,
                   fmt::format("md: the numbers of disks of the homogeneous gas, e.g. "
                               "10000,30000,100000 (default {})",
                               fmt::join(viscogas::app::kBenchMdSizes, ",")))
      ->delimiter(',')
      ->check(CLI::Range(std::size_t{100}, std::size_t{10000000}));
  double bench_phi = 0.0;  // 0: not given (0.2)
  bench
      ->add_option("--phi", bench_phi,
                   "md: packing fraction of the homogeneous gas (default 0.2; below ~0.13 the "
                   "cells are wider than sigma, docs/md.md \"Dilute gases\")")
      ->check(CLI::Range(1e-4, 0.5));
  std::vector<double> bench_cell_widths;
  bench
      ->add_option("--cell-widths", bench_cell_widths,
                   "md: measure the homogeneous gas with cells at least this wide, in sigma, "
                   "e.g. 1,2,4 (default: the engine's rule)")
      ->delimiter(',')
      ->check(CLI::Range(1.0, 1e4));
  int bench_split = 0;  // 0: not given
  bench
      ->add_option("--split", bench_split,
                   "md: also step S separate boxes of N/S disks in turns (the ceiling of a "
                   "sector engine, docs/md.md); N from --sizes (default 100000)")
      ->check(CLI::Range(2, 64));
  std::vector<std::uint64_t> bench_visits;
  bench
      ->add_option("--visits", bench_visits,
                   "md --split: collisions per box per turn, e.g. 1000,10000,100000 (the "
                   "default)")
      ->delimiter(',')
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1'000'000'000}));
  bool bench_spread = false;
  bench->add_flag("--spread", bench_spread,
                  "md: how far the disks missing from a strip reach into the gas in windows of "
                  "0.25-8 collisions per particle (homogeneous gas of --sizes N, default 100000, "
                  "or --checkpoint)");
  app.add_subcommand("keys",
                     "print every case key (type, default, range, meaning) as a Markdown table");
  for (auto* sc : {show, check, run}) {
    sc->add_option("--set", overrides, "override a key: --set linear.rtol=1e-10 (TOML value)");
  }
  show->add_option("CASE", case_name, "case name (in cases/) or path to a .toml file")->required();
  check->add_option("CASE", case_name, "case name (in cases/) or path to a .toml file");
  check->add_flag("--all", all, "validate every case in cases/");
  run->add_option("CASE", case_name, "case name (in cases/) or path to a .toml file")->required();
  auto* out_option = run->add_option("--out", out_dir, "output directory (default out/<case>)");
  auto* force_option = run->add_flag("--force", force, "replace an existing output directory");
  run->add_flag("--quiet", quiet, "no progress, notes or report on stderr");
  std::string process_grid;
  run->add_option("--process-grid", process_grid,
                  "hydro under mpirun: split the grid into PXxPY blocks, one per rank (default: "
                  "the split with the fewest halo cells)");
  std::string resume;
  // (A resumed run writes into DIR, its own directory: --out and --force would be ignored.)
  run->add_option("--resume", resume,
                  "md, hydro: continue the run whose checkpoint is in DIR (same case and --set; "
                  "a later end extends a completed run)")
      ->excludes(out_option)
      ->excludes(force_option);

  // A mistyped subcommand, or option of one, gets the nearest valid name.
  auto suggest = [](const std::string& word, const std::vector<std::string>& names) {
    const auto near = viscogas::cases::nearest(word, names);
    return near.empty() ? std::string() : fmt::format(" (did you mean \"{}\"?)", near);
  };
  std::vector<std::string> commands;
  for (const auto* sub : app.get_subcommands({})) commands.push_back(sub->get_name());
  if (argc > 1 && argv[1][0] != '-' &&
      std::find(commands.begin(), commands.end(), argv[1]) == commands.end()) {
    fmt::print(stderr, "error: unknown subcommand \"{}\"{}; subcommands: {}\n", argv[1],
               suggest(argv[1], commands), fmt::join(commands, ", "));
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ExtrasError& e) {
    // The first unexpected argument that looks like an option, against the subcommand's.
    for (const auto* sub : app.get_subcommands()) {
      std::vector<std::string> options;
      for (const auto* o : sub->get_options())
        for (const auto& n : o->get_lnames()) options.push_back("--" + n);
      for (const auto& extra : sub->remaining())
        if (extra.rfind("--", 0) == 0) {
          fmt::print(stderr, "error: {}: unknown option {}{}; `viscogas {} --help` lists them\n",
                     sub->get_name(), extra, suggest(extra, options), sub->get_name());
          return 2;
        }
    }
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }

  std::string command_line;
  for (int i = 0; i < argc; ++i) command_line += (i ? " " : "") + std::string(argv[i]);

  try {
    if (app.got_subcommand("version")) {
      fmt::print("viscogas {}\n", viscogas::app::version());
    } else if (app.got_subcommand("bench")) {
      if (viscogas::app::MpiSession::size() > 1) {
        fmt::print(stderr,
                   "error: viscogas bench runs on one rank (this is a run on {}); "
                   "tools/bench_mpi.py measures the hydro on several\n",
                   viscogas::app::MpiSession::size());
        return 2;
      }
      if (bench_what == "hydro" &&
          (bench_repeat != 0 || !bench_checkpoint.empty() || !bench_sizes.empty())) {
        fmt::print(stderr,
                   "viscogas: --repeat, --checkpoint and --sizes are options of bench md\n");
        return 2;
      }
      if (bench_what == "work-precision" && (!bench_checkpoint.empty() || !bench_sizes.empty())) {
        fmt::print(stderr, "viscogas: --checkpoint and --sizes are options of bench md\n");
        return 2;
      }
      if (bench_what != "md" && (bench_split != 0 || !bench_visits.empty())) {
        fmt::print(stderr, "viscogas: --split and --visits are options of bench md\n");
        return 2;
      }
      if ((bench_phi != 0.0 || !bench_cell_widths.empty()) &&
          (bench_what != "md" || !bench_checkpoint.empty() || bench_split != 0 || bench_spread)) {
        fmt::print(stderr,
                   "viscogas: --phi and --cell-widths are options of bench md's homogeneous gas "
                   "(not with --checkpoint, --split or --spread)\n");
        return 2;
      }
      if (bench_what != "md" && bench_spread) {
        fmt::print(stderr, "viscogas: --spread is an option of bench md\n");
        return 2;
      }
      if (bench_spread) {
        if (bench_split != 0 || !bench_visits.empty() || bench_repeat != 0 || bench_quick ||
            bench_sizes.size() > 1 || (!bench_sizes.empty() && !bench_checkpoint.empty())) {
          fmt::print(stderr,
                     "viscogas: --spread takes one size (--sizes N) or --checkpoint DIR, "
                     "and no other option\n");
          return 2;
        }
        return viscogas::app::bench_md_spread(bench_checkpoint,
                                              bench_sizes.empty() ? 100000 : bench_sizes.front());
      }
      if (!bench_visits.empty() && bench_split == 0) {
        fmt::print(stderr, "viscogas: --visits needs --split\n");
        return 2;
      }
      if (bench_split != 0) {
        if (!bench_checkpoint.empty()) {
          fmt::print(stderr, "viscogas: --split is for the homogeneous gas, not --checkpoint\n");
          return 2;
        }
        for (const std::size_t n : bench_sizes)
          if (n / static_cast<std::size_t>(bench_split) < 100) {
            fmt::print(stderr, "viscogas: --split {} leaves fewer than 100 disks per box of {}\n",
                       bench_split, n);
            return 2;
          }
        return viscogas::app::bench_md_split(
            bench_quick, bench_repeat ? bench_repeat : 1, bench_sizes, bench_split,
            bench_visits.empty() ? std::vector<std::uint64_t>{1000, 10000, 100000} : bench_visits);
      }
      if (!bench_checkpoint.empty() && !bench_sizes.empty()) {
        fmt::print(stderr, "viscogas: --sizes is for the homogeneous gas, not --checkpoint\n");
        return 2;
      }
      if (bench_what != "work-precision" && (!bench_grids.empty() || !bench_problem.empty())) {
        fmt::print(stderr, "viscogas: --grids and --problem are options of bench work-precision\n");
        return 2;
      }
      if (bench_what == "work-precision")
        return viscogas::app::bench_work_precision(
            bench_quick, bench_repeat, bench_grids,
            bench_problem.empty() ? "density_mode" : bench_problem);
      return bench_what == "md"
                 ? viscogas::app::bench_md(bench_quick, bench_checkpoint,
                                           bench_repeat ? bench_repeat : 1, bench_sizes,
                                           bench_phi != 0.0 ? bench_phi : 0.2, bench_cell_widths)
                 : viscogas::app::bench_hydro(bench_quick);
    } else if (app.got_subcommand("keys")) {
      fmt::print("{}", viscogas::cases::schema_markdown(viscogas::cases::case_schema()));
    } else if (app.got_subcommand("list")) {
      for (const auto& c : viscogas::cases::list_cases())
        fmt::print("{:<24} {}\n", c.name, c.description);
    } else if (app.got_subcommand("show")) {
      const auto c = viscogas::cases::load_case(case_name, overrides);
      print_notes(c);
      fmt::print("{}", c.to_toml());
    } else if (app.got_subcommand("check")) {
      if (all == !case_name.empty()) {
        fmt::print(stderr, "error: check takes either CASE or --all\n");
        return 2;
      }
      std::vector<std::string> names;
      if (all) {
        for (const auto& c : viscogas::cases::list_cases()) names.push_back(c.name);
      } else {
        names.push_back(case_name);
      }
      int bad = 0;
      for (const auto& n : names) {
        try {
          print_notes(viscogas::cases::load_case(n, overrides));
          fmt::print("{}: ok\n", n);
        } catch (const CaseError& e) {
          report(e);
          ++bad;
        }
      }
      return bad ? 2 : 0;
    } else if (app.got_subcommand("run")) {
      // --resume continues to DIR/case.toml's end (and schedule, snapshots) unless --set.
      if (!resume.empty()) overrides = viscogas::app::resume_overrides(resume, overrides);
      const auto c = viscogas::cases::load_case(case_name, overrides);
      quiet = quiet || !viscogas::app::MpiSession::root();
      if (!quiet) print_notes(c);
      viscogas::app::install_interrupt_handlers(!quiet);
      viscogas::app::RunOptions opts{out_dir, force, quiet, command_line, resume};
      if (!process_grid.empty()) {
        int px = 0, py = 0;
        char x = 0, rest = 0;
        if (std::sscanf(process_grid.c_str(), "%d%c%d%c", &px, &x, &py, &rest) != 3 ||
            x != 'x' || px < 1 || py < 1) {
          fmt::print(stderr, "error: --process-grid {}: expected PXxPY, e.g. 2x1\n",
                     process_grid);
          return 2;
        }
        opts.ranks = {px, py};
      }
      const auto out = viscogas::app::run_case(c, opts);
      if (!quiet) {  // the files the run left there, in a fixed order
        std::vector<std::string> files;
        for (const char* f :
             {"summary.json", "results.h5", "fields.xdmf", "case.toml", "checkpoint.bin"})
          if (std::filesystem::exists(out / f)) files.emplace_back(f);
        fmt::print(stderr, "results in {}/ ({})\n", out.string(), fmt::join(files, ", "));
      }
    }
  } catch (const CaseError& e) {
    return report(e);  // every rank validates the same case: all stop here
  } catch (const viscogas::app::Interrupted& e) {
    fmt::print(stderr, "{}\n", e.what());
    return 130;  // the hydro run loop stops every rank at the same step
  } catch (const viscogas::app::RunFailed& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;  // decided collectively too
  } catch (const viscogas::io::OutputError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    viscogas::app::MpiSession::abort(2);  // rank 0's files: the others must not wait
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    viscogas::app::MpiSession::abort(1);
    return 1;
  }
  return 0;
}
