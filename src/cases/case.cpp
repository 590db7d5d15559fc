// Case loading: TOML parse, --set overrides, schema validation in one pass, resolution.
#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <tuple>
#include <viscogas/cases/case.hpp>
#include <viscogas/cases/schema.hpp>

namespace viscogas::cases {
namespace fs = std::filesystem;

std::string Diagnostic::format() const {
  std::string s = origin + ": ";
  if (!key.empty()) s += key + ": ";
  return s + message;
}

namespace {

std::string join_diagnostics(const std::vector<Diagnostic>& d) {
  std::string s;
  for (const auto& x : d) s += x.format() + "\n";
  return s;
}

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string p; std::getline(ss, p, '.');) parts.push_back(p);
  return parts;
}

// Inserts value at a dotted path, creating tables on the way. Returns false if an
// intermediate key exists and is not a table.
template <typename Value>
bool insert_at(toml::table& root, const std::string& path, Value&& value) {
  auto parts = split_path(path);
  toml::table* t = &root;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    auto* n = t->get(parts[i]);
    if (!n) {
      t = t->insert(parts[i], toml::table{}).first->second.as_table();
    } else if (n->is_table()) {
      t = n->as_table();
    } else {
      return false;
    }
  }
  t->insert_or_assign(parts.back(), std::forward<Value>(value));
  return true;
}

std::string quote_list(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", \"" : "\"") + v[i] + "\"";
  return s;
}

std::string describe(const toml::node& n) {
  std::ostringstream os;
  if (n.is_table()) return "a table";
  if (n.is_array()) {
    os << "an array " << *n.as_array();
    return os.str();
  }
  if (n.is_string()) return "the string \"" + n.as_string()->get() + "\"";
  if (n.is_floating_point()) {
    // Always show a float as one ("-2.0", not "-2"), so it is not mistaken for an integer.
    std::string f = fmt::format("{}", n.as_floating_point()->get());
    if (f.find_first_of(".eEni") == std::string::npos) f += ".0";
    return "the float " + f;
  }
  if (n.is_integer()) return fmt::format("the integer {}", n.as_integer()->get());
  if (n.is_boolean()) return n.as_boolean()->get() ? "true" : "false";
  return "a date or time";
}

std::string bounds_text(const KeySpec& k) {
  std::string s;
  if (k.min) s += fmt::format("{} {}", k.min_exclusive ? ">" : ">=", *k.min);
  if (k.max)
    s += fmt::format("{}{} {}", s.empty() ? "" : " and ", k.max_exclusive ? "<" : "<=", *k.max);
  return s;
}

bool in_bounds(const KeySpec& k, double v) {
  if (k.min && (k.min_exclusive ? !(v > *k.min) : !(v >= *k.min))) return false;
  if (k.max && (k.max_exclusive ? !(v < *k.max) : !(v <= *k.max))) return false;
  return true;
}

std::optional<double> as_number(const toml::node& n) {
  if (n.is_floating_point()) return n.as_floating_point()->get();
  if (n.is_integer()) return static_cast<double>(n.as_integer()->get());
  return std::nullopt;
}

// A schema key with the same last component in another section ("gas.gamma" ->
// "collision.gamma"), or "".
std::string same_name_elsewhere(const std::string& word, const std::vector<std::string>& paths) {
  for (const auto& p : paths) {
    const auto dot = p.rfind('.');
    if (p.substr(dot == std::string::npos ? 0 : dot + 1) == word) return p;
  }
  return "";
}

toml::node_view<const toml::node> view_at(const toml::table& t, const std::string& path) {
  toml::node_view<const toml::node> v{t};
  for (const auto& p : split_path(path)) v = v[p];
  return v;
}

class Validator {
 public:
  Validator(const Schema& schema, const toml::table& doc, std::string origin,
            std::map<std::string, std::string> override_origins)
      : schema_(schema),
        doc_(doc),
        origin_(std::move(origin)),
        overrides_(std::move(override_origins)) {}

