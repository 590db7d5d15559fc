#!/usr/bin/env bash
# The XDMF files of a hydro run (fields.xdmf, fields-time.xdmf) and an md run (particles.xdmf,
# fields.xdmf of output.fields_grid) match their HDF5 files (check_xdmf.py), a damaged one is
# caught, and, where ParaView's pvpython is installed (VISCOGAS_PARAVIEW=1 tools/setup.sh),
# ParaView opens each in the x-y plane with its arrays and time steps (check_paraview.py,
# under xvfb-run); where it is not, that part is skipped, saying so.
# usage: test_xdmf.sh VISCOGAS_BINARY
set -u
bin="$1"
here="$(cd "$(dirname "$0")" && pwd)"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
fail=0
"$bin" run hd-quick --quiet --out "$tmp/hd" --set hydro.end.value=200.0 \
  --set 'output.snapshots=[0.0, 100.0, 200.0]' || { echo "FAIL: hydro run"; exit 1; }
"$bin" run md-quick --quiet --out "$tmp/md" --set gas.N=2000 --set md.end.value=40.0 \
  --set 'output.fields_grid=[10, 10]' --set 'output.snapshots=[0.0, 20.0, 40.0]' || { echo "FAIL: md run"; exit 1; }
/usr/bin/python3 "$here/check_xdmf.py" "$tmp/hd" "$tmp/md" || fail=1
# A damaged copy (one dimension wrong) must fail the check.
cp -r "$tmp/hd" "$tmp/bad"
sed -i '0,/Dimensions="24 24"/s//Dimensions="24 23"/' "$tmp/bad/fields.xdmf"
if /usr/bin/python3 "$here/check_xdmf.py" "$tmp/bad" > "$tmp/out" 2>&1; then
  echo "FAIL: check_xdmf.py passed a damaged file"; fail=1
else
  echo "ok   a damaged fields.xdmf is caught: $(grep -m1 FAIL "$tmp/out" | cut -c1-120)"
fi
if command -v pvpython > /dev/null && command -v xvfb-run > /dev/null; then
  hd_box=$(/usr/bin/python3 -c "import json; print(json.load(open('$tmp/hd/summary.json'))['grid']['box_side_sigma'])")
  md_box=$(/usr/bin/python3 -c "import json; print(json.load(open('$tmp/md/summary.json'))['box_side_sigma'])")
  for spec in "$hd_box $tmp/hd/fields.xdmf:nu,theta,w:3" "$hd_box $tmp/hd/fields-time.xdmf:nu,w:3" \
              "$md_box $tmp/md/particles.xdmf:vx,vy,v:3" "$md_box $tmp/md/fields.xdmf:nu,T,w:3"; do
    read -r box file <<< "$spec"
    # Debian's pvpython may abort in its GL teardown after the checks: the lines decide. It
    # also aborted once before them under a loaded ctest -j2 (X or GL start-up): a run that
    # printed no verdict is tried again, twice at most.
    line=""
    for try in 1 2 3; do
      timeout 300 xvfb-run -a pvpython "$here/check_paraview.py" "$box" "$file" > "$tmp/pv" 2>&1
      line=$(grep -E '^(ok|FAIL) ' "$tmp/pv")
      [ -n "$line" ] && break
    done
    if [[ "$line" == ok* ]] && [ -s "${file%%:*}.png" ]; then echo "paraview $line"
    else echo "FAIL paraview: $file"; tail -n 5 "$tmp/pv"; fail=1; fi
  done
else
  echo "skipped: the ParaView check (pvpython or xvfb-run not installed; VISCOGAS_PARAVIEW=1 tools/setup.sh installs them)"
fi
[ "$fail" -eq 0 ] && echo "xdmf: ok"
exit $fail
