#!/usr/bin/env bash
# Damaged checkpoints are refused with exit status 2 and a message naming the file and what
# is wrong, at once (within 10 s), never resumed: truncated files, corrupt lengths, NaN and
# out-of-box values, overlapping disks, a clock that runs backwards. With `valgrind`, every
# refusal runs under valgrind's memcheck and must also come within 5 s with no memcheck
# error (no read of a byte the file did not hold, no allocation of a corrupt length).
# usage: test_checkpoints.sh VISCOGAS_BINARY [valgrind]
set -u
bin="$1"
under=() limit=10
if [ "${2:-}" = valgrind ]; then
  command -v valgrind >/dev/null || { echo "FAIL: valgrind not installed (tools/setup.sh installs it)"; exit 1; }
  under=(valgrind -q --error-exitcode=99 --log-fd=3) limit=5
fi
refusals=0
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
fail=0

# Small runs with a checkpoint each (an md run of 400 disks, a hydro run on 16 x 16 cells).
"$bin" run md-quick --quiet --set gas.N=400 --set md.end.value=10.0 --set 'output.snapshots=[]' \
  --out "$tmp/md" || { echo "FAIL: md run"; exit 1; }
"$bin" run hd-quick --quiet --set hydro.nx=16 --set hydro.ny=16 --set hydro.end.value=20.0 \
  --set 'output.snapshots=[]' --out "$tmp/hd" || { echo "FAIL: hydro run"; exit 1; }

# damage SRC NAME PYTHON [raw]: a copy of run SRC as NAME with its checkpoint edited by
# PYTHON, which sees the bytes before the checksum as `b` (a bytearray), L (the case text's
# length) and struct. The checksum (FNV-1a 64 of all before it) is then made to match, so
# that the reader's checks of the contents are what is tested; with `raw`, it is kept.
damage() {
  rm -rf "$tmp/$2" && cp -r "$tmp/$1" "$tmp/$2" && rm -f "$tmp/$2/summary.json"
  /usr/bin/python3 - "$tmp/$2/checkpoint.bin" "$3" "${4:-}" <<'PY'
import struct, sys
path, code, raw = sys.argv[1:4]
whole = bytearray(open(path, "rb").read())
b, checksum = whole[:-8], whole[-8:]
L = struct.unpack_from("<Q", b, 8)[0]
exec(code)
if raw:
    b += checksum
else:
    h = 0xcbf29ce484222325
    for byte in b:
        h = ((h ^ byte) * 0x100000001b3) & 0xFFFFFFFFFFFFFFFF
    b += struct.pack("<Q", h)
open(path, "wb").write(b)
PY
}
# refused NAME PATTERN [--set ...]: resuming NAME exits 2 within 10 s, saying PATTERN.
refused() {
  local name=$1 pattern=$2 case=md-quick; shift 2
  [ -d "$tmp/$name" ] && grep -q 'module = "hydro"' "$tmp/$name/case.toml" && case=hd-quick
  local extra=(--set gas.N=400 --set md.end.value=10.0 --set 'output.snapshots=[]')
  [ "$case" = hd-quick ] && extra=(--set hydro.nx=16 --set hydro.ny=16 --set hydro.end.value=20.0 --set 'output.snapshots=[]')
  timeout "$limit" "${under[@]}" "$bin" run "$case" --quiet --resume "$tmp/$name" "${extra[@]}" "$@" \
    > "$tmp/out" 2>&1 3> "$tmp/vg"
  local rc=$?
  refusals=$((refusals + 1))
  if [ -s "$tmp/vg" ]; then echo "FAIL: $name: memcheck errors:"; head -n 30 "$tmp/vg"; fail=1; return; fi
  if [ "$rc" -ne 2 ]; then echo "FAIL: $name: exit $rc, expected 2 (124: over $limit s)"; cat "$tmp/out"; fail=1; return; fi
  if ! grep -qF -- "$pattern" "$tmp/out"; then echo "FAIL: $name: output lacks: $pattern"; cat "$tmp/out"; fail=1; fi
  grep -qF "$tmp/$name/checkpoint.bin" "$tmp/out" || { echo "FAIL: $name: the file is not named"; cat "$tmp/out"; fail=1; }
}

# Any changed byte, in the header or the payload, fails the checksum.
damage md md-flip 'b[len(b) // 2] ^= 0x10' raw
refused md-flip "corrupt checkpoint: its checksum does not match"
damage md md-flip-case 'b[20] ^= 0x01' raw
refused md-flip-case "its checksum does not match"
damage hd hd-flip 'b[-3] ^= 0x80' raw
refused hd-flip "its checksum does not match"
damage hd hd-flip-len 'b[48 + L] ^= 0x01' raw
refused hd-flip-len "its checksum does not match"
damage hd hd-cut 'del b[-100:]' raw
refused hd-cut "its checksum does not match"