  std::vector<Diagnostic> diagnostics;
  std::vector<std::string> notes;  // file keys set aside because an override made them moot
  toml::table resolved;

  void run() {
    for (const auto& spec : schema_.keys) resolve_key(spec);
    find_unknown(doc_, "");
  }

 private:
  // The --set that made path: the override of path itself, or of a key below it (an
  // unknown section that only an override created, e.g. --set nonsense.key=1).
  const std::string* override_of(const std::string& path) const {
    if (auto it = overrides_.find(path); it != overrides_.end()) return &it->second;
    const auto below = overrides_.lower_bound(path + ".");
    if (below != overrides_.end() && below->first.rfind(path + ".", 0) == 0) return &below->second;
    return nullptr;
  }

  std::string where(const std::string& path, const toml::node* n) const {
    if (const auto* o = override_of(path)) return *o;
    if (n) {
      const auto& src = n->source();
      if (src.begin.line > 0)
        return fmt::format("{}:{}:{}", origin_, src.begin.line, src.begin.column);
    }
    return origin_;
  }

  void error(const std::string& path, const toml::node* n, std::string msg) {
    const bool located = n && n->source().begin.line > 0 && !override_of(path);
    diagnostics.push_back({where(path, n), path, std::move(msg),
                           located ? static_cast<int>(n->source().begin.line) : 0,
                           located ? static_cast<int>(n->source().begin.column) : 0});
  }

  // Unknown keys are located at the key itself, not at its value.
  void error_at_key(const std::string& path, const toml::key& k, std::string msg) {
    if (override_of(path) || k.source().begin.line == 0)
      return error(path, nullptr, std::move(msg));
    const auto& b = k.source().begin;
    diagnostics.push_back({fmt::format("{}:{}:{}", origin_, b.line, b.column), path, std::move(msg),
                           static_cast<int>(b.line), static_cast<int>(b.column)});
  }

  // Returns the resolved string value of key if it resolved, else nullopt.
  std::optional<std::string> resolved_string(const std::string& path) const {
    auto v = view_at(resolved, path);
    if (auto s = v.value<std::string>()) return *s;
    return std::nullopt;
  }

  // "" if all conditions hold, else the text of the first that does not.
  std::string failed_condition(const std::vector<Condition>& when) const {
    for (const auto& c : when) {
      const auto v = resolved_string(c.key);
      if (!v || std::find(c.values.begin(), c.values.end(), *v) == c.values.end()) {
        std::string s = c.key + " = " + quote_list(c.values);
        if (c.values.size() > 1) s = c.key + " is one of " + quote_list(c.values);
        return s + (v ? fmt::format(" (here it is \"{}\")", *v) : std::string{});
      }
    }
    return "";
  }

  bool condition_overridden(const KeySpec& spec) const {
    for (const auto* when : {&spec.when, &spec.or_when})
      for (const auto& c : *when)
        if (overrides_.count(c.key)) return true;
    return false;
  }

  void resolve_key(const KeySpec& spec) {
    const auto v = view_at(doc_, spec.path);
    const toml::node* n = v.node();
    std::string failed = failed_condition(spec.when);
    if (!failed.empty() && !spec.or_when.empty()) {
      const std::string other = failed_condition(spec.or_when);
      failed = other.empty() ? "" : failed + ", or when " + other;
    }
    if (!failed.empty()) {
      if (n && !overrides_.count(spec.path) && condition_overridden(spec)) {
        // The file set it for the value the override replaced (e.g. hydro.cfl for an
        // explicit integrator, and --set hydro.integrator=arkode_imex): set aside, said.
        notes.push_back(fmt::format("{}: {} set aside: it applies only when {}",
                                    where(spec.path, n), spec.path, failed));
      } else if (n) {
        error(spec.path, n, "this key applies only when " + failed);
      }
      return;
    }
    if (!n) {
      if (spec.default_toml.empty()) {
        error(spec.path, nullptr,
              fmt::format("required key is missing ({}: {})", type_name(spec.type),
                          spec.description));
        return;
      }
      auto parsed = toml::parse("v = " + spec.default_toml);
      store(spec, *parsed["v"].node());
      return;
    }
    if (check_value(spec, *n)) store(spec, *n);
  }

