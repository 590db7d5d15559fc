#!/usr/bin/env bash
# tools/report.py on a small set of runs (the cases of tools/main.sh, cut short): each plot is
# drawn only for the runs it fits, snapshots titled at the requested C; the page has Figs. 1-5, embeds figures that exist, and every number of its table is the run's
# summary.json value (check_report.py); a page with a changed number fails the check; where
# Debian's chromium is installed, a headless screenshot of the page is taken (else skipped,
# saying so).
# usage: test_report.sh VISCOGAS_BINARY
set -u
bin="$1"
here="$(cd "$(dirname "$0")" && pwd)"
tools="$here/../../tools"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
fail=0
run() { "$bin" run "$@" --quiet --out "$tmp/runs/$1" || { echo "FAIL: run $1"; exit 1; }; }
run linear-shear
run linear-modes
run shear-mode-k0.03 --set hydro.end.value=3000.0
run fig5-shear-coupling --set hydro.end.value=3000.0
run prl2004-hd --set hydro.end.value=300.0 --set 'output.snapshots=[0.0, 200.0]'
run md-quick --set gas.N=2000 --set md.end.value=100.0 --set 'output.snapshots=[0.0, 100.0]'
for d in "$tmp"/runs/*; do
  case $(basename "$d") in
    linear-*) /usr/bin/python3 "$tools/plot_linear.py" "$d" > /dev/null ;;
    md-*) /usr/bin/python3 "$tools/plot_md.py" "$d" > /dev/null ;;
    *) /usr/bin/python3 "$tools/plot_hydro.py" "$d" > /dev/null ;;
  esac || { echo "FAIL: plot $d"; fail=1; }
done
# Each figure only for the runs it fits: Fig. 2 (hydro) and 3 for the thermal start, 4 and 5 for
# the shear mode; snapshot panels titled with the requested value, not the step's.
for f in fig2-energy.png fig3-density.png; do
  [ -e "$tmp/runs/prl2004-hd/$f" ] || { echo "FAIL: prl2004-hd has no $f"; fail=1; }
  [ ! -e "$tmp/runs/shear-mode-k0.03/$f" ] || { echo "FAIL: a shear-mode run drew $f"; fail=1; }
done
for f in fig4-shear.png fig5-modes.png; do
  [ -e "$tmp/runs/shear-mode-k0.03/$f" ] || { echo "FAIL: shear-mode-k0.03 has no $f"; fail=1; }
  [ ! -e "$tmp/runs/prl2004-hd/$f" ] || { echo "FAIL: prl2004-hd drew $f"; fail=1; }
done
titles=$(cd "$tools" && /usr/bin/python3 -c "
import h5py, sys, results_h5
f = h5py.File(sys.argv[1] + '/results.h5')
snaps = [f['snapshots'][k] for k in sorted(f['snapshots'])]
print(' | '.join(results_h5.snapshot_titles(f, snaps)), '|', ' '.join(f'{g.attrs[\"collisions\"]:.6g}' for g in snaps))
" "$tmp/runs/prl2004-hd")
case "$titles" in
  "C = 0 | C = 200 | 0 200") echo "FAIL: the check needs a snapshot taken past its C: $titles"; fail=1 ;;
  "C = 0 | C = 200 | 0 "*) echo "ok   snapshot titles at the requested C (taken at: ${titles##*| })" ;;
  *) echo "FAIL: snapshot titles: $titles"; fail=1 ;;
esac
/usr/bin/python3 "$tools/report.py" "$tmp/runs" --html "$tmp/report.html" > /dev/null || { echo "FAIL: report.py"; exit 1; }
/usr/bin/python3 "$here/check_report.py" "$tmp/report.html" "$tmp/runs" || fail=1
# The check catches a number that is not the summary's.
sed "0,/data-key='parameters.g2'>[^<]*</s//data-key='parameters.g2'>1.5</" "$tmp/report.html" > "$tmp/bad.html"
if /usr/bin/python3 "$here/check_report.py" "$tmp/bad.html" "$tmp/runs" > "$tmp/out" 2>&1; then
  echo "FAIL: check_report.py passed a changed number"; fail=1
else
  echo "ok   a changed number is caught: $(grep -m1 FAIL "$tmp/out")"
fi
browser=$(command -v chromium || command -v chromium-browser || true)
if [ -n "$browser" ]; then
  timeout 120 "$browser" --headless --no-sandbox --disable-gpu --window-size=1200,4000 \
    --screenshot="$tmp/report.png" "file://$tmp/report.html" > /dev/null 2>&1
  if [ -s "$tmp/report.png" ]; then echo "ok   chromium screenshot: $(stat -c %s "$tmp/report.png") bytes"
  else echo "FAIL: chromium wrote no screenshot"; fail=1; fi
else
  echo "skipped: the screenshot (Debian's chromium not installed: apt-get install chromium)"
fi
[ "$fail" -eq 0 ] && echo "report: ok"
exit $fail
