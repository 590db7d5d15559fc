#!/bin/bash
# Compares the md engine speed of two builds of viscogas, both running at the same time on
# one core in alternating slices, so that both see the same memory speed.
#
# This machine's memory speed at N = 1e5 changes by up to 2x from one hour to the next and
# by 40% from one minute to the next (docs/md.md, Performance), so that runs one after the
# other (tools/md_compare.sh) tell apart only differences of 10% or more. Here A and B
# run the same `viscogas bench md` (100 collisions per particle a measurement) side by
# side, pinned to one core, and are switched every SLICE seconds (SIGSTOP / SIGCONT):
# whatever the machine does in a minute, it does to both. The speed of each is its work
# over the CPU time it used (the bench's own rates count the stopped time too and are not
# used), so B/A = CPU time of A / CPU time of B, per round and the median over the rounds.
# The CPU time is the one the bench prints as "engine CPU seconds" (the measured engine
# work alone); if either build does not print that line, for both the
# whole process's, checkpoint loading and the bench's memory probes included (a change
# that speeds up the probes, such as huge pages from a malloc tunable, then looks
# faster). A build against itself reads 0.99-1.02 on the process CPU time and
# 1.003-1.010 on the engine's (docs/md-performance-log.md). It does not check
# trajectories: tools/md_compare.sh does.
#
# usage: tools/md_ab.sh [-r ROUNDS] [-s SLICE] [-k REPEAT] [-c CHECKPOINT_DIR | -n SIZES] BINARY_A BINARY_B
#   -k REPEAT: bench md --repeat REPEAT (default 2: ~15 CPU seconds a run from a checkpoint
#      of the paper run, of which ~1.5 s are the bench's memory probes);
#   -c DIR: from the checkpoint of an md run (DIR/case.toml + DIR/checkpoint.bin);
#   -n SIZES: the homogeneous gas of these sizes (bench md --sizes), default 100000.
#   e.g. cp build/viscogas /tmp/vg_old; (change, rebuild); tools/md_ab.sh -c /tmp/ck /tmp/vg_old build/viscogas
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/md_args.sh"
rounds=5 slice=0.5 checkpoint="" sizes=100000 repeat=2
while getopts "r:s:c:n:k:" opt; do
  case $opt in
    r) rounds=$OPTARG ;;
    s) slice=$OPTARG ;;
    c) checkpoint=$OPTARG ;;
    n) sizes=$OPTARG ;;
    k) repeat=$OPTARG ;;
    *) usage ;;
  esac
done
shift $((OPTIND - 1))
check_builds md_ab "$checkpoint" "$@"
a=$1 b=$2
core=$(($(nproc) - 1))
work=$(mktemp -d)
pids=()
# On exit: ends any bench still there, removes the work directory ("|| true": a kill of a bench
# that has ended fails, and under set -e that would end the trap before the rm).
trap 'for p in "${pids[@]}"; do kill -CONT "$p" 2>/dev/null || true; kill "$p" 2>/dev/null || true; done; rm -rf "$work"' EXIT
args=(bench md --repeat "$repeat")
if [ -n "$checkpoint" ]; then args+=(--checkpoint "$checkpoint"); else args+=(--sizes "$sizes"); fi

what="homogeneous gas, N = $sizes"
[ -n "$checkpoint" ] && what="from $checkpoint"
echo "md_ab: A = $a, B = $b; $what, bench --repeat $repeat; core $core, slices of $slice s"
for r in $(seq "$rounds"); do
  declare -A pid=() timer=()
  for x in a b; do
    bin=${!x}
    # /usr/bin/time reports the CPU time at the end; the bench is its child.
    taskset -c "$core" /usr/bin/time -f "%U %S" -o "$work/$x.cpu" "$bin" "${args[@]}" \
      >"$work/$x.out" 2>&1 &
    timer[$x]=$!
    until pid[$x]=$(pgrep -P "${timer[$x]}"); do sleep 0.01; done
    kill -STOP "${pid[$x]}"
  done
  pids=("${pid[a]}" "${pid[b]}")
  # A first in odd rounds, B in even ones.
  order="a b"
  [ $((r % 2)) -eq 0 ] && order="b a"
  running=2
  while [ $running -gt 0 ]; do
    running=0
    for x in $order; do
      p=${pid[$x]}
      # Still the bench (a child of its timer), not a process that got its pid since.
      [ "$(ps -o ppid= -p "$p" 2>/dev/null | tr -d ' ')" = "${timer[$x]}" ] || continue
      kill -CONT "$p" 2>/dev/null || continue
      running=$((running + 1))
      sleep "$slice"
      kill -STOP "$p" 2>/dev/null || true
    done
  done
  declare -A cpu=()
  for x in a b; do
    wait "${timer[$x]}" || { echo "md_ab: $x failed:"; cat "$work/$x.out"; exit 1; }
  done
  # The engine's own CPU time if both printed it, else the processes'.
  what=engine
  for x in a b; do grep -q "^engine CPU seconds: " "$work/$x.out" || what=process; done
  for x in a b; do
    if [ $what = engine ]; then
      cpu[$x]=$(awk '/^engine CPU seconds: / {printf "%.3f", $4}' "$work/$x.out")
    else
      cpu[$x]=$(awk 'END {printf "%.2f", $1 + $2}' "$work/$x.cpu")
    fi
  done
  echo "round $r: $what CPU seconds A ${cpu[a]}, B ${cpu[b]}; B/A speed $(awk -v a="${cpu[a]}" -v b="${cpu[b]}" 'BEGIN {printf "%.3f", a / b}')" |
    tee -a "$work/rounds"
  unset pid timer cpu
done
awk '{print $NF}' "$work/rounds" | sort -n | awk '{v[NR] = $1} END {m = NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2; printf "median B/A speed over %d rounds: %.3f (range %.3f-%.3f)\n", NR, m, v[1], v[NR]}'