  bool check_value(const KeySpec& spec, const toml::node& n) {
    const std::string bounds = bounds_text(spec);
    switch (spec.type) {
      case ValueType::kFloat: {
        auto x = as_number(n);
        if (!x) return fail(spec, n, "expected a number, got " + describe(n));
        if (!std::isfinite(*x))
          return fail(spec, n, "expected a finite number, got " + describe(n));
        if (!in_bounds(spec, *x))
          return fail(spec, n, fmt::format("expected a number {}, got {}", bounds, describe(n)));
        return true;
      }
      case ValueType::kInteger: {
        if (!n.is_integer()) {
          std::string hint;
          if (auto x = as_number(n);
              x && std::isfinite(*x) && std::floor(*x) == *x && std::abs(*x) < 9e15)
            hint = fmt::format(" (write {:.0f} without a decimal point or exponent)", *x);
          return fail(spec, n, "expected an integer, got " + describe(n) + hint);
        }
        if (!in_bounds(spec, static_cast<double>(n.as_integer()->get())))
          return fail(spec, n, fmt::format("expected an integer {}, got {}", bounds, describe(n)));
        return true;
      }
      case ValueType::kString: {
        if (!n.is_string()) return fail(spec, n, "expected a string, got " + describe(n));
        const auto& s = n.as_string()->get();
        if (!spec.choices.empty() &&
            std::find(spec.choices.begin(), spec.choices.end(), s) == spec.choices.end()) {
          std::string msg =
              fmt::format("expected one of {}, got \"{}\"", quote_list(spec.choices), s);
          if (auto near = nearest(s, spec.choices); !near.empty())
            msg += fmt::format(" (did you mean \"{}\"?)", near);
          return fail(spec, n, msg);
        }
        return true;
      }
      case ValueType::kBool:
        if (!n.is_boolean()) return fail(spec, n, "expected true or false, got " + describe(n));
        return true;
      case ValueType::kIntegerArray: {
        if (!n.is_array())
          return fail(spec, n, "expected an array of integers, got " + describe(n));
        bool ok = true;
        std::size_t i = 0;
        for (const auto& e : *n.as_array()) {
          if (!e.is_integer() || !in_bounds(spec, static_cast<double>(e.as_integer()->get())))
            ok = fail(spec, e,
                      fmt::format("element {} must be an integer{}{}, got {}", i,
                                  bounds.empty() ? "" : " ", bounds, describe(e)));
          ++i;
        }
        return ok;
      }
      case ValueType::kStringArray: {
        if (!n.is_array()) return fail(spec, n, "expected an array of strings, got " + describe(n));
        bool ok = true;
        std::size_t i = 0;
        std::set<std::string> seen;
        for (const auto& e : *n.as_array()) {
          if (!e.is_string()) {
            ok = fail(spec, e, fmt::format("element {} must be a string, got {}", i, describe(e)));
          } else {
            const auto& v = e.as_string()->get();
            if (!spec.choices.empty() &&
                std::find(spec.choices.begin(), spec.choices.end(), v) == spec.choices.end()) {
              std::string msg = fmt::format("element {} must be one of {}, got \"{}\"", i,
                                            quote_list(spec.choices), v);
              if (auto near = nearest(v, spec.choices); !near.empty())
                msg += fmt::format(" (did you mean \"{}\"?)", near);
              ok = fail(spec, e, msg);
            } else if (!seen.insert(v).second) {
              ok = fail(spec, e, fmt::format("element {} repeats \"{}\"", i, v));
            }
          }
          ++i;
        }
        return ok;
      }
      case ValueType::kFloatArray: {
        if (!n.is_array()) return fail(spec, n, "expected an array of numbers, got " + describe(n));
        bool ok = true;
        std::size_t i = 0;
        for (const auto& e : *n.as_array()) {
          auto x = as_number(e);
          if (!x || !std::isfinite(*x) || !in_bounds(spec, *x)) {
            ok = fail(spec, e,
                      fmt::format("element {} must be a finite number{}{}, got {}", i,
                                  bounds.empty() ? "" : " ", bounds, describe(e)));
          }
          ++i;
        }
        return ok;
      }
    }
    return false;
  }

