#!/usr/bin/python3
"""A tolerance (or step, or method) convergence study of one linear or hydro case.

Runs CASE once per value of one key (--vary KEY=V1,V2,...; the other --set options apply to
every run) into OUT_DIR/KEY=V, and compares each run's results at the end with those of the
reference run (--reference V; default the last value, so list the tightest last):

  linear  every mode's final amplitudes (summary.json modes[].final: w_perp, or rho,
          theta, W)
  hydro   summary.json final: E_over_E_HCS, E_over_E0, T_h_over_T0, density_variance,
          tau, collisions, time (those that the end condition fixes agree trivially)

A difference is relative to max(|reference value|, floor): relative wherever the value
exceeds the floor, absolute in units of the floor below it (a decayed mode of 1e-20 is noise
at atol = 1e-22 and rtol = 1e-4, and a shear mode's density variance of 6e-9 is round-off).
The floor is --floor, or atol/rtol of the run's case where it has them (linear.*, hydro.*
for the ARKODE steppers: where the integrators' error weights switch from relative to
absolute), or 1e-6 for the fixed-step hydro methods (the compared fields are O(1)).

For each run it prints the work (steps, right-hand-side evaluations, wall time), the
largest difference from the reference over those quantities and which one it is,
and, for a numeric key, the slope d log(difference) / d log(value) between successive
values (about 1 for a tolerance whose errors are proportional to it; the order of the
method for hydro.cfl of a fixed-step method, while the time error dominates). It writes
OUT_DIR/convergence.json (every quantity of every run) and OUT_DIR/convergence.png
(difference against wall time, and against the value). `viscogas bench work-precision` is
the same study for every hydro stepper on one fixed smooth problem.

A difference from the reference is an error estimate only where the reference is much more
accurate than the run: for a chaotic run (prl2004-hd past the first few hundred
collisions) two tolerances give two trajectories, and the differences measure the chaos.

A value whose directory holds a completed run is not run again; one holding a checkpoint of
an interrupted hydro run is resumed (Ctrl-C stops the running ones with their checkpoints).

--jobs J runs up to J values at once, one core each (their progress lines on stderr then
carry the value). The results are the same whatever J is; the wall times are not: runs
side by side share the machine's memory and caches (convergence.json records J).

usage: /usr/bin/python3 tools/convergence.py CASE OUT_DIR --vary KEY=V1,V2,...
           [--reference V] [--floor F] [--set KEY=VALUE ...] [--jobs J] [--viscogas PATH]
           [--quiet]
"""
import argparse
import json
import math
import pathlib
import subprocess
import sys
import tomllib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from case_runs import add_jobs_option, run_cases, set_options  # noqa: E402

MD_REFUSED = ("convergence: module md has no tolerance to vary "
              "(for md, tools/md_ensemble.py measures the scatter over seeds)")
HYDRO_QUANTITIES = ["E_over_E_HCS", "E_over_E0", "T_h_over_T0", "density_variance", "tau",
                    "collisions", "time"]


def parse_vary(spec):
    key, sep, values = spec.partition("=")
    values = [v.strip() for v in values.split(",") if v.strip()]
    if not sep or not key.strip() or len(values) < 2:
        raise argparse.ArgumentTypeError(
            f"--vary {spec}: give KEY=V1,V2,... with at least two values")
    if len(set(values)) != len(values):
        raise argparse.ArgumentTypeError(f"--vary {spec}: a value is given twice")
    return key.strip(), values


def quantities(summary):
    """The compared results of one run, name -> value, and its work."""
    module = summary["module"]
    q = {}
    if module == "linear":
        for m in summary["modes"]:
            for name, value in m["final"].items():
                q[f"k={m['k']:.6g} {name}"] = value
        steps = sum(m["cvode"]["steps"] for m in summary["modes"])
        evals = sum(m["cvode"]["rhs_evals"] for m in summary["modes"])
    elif module == "hydro":
        for name in HYDRO_QUANTITIES:
            q[name] = summary["final"][name]
        steps = summary["integrator"]["steps"]
        evals = summary["integrator"]["rhs_evaluations"]
    else:
        sys.exit(MD_REFUSED)
    return q, {"steps": steps, "rhs_evaluations": evals, "wall_s": summary["wall_time_s"]}


FIXED_STEP_FLOOR = 1e-6


def floor_of(summary):
    """atol/rtol of the run's case, or FIXED_STEP_FLOOR where it has no tolerances."""
    case = tomllib.loads(summary["resolved_case"])
    section = case.get(summary["module"], {})
    if "atol" in section and "rtol" in section:
        return section["atol"] / section["rtol"]
    return FIXED_STEP_FLOOR


def differences(q, ref, floor):
    """Difference of every quantity from the reference's, |a - r| / max(|r|, floor)
    (absolute where both are 0)."""
    out = {}
    for name, r in ref.items():
        a = q.get(name)
        if a is None or r is None:
            continue
        scale = max(abs(r), floor)
        out[name] = abs(a - r) / scale if scale > 0 else abs(a - r)
    return out


