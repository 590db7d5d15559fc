#!/usr/bin/env bash
# The hydro's MPI domain decomposition (docs/hydro.md, "Running on many ranks"): every explicit
# stepper on 1, 2, 3 and 4 ranks gives the serial run's fields bit for bit after at least 500
# steps of prl2004-hd physics, and its series and summary.json to 1e-12 (compare_runs.py);
# arkode_imex with GMRES + PFMG on 2 and 4 ranks gives the serial run within its tolerance; a
# checkpoint written on 2 ranks resumes on 1 and on 3 to the uninterrupted run's result; SIGTERM
# to mpirun checkpoints; bad splits and serial-only modules are refused with exit 2 and a
# message, never a hang.
# usage: test_mpi.sh VISCOGAS_BINARY MPIEXEC
set -u
bin="$1"
mpiexec="$2"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
fail=0
# OpenMPI: as root (CI), and more ranks than this machine's 2 cores.
mpi() {
  local np="$1"
  shift
  timeout 300 "$mpiexec" --allow-run-as-root --oversubscribe -np "$np" "$bin" "$@"
}
compare() { /usr/bin/python3 "$here/compare_runs.py" "$@" || fail=1; }
steps() { /usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['integrator']['steps'])" "$1/summary.json"; }

# Per stepper, an end in collisions per particle that takes at least 500 steps on 50 x 50.
for spec in ssp_rk3:350 ssp_rk54:450 tvd_ms4:100 arkode_erk:60 ssp_rk3_rkl2:500; do
  st="${spec%%:*}" end="${spec##*:}"
  set_=(--quiet --set hydro.integrator="$st" --set hydro.end.value="$end"
        --set "output.snapshots=[$((end / 2)), $end]")
  "$bin" run prl2004-hd "${set_[@]}" --out "$tmp/$st-serial" || { echo "FAIL: serial $st"; fail=1; continue; }
  n=$(steps "$tmp/$st-serial")
  [ "$n" -ge 500 ] || { echo "FAIL: $st took $n steps, fewer than 500"; fail=1; }
  runs=()
  for np in 1 2 3 4; do
    mpi "$np" run prl2004-hd "${set_[@]}" --out "$tmp/$st-$np" || { echo "FAIL: $st on $np ranks"; fail=1; }
    runs+=("$tmp/$st-$np")
  done
  # Both directions split (the halo's corners), and x alone (uneven blocks of 16-17 columns).
  mpi 4 run prl2004-hd "${set_[@]}" --process-grid 2x2 --out "$tmp/$st-2x2" || { echo "FAIL: $st 2x2"; fail=1; }
  mpi 3 run prl2004-hd "${set_[@]}" --process-grid 3x1 --out "$tmp/$st-3x1" || { echo "FAIL: $st 3x1"; fail=1; }
  echo "$st: $n steps"
  compare "$tmp/$st-serial" "${runs[@]}" "$tmp/$st-2x2" "$tmp/$st-3x1"
done
# The Enskog transport model's bulk viscosity, on both directions split.
ens=(--quiet --set hydro.transport.model=enskog --set hydro.end.value=100 --set "output.snapshots=[100]")
"$bin" run prl2004-hd "${ens[@]}" --out "$tmp/enskog-serial" &&
  mpi 4 run prl2004-hd "${ens[@]}" --process-grid 2x2 --out "$tmp/enskog-2x2" ||
  { echo "FAIL: enskog runs"; fail=1; }
compare "$tmp/enskog-serial" "$tmp/enskog-2x2"
# arkode_imex's Krylov path over the ranks (hypre's struct grid spans them): not bit for bit
# (PFMG's cycles and GMRES's sums depend on the split), but within its tolerance: at rtol 1e-6
# the fields at tau = 200 agree to ~6e-6 of their largest value, E/E_HCS to ~1e-8.
imex=(--quiet --set hydro.integrator=arkode_imex --set hydro.implicit_solver=gmres_pfmg
      --set hydro.rtol=1e-6 --set hydro.end.unit=tau --set hydro.end.value=200
      --set output.snapshot_unit=tau --set "output.snapshots=[200]")
"$bin" run prl2004-hd "${imex[@]}" --out "$tmp/imex-serial" &&
  mpi 2 run prl2004-hd "${imex[@]}" --out "$tmp/imex-2" &&
  mpi 4 run prl2004-hd "${imex[@]}" --process-grid 2x2 --out "$tmp/imex-2x2" ||
  { echo "FAIL: arkode_imex gmres_pfmg runs"; fail=1; }
