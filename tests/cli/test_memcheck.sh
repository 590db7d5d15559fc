#!/usr/bin/env bash
# Every case in cases/, cut short, under valgrind's memcheck: reads of uninitialised
# memory (which AddressSanitizer, tools/sanitize.sh, does not see), invalid accesses and
# uninitialised bytes written to files. Then md and hydro runs extended from their
# checkpoints (--resume: a checkpoint read back and written again). ~90 s on one core.
# Prints one line per run; exits 1 if any run had a memcheck error or failed.
# usage: test_memcheck.sh VISCOGAS_BINARY [OUT_DIR]   (default: a temporary directory,
#        removed at the end; tools/memcheck.sh runs it on build/viscogas)
set -euo pipefail
bin="$1"
command -v valgrind >/dev/null || { echo "FAIL: valgrind not installed (tools/setup.sh installs it)"; exit 1; }
if [ -n "${2:-}" ]; then
  out=$2
  mkdir -p "$out"
else
  out=$(mktemp -d)
  trap 'rm -rf "$out"' EXIT
fi

fail=0
# memcheck NAME ARGS...: one run of viscogas under memcheck; its report in $out/NAME.vg.
memcheck() {
  local name=$1 rc=0
  shift
  valgrind --error-exitcode=99 --track-origins=yes --log-file="$out/$name.vg" -q \
    "$bin" "$@" >"$out/$name.log" 2>&1 || rc=$?
  if [ "$rc" -eq 99 ] || [ -s "$out/$name.vg" ]; then
    echo "FAIL $name: memcheck errors ($out/$name.vg):"
    head -n 40 "$out/$name.vg"
    fail=1
  elif [ "$rc" -ne "${expect_rc:-0}" ]; then
    echo "FAIL $name: exit code $rc ($out/$name.log):"
    tail -n 5 "$out/$name.log"
    fail=1
  else
    echo "ok   $name"
  fi
}

# Cut short: md to 5 collisions per particle (or 5 time units; prl2004-md with 2e4 disks),
# hydro to 10 collisions per particle (or time units) on 16 x 16 cells.
for c in $("$bin" list | awk '{print $1}'); do
  case $c in stress-*) continue ;; esac  # label stress runs them; two of them below
  module=$("$bin" show "$c" | sed -n 's/^module = "\(.*\)"/\1/p')
  case $module in
    md)
      set -- --set md.end.value=5
      if [ "$c" = prl2004-md ]; then set -- "$@" --set gas.N=20000; fi ;;
    hydro)
      set -- --set hydro.end.value=10 --set hydro.nx=16 --set hydro.ny=16
      # thermal_modes down to 25 l0 need more than 16 cells in the paper's box: fewer modes.
      if "$bin" show "$c" | grep -q '^kind = "thermal_modes"'; then
        set -- "$@" --set hydro.initial.cutoff=100.0
      fi ;;
    *) set -- ;;
  esac
  memcheck "$c" run "$c" --out "$out/$c" --force --quiet "$@"
done

# The TC model (md), and a hydro run that fails (the packing guard; its last state written).
memcheck stress-eps0.5-md run stress-eps0.5-md --out "$out/stress-eps0.5-md" --force --quiet \
  --set md.end.value=5 --set gas.N=2000
expect_rc=1 memcheck stress-collapse-k0.02 run stress-collapse-k0.02 --out "$out/stress-collapse" \
  --force --quiet

# Checkpoints: md, and hydro with an explicit and the IMEX stepper, each run to an end and
# then extended to a later one with --resume.
memcheck md-quick-resume run md-quick --resume "$out/md-quick" --set md.end.value=10 --quiet
for integ in ssp_rk3 arkode_imex; do
  short=(--set "hydro.integrator=\"$integ\"" --set hydro.nx=16 --set hydro.ny=16)
  memcheck "hd-quick-$integ" run hd-quick --out "$out/hd-$integ" --force --quiet \
    --set hydro.end.value=5 "${short[@]}"
  memcheck "hd-quick-$integ-resume" run hd-quick --resume "$out/hd-$integ" --quiet \
    --set hydro.end.value=10 "${short[@]}"
done
exit "$fail"
