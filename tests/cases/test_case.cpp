// Case validation: messages in the user's words, all problems in one pass, overrides.
#include <catch2/catch.hpp>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <viscogas/cases/case.hpp>
#include <viscogas/cases/schema.hpp>

using namespace viscogas::cases;
using Catch::Matchers::Contains;

namespace {

const std::string kMinimal = R"(description = "d"
module = "linear"
[linear]
system = "shear"
k = [0.1]
tau_end = 10.0
)";

std::vector<Diagnostic> diagnostics_of(const std::string& text,
                                       const std::vector<std::string>& ov = {}) {
  try {
    parse_case(text, "t.toml", "t", ov);
  } catch (const CaseError& e) {
    return e.diagnostics();
  }
  return {};
}

std::string all_text(const std::vector<Diagnostic>& d) {
  std::string s;
  for (const auto& x : d) s += x.format() + "\n";
  return s;
}

}  // namespace

TEST_CASE("a minimal case resolves with defaults filled in", "[unit]") {
  const auto c = parse_case(kMinimal, "t.toml", "t");
  CHECK(c.get_float("gas.phi") == 0.2);
  CHECK(c.get_string("collision.model") == "viscoelastic");
  CHECK(c.get_float("collision.gamma") == 0.0577);
  CHECK(c.get_float("linear.rtol") == 1e-8);
  CHECK(c.get_float("linear.initial.w_perp") == 1.0);
  CHECK_FALSE(c.has("linear.initial.rho"));  // applies to system = "modes" only
  CHECK_FALSE(c.has("collision.eps"));       // applies to model = "constant" only
  // The resolved text parses again to the same case (round trip).
  const auto again = parse_case(c.to_toml(), "again.toml", "t");
  CHECK(again.to_toml() == c.to_toml());
}

TEST_CASE("every problem of a file is reported in one pass, with line and key", "[unit]") {
  std::ifstream in(std::string(VISCOGAS_SOURCE_DIR) + "/tests/data/bad-many.toml");
  std::stringstream ss;
  ss << in.rdbuf();
  const auto d = diagnostics_of(ss.str());
  const auto text = all_text(d);
  INFO(text);
  CHECK(d.size() == 7);
  CHECK_THAT(
      text, Contains("t.toml:5:7: gas.phi: expected a number > 0 and < 0.9069, got the float 1.5"));
  CHECK_THAT(text, Contains("t.toml:6:1: gas.sigm: unknown key (did you mean \"gas.sigma\"?)"));
  CHECK_THAT(text, Contains("t.toml:11:9: collision.gamma: this key applies only when "
                            "collision.model = \"viscoelastic\" (here it is \"constant\")"));
  CHECK_THAT(text, Contains("linear.system: expected one of \"shear\", \"modes\", got \"sheer\" "
                            "(did you mean \"shear\"?)"));
  CHECK_THAT(
      text,
      Contains(
          "t.toml:15:11: linear.k: element 1 must be a finite number > 0, got the float -2.0"));
  CHECK_THAT(text,
             Contains("t.toml:16:11: linear.tau_end: expected a finite number, got the float nan"));
  CHECK_THAT(text, Contains("t.toml:17:11: linear.samples: expected an integer, got the float "
                            "1000.0 (write 1000 without a decimal point or exponent)"));
}

TEST_CASE("syntax errors name the line", "[unit]") {
  std::ifstream in(std::string(VISCOGAS_SOURCE_DIR) + "/tests/data/bad-syntax.toml");
  std::stringstream ss;
  ss << in.rdbuf();
  const auto d = diagnostics_of(ss.str());
  REQUIRE(d.size() == 1);
  CHECK_THAT(d[0].format(), Contains("t.toml:1:"));
  CHECK_THAT(d[0].format(), Contains("TOML syntax error"));
}