compare "$tmp/imex-serial" "$tmp/imex-2" "$tmp/imex-2x2" --fields-only --fields-tolerance 5e-5
/usr/bin/python3 - "$tmp"/imex-{serial,2,2x2}/summary.json <<'PY' || fail=1
import json, sys
runs = [json.load(open(f)) for f in sys.argv[1:]]
ref = runs[0]["final"]["E_over_E_HCS"]
for r in runs:
    assert r["status"] == "completed" and r["final"]["tau"] == 200.0, r["status"]
    e = r["final"]["E_over_E_HCS"]
    assert abs(e - ref) < 1e-6 * ref, (r["parallel"], e, ref)
    assert r["integrator"]["linear_iterations"] > 0, r["integrator"]
print("arkode_imex gmres_pfmg, E/E_HCS at tau = 200 on 1, 2, 4 ranks:",
      [r["final"]["E_over_E_HCS"] for r in runs])
PY
/usr/bin/python3 - "$tmp/ssp_rk3-3/summary.json" "$tmp/ssp_rk3-2x2/summary.json" <<'PY' || fail=1
import json, sys
a, b = (json.load(open(f))["parallel"] for f in sys.argv[1:])
assert a["ranks"] == 3 and a["process_grid"] == [1, 3] and a["halo_cells"] == 3, a
assert b["ranks"] == 4 and b["process_grid"] == [2, 2], b
print("summary.json's parallel block:", a, b)
PY

# A checkpoint written on 2 ranks, resumed on 1 and on 3: the result of the serial run
# stopped and resumed at the same point (ssp_rk3 and tvd_ms4, whose history goes through the
# checkpoint). (An extended run's series keeps the row where its first part ended, which
# the uninterrupted run's series_every may skip; its fields are the uninterrupted run's.)
for spec in ssp_rk3:200:350 tvd_ms4:50:100; do
  IFS=: read -r st mid end <<< "$spec"
  set_=(--quiet --set hydro.integrator="$st" --set "output.snapshots=[$((end / 2)), $end]")
  mpi 2 run prl2004-hd "${set_[@]}" --set hydro.end.value="$mid" --out "$tmp/$st-part" ||
    { echo "FAIL: $st first part on 2 ranks"; fail=1; }
  "$bin" run prl2004-hd "${set_[@]}" --set hydro.end.value="$mid" --out "$tmp/$st-serial-resumed" &&
    "$bin" run prl2004-hd "${set_[@]}" --resume "$tmp/$st-serial-resumed" --set hydro.end.value="$end" ||
    { echo "FAIL: $st stopped and resumed serially"; fail=1; }
  for np in 1 3; do
    cp -r "$tmp/$st-part" "$tmp/$st-resumed-$np"
    mpi "$np" run prl2004-hd "${set_[@]}" --resume "$tmp/$st-resumed-$np" --set hydro.end.value="$end" ||
      { echo "FAIL: $st resumed on $np ranks"; fail=1; }
  done
  compare "$tmp/$st-serial-resumed" "$tmp/$st-resumed-1" "$tmp/$st-resumed-3"
  compare "$tmp/$st-serial" "$tmp/$st-serial-resumed" --fields-only
done

# SIGTERM to mpirun: every rank stops at the same step, rank 0 writes the checkpoint and the
# outputs marked "interrupted"; the run resumes on another number of ranks.
# (mpirun itself, not under timeout, which would take the signal)
"$mpiexec" --allow-run-as-root --oversubscribe -np 2 "$bin" run prl2004-hd --quiet \
  --set hydro.end.value=5000 --out "$tmp/term" &
pid=$!
for _ in $(seq 1 100); do [ -f "$tmp/term/case.toml" ] && break; sleep 0.1; done
sleep 2
kill -TERM "$pid"
wait "$pid"
rc=$?
status=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['status'])" "$tmp/term/summary.json" 2>/dev/null)
if [ "$rc" -eq 0 ] || [ "$status" != "interrupted" ] || [ ! -f "$tmp/term/checkpoint.bin" ]; then
  echo "FAIL: SIGTERM under mpirun: exit $rc, status '$status'"; fail=1