  bool fail(const KeySpec& spec, const toml::node& n, std::string msg) {
    error(spec.path, &n, std::move(msg));
    return false;
  }

  // Stores the value; numbers of float keys are stored as floats.
  void store(const KeySpec& spec, const toml::node& n) {
    if (spec.type == ValueType::kFloat) {
      insert_at(resolved, spec.path, toml::value<double>(*as_number(n)));
    } else if (spec.type == ValueType::kFloatArray) {
      toml::array a;
      for (const auto& e : *n.as_array()) a.push_back(*as_number(e));
      insert_at(resolved, spec.path, std::move(a));
    } else if (spec.type == ValueType::kIntegerArray || spec.type == ValueType::kStringArray) {
      insert_at(resolved, spec.path, *n.as_array());
    } else if (spec.type == ValueType::kInteger) {
      insert_at(resolved, spec.path, toml::value<int64_t>(n.as_integer()->get()));
    } else if (spec.type == ValueType::kBool) {
      insert_at(resolved, spec.path, toml::value<bool>(n.as_boolean()->get()));
    } else {
      insert_at(resolved, spec.path, toml::value<std::string>(n.as_string()->get()));
    }
  }

  void find_unknown(const toml::table& t, const std::string& prefix) {
    for (const auto& [k, v] : t) {
      const std::string path =
          prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
      const bool is_key = std::any_of(schema_.keys.begin(), schema_.keys.end(),
                                      [&](const KeySpec& s) { return s.path == path; });
      const bool is_section =
          std::any_of(schema_.keys.begin(), schema_.keys.end(),
                      [&](const KeySpec& s) { return s.path.rfind(path + ".", 0) == 0; });
      if (is_key) continue;  // checked by resolve_key
      if (is_section) {
        if (v.is_table()) {
          find_unknown(*v.as_table(), path);
        } else {
          error(path, &v, "expected a table (section), got " + describe(v));
        }
        continue;
      }
      // Valid names at this level: keys and sections alike.
      std::vector<std::string> siblings, all;
      const std::string lead = prefix.empty() ? "" : prefix + ".";
      for (const auto& s : schema_.keys) {
        all.push_back(s.path);
        if (s.path.rfind(lead, 0) != 0) continue;
        const std::string rest = s.path.substr(lead.size());
        siblings.push_back(rest.substr(0, rest.find('.')));
      }
      std::string msg = "unknown key";
      if (auto near = nearest(std::string(k.str()), siblings); !near.empty()) {
        msg += fmt::format(" (did you mean \"{}\"?)", prefix.empty() ? near : prefix + "." + near);
      } else if (auto moved = same_name_elsewhere(std::string(k.str()), all); !moved.empty()) {
        msg += fmt::format(" (did you mean \"{}\"?)", moved);
      } else if (!siblings.empty()) {
        std::sort(siblings.begin(), siblings.end());
        siblings.erase(std::unique(siblings.begin(), siblings.end()), siblings.end());
        msg += fmt::format("; valid keys here: {}", quote_list(siblings));
      }
      error_at_key(path, k, msg);
    }
  }

  const Schema& schema_;
  const toml::table& doc_;
  std::string origin_;
  std::map<std::string, std::string> overrides_;
};

}  // namespace

