#!/usr/bin/env bash
# Bad input cannot hurt: every malformed case file of tests/data/malformed/ (expected.tsv:
# name, then the message after "error: FILE") and every bad command line below exits with
# status 2 and its message, runs nothing and leaves no output directory.
# usage: test_malformed.sh VISCOGAS_BINARY DATA_DIR
set -u
bin=$1 data=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0 files=0 lines=0

while IFS=$'\t' read -r name message; do
  file="$data/malformed/$name.toml"
  for verb in check run; do
    args=("$verb" "$file")
    [ "$verb" = run ] && args+=(--out "$tmp/out-$name")
    "$bin" "${args[@]}" >"$tmp/log" 2>&1
    rc=$?
    if [ "$rc" -ne 2 ]; then echo "FAIL: $verb $name: exit $rc, expected 2"; cat "$tmp/log"; fail=1; continue; fi
    grep -qF -- "error: $file$message" "$tmp/log" || {
      echo "FAIL: $verb $name: lacks 'error: $file$message'"; cat "$tmp/log"; fail=1; }
  done
  [ ! -e "$tmp/out-$name" ] || { echo "FAIL: run $name left $tmp/out-$name"; fail=1; }
  files=$((files + 1))
done <"$data/malformed/expected.tsv"

# bad CODE... -- PATTERN: the command line after `viscogas` exits 2 saying PATTERN.
bad() {
  local pattern=$1; shift
  (cd "$tmp" && "$bin" "$@") >"$tmp/log" 2>&1
  local rc=$?
  if [ "$rc" -ne 2 ]; then echo "FAIL: viscogas $*: exit $rc, expected 2"; cat "$tmp/log"; fail=1; return; fi
  grep -qF -- "$pattern" "$tmp/log" || { echo "FAIL: viscogas $*: lacks '$pattern'"; cat "$tmp/log"; fail=1; }
  lines=$((lines + 1))
}
bad "A subcommand is required"
bad "error: unknown subcommand \"frobnicate\"; subcommands: list, show" frobnicate
bad "error: unknown subcommand \"rnu\" (did you mean \"run\"?)" rnu
bad "error: run: unknown option --forse (did you mean \"--force\"?)" run md-quick --forse
bad "CASE is required" run
bad "no such case file (did you mean \"md-quick\"?)" run md-quikc
bad "no such case file" run ./nosuch.toml
bad "expected key=value" run md-quick --set gas.phi
bad "expected key=value" run md-quick --set =1
bad "gas.phi: expected a number, got the string \"abc\"" run md-quick --set gas.phi=abc
bad "gas.phi: expected a number > 0 and < 0.9069, got the integer 2" run md-quick --set gas.phi=2
bad "gas.N: expected an integer, got the float 1.5" run md-quick --set gas.N=1.5
bad "md.end.value: expected a number > 0" run md-quick --set md.end.value=-1
bad "set the keys of a table one by one" run md-quick --set 'gas={phi=0.3}'
bad "one key=value per --set" run md-quick --set $'gas.phi=0.3\nmodule="md"'
bad 'error: run: unknown option --bogus; `viscogas run --help` lists them' run md-quick --bogus
bad "--out excludes --resume" run md-quick --out x --resume y
bad "--force excludes --resume" run md-quick --force --resume y
bad "is not a directory of an earlier run" run md-quick --resume "$tmp/nowhere"
bad "--resume is for md and hydro runs" run linear-shear --resume "$tmp"
bad "hydro.nx > 44 is needed" run prl2004-hd --set hydro.nx=32 --out "$tmp/o32"
bad "hydro.nx: this key applies only when module = \"hydro\"" run md-quick --set hydro.nx=16
bad "is a directory, not a case file" check "$tmp"
bad "--split and --visits are options of bench md" bench hydro --split 2
[ ! -e "$tmp/o32" ] || { echo "FAIL: a refused run left $tmp/o32"; fail=1; }

if [ "$files" -lt 40 ] || [ "$lines" -lt 20 ]; then
  echo "FAIL: only $files malformed files and $lines bad command lines were tried"; fail=1
fi
[ "$fail" -eq 0 ] && echo "malformed input: ok ($files case files, $lines command lines)"
exit $fail
