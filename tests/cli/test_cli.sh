#!/usr/bin/env bash
# Command-line behaviour: exit codes (0 ok, 2 bad input) and message text.
#   test_cli.sh VISCOGAS_BINARY DATA_DIR
set -u
bin=$1 data=$2
fail=0
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

expect() {  # expect CODE PATTERN -- command...
  local code=$1 pattern=$2; shift 3
  "$@" >"$tmp/out" 2>&1
  local rc=$?
  if [ "$rc" -ne "$code" ]; then echo "FAIL: '$*' exited $rc, expected $code"; cat "$tmp/out"; fail=1; return; fi
  if [ -n "$pattern" ] && ! grep -qF -- "$pattern" "$tmp/out"; then
    echo "FAIL: '$*' output lacks: $pattern"; cat "$tmp/out"; fail=1
  fi
}
also() {  # also PATTERN: the output of the last expect holds it too
  if ! grep -qF -- "$1" "$tmp/out"; then echo "FAIL: output lacks: $1"; cat "$tmp/out"; fail=1; fi
}

expect 0 "linear-shear" -- "$bin" list
expect 0 "system = \"shear\"" -- "$bin" show linear-shear
expect 0 "rtol = 1e-06" -- "$bin" show linear-shear --set linear.rtol=1e-6
expect 0 "linear-shear: ok" -- "$bin" check linear-shear
expect 2 "7 problems found; nothing was run." -- "$bin" check "$data/bad-many.toml"
expect 2 "gas.sigm: unknown key (did you mean \"gas.sigma\"?)" -- "$bin" check "$data/bad-many.toml"
expect 2 "TOML syntax error" -- "$bin" check "$data/bad-syntax.toml"
expect 2 "did you mean \"linear-shear\"?" -- "$bin" run linear-shaer
expect 2 "linear.rtol: expected a number" -- "$bin" run linear-shear --set linear.rtol=2 --out "$tmp/r"
# A file key that an override made inapplicable is set aside with a note; set on the command
# line itself it is an error.
expect 0 "hydro.cfl set aside: it applies only when hydro.integrator is one of" -- "$bin" check prl2004-hd --set hydro.integrator=arkode_imex
also "prl2004-hd: ok"
expect 2 "--set hydro.cfl=0.5: hydro.cfl: this key applies only when" -- "$bin" check prl2004-hd --set hydro.integrator=arkode_imex --set hydro.cfl=0.5
# hydro.implicit names effects of the case only.
expect 2 "hydro.implicit: viscosity is not in hydro.effects" -- "$bin" check prl2004-hd --set hydro.integrator=arkode_imex --set 'hydro.effects=["advection", "pressure", "heat_conduction", "cooling"]' --set 'hydro.implicit=["viscosity"]'
expect 0 "prl2004-hd: ok" -- "$bin" check prl2004-hd --set hydro.integrator=arkode_imex --set 'hydro.implicit=["viscosity", "heat_conduction"]'
expect 2 "gmres_pfmg preconditions heat conduction alone" -- "$bin" check prl2004-hd --set hydro.integrator=arkode_imex --set hydro.implicit_solver=gmres_pfmg --set 'hydro.implicit=["heat_conduction", "viscosity"]'
expect 0 "prl2004-hd: ok" -- "$bin" check prl2004-hd --set hydro.integrator=arkode_imex --set hydro.implicit_solver=gmres_pfmg
# Snapshots after an end in collisions: a note before the run, not an error.
expect 0 "note: output.snapshots: C = 800, 2000 after the end" -- "$bin" check md-quick --set md.end.value=500
also "md-quick: ok"
expect 2 "--set nonsense.key=1: nonsense: unknown key" -- "$bin" check md-quick --set nonsense.key=1
# Case files that are not regular files are refused at once, saying what they are.
mkfifo "$tmp/fifo"
expect 2 "is a directory, not a case file" -- "$bin" check "$tmp/"
expect 2 "is not a regular file (a device, FIFO or socket)" -- timeout 10 "$bin" check "$tmp/fifo"
expect 2 "is not a regular file (a device, FIFO or socket)" -- timeout 10 "$bin" check /dev/zero
head -c 2000000 /dev/zero | tr '\0' '#' > "$tmp/big.toml"
expect 2 "2000000 bytes: too large for a case file (at most 1048576)" -- "$bin" check "$tmp/big.toml"
# A run refused before it starts (here its initial state) leaves no directory behind.
expect 1 "thermal noise drew a non-positive density" -- "$bin" run prl2004-hd --set hydro.initial.kind=thermal_noise --set hydro.nx=256 --set hydro.ny=256 --out "$tmp/refused"
[ ! -e "$tmp/refused" ] || { echo "FAIL: a refused run left $tmp/refused"; fail=1; }
# --resume continues to DIR/case.toml's end: the named case's file (md-quick ends at 2000)
# extends nothing unless --set says so.
expect 0 "" -- "$bin" run md-quick --quiet --set gas.N=400 --set md.end.value=5.0 --out "$tmp/rs"
expect 0 "this run of md-quick has completed (summary.json); nothing to resume" -- "$bin" run md-quick --resume "$tmp/rs" --set gas.N=400
expect 0 "completed at C = 8 collisions per particle" -- "$bin" run md-quick --resume "$tmp/rs" --set gas.N=400 --set md.end.value=8.0
# A hydro failure says what, where and when, and the outputs end with the last finite state
# (8 x 8 cells of the paper's gas fail near C = 350).
expect 1 "failed: non-finite state: nu = -nan in cell (" -- "$bin" run prl2004-hd --quiet --set hydro.nx=8 --set hydro.ny=8 --set hydro.initial.kind=thermal_noise --set 'output.snapshots=[]' --out "$tmp/f8"
also "; the last finite state had nu in ["
/usr/bin/python3 -c "
import json, math
j = json.load(open('$tmp/f8/summary.json'))
assert j['status'].startswith('failed: non-finite state: nu = '), j['status']
f = j['final']
assert all(math.isfinite(f[k]) for k in ('tau', 'collisions', 'E_over_E_HCS')), f
assert str(round(f['collisions'], 4))[:5] in j['status'], (f['collisions'], j['status'])
" || { echo "FAIL: the failed run's summary"; fail=1; }
# thermal_modes on a grid too coarse for its cutoff: refused, naming what would do.
expect 2 "hydro.initial.cutoff: the thermal modes down to 25 l0 reach wave index 22 in a box of 570.3 l0, which hydro.nx = 32 does not resolve: hydro.nx > 44 is needed, or a cutoff above 35.64 l0" -- "$bin" check prl2004-hd --set hydro.nx=32
expect 0 "prl2004-hd: ok" -- "$bin" check prl2004-hd --set hydro.nx=32 --set hydro.initial.cutoff=36.0
# The physical clock in the elastic limit: gamma = 0 with an end in time runs to that time.
expect 0 "" -- "$bin" run hd-quick --quiet --set collision.gamma=0.0 --set hydro.end.unit=time --set hydro.end.value=20 --set hydro.nx=8 --set hydro.ny=8 --set 'output.snapshots=[]' --out "$tmp/g0"
/usr/bin/python3 -c "
import json, sys
j = json.load(open('$tmp/g0/summary.json'))
assert j['status'] == 'completed' and j['integrator']['steps'] > 0, j['status']
assert abs(j['final']['time'] - 20.0) < 1e-9, j['final']['time']
" || { echo "FAIL: gamma = 0 with an end in time"; fail=1; }
# A case too large for the machine's memory is refused at validation, with the estimate.
expect 2 "hydro.nx: 6.71e+07 cells need about 45.1 GB" -- env VISCOGAS_MAX_MEMORY_GB=20 "$bin" check prl2004-hd --set hydro.nx=8192 --set hydro.ny=8192
also "more than VISCOGAS_MAX_MEMORY_GB = 20 (20 GB); set VISCOGAS_MAX_MEMORY_GB to try anyway"
expect 2 "gas.N: 1e+12 disks need about 2.48e+05 GB (an estimate: docs/cases.md, \"Validation\"), more than this machine's memory" -- env -u VISCOGAS_MAX_MEMORY_GB "$bin" run md-quick --set gas.N=1000000000000 --out "$tmp/huge"
[ ! -e "$tmp/huge" ] || { echo "FAIL: a refused run left $tmp/huge"; fail=1; }
expect 2 "more than VISCOGAS_MAX_MEMORY_GB = 0.01 (0.01 GB)" -- env VISCOGAS_MAX_MEMORY_GB=0.01 "$bin" check md-quick
expect 0 "prl2004-hd: ok" -- env VISCOGAS_MAX_MEMORY_GB=100 "$bin" check prl2004-hd --set hydro.nx=8192 --set hydro.ny=8192
# One scalar or array per --set: no table (it replaced the whole section), no second line.
expect 2 "set the keys of a table one by one (--set gas.KEY=VALUE)" -- "$bin" check md-quick --set 'gas={phi=0.3}'
expect 2 "one key=value per --set: this one holds a line break" -- "$bin" check md-quick --set $'gas.phi=0.3\nmodule="md"'
expect 0 "md-quick: ok" -- "$bin" check md-quick --set 'output.snapshots=[0.0, 100.0]'
expect 2 "" -- "$bin" run
expect 2 "" -- "$bin" frobnicate
[ -e "$tmp/r" ] && { echo "FAIL: a rejected case created its output directory"; fail=1; }
expect 0 "results in" -- "$bin" run linear-shear --set linear.samples=11 --set linear.tau_end=10.0 --out "$tmp/r"
expect 2 "exists and is not empty; pass --force" -- "$bin" run linear-shear --out "$tmp/r"
# The closing line names the files the run wrote, and only those.
expect 0 "results in $tmp/nh/ (summary.json, case.toml)" -- "$bin" run linear-shear --set output.hdf5=false --set linear.samples=11 --set linear.tau_end=10.0 --out "$tmp/nh"
expect 0 "" -- "$bin" run linear-shear --quiet --force --set linear.samples=11 --set linear.tau_end=10.0 --out "$tmp/r"
expect 2 "--resume is for md and hydro runs" -- "$bin" run linear-shear --resume "$tmp/r"
expect 2 "--out excludes --resume" -- "$bin" run md-quick --resume "$tmp/r" --out "$tmp/o"
expect 2 "--force excludes --resume" -- "$bin" run md-quick --resume "$tmp/r" --force
# --force removes only an earlier run's directory: never the working directory, a parent of
# it, or a directory without case.toml or with a subdirectory; nothing is removed then.
mkdir -p "$tmp/mine/sub" && cp "$data/../../cases/linear-shear.toml" "$tmp/mine/c.toml"
expect 2 "is not one: it is the current directory or one of its parents; nothing was removed" -- bash -c "cd '$tmp/mine' && '$bin' run c.toml --out . --force"
expect 2 "it is the current directory or one of its parents" -- bash -c "cd '$tmp/mine/sub' && '$bin' run ../c.toml --out .. --force"
expect 2 "it is the current directory or one of its parents" -- bash -c "cd '$tmp/mine' && '$bin' run c.toml --out ./ --force"
expect 2 "it holds no case.toml" -- "$bin" run linear-shear --out "$tmp/mine" --force
cp "$tmp/r/case.toml" "$tmp/mine/case.toml"
expect 2 "it holds a directory (sub)" -- "$bin" run linear-shear --out "$tmp/mine" --force
[ -f "$tmp/mine/c.toml" ] && [ -d "$tmp/mine/sub" ] || { echo "FAIL: --force removed a directory that is not a run's"; fail=1; }
expect 2 "no checkpoint to resume from" -- "$bin" run md-elastic --resume "$tmp/r"
expect 0 "collisions/s" -- "$bin" bench md --quick
also "memory before: dependent loads"
# hydro: SIGINT checkpoints a run (exit status 130, status "interrupted"), and --resume
# continues it to the end. The signal goes once the run has started (case.toml written).
h=(--set hydro.nx=24 --set hydro.ny=24 --set hydro.initial.cutoff=50.0)
"$bin" run prl2004-hd "${h[@]}" --out "$tmp/h" >"$tmp/h.log" 2>&1 &
pid=$!
for _ in $(seq 200); do [ -e "$tmp/h/case.toml" ] && break; sleep 0.1; done
sleep 0.5
kill -INT "$pid"
wait "$pid"
rc=$?
[ "$rc" -eq 130 ] || { echo "FAIL: interrupted hydro run exited $rc, expected 130"; cat "$tmp/h.log"; fail=1; }
[ -e "$tmp/h/checkpoint.bin" ] || { echo "FAIL: interrupted hydro run left no checkpoint.bin"; fail=1; }
grep -q '"status": "interrupted"' "$tmp/h/summary.json" || { echo "FAIL: summary.json not marked interrupted"; fail=1; }
grep -q "viscogas: stop requested; the run stops at its next resumable point" "$tmp/h.log" || { echo "FAIL: the stop request was not acknowledged on stderr"; cat "$tmp/h.log"; fail=1; }
expect 2 "different resolved case" -- "$bin" run prl2004-hd --set hydro.nx=24 --set hydro.ny=24 --set hydro.initial.cutoff=50.0 --set seed=2 --resume "$tmp/h"
expect 0 "resuming at C =" -- "$bin" run prl2004-hd "${h[@]}" --resume "$tmp/h"
also "completed after"
grep -q '"status": "completed"' "$tmp/h/summary.json" || { echo "FAIL: resumed hydro run not completed"; fail=1; }
grep -q '"exact": true' "$tmp/h/summary.json" || { echo "FAIL: summary.json lacks resumed.exact"; fail=1; }
# A run that ends before some of output.snapshots completes, warns, and lists them.
expect 0 "the run ended at C = 20 collisions per particle, before the snapshots at C = 200, 800, 2000 (output.snapshots); not taken" -- "$bin" run md-quick --set gas.N=1000 --set md.end.value=20.0 --out "$tmp/m2"
grep -q '"snapshots_not_reached": \[' "$tmp/m2/summary.json" || { echo "FAIL: md summary.json lacks snapshots_not_reached"; fail=1; }
grep -q '"per_side": 62,' "$tmp/m2/summary.json" || { echo "FAIL: md summary.json lacks the cells (62 per side at N = 1000, phi = 0.2)"; fail=1; }
expect 0 "before the snapshots at C = 200, 800, 7500, 20000, 70000" -- "$bin" run prl2004-hd "${h[@]}" --set hydro.end.value=30 --out "$tmp/h2"
expect 0 "" -- "$bin" run md-quick --quiet --set gas.N=1000 --set md.end.value=20.0 --set md.checkpoint_interval=10.0 --out "$tmp/m"
cp "$tmp/m/summary.json" "$tmp/m.summary"
expect 0 "has completed (summary.json); nothing to resume" -- "$bin" run md-quick --set gas.N=1000 --set md.end.value=20.0 --set md.checkpoint_interval=10.0 --resume "$tmp/m"
cmp -s "$tmp/m/summary.json" "$tmp/m.summary" || { echo "FAIL: resuming a completed run rewrote its summary.json"; fail=1; }
# Running into a directory that holds a checkpoint points to --resume, and changes nothing.
expect 2 "output directory $tmp/m holds a run (completed) with a checkpoint; pass --resume $tmp/m to continue or extend it" -- "$bin" run md-quick --set gas.N=1000 --set md.end.value=20.0 --out "$tmp/m"
cmp -s "$tmp/m/summary.json" "$tmp/m.summary" || { echo "FAIL: a refused run changed the directory"; fail=1; }
expect 0 "from the checkpoint in $tmp/m at C = 20 collisions per particle" -- "$bin" bench md --quick --checkpoint "$tmp/m"
expect 0 "best, median, worst (2 runs)" -- "$bin" bench md --quick --repeat 2 --checkpoint "$tmp/m"
also "engine CPU seconds: "
also "(the 2 measurements above, without setup and probes)"
expect 2 "no checkpoint to resume from" -- "$bin" bench md --checkpoint "$tmp/r"
# A completed md run resumed with a later end is extended; other changes are refused.
cp -r "$tmp/m" "$tmp/mx"
expect 0 "resuming at C = 20, extending the run from md.end.value = 20 to 30 (the same as an uninterrupted run of the new case)" -- "$bin" run md-quick --set gas.N=1000 --set md.end.value=30.0 --set md.checkpoint_interval=10.0 --resume "$tmp/mx"
expect 2 "md.end.value: 25 is before the checkpoint, at C = 30: --resume can extend a run, not shorten it" -- "$bin" run md-quick --set gas.N=1000 --set md.end.value=25.0 --set md.checkpoint_interval=10.0 --resume "$tmp/mx"
expect 2 "(seed differs); resume with the same case and --set options" -- "$bin" run md-quick --set gas.N=1000 --set seed=7 --set md.end.value=40.0 --resume "$tmp/mx"
also "to extend the run, change only md.end.value, md.checkpoint_interval, output.snapshots"
expect 2 "options of bench md" -- "$bin" bench hydro --repeat 2
expect 0 "arkode_imex rtol 1e-08" -- "$bin" bench work-precision --quick
also "ssp_rk3    cfl 0.8"
also "imex_gmres_pfmg rtol 1e-06"
also "ssp_rk3_rkl2   cfl 0.05"
if grep -q "failed" "$tmp/out"; then echo "FAIL: a work-precision run failed"; cat "$tmp/out"; fail=1; fi
cp "$tmp/out" "$tmp/wp.txt"
expect 0 "wrote $tmp/wp.png (16 runs, grids 32^2)" -- /usr/bin/python3 "$(dirname "$0")/../../tools/plot_work_precision.py" "$tmp/wp.txt" "$tmp/wp.png"
[ -s "$tmp/wp.png" ] || { echo "FAIL: plot_work_precision.py wrote no PNG"; fail=1; }
# The plot scripts draw the runs of their module, and name the right script for another's.
tools="$(dirname "$0")/../../tools"
expect 0 "$tmp/m/fig2-energy.png" -- /usr/bin/python3 "$tools/plot_md.py" "$tmp/m"
expect 0 "$tmp/h/fig2-energy.png" -- /usr/bin/python3 "$tools/plot_hydro.py" "$tmp/h"
expect 0 ".png" -- /usr/bin/python3 "$tools/plot_linear.py" "$tmp/r"
expect 1 "holds a run of the md module: use tools/plot_md.py" -- /usr/bin/python3 "$tools/plot_hydro.py" "$tmp/m"
expect 1 "holds a run of the hydro module: use tools/plot_hydro.py" -- /usr/bin/python3 "$tools/plot_linear.py" "$tmp/h"
expect 1 "plot_md: $tmp/results.h5 not found (was output.hdf5 = false?)" -- /usr/bin/python3 "$tools/plot_md.py" "$tmp"
# MD against hydro at equal physical time: runs of the same gas, or a refusal naming what differs.
expect 0 "" -- "$bin" run prl2004-hd --quiet --set gas.N=1000 --set hydro.nx=8 --set hydro.ny=8 --set hydro.end.value=20 --out "$tmp/h8"
expect 0 "md: E/E_HCS(t) peaks at" -- /usr/bin/python3 "$tools/compare_md_hydro.py" "$tmp/m" "$tmp/h8" --png "$tmp/cmp.png" --json "$tmp/cmp.json"
also "    1e+01 |"
also "(hydro, transport model prl2004)"
also "cluster milestones (density variance over 2 x 2 boxes in md, 2 x 2 in hydro"
also "  clusters_form            md "
[ -s "$tmp/cmp.png" ] && [ -s "$tmp/cmp.json" ] || { echo "FAIL: compare_md_hydro.py wrote no PNG or JSON"; fail=1; }
expect 1 "not of the same gas (gas.N = 1000 against 100000)" -- /usr/bin/python3 "$tools/compare_md_hydro.py" "$tmp/m" "$tmp/h"
expect 1 "holds a run of the hydro module, not md" -- /usr/bin/python3 "$tools/compare_md_hydro.py" "$tmp/h8" "$tmp/h8"
# hydro with scaled transport coefficients: named by the comparison; a scale must be > 0 (linear too).
expect 0 "" -- "$bin" run prl2004-hd --quiet --set gas.N=1000 --set hydro.nx=8 --set hydro.ny=8 --set hydro.end.value=20 --set hydro.transport.eta_scale=1.08 --out "$tmp/h8s"
expect 0 "(hydro, transport model prl2004, eta x 1.08)" -- /usr/bin/python3 "$tools/compare_md_hydro.py" "$tmp/m" "$tmp/h8s" --png "$tmp/cmps.png" --json "$tmp/cmps.json"
expect 2 "hydro.transport.kappa_scale: expected a number > 0" -- "$bin" check prl2004-hd --set hydro.transport.kappa_scale=0.0
expect 2 "linear.transport.eta_scale: expected a number > 0" -- "$bin" check linear-shear --set linear.transport.eta_scale=-1.0
# The md's shear viscosity from a shear wave (md-shear-wave, 2000 disks: a second).
expect 0 "" -- "$bin" run md-shear-wave --quiet --set gas.N=2000 --set md.initial.mode_index=1 --set md.end.value=120 --out "$tmp/sw"
expect 0 "mean of 1: eta/eta0 = " -- /usr/bin/python3 "$tools/md_transport.py" "$tmp/sw" --json "$tmp/sw.json"
also "dense Enskog 1.3036"
# Runs of two wavenumbers: one mean each, not one of both.
expect 0 "" -- "$bin" run md-shear-wave --quiet --set gas.N=2000 --set md.initial.mode_index=2 --set md.end.value=40 --out "$tmp/sw2"
expect 0 "mean of 1 at k = 0.0709/sigma: eta/eta0 = " -- /usr/bin/python3 "$tools/md_transport.py" "$tmp/sw" "$tmp/sw2"
also "mean of 1 at k = 0.1418/sigma: eta/eta0 = "
also "(the ln(1/k) fit needs at least two seeds at each wavenumber)"
[ -s "$tmp/sw.json" ] || { echo "FAIL: md_transport.py wrote no JSON"; fail=1; }
expect 1 "did not start from a shear or heat wave" -- /usr/bin/python3 "$tools/md_transport.py" "$tmp/m"
expect 1 "holds a run of the hydro module, not md" -- /usr/bin/python3 "$tools/md_transport.py" "$tmp/h8"
expect 2 "md.initial.amplitude: " -- "$bin" check md-shear-wave --set md.initial.amplitude=1.5
# Green-Kubo: the heat moment of an elastic run, the tool's table, and the refusals.
expect 0 "" -- "$bin" run md-elastic --quiet --set gas.N=1000 --set md.end.value=2000 --set output.heat_moment_interval=0.25 --out "$tmp/gk"
expect 0 "the md's tail over mode coupling's" -- /usr/bin/python3 "$tools/md_green_kubo.py" "$tmp/gk" --blocks 4 --json "$tmp/gk.json"
also "with the converged Sonine factor 1.5448"
[ -s "$tmp/gk.json" ] || { echo "FAIL: md_green_kubo.py wrote no JSON"; fail=1; }
expect 1 "has no /heat_moment" -- /usr/bin/python3 "$tools/md_green_kubo.py" "$tmp/sw"
expect 2 "the heat moment needs collisions that conserve energy" -- "$bin" check md-quick --set output.heat_moment_interval=0.5
# The research driver tools/experiments/md_density_waves.cpp: usage, and rows of the sizes asked for.
dw="$(dirname "$bin")/md_density_waves"
expect 2 "usage: md_density_waves equilibrium" -- "$dw"
expect 0 "" -- "$dw" temperature_wave 400 0.2 0.3 0 10 0.5 1 "$tmp/tw.bin"
expect 0 "" -- "$dw" equilibrium 400 0.2 10 0.5 1 "$tmp/eq.bin"
[ "$(stat -c %s "$tmp/tw.bin")" = $((8 * (4 + 21))) ] || { echo "FAIL: temperature_wave wrote $(stat -c %s "$tmp/tw.bin") bytes"; fail=1; }
[ "$(stat -c %s "$tmp/eq.bin")" = $((8 * (4 + 21 * 8))) ] || { echo "FAIL: equilibrium wrote $(stat -c %s "$tmp/eq.bin") bytes"; fail=1; }
# heat_density: the header has T too, a row rho_k and e_k; its rho_k are equilibrium's (the same run).
expect 0 "" -- "$dw" heat_density 400 0.2 10 0.5 1 "$tmp/hd.bin"
[ "$(stat -c %s "$tmp/hd.bin")" = $((8 * (5 + 21 * 16))) ] || { echo "FAIL: heat_density wrote $(stat -c %s "$tmp/hd.bin") bytes"; fail=1; }
expect 0 "same rho_k: True" -- /usr/bin/python3 -c "import numpy as np; e = np.fromfile('$tmp/eq.bin')[4:].reshape(-1, 2, 4); h = np.fromfile('$tmp/hd.bin')[5:].reshape(-1, 2, 8); print('same rho_k:', bool((e == h[:, :, :4]).all()))"
expect 0 "kappa/kappa0 from C_q, one exponential" -- /usr/bin/python3 "$tools/experiments/fit_density_waves.py" heat_density "$tmp/hd.bin" --from 0.5 --to 5
# F(k, t) reads both kinds of file; the same run gives the same value twice.
expect 0 "" -- /usr/bin/python3 "$tools/experiments/fit_density_waves.py" equilibrium "$tmp/eq.bin" "$tmp/hd.bin" --from 0.5 --to 5
grep -qE "^l = 1, k = [0-9.]+: kappa/kappa0 per file \[([0-9.]+), \1\]" "$tmp/out" || { echo "FAIL: F(k, t) of one run from both files differs"; cat "$tmp/out"; fail=1; }
# Runs of different lengths are pooled weighted by length (a run's variance ~ 1 / length); equal
# weights give the plain mean and standard error.
expect 0 "weights ok" -- /usr/bin/python3 -c "import sys; sys.path.insert(0, '$tools/experiments'); from fit_density_waves import mean_and_error as m; assert m([1.0, 2.0], [5, 5]) == m([1.0, 2.0]) == (1.5, 0.5); a, e = m([1.0, 2.0], [3, 1]); assert abs(a - 1.25) < 1e-15 and abs(e - 0.75 ** 0.5 / 2) < 1e-15, (a, e); print('weights ok')"
# self_diffusion: lags 0.5, 1, 1.5, 2 (MAXLAG 2), then 8 pieces of sums and counts; the fit reads it.
expect 0 "" -- "$dw" self_diffusion 400 0.2 20 0.5 2 1 "$tmp/sd.bin"
[ "$(stat -c %s "$tmp/sd.bin")" = $((8 * (4 + 1 + 4 + 8 * 2 * 4))) ] || { echo "FAIL: self_diffusion wrote $(stat -c %s "$tmp/sd.bin") bytes"; fail=1; }
expect 0 "1 files, 8 pieces, N = 400" -- /usr/bin/python3 "$tools/experiments/fit_density_waves.py" self_diffusion "$tmp/sd.bin" --from 1

