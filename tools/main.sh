#!/usr/bin/env bash
# The main job: installs what is missing, builds, and reproduces the paper's linear
# analysis (Fig. 4 closed forms, k_par*), hydro results (Figs. 2 right, 3, 4, 5) and a
# tenth-size MD run (Figs. 1, 2 left), with plots, and that MD run against hydro of the same
# gas (hd-quick, docs/md-vs-hydro.md), and writes out/report.html, the reproduction report.
# About four minutes on one core.
#   tools/main.sh [OUT_ROOT]      (default: out/)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/tools/setup.sh"
out="${1:-$root/out}"
bin="${BUILD_DIR:-$root/build}/viscogas"
for c in linear-shear linear-modes; do
  "$bin" run "$c" --out "$out/$c" --force
  png=$(/usr/bin/python3 "$root/tools/plot_linear.py" "$out/$c")
  echo "$c: results in $out/$c/ (summary.json, results.h5), plot $png"
done
for c in shear-mode-k0.03 shear-mode-k0.08 shear-mode-k0.2 fig5-shear-coupling prl2004-hd hd-quick; do
  "$bin" run "$c" --out "$out/$c" --force
  pngs=$(/usr/bin/python3 "$root/tools/plot_hydro.py" "$out/$c" | tr '\n' ' ')
  echo "$c: results in $out/$c/ (summary.json, results.h5, fields.xdmf), plots $pngs"
done
"$bin" run md-quick --out "$out/md-quick" --force
pngs=$(/usr/bin/python3 "$root/tools/plot_md.py" "$out/md-quick" | tr '\n' ' ')
echo "md-quick: results in $out/md-quick/ (summary.json, results.h5), plots $pngs"
/usr/bin/python3 "$root/tools/compare_md_hydro.py" "$out/md-quick" "$out/hd-quick" \
  --png "$out/compare-md-hydro.png" --json "$out/compare-md-hydro.json"
# One page for all of it: Figs. 1-5, the paper's numbers beside ours, provenance.
report=$(/usr/bin/python3 "$root/tools/report.py" "$out" --html "$out/report.html")
echo "the reproduction report: $report"