# md: the disks' vector starts at 16 + L (length), its first disk (x, y, ux, uy, t) at 24 + L.
damage md md-trunc 'del b[len(b) // 2:]'
refused md-trunc "truncated or corrupt checkpoint"
damage md md-trunc-head 'del b[20:]'
refused md-trunc-head "checkpoint"
damage md md-len 'struct.pack_into("<Q", b, 16 + L, 1 << 60)'
refused md-len "truncated or corrupt checkpoint"
damage md md-nan 'struct.pack_into("<d", b, 24 + L, float("nan"))'
refused md-nan "corrupt checkpoint: disk 0: x = nan"
damage md md-far 'struct.pack_into("<d", b, 24 + L, 1e300)'
refused md-far "corrupt checkpoint: disk 0 at (1e+300"
damage md md-neg 'struct.pack_into("<d", b, 32 + L, -3.0)'
refused md-neg "outside the box"
damage md md-inf 'struct.pack_into("<d", b, 40 + L, float("inf"))'
refused md-inf "corrupt checkpoint: disk 0: x ="
damage md md-overlap 'b[64 + L:80 + L] = b[24 + L:40 + L]'
refused md-overlap "corrupt checkpoint: disks 0 and 1 overlap"
damage md md-magic 'b[0:8] = b"VGMDCKP9"'
refused md-magic "not a viscogas md checkpoint"
damage md md-case 'b[16:16 + 11] = b"description"[::-1]'
refused md-case "checkpoint"

# hydro: tau at 16 + L, step at 24 + L, the state's length at 48 + L, nu[0] at 56 + L.
damage hd hd-trunc 'del b[len(b) * 2 // 3:]'
refused hd-trunc "truncated or corrupt checkpoint"
damage hd hd-len 'struct.pack_into("<Q", b, 48 + L, 1 << 61)'
refused hd-len "truncated or corrupt checkpoint"
damage hd hd-len-small 'struct.pack_into("<Q", b, 48 + L, 17)'
refused hd-len-small "checkpoint"
damage hd hd-tau 'struct.pack_into("<d", b, 16 + L, -100.0)'
refused hd-tau "corrupt checkpoint: tau = -100"
damage hd hd-tau-nan 'struct.pack_into("<d", b, 16 + L, float("nan"))'
refused hd-tau-nan "corrupt checkpoint: tau = nan"
damage hd hd-step 'struct.pack_into("<q", b, 24 + L, -5)'
refused hd-step "corrupt checkpoint: step = -5"
damage hd hd-nu 'struct.pack_into("<d", b, 56 + L, float("nan"))'
refused hd-nu "corrupt checkpoint: nu = nan in cell 0 of 256"
damage hd hd-nu-neg 'struct.pack_into("<d", b, 56 + L + 8 * 7, -0.5)'
refused hd-nu-neg "corrupt checkpoint: nu = -0.5 in cell 7 of 256"
damage hd hd-theta 'struct.pack_into("<d", b, 56 + L + 8 * (3 * 256 + 2), 0.0)'
refused hd-theta "corrupt checkpoint: Theta = 0 in cell 2 of 256"
damage hd hd-px 'struct.pack_into("<d", b, 56 + L + 8 * 256, float("inf"))'
refused hd-px "corrupt checkpoint: p_x = inf in cell 0 of 256"
damage hd hd-clock 'struct.pack_into("<d", b, 56 + L + 8 * 4 * 256, float("nan"))'
refused hd-clock "corrupt checkpoint: collisions per particle C = nan"
damage hd hd-clock-back 'struct.pack_into("<d", b, 56 + L + 8 * 4 * 256, 1.0)'
refused hd-clock-back "lies before its last series row"
damage hd hd-magic 'b[0:8] = b"XXXXXXXX"'
refused hd-magic "not a viscogas hydro checkpoint"
damage hd hd-empty 'del b[:]' raw
refused hd-empty "checkpoint"

# The undamaged ones still resume (extended, so that there is something to do).
"$bin" run md-quick --quiet --resume "$tmp/md" --set gas.N=400 --set md.end.value=12.0 \
  --set 'output.snapshots=[]' || { echo "FAIL: the md checkpoint does not resume"; fail=1; }
"$bin" run hd-quick --quiet --resume "$tmp/hd" --set hydro.nx=16 --set hydro.ny=16 \
  --set hydro.end.value=25.0 --set 'output.snapshots=[]' || { echo "FAIL: the hydro checkpoint does not resume"; fail=1; }
# Checkpoints of the previous formats (md 5, hydro 3: tests/data/old-checkpoints/, written by
# the build before the modes' signed parts) are continued: the rows before the resume have
# NaN signed parts, the rows after it numbers.
here="$(cd "$(dirname "$0")" && pwd)"
for old in md-format5 hydro-format3; do
  cp -r "$here/../data/old-checkpoints/$old" "$tmp/$old"
  if [ "$old" = md-format5 ]; then
    args=(md-quick --set gas.N=400 --set md.end.value=14.0 --set 'output.snapshots=[]')
  else
    args=(hd-quick --set hydro.nx=16 --set hydro.ny=16 --set hydro.end.value=30.0 --set 'output.snapshots=[]')
  fi
  if ! "$bin" run "${args[@]}" --quiet --resume "$tmp/$old" > "$tmp/out" 2>&1; then
    echo "FAIL: the $old checkpoint is not continued"; cat "$tmp/out"; fail=1; continue
  fi
  /usr/bin/python3 - "$tmp/$old/results.h5" <<'PY' || { echo "FAIL: $old: signed parts"; fail=1; }
import sys, h5py, numpy as np
s = h5py.File(sys.argv[1], "r")["series"]
a = s["rho_k_cos"][:, 0]
assert np.isnan(a[0]) and np.all(np.isfinite(a[-2:])), a
PY
done
[ "$fail" -eq 0 ] && echo "checkpoints: ok, $refusals damaged ones refused${under:+ under valgrind}"
exit $fail
