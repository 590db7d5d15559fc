#!/usr/bin/env bash
# tools/md_ensemble.py end to end on a small gas: two seeds run, differ, are summarised;
# run again, the completed seeds are not rerun; a directory of another case is refused;
# --jobs 2 gives the same runs; Ctrl-C stops both running seeds with their checkpoints, and
# the same command resumes them to the results of uninterrupted runs.
# usage: test_md_ensemble.sh VISCOGAS_BINARY
set -euo pipefail
bin="$1"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
ens() {
  /usr/bin/python3 "$root/tools/md_ensemble.py" md-quick "$out/ens" --viscogas "$bin" --quiet \
    --seeds 1-2 --set md.end.value=30 --set 'output.snapshots=[]' \
    --set 'output.fields_grid=[4,4]' "$@"
}

ens --set gas.N=300 > "$out/first.log" || fail "first ensemble run failed: $(cat "$out/first.log")"
grep -q "seed 1 (run)" "$out/first.log" || fail "seed 1 not run"
/usr/bin/python3 - "$out/ens/ensemble.json" <<'PY' || fail "ensemble.json"
import json, sys
r = json.load(open(sys.argv[1]))
a, b = r["per_seed"]["1"], r["per_seed"]["2"]
assert r["seeds"] == [1, 2], r["seeds"]
assert a["final_E_over_E0"] != b["final_E_over_E0"], "two seeds gave the same run"
assert 0 < a["final_E_over_E0"] < 1 and 0 <= a["flow_share_final"] <= 1
s = r["statistics"]["final_E_over_E0"]
assert s["n"] == 2 and s["min"] <= s["max"]
PY
[ -s "$out/ens/ensemble.png" ] || fail "no ensemble.png"

ens --set gas.N=300 > "$out/second.log" || fail "second ensemble run failed"
grep -q "seed 2 (already completed)" "$out/second.log" || fail "completed seed was rerun"

if ens --set gas.N=310 > "$out/third.log" 2>&1; then fail "a run of another case was accepted"; fi
grep -q "holds a run of another case" "$out/third.log" || fail "message: $(cat "$out/third.log")"
same_seeds() {  # the per-seed results of two ensemble.json files are equal
  /usr/bin/python3 - "$1" "$2" <<'PY'
import json, sys
a, b = (json.load(open(f))["per_seed"] for f in sys.argv[1:])
assert a == b, (a, b)
PY
}
/usr/bin/python3 "$root/tools/md_ensemble.py" md-quick "$out/par" --viscogas "$bin" --quiet \
  --seeds 1-2 --set md.end.value=30 --set 'output.snapshots=[]' --set 'output.fields_grid=[4,4]' \
  --set gas.N=300 --jobs 2 > "$out/par.log" || fail "--jobs 2 failed: $(cat "$out/par.log")"
same_seeds "$out/ens/ensemble.json" "$out/par/ensemble.json" || fail "--jobs 2 gave other runs"

# Ctrl-C (SIGINT to the script's process group) while both seeds run (~1.5 s each).
long() {
  /usr/bin/python3 "$root/tools/md_ensemble.py" md-quick "$1" --viscogas "$bin" --quiet \
    --seeds 1-2 --set gas.N=1000 --set md.end.value=5000 --set 'output.snapshots=[]' \
    --set 'output.fields_grid=[4,4]' --jobs 2
}
setsid bash -c "$(declare -f long); root='$root' bin='$bin' long '$out/int'" > "$out/int.log" 2>&1 &
pid=$!
for _ in $(seq 100); do
  [ -e "$out/int/seed-1/case.toml" ] && [ -e "$out/int/seed-2/case.toml" ] && break
  sleep 0.05
done
sleep 0.3
kill -INT -- "-$pid"
rc=0
wait "$pid" || rc=$?
[ "$rc" -ne 0 ] || fail "an interrupted ensemble exited 0: $(cat "$out/int.log")"
grep -q "interrupted: seed 1 (checkpoint in .*), seed 2 (checkpoint in" "$out/int.log" ||
  grep -q "interrupted: seed 2 (checkpoint in .*), seed 1 (checkpoint in" "$out/int.log" ||
  fail "message: $(cat "$out/int.log")"
grep -q "the same command continues" "$out/int.log" || fail "message: $(cat "$out/int.log")"
long "$out/int" > "$out/resumed.log" || fail "resuming failed: $(cat "$out/resumed.log")"
for s in 1 2; do
  grep -q "seed $s (resumed)" "$out/resumed.log" || fail "seed $s not resumed: $(cat "$out/resumed.log")"
done
long "$out/ref" > "$out/ref.log" || fail "uninterrupted run failed: $(cat "$out/ref.log")"
same_seeds "$out/int/ensemble.json" "$out/ref/ensemble.json" ||
  fail "interrupted and resumed seeds differ from uninterrupted ones"
echo "md_ensemble: ok"