CaseError::CaseError(std::vector<Diagnostic> diagnostics)
    : std::runtime_error(join_diagnostics(diagnostics)), diagnostics_(std::move(diagnostics)) {}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub =
          prev[j - 1] + (std::tolower(a[i - 1]) == std::tolower(b[j - 1]) ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string nearest(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const auto& c : candidates) {
    const auto d = edit_distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}


// Where each key of the file stands ("file:line:col"), for diagnostics found after
// validation (CaseDocument::problem). Arrays count as one key.
void collect_locations(const toml::table& t, const std::string& prefix, const std::string& origin,
                       std::map<std::string, std::string>& out) {
  for (const auto& [k, node] : t) {
    const std::string path =
        prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const auto* sub = node.as_table()) {
      collect_locations(*sub, path, origin, out);
    } else if (const auto& b = node.source().begin; b.line > 0) {
      out[path] = fmt::format("{}:{}:{}", origin, b.line, b.column);
    }
  }
}

CaseDocument parse_case(const std::string& text, const std::string& origin, const std::string& name,
                        const std::vector<std::string>& overrides) {
  std::vector<Diagnostic> diags;
  toml::table doc;
  try {
    doc = toml::parse(text, origin);
  } catch (const toml::parse_error& e) {
    diags.push_back(
        {fmt::format("{}:{}:{}", origin, e.source().begin.line, e.source().begin.column), "",
         "TOML syntax error: " + std::string(e.description())});
    throw CaseError(diags);
  }

  std::map<std::string, std::string> override_origins;
  for (const auto& o : overrides) {
    const std::string where = "--set " + o;
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0) {
      diags.push_back({where, "", "expected key=value, e.g. --set linear.rtol=1e-10"});
      continue;
    }
    const std::string key = o.substr(0, eq), text_value = o.substr(eq + 1);
    // One key and one value per --set: a line break would let a second key in unseen, and
    // a table would replace the case's whole section (gas={phi=0.3} dropped gas.N).
    if (o.find_first_of("\r\n") != std::string::npos) {
      diags.push_back({where, "", "one key=value per --set: this one holds a line break"});
      continue;
    }
    toml::table parsed;
    try {
      parsed = toml::parse("v = " + text_value);
    } catch (const toml::parse_error&) {
      parsed.insert_or_assign("v", text_value);  // a bare word is a string
    }
    const auto* value = parsed.get("v");
    bool has_table = parsed.size() != 1 || value->is_table();
    if (const auto* arr = value->as_array())
      for (const auto& e : *arr) has_table = has_table || e.is_table() || e.is_array();
    if (has_table) {
      diags.push_back({where, key,
                       "--set takes a number, string, boolean or array of them; set the keys of "
                       "a table one by one (--set " +
                           key + ".KEY=VALUE)"});
      continue;
    }
    bool inserted = false;
    value->visit([&](auto&& x) { inserted = insert_at(doc, key, x); });
    if (!inserted) {
      diags.push_back({where, key, "a parent of this key is not a table"});
      continue;
    }
    override_origins[key] = where;
  }

  Validator v(case_schema(), doc, origin, override_origins);
  v.run();
  // In file order; problems without a line (missing keys, overrides) first.
  std::stable_sort(v.diagnostics.begin(), v.diagnostics.end(),
                   [](const Diagnostic& a, const Diagnostic& b) {
                     return std::tie(a.line, a.column) < std::tie(b.line, b.column);
                   });
  diags.insert(diags.end(), v.diagnostics.begin(), v.diagnostics.end());
  if (!diags.empty()) throw CaseError(diags);

  std::map<std::string, std::string> origins;  // overrides first: they win
  collect_locations(doc, "", origin, origins);
  for (const auto& [key, where] : override_origins) origins[key] = where;
  CaseDocument resolved(name, origin, std::move(v.resolved), std::move(v.notes),
                        std::move(origins));
  auto applies = [&](const std::vector<Condition>& when) {
    return std::all_of(when.begin(), when.end(), [&](const Condition& c) {
      return resolved.has(c.key) && std::find(c.values.begin(), c.values.end(),
                                              resolved.get_string(c.key)) != c.values.end();
    });
  };
  for (const auto& cc : case_schema().cross_checks)
    if (applies(cc.when)) cc.check(resolved, diags);
  if (!diags.empty()) throw CaseError(diags);
  for (const auto& a : case_schema().advisories) {
    if (!applies(a.when)) continue;
    std::vector<std::string> notes;
    a.note(resolved, notes);
    for (auto& n : notes) resolved.add_note(std::move(n));
  }
  return resolved;
}

