#!/usr/bin/env bash
# tools/convergence.py end to end: a tolerance study of linear-shear (differences fall with
# rtol, about in proportion), a step study of ssp_rk3 on a smooth hydro flow (slope 3, the
# method's order), the same with --jobs 2, a grid study (hydro.n), a rerun that reuses the
# completed runs, and refused input.
# usage: test_convergence.sh VISCOGAS_BINARY
set -euo pipefail
bin="$1"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
conv() { /usr/bin/python3 "$root/tools/convergence.py" "$@" --viscogas "$bin" --quiet; }

conv linear-shear "$out/lin" --vary linear.rtol=1e-4,1e-6,1e-8,1e-10 > "$out/lin.log" ||
  fail "linear study failed: $(cat "$out/lin.log")"
/usr/bin/python3 - "$out/lin/convergence.json" <<'PY' || fail "linear convergence.json: $(cat "$out/lin.log")"
import json, sys
r = json.load(open(sys.argv[1]))
d = [run["max_difference"] for run in r["runs"]]
assert r["reference"] == "1e-10" and d[-1] is None, r["reference"]
# Tolerance proportionality of CVODE: each hundredfold tightening cuts the difference
# from the reference at least tenfold, at most 1e4-fold (slope 0.5-2 per decade).
assert d[0] > 10 * d[1] > 100 * d[2], d
for run in r["runs"][1:-1]:
    assert 0.5 < run["slope"] < 2.0, run["slope"]
PY

# ssp_rk3 on the Fig. 4 shear mode (32 x 4 cells to tau = 300): the time error dominates
# the differences from cfl 0.1, so halving the step cuts them 8-fold (slope 3; 2.5-3.7
# allows the reference's own error, 1/8 of the finest run's).
conv shear-mode-k0.08 "$out/hyd" --vary hydro.cfl=0.8,0.4,0.2,0.1 --set hydro.nx=32 \
  --set hydro.ny=4 --set hydro.end.value=300.0 > "$out/hyd.log" || fail "hydro study failed: $(cat "$out/hyd.log")"
/usr/bin/python3 - "$out/hyd/convergence.json" <<'PY' || fail "hydro convergence.json: $(cat "$out/hyd.log")"
import json, sys
r = json.load(open(sys.argv[1]))
for run in r["runs"][1:-1]:
    assert 2.5 < run["slope"] < 3.7, (run["value"], run["slope"])
PY
[ -s "$out/hyd/convergence.png" ] || fail "no convergence.png"

# The same study two runs at a time: the same results (the wall times may differ).
conv shear-mode-k0.08 "$out/par" --vary hydro.cfl=0.8,0.4,0.2,0.1 --set hydro.nx=32 \
  --set hydro.ny=4 --set hydro.end.value=300.0 --jobs 2 > "$out/par.log" ||
  fail "hydro study with --jobs 2 failed: $(cat "$out/par.log")"
/usr/bin/python3 - "$out/hyd/convergence.json" "$out/par/convergence.json" <<'PY' || fail "--jobs 2 differs: $(cat "$out/par.log")"
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:])
assert a["jobs"] == 1 and b["jobs"] == 2
for x, y in zip(a["runs"], b["runs"], strict=True):
    assert x["value"] == y["value"] and x["quantities"] == y["quantities"], (x, y)
    assert x["steps"] == y["steps"] and x["max_difference"] == y["max_difference"], (x, y)
PY
grep -q "2 at a time, so the wall times share the machine" "$out/par.log" || fail "no note of --jobs: $(cat "$out/par.log")"

# A grid study (hydro.n sets nx and ny) of hd-quick's gas from one thermal_modes field to
# C = 300: every grid gets the same field, the milestones and E/E_HCS at fixed C are
# compared, and the observed orders are printed.
conv hd-quick "$out/grid" --vary hydro.n=16,32,64 --set 'hydro.initial.kind="thermal_modes"' \
  --set hydro.end.value=300.0 --set 'output.snapshots=[]' > "$out/grid.log" ||
  fail "grid study failed: $(cat "$out/grid.log")"
/usr/bin/python3 - "$out/grid/convergence.json" <<'PY' || fail "grid convergence.json: $(cat "$out/grid.log")"
import json, sys
r = json.load(open(sys.argv[1]))
nx = [json.load(open(run["dir"] + "/summary.json"))["grid"]["nx"] for run in r["runs"]]
assert nx == [16, 32, 64], nx
q = r["runs"][-1]["quantities"]
for name in ("clusters_form", "density_variance_peak", "E_over_E_HCS at C=100",
             "E_over_E_HCS at C=200"):
    assert q.get(name) is not None, (name, q)
assert r["observed_orders"]["ratio"] == 2.0, r["observed_orders"]
assert "clusters_form" in r["observed_orders"]["orders"]
# The time the clusters form converges: 32^2 and 64^2 within 2%, closer than 16^2 and 32^2.
c = [run["quantities"]["clusters_form"] for run in r["runs"]]
assert abs(c[1] - c[2]) < 0.02 * c[2] and abs(c[1] - c[2]) < abs(c[0] - c[1]), c
PY
grep -q "observed order" "$out/grid.log" || fail "no observed orders: $(cat "$out/grid.log")"
[ -s "$out/grid/series.png" ] || fail "no series.png of the grid study"
if conv hd-quick "$out/gridbad" --vary hydro.n=16,32 --set hydro.nx=8 > "$out/gridbad.log" 2>&1; then
  fail "--set hydro.nx accepted beside --vary hydro.n"
fi
grep -q "do not --set hydro.nx, hydro.ny too" "$out/gridbad.log" || fail "message: $(cat "$out/gridbad.log")"

conv linear-shear "$out/lin" --vary linear.rtol=1e-4,1e-6,1e-8,1e-10 > "$out/again.log" || fail "rerun failed"
grep -q "linear.rtol=1e-6 (already completed)" "$out/again.log" || fail "a completed run was rerun"

if conv linear-shear "$out/bad" --vary linear.rtol=1e-4 > "$out/bad.log" 2>&1; then fail "one value accepted"; fi
grep -q "at least two values" "$out/bad.log" || fail "message: $(cat "$out/bad.log")"
if conv md-quick "$out/md" --vary seed=1,2 --set gas.N=100 --set md.end.value=1.0 > "$out/md.log" 2>&1; then
  fail "an md study was accepted"
fi
grep -q "md_ensemble.py" "$out/md.log" || fail "message: $(cat "$out/md.log")"
[ ! -e "$out/md" ] || fail "the md study ran before it was refused"
echo "convergence: ok"
