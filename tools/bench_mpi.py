#!/usr/bin/python3
"""Strong scaling of the hydro's MPI domain decomposition, measured in turns.

  tools/bench_mpi.py [--ranks 1,2] [--grids 256,512] [--repeat 3] [--binary build/viscogas]
                     [--baseline OTHER_BINARY]

For each grid n x n, runs the paper's physics (prl2004-hd, thermal_modes start) for a fixed
collision count on P ranks (mpirun -np P; P = 1 also without mpirun: "serial"), the
variants in turns (A, B, C, A, B, C, ...), so that a machine whose speed drifts treats them
alike. Prints, per grid and variant, the wall time per step of the run loop (its best and
median over the repeats, from summary.json's wall_time_s and steps), the speed-up and the
strong-scaling efficiency S / P of the medians against P = 1, and the share of rank 0's
run-loop time spent in halo exchanges and reductions (summary.json's
parallel.communication_s). With --baseline, that binary (an earlier build) runs serially
in the same turns, for the serial path's speed against it.
"""
import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile

# Collisions per particle per grid: a few hundred steps, a few seconds on one core.
END = {128: 40.0, 256: 20.0, 512: 8.0, 1024: 3.0}


def run(cmd, out):
    shutil.rmtree(out, ignore_errors=True)
    subprocess.run(cmd + ["--out", out, "--quiet"], check=True, stdout=subprocess.DEVNULL)
    s = json.load(open(os.path.join(out, "summary.json")))
    return s["wall_time_s"], s["integrator"]["steps"], s.get("parallel", {}).get("communication_s", 0.0)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--ranks", default="1,2")
    ap.add_argument("--grids", default="256,512")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--binary", default=os.path.join(os.path.dirname(__file__), "..", "build", "viscogas"))
    ap.add_argument("--baseline", help="an earlier build's binary, run serially in the same turns")
    ap.add_argument("--mpiexec", default=shutil.which("mpirun") or "mpirun")
    ap.add_argument("--bind-to", default="none",
                    help="mpirun's --bind-to (default none: on a shared machine OpenMPI's "
                         "binding of one rank to core 0 measured 1.3x slower than the "
                         "unbound serial run, whose core the kernel chooses)")
    a = ap.parse_args()
    ranks = [int(r) for r in a.ranks.split(",")]
    tmp = tempfile.mkdtemp(prefix="bench_mpi.")
    print(f"# tools/bench_mpi.py --ranks {a.ranks} --grids {a.grids} --repeat {a.repeat} "
          f"--bind-to {a.bind_to}"
          f"{' --baseline ' + a.baseline if a.baseline else ''}")
    print(f"# {os.cpu_count()} cores; wall time per step of the run loop; efficiency = "
          "speed-up / P, medians")
    try:
        for n in [int(g) for g in a.grids.split(",")]:
            end = END.get(n, 8.0 * (512 / n) ** 2)
            case = ["run", "prl2004-hd", "--set", f"hydro.nx={n}", "--set", f"hydro.ny={n}",
                    "--set", f"hydro.end.value={end}", "--set", "output.snapshots=[]",
                    "--set", "hydro.checkpoint_minutes=0"]
            variants = [("serial", [a.binary] + case)]
            if a.baseline:
                variants.append(("baseline", [a.baseline] + case))
            mpi = [a.mpiexec, "--allow-run-as-root", "--oversubscribe", "--bind-to", a.bind_to]
            for p in ranks:
                variants.append((f"P={p}", mpi + ["-np", str(p), a.binary] + case))
            per = {name: [] for name, _ in variants}
            for _ in range(a.repeat):
                for name, cmd in variants:
                    wall, steps, comm = run(cmd, os.path.join(tmp, "run"))
                    per[name].append((wall / steps, comm / wall, steps))
            print(f"\n{n} x {n}, C = 0 to {end:g} ({per['serial'][0][2]} steps)")
            print(f"{'variant':>9} {'best ms/step':>13} {'median':>9} {'speed-up':>9} "
                  f"{'efficiency':>11} {'communication':>14}")
            ref = statistics.median(t for t, _, _ in per["P=1"]) if "P=1" in per else None
            for name, _ in variants:
                times = [t for t, _, _ in per[name]]
                med = statistics.median(times)
                line = f"{name:>9} {1e3 * min(times):13.3f} {1e3 * med:9.3f}"
                if ref and name.startswith("P="):
                    p = int(name[2:])
                    line += f" {ref / med:9.3f} {ref / med / p:11.3f}"
                    line += f" {100 * statistics.median(c for _, c, _ in per[name]):13.1f}%"
                elif ref:
                    line += f" {ref / med:9.3f}"
                print(line, flush=True)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
