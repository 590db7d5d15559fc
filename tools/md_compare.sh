#!/bin/bash
# Compares two builds of viscogas on the md engine, the way docs/md.md's Performance
# section was measured:
#   1. same trajectories? md-quick to 40 collisions per particle with both; every dataset of
#      results.h5 compared bit for bit (NaN-aware);
#   2. speed: `viscogas bench md --quick` with A and B in turns (A first in odd rounds, B
#      first in even ones), ROUNDS rounds, from a checkpoint directory (DIR/case.toml +
#      DIR/checkpoint.bin of any md run) if given, else in the homogeneous gas (N = 1e4
#      and 1e5). Every round and the medians are
#      printed. This machine's speed changes by up to 2x within an hour, so compare only
#      binaries measured in turns, and trust a difference only if most rounds agree; for
#      differences under ~10%, tools/md_ab.sh (both side by side on one core) is sharper.
#
# usage: tools/md_compare.sh [-r ROUNDS] [-c CHECKPOINT_DIR] BINARY_A BINARY_B
#   e.g. cp build/viscogas /tmp/vg_old; (change, rebuild); tools/md_compare.sh /tmp/vg_old build/viscogas
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/md_args.sh"
rounds=3
checkpoint=
while getopts "r:c:" opt; do
  case $opt in
    r) rounds=$OPTARG ;;
    c) checkpoint=$OPTARG ;;
    *) usage ;;
  esac
done
shift $((OPTIND - 1))
check_builds md_compare "$checkpoint" "$@"
# shellcheck disable=SC2034  # read by name: bin=${!x}
a=$1 b=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

echo "== trajectories (md-quick to C = 40)"
for x in a b; do
  bin=${!x}
  "$bin" run md-quick --set md.end.value=40 --out "$work/$x" --force --quiet
done
/usr/bin/python3 - "$work/a/results.h5" "$work/b/results.h5" <<'PY'
import sys
import h5py
import numpy as np

fa, fb = h5py.File(sys.argv[1], "r"), h5py.File(sys.argv[2], "r")
names = []
fa.visititems(lambda n, o: names.append(n) if isinstance(o, h5py.Dataset) else None)
differ = [n for n in names if n not in fb or not np.array_equal(
    fa[n][()], fb[n][()], equal_nan=fa[n].dtype.kind == "f")]
print("identical: all %d datasets" % len(names) if not differ else
      "DIFFERENT: " + " ".join(differ))
PY

echo "== speed, $rounds rounds in turns${checkpoint:+, from $checkpoint}: collisions/s of each bench row"
[ -z "$checkpoint" ] && echo "   (N = 1e4 elastic, viscoelastic; N = 1e5 elastic, viscoelastic)"
args=(bench md --quick)
[ -n "$checkpoint" ] && args+=(--checkpoint "$checkpoint")
for r in $(seq "$rounds"); do
  # A first in odd rounds, B first in even ones: the second binary of a round was measured
  # up to 40% faster by order alone (docs/md-performance-log.md).
  order="a b"
  [ $((r % 2)) -eq 0 ] && order="b a"
  for x in $order; do
    bin=${!x}
    out=$("$bin" "${args[@]}" 2>/dev/null)
    rates=$(awk '$1 ~ /^[0-9]+$/ {printf "%s ", $3}' <<<"$out")
    echo "$x $rates" >>"$work/rates"
    # The memory latency the run began with, where the build prints it (viscogas bench md
    # does): tells a slow hour from a slow engine.
    mem=$(sed -n 's/^memory before: dependent loads //p' <<<"$out")
    echo "$x $rates${mem:+  (memory: $mem)}"
  done
done
/usr/bin/python3 - "$work/rates" <<'PY'
import statistics
import sys

rows = [line.split() for line in open(sys.argv[1])]
med = {}
for x in "ab":
    cols = list(zip(*[list(map(float, r[1:])) for r in rows if r[0] == x]))
    med[x] = [statistics.median(c) for c in cols]
    print("median", x, " ".join("%.3e" % m for m in med[x]))
print("B/A    ", " ".join("%.3f" % (mb / ma) for ma, mb in zip(med["a"], med["b"])))
PY
