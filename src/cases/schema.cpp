#include <fmt/format.h>

#include <viscogas/cases/schema.hpp>

namespace viscogas::cases {

std::string type_name(ValueType t) {
  switch (t) {
    case ValueType::kFloat:
      return "number";
    case ValueType::kInteger:
      return "integer";
    case ValueType::kString:
      return "string";
    case ValueType::kBool:
      return "boolean";
    case ValueType::kFloatArray:
      return "array of numbers";
    case ValueType::kIntegerArray:
      return "array of integers";
    case ValueType::kStringArray:
      return "array of strings";
  }
  return "?";
}

std::string schema_markdown(const Schema& s) {
  std::string out =
      "| key | type | default | allowed | applies when | meaning |\n"
      "|---|---|---|---|---|---|\n";
  for (const auto& k : s.keys) {
    std::string allowed;
    if (k.min) allowed += fmt::format("{} {}", k.min_exclusive ? ">" : ">=", *k.min);
    if (k.max)
      allowed +=
          fmt::format("{}{} {}", allowed.empty() ? "" : ", ", k.max_exclusive ? "<" : "<=", *k.max);
    for (std::size_t i = 0; i < k.choices.size(); ++i)
      allowed += (i ? ", `" : "`") + k.choices[i] + "`";
    auto conditions = [](const std::vector<Condition>& list) {
      std::string w;
      for (const auto& c : list) {
        if (!w.empty()) w += " and ";
        w += "`" + c.key + "` = ";
        for (std::size_t i = 0; i < c.values.size(); ++i)
          w += (i ? " or `" : "`") + c.values[i] + "`";
      }
      return w;
    };
    std::string when = conditions(k.when);
    if (!k.or_when.empty()) when += "; or " + conditions(k.or_when);
    const std::string def = k.default_toml.empty() ? "required" : "`" + k.default_toml + "`";
    out += fmt::format("| `{}` | {} | {} | {} | {} | {} |\n", k.path, type_name(k.type), def,
                       allowed, when.empty() ? "always" : when, k.description);
  }
  return out;
}

const Schema& case_schema() {
  static const Schema schema = [] {
    Schema s;
    add_common_schema(s);
    add_linear_schema(s);
    add_hydro_schema(s);
    add_md_schema(s);
    add_memory_check(s);
    return s;
  }();
  return schema;
}

}  // namespace viscogas::cases