fs::path cases_directory() {
  if (const char* env = std::getenv("VISCOGAS_CASES"); env && *env) return env;
  return VISCOGAS_SOURCE_CASES_DIR;
}

fs::path locate_case(const std::string& name_or_path) {
  const bool is_path = name_or_path.find('/') != std::string::npos ||
                       (name_or_path.size() > 5 && name_or_path.ends_with(".toml"));
  if (is_path) return name_or_path;
  return cases_directory() / (name_or_path + ".toml");
}

CaseDocument load_case(const std::string& name_or_path, const std::vector<std::string>& overrides) {
  const fs::path p = locate_case(name_or_path);
  std::error_code ec;
  const auto status = fs::status(p, ec);
  if (!fs::exists(status)) {
    std::string msg = "no such case file";
    if (p.parent_path() == cases_directory()) {
      std::vector<std::string> names;
      for (const auto& c : list_cases()) names.push_back(c.name);
      if (auto near = nearest(name_or_path, names); !near.empty())
        msg += fmt::format(" (did you mean \"{}\"?)", near);
      msg += "; `viscogas list` shows the named cases";
    }
    throw CaseError({{p.string(), "", msg}});
  }
  // Only a regular file of a case's size is read: a FIFO would block, /dev/zero never end.
  if (fs::is_directory(status))
    throw CaseError({{p.string(), "", "is a directory, not a case file"}});
  if (!fs::is_regular_file(status))
    throw CaseError({{p.string(), "", "is not a regular file (a device, FIFO or socket)"}});
  constexpr std::uintmax_t kMaxCaseBytes = 1 << 20;
  if (const auto size = fs::file_size(p, ec); !ec && size > kMaxCaseBytes)
    throw CaseError({{p.string(), "",
                      fmt::format("{} bytes: too large for a case file (at most {})", size,
                                  kMaxCaseBytes)}});
  std::ifstream in(p);
  if (!in)
    throw CaseError({{p.string(), "", std::string("cannot be read: ") + std::strerror(errno)}});
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_case(ss.str(), p.string(), p.stem().string(), overrides);
}

std::vector<CaseListing> list_cases() {
  std::vector<CaseListing> out;
  const auto dir = cases_directory();
  if (!fs::is_directory(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".toml") continue;
    CaseListing l{e.path().stem().string(), ""};
    try {
      auto t = toml::parse_file(e.path().string());
      l.description = t["description"].value_or(std::string("(no description)"));
    } catch (const toml::parse_error& err) {
      l.description = "(invalid TOML: " + std::string(err.description()) + ")";
    }
    out.push_back(l);
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  return out;
}

// --- CaseDocument ------------------------------------------------------------------------------

CaseDocument::CaseDocument(std::string name, fs::path source, toml::table resolved,
                           std::vector<std::string> notes,
                           std::map<std::string, std::string> origins)
    : name_(std::move(name)),
      source_(std::move(source)),
      resolved_(std::move(resolved)),
      notes_(std::move(notes)),
      origins_(std::move(origins)) {}

Diagnostic CaseDocument::problem(const std::string& key, std::string message) const {
  if (auto it = origins_.find(key); it != origins_.end())
    return {it->second, key, std::move(message)};
  return {source_.string(), key, std::move(message)};  // a default
}

namespace {

// Shortest text that reads back to the same double, always with a '.' or exponent.
std::string float_text(double x) {
  std::string f = fmt::format("{}", x);
  if (f.find_first_of(".eEni") == std::string::npos) f += ".0";
  return f;
}

std::string string_text(const std::string& v) {
  std::string out = "\"";
  for (char ch : v) {
    switch (ch) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(ch) < 0x20)
          out += fmt::format("\\u{:04x}", ch);
        else
          out += ch;
    }
  }
  return out + "\"";
}

