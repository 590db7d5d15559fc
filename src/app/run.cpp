#include <fmt/format.h>
#include <fmt/ranges.h>

#include <toml++/toml.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <iterator>
#include <optional>
#include <sstream>
#include <viscogas/app/mpi_session.hpp>
#include <viscogas/app/run.hpp>
#include <viscogas/io/binary.hpp>
#include <viscogas/io/output_dir.hpp>

#include "viscogas_version.h"  // generated at build time: VISCOGAS_VERSION_STRING

namespace viscogas::app {

std::string version() {
  return VISCOGAS_VERSION_STRING;
}

nlohmann::json provenance(const cases::CaseDocument& c, const RunOptions& opts) {
  return {{"viscogas_version", version()},      {"case", c.name()},
          {"case_source", c.source().string()}, {"command_line", opts.command_line},
          {"seed", c.get_int("seed")},          {"resolved_case", c.to_toml()}};
}

void write_provenance(io::Hdf5File& h5, const cases::CaseDocument& c, const RunOptions& opts) {
  h5.attribute("/", "viscogas_version", version());
  h5.attribute("/", "case", c.name());
  h5.attribute("/", "case_source", c.source().string());
  h5.attribute("/", "command_line", opts.command_line);
  h5.attribute("/", "seed", static_cast<long long>(c.get_int("seed")));
  h5.attribute("/", "resolved_case", c.to_toml());
}

std::ifstream open_checkpoint(const std::filesystem::path& file, const char (&magic)[8],
                              const std::string& kind, const cases::CaseDocument& c,
                              const std::vector<std::string>& may_differ,
                              std::optional<cases::CaseDocument>* extends, const char* older,
                              bool* is_older) {
  std::ifstream i(file, std::ios::binary);
  if (!i) throw cases::CaseError({{file.string(), "", "no checkpoint to resume from"}});
  char word[8];
  i.read(word, 8);
  const bool old_format = i && older && std::memcmp(word, older, 8) == 0;
  if (!i || (std::memcmp(word, magic, 8) != 0 && !old_format))
    throw cases::CaseError({{file.string(), "", "not a viscogas " + kind + " checkpoint"}});
  if (is_older) *is_older = old_format;
  if (!old_format) {  // the current formats end with a checksum of all before it
    const auto size = std::filesystem::file_size(file);
    std::string bytes(size, '\0');
    std::ifstream all(file, std::ios::binary);
    all.read(bytes.data(), static_cast<std::streamsize>(size));
    std::uint64_t stored = 0;
    if (size >= 16) std::memcpy(&stored, bytes.data() + size - 8, 8);
    if (!all || size < 16 || io::fnv1a64(bytes.data(), size - 8) != stored)
      throw cases::CaseError({{file.string(), "",
                               "corrupt checkpoint: its checksum does not match (the file was "
                               "damaged or changed after it was written)"}});
  }
  if (extends) extends->reset();
  const std::string stored = io::get_string(i);
  if (stored != c.to_toml()) {
    // Which keys differ (the texts may also differ only in form, between versions).
    std::optional<cases::CaseDocument> old;
    try {
      old = cases::parse_case(stored, file.string(), c.name());
    } catch (const cases::CaseError&) {
      // not a valid case of this version (a key renamed, say): refused below
    }
    const bool readable = old.has_value();
    std::vector<std::string> differ;
    if (old) differ = cases::differing_keys(*old, c);
    if (extends && !differ.empty()) *extends = old;
    std::erase_if(differ, [&](const std::string& k) {
      return std::find(may_differ.begin(), may_differ.end(), k) != may_differ.end();
    });
    if (!readable || !differ.empty())
      throw cases::CaseError(
          {{file.string(), "",
            fmt::format("the checkpoint was made with a different resolved case ({}); resume "
                        "with the same case and --set options (its case.toml is in the same "
                        "directory){}",
                        readable ? fmt::format("{} differ{}", fmt::join(differ, ", "),
                                               differ.size() == 1 ? "s" : "")
                                 : "not a valid case of this version",
                        may_differ.empty() ? std::string()
                                           : fmt::format("; to extend the run, change only {}",
                                                         fmt::join(may_differ, ", ")))}});
  }
  return i;
}

std::string check_extension(const cases::CaseDocument& c, const cases::CaseDocument& old,
                            const std::string& end_key, const RunPosition& at, std::size_t taken) {
  std::vector<cases::Diagnostic> d;
  const std::string end_unit = c.get_string(c.get_string("module") + ".end.unit");
  const double end = c.get_float(end_key), done = at.in(end_unit);
  if (end < done)
    d.push_back(c.problem(end_key, fmt::format("{} is before the checkpoint, at {} = {}: --resume "
                                               "can extend a run, not shorten it",
                                               end, cases::unit_symbol(end_unit), done)));
  const std::string snap_unit = c.get_string("output.snapshot_unit");
  const std::string sym = cases::unit_symbol(snap_unit);
  const double snap_done = at.in(snap_unit);
  const auto was = old.get_float_array("output.snapshots");
  const auto now = c.get_float_array("output.snapshots");
  const auto k = static_cast<std::ptrdiff_t>(taken);
  if (static_cast<std::ptrdiff_t>(now.size()) < k ||
      !std::equal(was.begin(), was.begin() + k, now.begin())) {
    d.push_back(c.problem("output.snapshots",
                          fmt::format("the checkpoint has taken the snapshots at {} = [{}]: the "
                                      "list must begin with them",
                                      sym, fmt::join(was.begin(), was.begin() + k, ", "))));
  } else {
    const auto early =
        std::find_if(now.begin() + k, now.end(), [&](double s) { return s <= snap_done; });
    if (early != now.end())
      d.push_back(c.problem("output.snapshots",
                            fmt::format("{} = {} is not after the checkpoint's {} = {}: that "
                                        "snapshot can no longer be taken",
                                        sym, *early, sym, snap_done)));
  }
  if (!d.empty()) throw cases::CaseError(d);
  std::vector<std::string> others = cases::differing_keys(old, c);
  std::erase(others, end_key);
  const double old_end = old.get_float(end_key);
  return (end != old_end
              ? fmt::format(", extending the run from {} = {} to {}", end_key, old_end, end)
              : std::string()) +
         (others.empty() ? std::string() : fmt::format(", with a new {}", fmt::join(others, ", ")));
}

void save_checkpoint(const io::OutputDir& od, const char (&magic)[8], const std::string& case_text,
                     const std::function<void(std::ostream&)>& body) {
  std::ostringstream b(std::ios::binary);
  b.write(magic, 8);
  io::put_string(b, case_text);
  body(b);
  const std::string bytes = std::move(b).str();
  {
    std::ofstream o(od.partial("checkpoint.bin"), std::ios::binary);
    o.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    io::put(o, io::fnv1a64(bytes.data(), bytes.size()));
    if (!o) throw io::OutputError("cannot write " + od.partial("checkpoint.bin").string());
  }
  od.commit("checkpoint.bin");
}

std::vector<double> snapshots_not_reached(const cases::CaseDocument& c, std::size_t taken,
                                          const std::string& status, const RunPosition& end,
                                          const RunOptions& opts) {
  const auto asked = c.get_float_array("output.snapshots");
  std::vector<double> missed(
      asked.begin() + static_cast<std::ptrdiff_t>(std::min(taken, asked.size())), asked.end());
  const std::string unit = c.get_string("output.snapshot_unit");
  const std::string sym = cases::unit_symbol(unit);
  if (!missed.empty() && status == "completed" && !opts.quiet)
    fmt::print(stderr,
               "warning: {} {}: the run ended at {} = {:.6g}{}, before the snapshot{} at {} = {} "
               "(output.snapshots); not taken\n",
               c.get_string("module"), c.name(), sym, end.in(unit),
               unit == "collisions" ? " collisions per particle" : "", missed.size() > 1 ? "s" : "",
               sym, fmt::join(missed, ", "));
  return missed;
}

namespace {

// The status that DIR/summary.json gives its run; nullopt if there is no readable summary.
std::optional<std::string> summary_status(const std::filesystem::path& dir) {
  std::ifstream summary(dir / "summary.json");
  if (!summary) return std::nullopt;
  const auto j = nlohmann::json::parse(summary, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object()) return std::nullopt;
  return j.value("status", "of unknown status");
}

// Whether DIR holds a completed run of the resolved case c: its case.toml is c's, and its
// summary.json (written last) says "completed".
bool run_completed(const std::filesystem::path& dir, const cases::CaseDocument& c) {
  std::ifstream case_file(dir / "case.toml");
  if (!case_file) return false;
  const std::string case_text{std::istreambuf_iterator<char>(case_file), {}};
  return case_text == c.to_toml() && summary_status(dir) == "completed";
}

}  // namespace

std::filesystem::path run_case(const cases::CaseDocument& c, const RunOptions& opts) {
  const auto module = c.get_string("module");
  if (MpiSession::size() > 1 && module != "hydro")
    throw cases::CaseError(
        {{c.source().string(), "module",
          fmt::format("the {} module runs on one rank, and this is a run on {} (mpirun -np {}): "
                      "run it without mpirun; only hydro runs are split over ranks",
                      module, MpiSession::size(), MpiSession::size())}});
  if (!opts.resume_dir.empty() && module == "linear")
    throw cases::CaseError({{c.source().string(), "module",
                             "--resume is for md and hydro runs (a linear run takes seconds: run "
                             "it again)"}});
  const std::filesystem::path out =
      !opts.resume_dir.empty()
          ? opts.resume_dir
          : (opts.out_dir.empty() ? std::filesystem::path("out") / c.name() : opts.out_dir);
  if (!opts.resume_dir.empty() && run_completed(out, c)) {
    if (!opts.quiet)
      fmt::print(stderr,
                 "{}: this run of {} has completed (summary.json); nothing to resume, no file "
                 "changed. To run it again, leave out --resume (and pass --force).\n",
                 out.string(), c.name());
    return out;
  }
  // A run that left a checkpoint is most likely wanted back with --resume, not replaced:
  // say so instead of only "exists and is not empty".
  if (opts.resume_dir.empty() && !opts.force && module != "linear" &&
      std::filesystem::exists(out / "checkpoint.bin")) {
    const std::string status = summary_status(out).value_or("without a summary");
    throw io::OutputError(fmt::format(
        "output directory {} holds a run ({}) with a checkpoint; pass --resume {} to continue "
        "or extend it, --force to replace it, or --out to choose another",
        out.string(), status, out.string()));
  }
  // Under mpirun rank 0 makes the directory and writes every file; the others read it only
  // (the checkpoint they resume), once it exists.
  const bool fresh = opts.resume_dir.empty() && MpiSession::root();
  std::optional<io::OutputDir> made;
  if (fresh) {
    made.emplace(out, opts.force);
    made->write_text("case.toml", c.to_toml());
  }
  MpiSession::barrier();
  const io::OutputDir dir = fresh ? *made : io::OutputDir::existing(out);
  MpiSession::barrier();  // before rank 0 may remove the directory of a run refused below
  try {
    if (module == "linear") run_linear(c, opts, dir);
    if (module == "hydro") run_hydro(c, opts, dir);
    if (module == "md") run_md(c, opts, dir);
  } catch (...) {
    // A new run refused before it wrote anything (its initial state, say) leaves nothing:
    // the directory it made holds only case.toml then.
    std::error_code ec;
    if (fresh) {
      bool only_case = true;
      for (const auto& e : std::filesystem::directory_iterator(out, ec))
        only_case = only_case && e.path().filename() == "case.toml";
      if (!ec && only_case) std::filesystem::remove_all(out, ec);
    }
    throw;
  }
  return out;
}

std::vector<std::string> resume_overrides(const std::filesystem::path& dir,
                                          std::vector<std::string> overrides) {
  toml::table stored;
  try {
    stored = toml::parse_file((dir / "case.toml").string());
  } catch (const std::exception&) {
    return overrides;  // open_checkpoint says what is wrong with the directory
  }
  const auto module = stored["module"].value_or(std::string());
  const auto& keys = module == "md" ? md_extension_keys() : hydro_extension_keys();
  for (const auto& key : keys) {
    if (std::any_of(overrides.begin(), overrides.end(),
                    [&](const std::string& o) { return o.rfind(key + "=", 0) == 0; }))
      continue;
    const auto node = toml::at_path(stored, key);
    auto number = [](const toml::node& n) -> std::optional<std::string> {
      if (const auto v = n.value_exact<double>()) return fmt::format("{}", *v);
      if (const auto v = n.value_exact<std::int64_t>()) return fmt::format("{}", *v);
      return std::nullopt;
    };
    if (!node) continue;
    if (const auto* arr = node.as_array()) {
      std::vector<std::string> items;
      for (const auto& e : *arr)
        if (auto v = number(e)) items.push_back(*v);
      overrides.push_back(fmt::format("{}=[{}]", key, fmt::join(items, ", ")));
    } else if (auto v = number(*node.node())) {
      overrides.push_back(key + "=" + *v);
    }
  }
  return overrides;
}

}  // namespace viscogas::app
