#pragma once
// Running a validated case: dispatch on `module`, provenance, output files.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <viscogas/cases/case.hpp>
#include <viscogas/hydro/initial.hpp>
#include <viscogas/hydro/simulation.hpp>
#include <viscogas/io/hdf5_file.hpp>
#include <viscogas/io/output_dir.hpp>
#include <viscogas/md/engine.hpp>

namespace viscogas::hydro {
class Decomposition;
}

namespace viscogas::app {

// The process grid of a hydro run under mpirun (viscogas run --process-grid PXxPY);
// 0 x 0: the one that sends the fewest halo cells (hydro::Decomposition::choose).
struct ProcessGrid {
  int px = 0, py = 0;
};

struct RunOptions {
  std::filesystem::path out_dir;  // empty: out/<case name>
  bool force = false;
  bool quiet = false;
  std::string command_line;
  std::filesystem::path resume_dir;  // md, hydro: continue the run whose checkpoint is in this
                                     // directory
  ProcessGrid ranks;                 // hydro under mpirun
};

// Version string of this build ("0.1.0 (git abc1234)").
std::string version();

// Provenance written into every output: version, case name and source, resolved case, seed.
nlohmann::json provenance(const cases::CaseDocument& c, const RunOptions& opts);
void write_provenance(io::Hdf5File& h5, const cases::CaseDocument& c, const RunOptions& opts);

// Opens a checkpoint file of an md or hydro run for reading, past its header: its magic
// word must be `magic` (else "not a viscogas <kind> checkpoint"), and it must have been made
// with the resolved case c, except for the keys in `may_differ` (md's extension keys).
// CaseError if not (naming the keys that differ), or if there is no such file.
// `extends`: if given, receives the checkpoint's case when its values differ from c's (then
// only in may_differ: the run is extended), and is left empty when they do not.
// `older`: the magic word of the previous format, which the caller still reads (nullptr:
// none); *is_older then says whether the file has it.
std::ifstream open_checkpoint(const std::filesystem::path& file, const char (&magic)[8],
                              const std::string& kind, const cases::CaseDocument& c,
                              const std::vector<std::string>& may_differ = {},
                              std::optional<cases::CaseDocument>* extends = nullptr,
                              const char* older = nullptr, bool* is_older = nullptr);
// Where a run is, in each unit its end (*.end.unit) and its snapshots (output.snapshot_unit)
// may be given in: collisions per particle, tau (the hydro's; NaN in the md), physical time.
struct RunPosition {
  double collisions = 0, tau = NAN, time = 0;
  double in(const std::string& unit) const {
    return unit == "collisions" ? collisions : unit == "tau" ? tau : time;
  }
};

// Extending a run (docs/outputs.md): a run of case c resumed from a checkpoint made with case
// `old`, which differs from c in extension keys only (open_checkpoint made sure), at `at`.
// Checks c against what the checkpoint has done: c's end (`end_key`, in c's end unit) must not
// be before the checkpoint; c's output.snapshots must begin with the `taken` snapshots of old's
// list and ask for the others after the checkpoint (in output.snapshot_unit, which is not an
// extension key). CaseError naming the key if not. Returns what the run changes, for its report
// on stderr: ", extending the run from <end_key> = A to B" and/or ", with a new <other keys>".
std::string check_extension(const cases::CaseDocument& c, const cases::CaseDocument& old,
                            const std::string& end_key, const RunPosition& at, std::size_t taken);
// Its counterpart: writes DIR/checkpoint.bin atomically (the partial file renamed when
// whole), the header that open_checkpoint checks, then what `body` writes.
void save_checkpoint(const io::OutputDir& od, const char (&magic)[8], const std::string& case_text,
                     const std::function<void(std::ostream&)>& body);

// The entries of output.snapshots after the first `taken`: the snapshots the run did not
// reach. For a completed run (status "completed", ended at `end`) that is not empty, a warning
// on stderr names them (a run whose end was shortened with --set, say: not an error); md and
// hydro list them in summary.json as "snapshots_not_reached".
std::vector<double> snapshots_not_reached(const cases::CaseDocument& c, std::size_t taken,
                                          const std::string& status, const RunPosition& end,
                                          const RunOptions& opts);

// Runs the case; returns the output directory.
std::filesystem::path run_case(const cases::CaseDocument& c, const RunOptions& opts);

// --resume DIR continues the run as DIR/case.toml has it: the overrides, plus KEY=VALUE from
// DIR/case.toml for each key a run may be extended in (md_ and hydro_extension_keys) that
// `overrides` does not set, so that the named case's file (its md.end.value, say) changes
// nothing unless asked with --set. Unchanged if DIR/case.toml cannot be read.
std::vector<std::string> resume_overrides(const std::filesystem::path& dir,
                                          std::vector<std::string> overrides);
const std::vector<std::string>& md_extension_keys();
const std::vector<std::string>& hydro_extension_keys();

// Thrown after the outputs of an interrupted run are written (exit status 130).
struct Interrupted : std::runtime_error {
  Interrupted() : std::runtime_error("interrupted; outputs written, marked \"interrupted\"") {}
};

// Module entry points (one file each in src/app/).
void run_linear(const cases::CaseDocument& c, const RunOptions& opts, const io::OutputDir& out);
void run_hydro(const cases::CaseDocument& c, const RunOptions& opts, const io::OutputDir& out);
void run_md(const cases::CaseDocument& c, const RunOptions& opts, const io::OutputDir& out);
// The engine state in DIR/checkpoint.bin of an md run of case c (CaseError if it is missing,
// damaged, or made with another resolved case).
md::EngineState read_md_checkpoint(const std::filesystem::path& dir, const cases::CaseDocument& c);

// Everything a hydro case builds, in construction order (the right-hand side refers to
// the transport and frame, which refer to the gas and collision model).
struct HydroProblem {
  // Under mpirun with more than one rank, rhs is this rank's part of a domain decomposition
  // over MPI_COMM_WORLD (CaseError if the grid cannot be split so, or the integrator cannot
  // run on it).
  explicit HydroProblem(const cases::CaseDocument& c, ProcessGrid ranks = {});
  ~HydroProblem();
  physics::Gas gas;
  std::unique_ptr<physics::CollisionModel> model;
  std::unique_ptr<hydro::Transport> transport;
  std::unique_ptr<hydro::ReferenceFrame> frame;
  std::unique_ptr<hydro::Decomposition> decomposition;  // none when serial
  std::unique_ptr<hydro::RightHandSide> rhs;
  std::vector<std::string> effects;
  double box_side = 0;  // sigma
  hydro::InitialCondition initial;
  hydro::StepperOptions stepper;
  hydro::RunSettings settings;
};
// resumed_from: the checkpoint the run continued, if any (summary.json says so);
// extended_from_end: its case's hydro.end.value if the run extended it (NaN: not extended).
void write_hydro_outputs(const cases::CaseDocument& c, const RunOptions& opts,
                         const io::OutputDir& od, const HydroProblem& p, const hydro::RunResult& r,
                         const hydro::RunCheckpoint* resumed_from = nullptr,
                         bool resumed_exactly = true, double extended_from_end = NAN);
// DIR/checkpoint.bin of a hydro run (format private to run_hydro.cpp), written atomically;
// reading it checks that it was made with the same resolved case c, or one that differs only
// in the keys a run may be extended in (hydro.end.value, hydro.checkpoint_minutes,
// output.snapshots; CaseError if not, or if it is missing or damaged). `extends`: as for
// open_checkpoint.
void write_hydro_checkpoint(const io::OutputDir& od, const std::string& case_text,
                            const hydro::RunCheckpoint& k);
hydro::RunCheckpoint read_hydro_checkpoint(const std::filesystem::path& dir,
                                           const cases::CaseDocument& c,
                                           std::optional<cases::CaseDocument>* extends = nullptr);

}  // namespace viscogas::app