expect 2 "--set md.initial.amplitude=0.1: md.initial.amplitude: this key applies only when" -- "$bin" check md-quick --set md.initial.amplitude=0.1
# A wave in the md against hydro of the same gas (md-sound-wave, hd-sound-wave; 2000 disks).
expect 0 "" -- "$bin" run md-sound-wave --quiet --set gas.N=2000 --set md.end.value=30 --out "$tmp/sw1"
expect 0 "" -- "$bin" run hd-sound-wave --quiet --set gas.N=2000 --set hydro.end.value=30 --out "$tmp/hw1"
expect 0 "hd-sound-wave (enskog): rms(hydro - md)/rms(md): rho " -- /usr/bin/python3 "$tools/compare_modes.py" --md "$tmp/sw1" --hydro "$tmp/hw1" --png "$tmp/cm.png" --json "$tmp/cm.json"
[ -s "$tmp/cm.png" ] && [ -s "$tmp/cm.json" ] || { echo "FAIL: compare_modes.py wrote no PNG or JSON"; fail=1; }
expect 1 "is not of the same gas" -- /usr/bin/python3 "$tools/compare_modes.py" --md "$tmp/sw1" --hydro "$tmp/h8"
expect 0 "hd-sound-wave: ok" -- "$bin" check hd-sound-wave --set hydro.initial.kind=temperature_mode
# The heat mode (a temperature wave at uniform pressure) gives kappa; too large a wave is refused.
expect 0 "" -- "$bin" run md-sound-wave --quiet --set gas.N=2000 --set md.initial.kind=heat_mode --set md.end.value=60 --out "$tmp/hm"
expect 0 "mean of 1: kappa/kappa0 = " -- /usr/bin/python3 "$tools/md_transport.py" "$tmp/hm"
also "dense Enskog 1.5023"
also "with the converged Sonine factor 1.5448"
also "of it)"  # the sound the heat-mode fit takes in, as a fraction of the heat mode
also "the 2D long-time tail: d(kappa/kappa0)/d ln(1/k) = 0.0621 (heat and shear modes 0.0298, two sounds 0.0323)"
expect 1 "the runs differ in kind" -- /usr/bin/python3 "$tools/md_transport.py" "$tmp/hm" "$tmp/sw"
expect 2 "md.initial.amplitude: the heat mode's density wave (0.596) would push the lattice start's columns (1.98 sigma apart) closer than sigma; at most 0.748 here" -- "$bin" check md-sound-wave --set md.initial.kind=heat_mode --set md.initial.amplitude=0.9
expect 0 "md-sound-wave: ok" -- "$bin" check md-sound-wave --set md.initial.kind=temperature_mode
expect 1 "lacks mode 7" -- /usr/bin/python3 "$tools/compare_modes.py" --md "$tmp/sw1" --hydro "$tmp/hw1" --mode 7
expect 2 "options of bench md" -- "$bin" bench work-precision --quick --sizes 500
expect 2 "options of bench work-precision" -- "$bin" bench hydro --quick --grids 64
expect 2 "--problem: cluste not in {density_mode,cluster}" -- "$bin" bench work-precision --problem cluste
expect 0 "    2000   viscoelastic" -- "$bin" bench md --quick --sizes 500,2000
expect 2 "not --checkpoint" -- "$bin" bench md --quick --sizes 500 --checkpoint "$tmp/m"
# A dilute gas: cells wider than sigma (docs/md.md, "Dilute gases").
expect 0 "N = 2000: the engine's cells 5.66 sigma wide" -- "$bin" bench md --quick --sizes 2000 --phi 0.01
expect 0 "cells >= 8 sigma" -- "$bin" bench md --quick --sizes 2000 --phi 0.01 --cell-widths 1,8
expect 2 "--phi and --cell-widths are options of bench md's homogeneous gas" -- "$bin" bench md --phi 0.01 --checkpoint "$tmp/m"
expect 2 "" -- "$bin" bench md --sizes 50
expect 2 "" -- "$bin" bench md --repeat 0
# The ceiling of a sector engine: one box against separate boxes stepped in turns.
expect 0 "    2000        elastic            4 x 500, K = 1000" -- "$bin" bench md --quick --split 4 --sizes 2000 --visits 10,1000
also "4 x 500, K = 10: "
also "x the one box (medians)"
expect 2 "--visits needs --split" -- "$bin" bench md --quick --visits 10
expect 2 "--split and --visits are options of bench md" -- "$bin" bench hydro --split 2
expect 2 "--split is for the homogeneous gas, not --checkpoint" -- "$bin" bench md --split 2 --checkpoint "$tmp/m"
expect 2 "--split 64 leaves fewer than 100 disks per box of 1000" -- "$bin" bench md --split 64 --sizes 1000
expect 2 "" -- "$bin" bench md --split 1
# How far the disks missing from a strip reach: from a homogeneous gas and from a checkpoint.
expect 0 "window (collisions/particle)  disks reached" -- "$bin" bench md --spread --sizes 2000
also "B has the disks of the strip x in"
expect 0 "from the checkpoint in $tmp/m at C = 20" -- "$bin" bench md --spread --checkpoint "$tmp/m"
expect 2 "--spread takes one size (--sizes N) or --checkpoint DIR, and no other option" -- "$bin" bench md --spread --repeat 2
expect 2 "--spread is an option of bench md" -- "$bin" bench hydro --spread
# Progress in a log (stderr not a terminal): a first line within 10 s, with the time left.
timeout -s TERM 13 "$bin" run prl2004-hd --out "$tmp/log-progress" > /dev/null 2> "$tmp/progress.log"
if grep -q "collisions/particle.*%, about .* left)" "$tmp/progress.log"; then
  echo "ok: a log gets its first progress line within 10 s"
else
  echo "FAIL: no progress line in a log within 13 s:"; cat "$tmp/progress.log"; fail=1
fi
exit $fail