else
  at=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['final']['collisions'] + 10)" "$tmp/term/summary.json")
  mpi 3 run prl2004-hd --quiet --resume "$tmp/term" --set hydro.end.value="$at" ||
    { echo "FAIL: resuming the interrupted run on 3 ranks"; fail=1; }
fi

# A run that breaks down (gamma = 0.3: Theta goes negative near C = 33) stops every rank at
# the same step with the serial run's message (the same cell, value and time) and exit 1.
gam=(--quiet --set collision.gamma=0.3 --set hydro.end.value=100)
"$bin" run prl2004-hd "${gam[@]}" --out "$tmp/broken-serial" 2>/dev/null
rc1=$?
mpi 3 run prl2004-hd "${gam[@]}" --out "$tmp/broken-3" >/dev/null 2>&1
rc3=$?
s1=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['status'])" "$tmp/broken-serial/summary.json" 2>&1)
s3=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['status'])" "$tmp/broken-3/summary.json" 2>&1)
if [ "$rc1" -ne 1 ] || [ "$rc3" -eq 0 ] || [ "$s1" != "$s3" ] || [[ "$s1" != failed:*cell* ]]; then
  echo "FAIL: a breakdown on 3 ranks: exit $rc3 (serial $rc1), status '$s3' against '$s1'"; fail=1
fi
# The packing guard and the stall guard (their densest cell found across ranks), likewise.
for stress in "stress-eps0.5-hd" "stress-gamma0.3 --set hydro.min_step_ratio=0.3"; do
  read -r name extra <<< "$stress"
  "$bin" run $name --quiet $extra --out "$tmp/$name-serial" 2>/dev/null
  mpi 2 run $name --quiet $extra --out "$tmp/$name-2" >/dev/null 2>&1
  s1=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['status'])" "$tmp/$name-serial/summary.json" 2>&1)
  s2=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['status'])" "$tmp/$name-2/summary.json" 2>&1)
  if [ "$s1" != "$s2" ] || [[ "$s1" != failed:*cell* ]]; then
    echo "FAIL: $name on 2 ranks: status '$s2' against '$s1'"; fail=1
  fi
done

# Refusals: exit status 2 and the message, from rank 0 only, never a hang (timeout 300).
refused() {  # refused NP PATTERN ARGS...
  local np="$1" pattern="$2"
  shift 2
  out=$(mpi "$np" "$@" --out "$tmp/refused" 2>&1)
  rc=$?
  if [ "$rc" -ne 2 ] || ! grep -q -- "$pattern" <<< "$out"; then
    echo "FAIL: mpirun -np $np $*: exit $rc, expected 2 and '$pattern'; got:"; echo "$out" | head -5; fail=1
  fi
  [ "$(grep -c -- "$pattern" <<< "$out")" -le 1 ] || { echo "FAIL: more than one rank printed: $*"; fail=1; }
  [ ! -e "$tmp/refused" ] || { echo "FAIL: a refused run left $tmp/refused"; fail=1; rm -rf "$tmp/refused"; }
}
refused 2 "the md module runs on one rank" run md-quick --quiet
refused 2 "the linear module runs on one rank" run linear-modes --quiet
refused 2 "arkode_imex solves its implicit part with KLU" run prl2004-hd --set hydro.integrator=arkode_imex
small=(--set hydro.nx=4 --set hydro.ny=4 --set hydro.initial.kind=uniform)
refused 2 "cannot be split over 2 ranks" run hd-quick "${small[@]}"
refused 3 "does not match the 3 ranks" run prl2004-hd --process-grid 2x1
refused 2 "cannot be split into 1 x 2 blocks" run hd-quick "${small[@]}" --set hydro.nx=64 --process-grid 1x2
out=$(mpi 2 bench hydro --quick 2>&1)
[ $? -eq 2 ] && [ "$(grep -c "viscogas bench runs on one rank" <<< "$out")" -eq 1 ] ||
  { echo "FAIL: bench under mpirun: $out" | head -5; fail=1; }
out=$("$bin" run prl2004-hd --process-grid 2x1 --out "$tmp/refused" 2>&1)
[ $? -eq 2 ] && grep -q "this run has one" <<< "$out" || { echo "FAIL: --process-grid without mpirun: $out"; fail=1; }

[ "$fail" -eq 0 ] && echo "all MPI checks passed"
exit "$fail"