std::string value_text(const toml::node& n) {
  if (n.is_floating_point()) return float_text(n.as_floating_point()->get());
  if (n.is_integer()) return fmt::format("{}", n.as_integer()->get());
  if (n.is_boolean()) return n.as_boolean()->get() ? "true" : "false";
  if (n.is_string()) return string_text(n.as_string()->get());
  std::string s = "[";
  for (const auto& e : *n.as_array()) s += (s.size() > 1 ? ", " : "") + value_text(e);
  return s + "]";
}

}  // namespace

// Resolved keys in schema order, one [section] per table, floats in shortest round-trip form.
std::string CaseDocument::to_toml() const {
  std::vector<std::pair<std::string, std::string>> sections;  // (name, lines), first-seen order
  for (const auto& spec : case_schema().keys) {
    const auto v = view_at(resolved_, spec.path);
    if (!v.node()) continue;
    const auto dot = spec.path.rfind('.');
    const std::string sec = dot == std::string::npos ? "" : spec.path.substr(0, dot);
    auto it = std::find_if(sections.begin(), sections.end(),
                           [&](const auto& p) { return p.first == sec; });
    if (it == sections.end()) it = sections.insert(sections.end(), {sec, ""});
    it->second += spec.path.substr(dot == std::string::npos ? 0 : dot + 1) + " = " +
                  value_text(*v.node()) + "\n";
  }
  std::string out;
  for (const auto& [name, lines] : sections)
    out += (name.empty() ? "" : "\n[" + name + "]\n") + lines;
  return out;
}

std::string unit_symbol(const std::string& unit) {
  return unit == "collisions" ? "C" : unit == "tau" ? "tau" : "t";
}

std::vector<std::string> differing_keys(const CaseDocument& a, const CaseDocument& b) {
  std::vector<std::string> keys;
  for (const auto& spec : case_schema().keys) {
    const auto* x = view_at(a.table(), spec.path).node();
    const auto* y = view_at(b.table(), spec.path).node();
    if ((x == nullptr) != (y == nullptr) || (x && value_text(*x) != value_text(*y)))
      keys.push_back(spec.path);
  }
  return keys;
}

const toml::node& CaseDocument::at(const std::string& path) const {
  const auto v = view_at(resolved_, path);
  if (!v.node()) throw std::logic_error("case key not resolved: " + path);
  return *v.node();
}

bool CaseDocument::has(const std::string& path) const {
  return view_at(resolved_, path).node() != nullptr;
}

double CaseDocument::get_float(const std::string& path) const {
  return *as_number(at(path));
}

long long CaseDocument::get_int(const std::string& path) const {
  return at(path).as_integer()->get();
}

std::string CaseDocument::get_string(const std::string& path) const {
  const auto& n = at(path);
  if (!n.is_string()) throw std::logic_error("case key is not a string: " + path);
  return n.as_string()->get();
}

bool CaseDocument::get_bool(const std::string& path) const {
  return at(path).as_boolean()->get();
}

std::vector<long long> CaseDocument::get_int_array(const std::string& path) const {
  std::vector<long long> out;
  for (const auto& e : *at(path).as_array()) out.push_back(e.as_integer()->get());
  return out;
}

std::vector<std::string> CaseDocument::get_string_array(const std::string& path) const {
  std::vector<std::string> out;
  for (const auto& e : *at(path).as_array()) out.push_back(e.as_string()->get());
  return out;
}

std::vector<double> CaseDocument::get_float_array(const std::string& path) const {
  std::vector<double> out;
  for (const auto& e : *at(path).as_array()) out.push_back(*as_number(e));
  return out;
}

}  // namespace viscogas::cases
