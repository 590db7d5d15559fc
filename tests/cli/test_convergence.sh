#!/usr/bin/env bash
# tools/convergence.py end to end: a tolerance study of linear-shear (differences fall with
# rtol, about in proportion), a step study of ssp_rk3 on a smooth hydro flow (slope 3, the
# method's order), the same with --jobs 2, a rerun that reuses the completed runs, and
# refused input.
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
