#!/usr/bin/env bash
# Killed at any moment, a run leaves a directory that is either resumable to the
# uninterrupted run's result (bit for bit) or refused with exit 2 and a message, never an
# inconsistent one (summary.json and results.h5 saying different things, a summary without
# the files it describes). For an md and a hydro run: SIGKILL just before each of the run's
# renames (the test hook VISCOGAS_TEST_KILL_AT_COMMIT, io/output_dir.hpp), and at random
# moments during the run.
# usage: test_kill.sh VISCOGAS_BINARY
set -u
bin="$1"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
fail=0
# Runs of ~0.5 s (one core), with a checkpoint every ~0.05 s.
md=(md-quick --set gas.N=4000 --set md.end.value=400.0 --set md.checkpoint_interval=40.0
    --set 'output.snapshots=[0.0, 200.0]')
hd=(hd-quick --set hydro.end.value=1000.0 --set hydro.checkpoint_minutes=0.001
    --set 'output.snapshots=[0.0, 500.0]')

# final DIR: the uninterrupted result's fingerprint (status and final block of summary.json,
# the series' last row in results.h5).
final() {
  /usr/bin/python3 - "$1" <<'PY'
import json, sys, h5py
d = sys.argv[1]
j = json.load(open(d + "/summary.json"))
h = h5py.File(d + "/results.h5", "r")
row = [repr(float(h["series"][k][-1])) for k in sorted(h["series"].keys())
       if h["series"][k].ndim == 1 and h["series"][k].dtype.kind == "f"]
print(j["status"], json.dumps(j["final"], sort_keys=True), " ".join(row))
PY
}
# consistent DIR: summary.json, if there, agrees with results.h5 and case.toml is there.
consistent() {
  /usr/bin/python3 - "$1" <<'PY'
import json, os, sys, h5py
d = sys.argv[1]
if os.path.exists(d + "/summary.json"):
    j = json.load(open(d + "/summary.json"))
    assert os.path.exists(d + "/case.toml"), "summary.json without case.toml"
    if os.path.exists(d + "/results.h5"):
        s = h5py.File(d + "/results.h5", "r").attrs["status"]
        s = s.decode() if isinstance(s, bytes) else str(s)
        assert s == j["status"], f"results.h5 says {s!r}, summary.json {j['status']!r}"
PY
}
# after_kill NAME CASE...: the killed run in $tmp/NAME is consistent and resumes to the
# reference result, or is refused with exit 2.
after_kill() {
  local name=$1; shift
  local dir="$tmp/$name"
  if ! consistent "$dir" 2> "$tmp/err"; then echo "FAIL $name: inconsistent: $(tail -n 1 "$tmp/err")"; fail=1; return; fi
  local rc=0
  "$bin" run "$@" --quiet --resume "$dir" > "$tmp/out" 2>&1 || rc=$?
  if [ "$rc" -eq 2 ]; then
    grep -q "error" "$tmp/out" || { echo "FAIL $name: exit 2 without a message"; fail=1; }
    echo "ok   $name: refused: $(head -n 1 "$tmp/out" | cut -c1-150)"
    return
  fi
  if [ "$rc" -ne 0 ]; then echo "FAIL $name: resume exit $rc"; cat "$tmp/out"; fail=1; return; fi
  if [ "$(final "$dir")" != "$ref" ]; then
    echo "FAIL $name: resumed result differs from the uninterrupted run"; final "$dir"; echo "$ref"; fail=1; return
  fi
  echo "ok   $name: resumed to the uninterrupted result"
}

for kind in md hd; do
  if [ $kind = md ]; then args=("${md[@]}"); else args=("${hd[@]}"); fi
  "$bin" run "${args[@]}" --quiet --out "$tmp/$kind-ref" || { echo "FAIL: $kind reference run"; exit 1; }
  ref=$(final "$tmp/$kind-ref")
  # Just before each rename: until the K-th commit is past the run's last.
  for k in $(seq 1 60); do
    # (in a subshell whose stderr is dropped: bash reports the kill there)
    rc=$( (VISCOGAS_TEST_KILL_AT_COMMIT=$k "$bin" run "${args[@]}" --quiet --out "$tmp/$kind-c$k" \
      > /dev/null 2>&1; echo $?) 2> /dev/null)
    if [ "$rc" -eq 0 ]; then echo "ok   $kind: $((k - 1)) renames, each killed before"; break; fi
    if [ "$rc" -ne 137 ]; then echo "FAIL $kind-c$k: exit $rc, not SIGKILL"; fail=1; continue; fi
    after_kill "$kind-c$k" "${args[@]}"
  done
  # At random moments (seeded: the same moments every time), within the run's wall time.
  RANDOM=7
  for r in 1 2 3 4 5 6; do
    "$bin" run "${args[@]}" --quiet --out "$tmp/$kind-r$r" > /dev/null 2>&1 &
    pid=$!
    sleep "0.$((RANDOM % 6))$((RANDOM % 10))"
    kill -KILL "$pid" 2> /dev/null && killed=yes || killed="no (it had ended)"
    wait "$pid" 2> /dev/null
    [ -d "$tmp/$kind-r$r" ] || { echo "ok   $kind-r$r: killed before its directory existed"; continue; }
    echo "     $kind-r$r: killed: $killed"
    after_kill "$kind-r$r" "${args[@]}"
  done
done
# SIGTERM within a second, in the middle of one long md chunk (md.series_interval = 500
# collisions per particle of 20 000 disks: 5e6 collisions, seconds): the engine's event loop
# asks every 65 536 events. The run stops "interrupted" with a checkpoint it resumes from.
long=(md-quick --set gas.N=20000 --set md.series_interval=500.0 --set md.end.value=500.0
      --set 'output.snapshots=[]')
"$bin" run "${long[@]}" --quiet --out "$tmp/term" > /dev/null 2>&1 &
pid=$!
sleep 1.5
t0=$(date +%s.%N)
kill -TERM "$pid"
wait "$pid"
rc=$?
took=$(echo "$(date +%s.%N) - $t0" | bc)
status=$(/usr/bin/python3 -c "import json; print(json.load(open('$tmp/term/summary.json'))['status'])" 2>/dev/null)
if [ "$rc" -ne 130 ] && [ "$rc" -ne 143 ] && [ "$rc" -ne 1 ]; then echo "FAIL term: exit $rc"; fail=1
elif [ "$status" != interrupted ]; then echo "FAIL term: status '$status'"; fail=1
elif [ "$(echo "$took > 1.0" | bc)" -eq 1 ]; then echo "FAIL term: stopped $took s after SIGTERM"; fail=1
elif ! "$bin" run "${long[@]}" --quiet --resume "$tmp/term" > "$tmp/out" 2>&1; then
  echo "FAIL term: does not resume"; cat "$tmp/out"; fail=1
else
  # Stopped within a chunk, not where the uninterrupted run resynchronises: not bit for bit.
  exact=$(/usr/bin/python3 -c "import json; print(json.load(open('$tmp/term/summary.json'))['resumed']['exact'])")
  if [ "$exact" != False ]; then echo "FAIL term: resumed.exact = $exact within a chunk"; fail=1
  else echo "ok   term: md stopped $took s after SIGTERM (exit $rc), resumed (not bit for bit, as summary.json says)"; fi
fi
[ "$fail" -eq 0 ] && echo "kill-at-random: ok"
exit $fail