def numeric(values):
    try:
        return [float(v) for v in values]
    except ValueError:
        return None


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 usage=__doc__.split("usage: ")[1])
    ap.add_argument("case")
    ap.add_argument("out_dir", type=pathlib.Path)
    ap.add_argument("--vary", type=parse_vary, required=True, metavar="KEY=V1,V2,...")
    ap.add_argument("--reference", help="the value whose run is the reference (default: the last)")
    ap.add_argument("--floor", type=float, help="differences are relative above it, absolute "
                    "in its units below (default: atol/rtol of the case, or 1e-6)")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--viscogas", default=str(pathlib.Path(__file__).resolve().parents[1] / "build" / "viscogas"))
    ap.add_argument("--quiet", action="store_true", help="no progress from the runs")
    add_jobs_option(ap, "values")  # (their wall times then share the machine)
    args = ap.parse_args()
    key, values = args.vary
    if any(kv.split("=", 1)[0].strip() == key for kv in args.set):
        sys.exit(f"convergence: {key} is the varied key; do not --set it too")
    reference = args.reference if args.reference is not None else values[-1]
    if reference not in values:
        sys.exit(f"convergence: --reference {reference} is not one of the values {values}")
    # An md case has nothing to converge: refused before anything runs.
    shown = subprocess.run([args.viscogas, "show", args.case]
                           + set_options(args.set + [f"{key}={values[0]}"]),
                           capture_output=True, text=True)
    if shown.returncode != 0:
        sys.exit(shown.stderr.strip() or f"convergence: `viscogas show {args.case}` failed")
    if tomllib.loads(shown.stdout).get("module") == "md":
        sys.exit(MD_REFUSED)
    args.out_dir.mkdir(parents=True, exist_ok=True)

    todo = [(args.set + [f"{key}={v}"], args.out_dir / f"{key}={v}", f"{key}={v}") for v in values]
    done = {}  # index in values -> the run's entry

    def measure(k, how):  # as each run completes (in that order with --jobs > 1)
        summary = json.loads((todo[k][1] / "summary.json").read_text())
        q, work = quantities(summary)
        done[k] = {"value": values[k], "how": how, "dir": str(todo[k][1]), "quantities": q,
                   "floor": args.floor if args.floor is not None else floor_of(summary),
                   **work}
        print(f"{key}={values[k]} ({how}): {work['steps']} steps, {work['wall_s']:.3g} s",
              flush=True)

    run_cases(args.viscogas, args.case, todo, args.quiet, "convergence", args.jobs, measure)
    runs = [done[k] for k in range(len(values))]

    ref = next(r for r in runs if r["value"] == reference)
    xs = numeric(values)
    for r in runs:
        r["differences"] = differences(r["quantities"], ref["quantities"], r["floor"])
        if r is ref:
            r["max_difference"], r["worst"] = None, None
        else:
            worst = max(r["differences"], key=r["differences"].get)
            r["max_difference"], r["worst"] = r["differences"][worst], worst
    # Slopes between successive non-reference runs with a positive difference.
    others = [(i, r) for i, r in enumerate(runs) if r is not ref]
    for (i, a), (j, b) in zip(others, others[1:]):
        b["slope"] = None
        if xs and a["max_difference"] and b["max_difference"] and xs[i] > 0 and xs[j] > 0 \
                and xs[i] != xs[j]:
            b["slope"] = (math.log(b["max_difference"]) - math.log(a["max_difference"])) / (
                math.log(xs[j]) - math.log(xs[i]))

    print(f"\n{args.case}, {key} varied; reference {key}={reference}"
          + (f"; --set {' '.join(args.set)}" if args.set else "")
          + (f"; runs {args.jobs} at a time, so the wall times share the machine"
             if args.jobs > 1 else ""))
    print(f"  {'value':>12} {'steps':>9} {'F evals':>9} {'wall s':>8} {'max diff':>14}"
          f" {'slope':>6}  quantity")
    for r in runs:
        diff = "reference" if r is ref else f"{r['max_difference']:.3g}"
        slope = r.get("slope")
        print(f"  {r['value']:>12} {r['steps']:>9} {r['rhs_evaluations']:>9} {r['wall_s']:>8.3g}"
              f" {diff:>14} {'' if slope is None else f'{slope:.2f}':>6}  {r['worst'] or ''}")

    report = {"case": args.case, "key": key, "values": values, "reference": reference,
              "set": args.set, "jobs": args.jobs, "runs": runs}
    (args.out_dir / "convergence.json").write_text(json.dumps(report, indent=2) + "\n")

    shown = [r for r in runs if r is not ref and r["max_difference"]]
    fig, axes = plt.subplots(1, 2 if xs else 1, figsize=(10 if xs else 5.5, 4), squeeze=False)
    ax = axes[0][0]
    ax.loglog([r["wall_s"] for r in shown], [r["max_difference"] for r in shown], "o-")
    for r in shown:
        ax.annotate(r["value"], (r["wall_s"], r["max_difference"]), fontsize=7,
                    xytext=(3, 3), textcoords="offset points")
    ax.set_xlabel("wall time (s)")
    ax.set_ylabel(f"largest difference from {key}={reference}")
    if xs:
        ax = axes[0][1]
        names = sorted({n for r in shown for n in r["differences"]})
        for n in names:
            pts = [(float(r["value"]), r["differences"][n]) for r in shown
                   if r["differences"].get(n, 0) > 0]
            if pts:
                ax.loglog(*zip(*pts), "o-", lw=0.8, label=n)
        ax.set_xlabel(key)
        ax.set_ylabel("difference (relative above atol/rtol)")
        ax.legend(fontsize=6)
    fig.suptitle(f"{args.case}: {key}", fontsize=10)
    fig.tight_layout()
    fig.savefig(args.out_dir / "convergence.png", dpi=130)
    print(args.out_dir / "convergence.json")
    print(args.out_dir / "convergence.png")


if __name__ == "__main__":
    main()