TEST_CASE("missing required keys and wrong types", "[unit]") {
  const auto d = diagnostics_of("module = \"linear\"\n[linear]\nsystem = 3\nk=[0.1]\n");
  const auto text = all_text(d);
  INFO(text);
  CHECK_THAT(text, Contains("t.toml: description: required key is missing (string:"));
  CHECK_THAT(text, Contains("t.toml:3:10: linear.system: expected a string, got the integer 3"));
  CHECK_THAT(text, Contains("linear.tau_end: required key is missing"));
  const auto d2 = diagnostics_of(kMinimal + "[gas.phi]\nx = 1\n");
  CHECK_THAT(all_text(d2), Contains("gas.phi: expected a number, got a table"));
  const auto d3 = diagnostics_of("gas = 3\n" + kMinimal);
  CHECK_THAT(all_text(d3),
             Contains("t.toml:1:7: gas: expected a table (section), got the integer 3"));
  const auto d4 = diagnostics_of("linar = 1\n" + kMinimal);
  CHECK_THAT(all_text(d4), Contains("t.toml:1:1: linar: unknown key (did you mean \"linear\"?)"));
  const auto d5 = diagnostics_of(kMinimal + "zzz = 1\n");
  CHECK_THAT(all_text(d5),
             Contains("linear.zzz: unknown key; valid keys here: \"atol\", \"box_sides\""));
  const auto d6 = diagnostics_of(kMinimal + "[gas]\ngamma = 0.1\n");
  CHECK_THAT(all_text(d6),
             Contains("t.toml:8:1: gas.gamma: unknown key (did you mean \"collision.gamma\"?)"));
}

TEST_CASE("cross-key checks: wavenumbers needed, constant eps refused by linear", "[unit]") {
  const auto d = diagnostics_of(R"(description = "d"
module = "linear"
[collision]
model = "constant"
eps = 0.9
[linear]
system = "shear"
tau_end = 10.0
)");
  const auto text = all_text(d);
  INFO(text);
  CHECK(d.size() == 2);
  CHECK_THAT(text, Contains("give at least one wavenumber"));
  CHECK_THAT(text, Contains("use collision.model = \"viscoelastic\" or \"elastic\""));
}

TEST_CASE("cross-key problems are located where the user gave the key", "[unit]") {
  // At its line in the file, at its --set override, or at the file when it is a default.
  const std::string imex = R"(description = "d"
module = "hydro"
[hydro]
integrator = "arkode_imex"
order = 2
[hydro.end]
unit = "tau"
value = 1.0
[hydro.initial]
kind = "uniform"
)";
  CHECK_THAT(all_text(diagnostics_of(imex)),
             Contains("t.toml:5:9: hydro.order: arkode_imex has ARKODE's IMEX pairs"));
  CHECK_THAT(all_text(diagnostics_of(imex, {"hydro.order=2"})),
             Contains("--set hydro.order=2: hydro.order: arkode_imex has"));
  const auto d = diagnostics_of(kMinimal, {"collision.model=constant", "collision.eps=0.9"});
  CHECK_THAT(all_text(d), Contains("--set collision.model=constant: collision.model: the linear "
                                   "module solves"));
  const auto defaults = diagnostics_of(R"(description = "d"
module = "linear"
[linear]
system = "shear"
tau_end = 10.0
)");
  CHECK_THAT(all_text(defaults), Contains("t.toml: linear.k: give at least one wavenumber"));
}

