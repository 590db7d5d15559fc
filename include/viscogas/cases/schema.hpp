#pragma once
// The case-file schema as data: every key a case may contain, with its type, default,
// allowed range or choices, the condition under which it applies, and a one-line meaning.
// Modules register their sections in src/cases/schema_*.cpp; docs/cases.md is the
// human-readable form of the same table (a test checks the two agree).

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace viscogas::cases {

enum class ValueType { kFloat, kInteger, kString, kBool, kFloatArray, kIntegerArray, kStringArray };

// A key applies only when another (earlier) key has one of the given string values.
struct Condition {
  std::string key;
  std::vector<std::string> values;
};

struct KeySpec {
  std::string path;  // dotted, e.g. "linear.rtol"
  ValueType type;
  std::string description;
  // Default as TOML text (e.g. "1e-8", "\"bdf\"", "[0.0, 1e3]"); empty: the key is required.
  std::string default_toml;
  std::optional<double> min;  // numeric bounds (arrays: every element)
  std::optional<double> max;
  bool min_exclusive = false;
  bool max_exclusive = false;
  std::vector<std::string> choices;  // for strings and string arrays (every element)
  std::vector<Condition> when;       // all must hold ...
  std::vector<Condition> or_when;    // ... or, if given, all of these
};

class CaseDocument;
struct Diagnostic;

// A check across keys, run after every key passed its own checks.
struct CrossCheck {
  std::vector<Condition> when;
  std::function<void(const CaseDocument&, std::vector<Diagnostic>&)> check;
};

// A remark on a valid case, run after the cross checks passed: something the user may not
// expect but did not get wrong (e.g. a snapshot after the end). show, check and run print
// each as a "note:" line.
struct Advisory {
  std::vector<Condition> when;
  std::function<void(const CaseDocument&, std::vector<std::string>&)> note;
};

struct Schema {
  std::vector<KeySpec> keys;
  std::vector<CrossCheck> cross_checks;
  std::vector<Advisory> advisories;
};

// The full schema: common sections plus every module's.
const Schema& case_schema();

// Registration of the parts (one per file in src/cases/).
void add_common_schema(Schema& s);
void add_linear_schema(Schema& s);
void add_hydro_schema(Schema& s);
void add_md_schema(Schema& s);
// The memory a run needs against the machine's (schema_memory.cpp).
void add_memory_check(Schema& s);
// <module>.transport.eta_scale and kappa_scale, of the same meaning in hydro and linear:
// factors (> 0, default 1) on the transport model's eta and kappa. `scope` ends the
// description's first clause (" everywhere" for hydro), `doc` says where the md's values are.
void add_transport_scale_keys(Schema& s, const std::string& module, const std::string& scope,
                              const std::string& doc);

std::string type_name(ValueType t);

// The schema as Markdown table rows: | `path` | type | default | allowed | applies when | meaning |
std::string schema_markdown(const Schema& s);

}  // namespace viscogas::cases
