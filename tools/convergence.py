#!/usr/bin/python3
"""A tolerance (or step, or method) convergence study of one linear or hydro case.

Runs CASE once per value of one key (--vary KEY=V1,V2,...; the other --set options apply to
every run) into OUT_DIR/KEY=V, and compares each run's results at the end with those of the
reference run (--reference V; default the last value, so list the tightest last):

  linear  every mode's final amplitudes (summary.json modes[].final: w_perp, or rho,
          theta, W)
  hydro   summary.json final: E_over_E_HCS, E_over_E0, T_h_over_T0, density_variance,
          density_variance_cg, tau, collisions, time (those that the end condition fixes
          agree trivially); in a grid study (--vary hydro.n, hydro.nx or hydro.ny) or with
          --at-collisions also the milestones (milestones_collisions: the end of the HCS,
          clusters form, the coarse-grained variance's peak and its value, dissolution)
          and E/E_HCS at the collision counts of --at-collisions (from results.h5, by
          linear interpolation in log C between rows; default 100, 200, 500, 1000, 2000,
          5000, ... up to the shortest run's end). Both are resolved only to a step or a
          row, so they are left out of step and tolerance studies unless asked for.

`--vary hydro.n=50,100,200` is a grid study: each value sets hydro.nx and hydro.ny. Start
such a study from an initial state that is the same on every grid (hydro.initial.kind =
"thermal_modes"): cell-by-cell noise starts each grid from another field.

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
method for hydro.cfl of a fixed-step method, while the time error dominates). For three or
more numeric values in a constant ratio r, it also prints every quantity of every run and
its observed order from the last three, p = ln(|q1 - q2| / |q2 - q3|) / ln r (Richardson;
meaningful only where the differences shrink monotonically). It writes
OUT_DIR/convergence.json (every quantity of every run) and OUT_DIR/convergence.png
(difference against wall time, and against the value); for hydro in a grid study (or with
--at-collisions) also OUT_DIR/series.png, E/E_HCS(C) and the coarse-grained density variance
of every run. `viscogas bench work-precision` is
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
           [--reference V] [--floor F] [--set KEY=VALUE ...] [--at-collisions C1,C2,...]
           [--jobs J] [--viscogas PATH] [--quiet]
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
from results_h5 import open_run  # noqa: E402

MD_REFUSED = ("convergence: module md has no tolerance to vary "
              "(for md, tools/md_ensemble.py measures the scatter over seeds)")
HYDRO_QUANTITIES = ["E_over_E_HCS", "E_over_E0", "T_h_over_T0", "density_variance",
                    "density_variance_cg", "tau", "collisions", "time"]
HYDRO_MILESTONES = ["hcs_energy_deviates_10pc", "clusters_form", "density_variance_peak",
                    "density_variance_peak_value", "clusters_dissolved"]
# hydro.n V: a grid of V x V cells.
GRID_KEY = "hydro.n"


def value_sets(key, value):
    """The --set options that give `key` the value `value`."""
    if key == GRID_KEY:
        return [f"hydro.nx={value}", f"hydro.ny={value}"]
    return [f"{key}={value}"]


def default_collisions(end):
    """100, 200, 500, 1000, ... up to `end`."""
    out, decade = [], 100.0
    while decade <= end:
        out += [c for c in (decade, 2 * decade, 5 * decade) if c <= end]
        decade *= 10
    return out


def energy_at(run_dir, collisions):
    """E/E_HCS of a hydro run at each collision count (log-linear interpolation in C)."""
    import numpy as np
    with open_run(run_dir, "hydro", "convergence") as f:
        c = f["series/collisions"][:]
        e = f["series/E_over_E_HCS"][:]
    keep = c > 0
    return {f"E_over_E_HCS at C={x:g}": float(np.interp(np.log(x), np.log(c[keep]), e[keep]))
            for x in collisions if c[keep].size and c[keep][0] <= x <= c[-1]}


def parse_vary(spec):
    key, sep, values = spec.partition("=")
    values = [v.strip() for v in values.split(",") if v.strip()]
    if not sep or not key.strip() or len(values) < 2:
        raise argparse.ArgumentTypeError(
            f"--vary {spec}: give KEY=V1,V2,... with at least two values")
    if len(set(values)) != len(values):
        raise argparse.ArgumentTypeError(f"--vary {spec}: a value is given twice")
    return key.strip(), values


def quantities(summary, milestones=False):
    """The compared results of one run, name -> value, and its work (hydro: with the
    milestones if asked)."""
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
            q[name] = summary["final"].get(name)
        for name in HYDRO_MILESTONES if milestones else []:
            q[name] = summary["milestones_collisions"].get(name)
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


def fmt(v):
    return "never" if v is None else f"{v:.5g}"


def observed_orders(runs, xs):
    """{ratio, orders: quantity -> p} from the last three runs, if their numeric values stand
    in one ratio (within 1%); p None where it is undefined (a difference of zero, or a
    quantity missing or never reached in one of them). None if there is no such triple."""
    if not xs or len(xs) < 3:
        return None
    (a, b, c), ra, rb = xs[-3:], runs[-3]["quantities"], runs[-2]["quantities"]
    if a <= 0 or b <= 0 or c <= 0 or abs(math.log(b / a) - math.log(c / b)) > 0.01 * abs(
            math.log(b / a)) or a == b:
        return None
    rc = runs[-1]["quantities"]
    orders = {}
    for name in rc:
        va, vb, vc = ra.get(name), rb.get(name), rc.get(name)
        p = None
        if None not in (va, vb, vc) and va != vb and vb != vc:
            p = math.log(abs(va - vb) / abs(vb - vc)) / abs(math.log(b / a))
        orders[name] = p
    return {"ratio": b / a, "orders": orders}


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
    ap.add_argument("--at-collisions", metavar="C1,C2,...",
                    type=lambda t: [float(v) for v in t.split(",") if v.strip()],
                    help="hydro: compare E/E_HCS at these collision counts (default 100, 200, "
                    "500, ... up to the end)")
    ap.add_argument("--viscogas", default=str(pathlib.Path(__file__).resolve().parents[1] / "build" / "viscogas"))
    ap.add_argument("--quiet", action="store_true", help="no progress from the runs")
    add_jobs_option(ap, "values")  # (their wall times then share the machine)
    args = ap.parse_args()
    key, values = args.vary
    varied = {kv.split("=", 1)[0] for kv in value_sets(key, values[0])}
    if any(kv.split("=", 1)[0].strip() in varied for kv in args.set):
        sys.exit(f"convergence: {key} is the varied key; do not --set {', '.join(sorted(varied))}"
                 " too")
    reference = args.reference if args.reference is not None else values[-1]
    if reference not in values:
        sys.exit(f"convergence: --reference {reference} is not one of the values {values}")
    # An md case has nothing to converge: refused before anything runs.
    shown = subprocess.run([args.viscogas, "show", args.case]
                           + set_options(args.set + value_sets(key, values[0])),
                           capture_output=True, text=True)
    if shown.returncode != 0:
        sys.exit(shown.stderr.strip() or f"convergence: `viscogas show {args.case}` failed")
    if tomllib.loads(shown.stdout).get("module") == "md":
        sys.exit(MD_REFUSED)
    args.out_dir.mkdir(parents=True, exist_ok=True)
    milestones = key in (GRID_KEY, "hydro.nx", "hydro.ny") or args.at_collisions is not None

    todo = [(args.set + value_sets(key, v), args.out_dir / f"{key}={v}", f"{key}={v}")
            for v in values]
    done = {}  # index in values -> the run's entry

    def measure(k, how):  # as each run completes (in that order with --jobs > 1)
        summary = json.loads((todo[k][1] / "summary.json").read_text())
        q, work = quantities(summary, milestones)
        done[k] = {"value": values[k], "how": how, "dir": str(todo[k][1]), "quantities": q,
                   "floor": args.floor if args.floor is not None else floor_of(summary),
                   **work}
        print(f"{key}={values[k]} ({how}): {work['steps']} steps, {work['wall_s']:.3g} s",
              flush=True)

    run_cases(args.viscogas, args.case, todo, args.quiet, "convergence", args.jobs, measure)
    runs = [done[k] for k in range(len(values))]
    if milestones and runs[0]["quantities"].get("collisions") is not None:  # hydro
        at = args.at_collisions or default_collisions(
            min(r["quantities"]["collisions"] for r in runs))
        for r in runs:
            r["quantities"].update(energy_at(pathlib.Path(r["dir"]), at))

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

    orders = observed_orders(runs, xs)
    if orders:
        print(f"\n  every quantity, and its observed order from the last three values"
              f" (ratio {orders['ratio']:.3g}):")
        print(f"  {'quantity':<34}" + "".join(f" {r['value']:>12}" for r in runs) + f" {'order':>7}")
        for name, p in orders["orders"].items():
            cells = "".join(f" {fmt(r['quantities'].get(name)):>12}" for r in runs)
            print(f"  {name:<34}{cells} {'' if p is None else f'{p:.2f}':>7}")

    report = {"case": args.case, "key": key, "values": values, "reference": reference,
              "set": args.set, "jobs": args.jobs, "runs": runs, "observed_orders": orders}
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
    if milestones and runs[0]["quantities"].get("collisions") is not None:
        plot_series(args.case, key, runs, args.out_dir / "series.png")
        print(args.out_dir / "series.png")


def plot_series(case, key, runs, png):
    """E/E_HCS(C) and the coarse-grained density variance of every hydro run."""
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.2))
    for r in runs:
        with open_run(pathlib.Path(r["dir"]), "hydro", "convergence") as f:
            c = f["series/collisions"][:]
            e = f["series/E_over_E_HCS"][:]
            v = f["series/density_variance_cg"][:] if "density_variance_cg" in f["series"] else None
        keep = c > 0
        a1.loglog(c[keep], e[keep], lw=1, label=f"{key}={r['value']}")
        if v is not None:
            a2.loglog(c[keep], v[keep], lw=1, label=f"{key}={r['value']}")
    a1.set_xlabel("collisions per particle C")
    a1.set_ylabel("E / E_HCS")
    a1.legend(fontsize=8)
    a2.set_xlabel("collisions per particle C")
    a2.set_ylabel("coarse-grained density variance")
    a2.legend(fontsize=8)
    fig.suptitle(f"{case}: E/E_HCS and the density variance over output.coarse_grain boxes, "
                 f"{key} varied", fontsize=10)
    fig.tight_layout()
    fig.savefig(png, dpi=130)


if __name__ == "__main__":
    main()