TEST_CASE("overrides (--set) are applied, typed, and reported by their origin", "[unit]") {
  const auto c =
      parse_case(kMinimal, "t.toml", "t",
                 {"linear.rtol=1e-11", "collision.model=elastic", "linear.k=[0.2, 0.3]"});
  CHECK(c.get_float("linear.rtol") == 1e-11);
  CHECK(c.get_string("collision.model") == "elastic");
  CHECK(c.get_float_array("linear.k").size() == 2);
  const auto d = diagnostics_of(kMinimal, {"linear.rtol=-1", "linear.rtoll=1", "nonsense"});
  const auto text = all_text(d);
  INFO(text);
  CHECK_THAT(text, Contains("--set linear.rtol=-1: linear.rtol: expected a number >= 1e-15 and < "
                            "1, got the integer -1"));
  CHECK_THAT(
      text,
      Contains("--set linear.rtoll=1: linear.rtoll: unknown key (did you mean \"linear.rtol\"?)"));
  CHECK_THAT(text, Contains("--set nonsense: expected key=value"));
  // An unknown section that only an override made is blamed on that override, not the file.
  const auto d3 = diagnostics_of(kMinimal, {"nonsense.key=1"});
  CHECK_THAT(all_text(d3), Contains("--set nonsense.key=1: nonsense: unknown key"));
  // A string where a number is expected is an error, not coerced.
  const auto d2 = diagnostics_of(kMinimal, {"linear.tau_end=abc"});
  CHECK_THAT(all_text(d2), Contains("linear.tau_end: expected a number, got the string \"abc\""));
}

TEST_CASE("unknown case names suggest the nearest named case", "[unit]") {
  try {
    load_case("linear-shaer");
    FAIL("no error");
  } catch (const CaseError& e) {
    CHECK_THAT(std::string(e.what()), Contains("did you mean \"linear-shear\"?"));
  }
}

TEST_CASE("docs/cases.md documents every schema key, and only those", "[unit]") {
  std::ifstream in(std::string(VISCOGAS_SOURCE_DIR) + "/docs/cases.md");
  REQUIRE(in);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  std::set<std::string> schema_keys, doc_keys;
  for (const auto& k : case_schema().keys) schema_keys.insert(k.path);
  // Keys are documented as table rows: | `path` | type | default | meaning |
  const std::regex row(R"(\n\| `([A-Za-z0-9_.]+)` \|)");
  for (auto it = std::sregex_iterator(doc.begin(), doc.end(), row); it != std::sregex_iterator();
       ++it)
    doc_keys.insert((*it)[1]);
  for (const auto& k : schema_keys) CHECK(doc_keys.count(k) == 1);
  for (const auto& k : doc_keys) CHECK(schema_keys.count(k) == 1);
  // And the table is exactly what `viscogas keys` prints (regenerate the doc if not).
  CHECK(doc.find(schema_markdown(case_schema())) != std::string::npos);
}

TEST_CASE("every named case validates", "[unit]") {
  const auto cases = list_cases();
  CHECK(cases.size() >= 2);
  for (const auto& c : cases) {
    INFO("case " << c.name);
    CHECK_NOTHROW(load_case(c.name));
  }
}

TEST_CASE("output.snapshots must increase, for hydro and md alike", "[unit]") {
  for (const std::string c : {"prl2004-hd", "md-quick"}) {
    INFO(c);
    try {
      load_case(c, {"output.snapshots=[10.0, 5.0]"});
      FAIL("no error");
    } catch (const CaseError& e) {
      REQUIRE(e.diagnostics().size() == 1);
      CHECK_THAT(e.diagnostics()[0].format(),
                 Contains("output.snapshots: the snapshots must increase"));
    }
  }
}

TEST_CASE("md: too few disks, or too dense for the initial square lattice, refused at check time",
          "[unit]") {
  const auto problems = [](const std::vector<std::string>& ov) {
    try {
      load_case("md-quick", ov);
    } catch (const CaseError& e) {
      return all_text(e.diagnostics());
    }
    return std::string();
  };
  CHECK_THAT(problems({"gas.N=15"}), Contains("gas.N: the md module needs at least 16 disks"));
  // N = 1e4: a 100 x 100 lattice, spacing L/100 > sigma below phi = pi/4.
  CHECK(problems({"gas.phi=0.78"}).empty());
  CHECK_THAT(problems({"gas.phi=0.79"}), Contains("gas.phi: the md module starts from a square "
                                                  "lattice of 100 x 100 sites"));
  // N = 17: 5 x 5 sites, so phi < (pi/4) (sqrt(17)/5)^2 = 0.5341.
  CHECK(problems({"gas.N=17", "gas.phi=0.53"}).empty());
  CHECK_THAT(problems({"gas.N=17", "gas.phi=0.54"}), Contains("below phi = 0.5341"));
}

