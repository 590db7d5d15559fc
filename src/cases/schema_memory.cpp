// The memory a hydro or md run needs, estimated from its case, against the memory this
// machine has (or VISCOGAS_MAX_MEMORY_GB): a case that cannot fit is refused by validation
// (check, show and run alike), before anything is allocated or written.
#include <fmt/format.h>
#include <unistd.h>

#include <cstdlib>
#include <string>
#include <viscogas/cases/case.hpp>
#include <viscogas/cases/schema.hpp>

namespace viscogas::cases {
namespace {

// Measured peak resident sets (Release build, 2026-12-22, this machine kind): hydro with
// ssp_rk3 45 MB at 256^2 and 139 MB at 512^2 (one snapshot), so ~480 bytes per cell above
// ~15 MB; arkode_imex's KLU factors hold ~100 nonzeros per cell on large grids (issue 36),
// ~2 kB per cell with the Jacobian. md ~112 bytes per disk (docs/md.md, "Performance").
// Each snapshot keeps 4 doubles per cell (hydro) or per disk (md) in memory.
constexpr double kBase = 20e6;
constexpr double kHydroCell = 480.0, kImexCell = 2000.0, kMdDisk = 120.0, kSnapshotItem = 32.0;

double available_bytes(std::string& what) {
  if (const char* env = std::getenv("VISCOGAS_MAX_MEMORY_GB"); env && *env) {
    char* end = nullptr;
    const double gb = std::strtod(env, &end);
    if (end != env && gb > 0) {
      what = fmt::format("VISCOGAS_MAX_MEMORY_GB = {:g}", gb);
      return gb * 1e9;
    }
  }
  what = "this machine's memory";
  const long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && size > 0 ? static_cast<double>(pages) * static_cast<double>(size) : 1e300;
}

}  // namespace

void add_memory_check(Schema& s) {
  s.cross_checks.push_back(
      {.when = {{"module", {"hydro", "md"}}},
       .check = [](const CaseDocument& c, std::vector<Diagnostic>& d) {
         const bool hydro = c.get_string("module") == "hydro";
         const double snapshots = static_cast<double>(c.get_float_array("output.snapshots").size());
         double items = 0.0, bytes = 0.0;
         std::string key, unit;
         if (hydro) {
           items = static_cast<double>(c.get_int("hydro.nx")) * static_cast<double>(c.get_int("hydro.ny"));
           const bool imex = c.get_string("hydro.integrator") == "arkode_imex";
           bytes = kBase + items * ((imex ? kImexCell : kHydroCell) + snapshots * kSnapshotItem);
           key = "hydro.nx";
           unit = "cells";
         } else {
           items = static_cast<double>(c.get_int("gas.N"));
           bytes = kBase + items * (kMdDisk + snapshots * kSnapshotItem);
           key = "gas.N";
           unit = "disks";
         }
         std::string what;
         const double limit = available_bytes(what);
         if (bytes > limit)
           d.push_back(c.problem(
               key, fmt::format("{:.3g} {} need about {:.3g} GB (an estimate: docs/cases.md, "
                                "\"Validation\"), more than {} ({:.3g} GB); set "
                                "VISCOGAS_MAX_MEMORY_GB to try anyway",
                                items, unit, bytes / 1e9, what, limit / 1e9)));
       }});
}

}  // namespace viscogas::cases
