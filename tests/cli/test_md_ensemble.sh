#!/usr/bin/env bash
# tools/md_ensemble.py end to end on a small gas: two seeds run, differ, are summarised;
# run again, the completed seeds are not rerun; a directory of another case is refused.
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
echo "md_ensemble: ok"
