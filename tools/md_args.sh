# shellcheck shell=bash
# Sourced by tools/md_ab.sh and tools/md_compare.sh, which take the same arguments: two
# builds of viscogas, and optionally (-c) the directory of an md run with a checkpoint.
# usage: prints the calling script's header (its comment up to the first `set` line), exits 2.
usage() {
  sed -n '2,/^set /{/^set /!p}' "$0" >&2
  exit 2
}
# check_builds NAME CHECKPOINT_DIR "$@": exactly two executables left, and CHECKPOINT_DIR
# (if not empty) holds a checkpoint.bin.
check_builds() {
  local name=$1 checkpoint=$2
  shift 2
  if [ $# -ne 2 ] || [ ! -x "$1" ] || [ ! -x "$2" ]; then usage; fi
  if [ -n "$checkpoint" ] && [ ! -f "$checkpoint/checkpoint.bin" ]; then
    echo "$name: no checkpoint.bin in $checkpoint" >&2
    exit 2
  fi
}