TEST_CASE("differing_keys names the resolved keys two cases disagree on", "[unit]") {
  const auto a = load_case("linear-shear");
  CHECK(differing_keys(a, load_case("linear-shear")).empty());
  // A case read back from its own resolved text is the same case.
  CHECK(differing_keys(a, parse_case(a.to_toml(), "text", "linear-shear")).empty());
  const auto b = load_case("linear-shear", {"linear.rtol=1e-6", "seed=5"});
  CHECK(differing_keys(a, b) == std::vector<std::string>{"seed", "linear.rtol"});
  // Keys of another module: present in one case only.
  const auto md = load_case("md-quick");
  const auto keys = differing_keys(a, md);
  CHECK(std::find(keys.begin(), keys.end(), "md.end.value") != keys.end());
  CHECK(std::find(keys.begin(), keys.end(), "linear.rtol") != keys.end());
}

TEST_CASE("snapshots after an end in collisions are announced before the run, not refused",
          "[unit]") {
  CHECK(load_case("md-quick").notes().empty());
  const auto md = load_case("md-quick", {"md.end.value=500"});
  REQUIRE(md.notes().size() == 1);
  CHECK_THAT(md.notes()[0], Contains("output.snapshots: C = 800, 2000 after the end "
                                     "(md.end.value = 500 collisions per particle)"));
  // An end in time: where it falls in collisions is not known before the run.
  CHECK(load_case("md-quick", {"md.end.unit=time", "md.end.value=1"}).notes().empty());
  const auto hd = load_case("prl2004-hd", {"hydro.end.unit=collisions", "hydro.end.value=1",
                                           "output.snapshots=[0.0, 2.0]"});
  REQUIRE(hd.notes().size() == 1);
  CHECK_THAT(hd.notes()[0], Contains("C = 2 after the end (hydro.end.value = 1 collisions"));
  // Snapshots in the end's unit, tau: announced the same way; in another unit, not.
  const auto by_tau =
      load_case("prl2004-hd", {"hydro.end.unit=tau", "hydro.end.value=10",
                               "output.snapshot_unit=tau", "output.snapshots=[5.0, 20.0]"});
  REQUIRE(by_tau.notes().size() == 1);
  CHECK_THAT(by_tau.notes()[0], Contains("tau = 20 after the end (hydro.end.value = 10 tau)"));
  CHECK(load_case("prl2004-hd",
                  {"hydro.end.unit=tau", "hydro.end.value=10", "output.snapshots=[5.0, 20.0]"})
            .notes()
            .empty());
}

TEST_CASE("output.snapshot_unit: tau in the hydro only", "[unit]") {
  CHECK(load_case("prl2004-hd", {"output.snapshot_unit=tau"}).get_string("output.snapshot_unit") ==
        "tau");
  CHECK(load_case("md-quick", {"output.snapshot_unit=time"}).get_string("output.snapshot_unit") ==
        "time");
  try {
    load_case("md-quick", {"output.snapshot_unit=tau"});
    FAIL("no error");
  } catch (const CaseError& e) {
    REQUIRE(e.diagnostics().size() == 1);
    CHECK_THAT(e.diagnostics()[0].format(), Contains("output.snapshot_unit: the md has no tau"));
  }
}

TEST_CASE("hydro: an effect list in which nothing bounds the time step is refused", "[unit]") {
  const auto problems = [](const std::string& effects) {
    try {
      load_case("prl2004-hd", {"hydro.effects=" + effects});
    } catch (const CaseError& e) {
      return all_text(e.diagnostics());
    }
    return std::string();
  };
  CHECK_THAT(problems("[]"),
             Contains("hydro.effects: no effect in this list bounds the time step"));
  CHECK_THAT(problems("[\"density_heat_flux\"]"), Contains("include one of advection, pressure"));
  CHECK(problems("[\"density_heat_flux\", \"cooling\"]").empty());
  CHECK(problems("[\"advection\"]").empty());
}
