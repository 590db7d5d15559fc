#pragma once
// A case: a TOML file in cases/ (named by its file stem) or any path, plus command-line
// overrides (--set key=value), validated against the schema in one pass and resolved
// (defaults filled in). Every problem is reported in the user's words: file, line,
// column, full key path, what was expected, and the nearest valid key for a typo.

#include <toml++/toml.h>

#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace viscogas::cases {

struct Diagnostic {
  std::string origin;  // "cases/x.toml:12:3" or "--set linear.rtol=..."
  std::string key;     // full key path ("" for file-level problems)
  std::string message;
  int line = 0;  // 0: not located in the file
  int column = 0;
  std::string format() const;
};

// Thrown when a case is invalid; carries every diagnostic found.
class CaseError : public std::runtime_error {
 public:
  explicit CaseError(std::vector<Diagnostic> diagnostics);
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
};

// The resolved, validated case. Accessors take full dotted paths of schema keys.
class CaseDocument {
 public:
  // origins: where the user gave each key, "--set key=value" or "file:line:col".
  CaseDocument(std::string name, std::filesystem::path source, toml::table resolved,
               std::vector<std::string> notes = {},
               std::map<std::string, std::string> origins = {});
  const std::string& name() const { return name_; }
  const std::filesystem::path& source() const { return source_; }
  const toml::table& table() const { return resolved_; }
  // Remarks on the case, one line each, which the CLI prints: keys of the file set aside
  // because an override made them inapplicable (e.g. hydro.cfl once --set
  // hydro.integrator=arkode_imex), and the schema's advisories.
  const std::vector<std::string>& notes() const { return notes_; }
  void add_note(std::string note) { notes_.push_back(std::move(note)); }
  // The resolved case as TOML text (what `viscogas show` prints and outputs embed).
  std::string to_toml() const;
  // A problem with `key` found after validation (the schema's cross checks), located where
  // the user gave the key: its --set override, its line in the file, or the file (default).
  Diagnostic problem(const std::string& key, std::string message) const;

  bool has(const std::string& path) const;
  double get_float(const std::string& path) const;
  long long get_int(const std::string& path) const;
  std::string get_string(const std::string& path) const;
  bool get_bool(const std::string& path) const;
  std::vector<double> get_float_array(const std::string& path) const;
  std::vector<long long> get_int_array(const std::string& path) const;
  std::vector<std::string> get_string_array(const std::string& path) const;

 private:
  const toml::node& at(const std::string& path) const;
  std::string name_;
  std::filesystem::path source_;
  toml::table resolved_;
  std::vector<std::string> notes_;
  std::map<std::string, std::string> origins_;
};

// Directory of named cases: $VISCOGAS_CASES if set, else the source tree's cases/.
std::filesystem::path cases_directory();
// A case argument is a path if it contains '/' or ends in ".toml", else a name in cases/.
std::filesystem::path locate_case(const std::string& name_or_path);

// Reads, applies the overrides ("a.b=value", value in TOML syntax; a bare word is a
// string), validates and resolves. Throws CaseError listing every problem.
CaseDocument load_case(const std::string& name_or_path,
                       const std::vector<std::string>& overrides = {});
// The same from TOML text (origin names the text in diagnostics).
CaseDocument parse_case(const std::string& text, const std::string& origin, const std::string& name,
                        const std::vector<std::string>& overrides = {});

struct CaseListing {
  std::string name;
  std::string description;
};
std::vector<CaseListing> list_cases();

// The schema keys whose resolved values differ between cases a and b (or that only one of
// them has), in schema order: what a checkpoint's case and a resuming case disagree on.
std::vector<std::string> differing_keys(const CaseDocument& a, const CaseDocument& b);

// The symbol of a unit of *.end.unit or output.snapshot_unit in messages: "C" (collisions per
// particle), "tau", "t" (time).
std::string unit_symbol(const std::string& unit);

// Edit distance, for "did you mean" hints.
std::size_t edit_distance(const std::string& a, const std::string& b);
// The candidate nearest to word within a small edit distance, or "".
std::string nearest(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace viscogas::cases
