#!/usr/bin/python3
"""An md case run over several seeds, and how much its results scatter between them.

One realization of the vortex phase is not a measurement (docs/md.md: two runs from the
same seed that differed only in round-off agreed to 1% up to C = 200 and then went their own
ways, E/E_HCS peaking at 2.4e7 in one and 1.7e10 in the other). This runs CASE once per
seed into OUT_DIR/seed-K (with `--set seed=K` and the other --set options), and prints and
writes to OUT_DIR/ensemble.json, per seed and over the seeds (mean, standard deviation,
min, max; for quantities spanning decades the mean and deviation of log10):

  C_hcs_end           the first collision count at which E deviates from the cooling law by
                      more than 10% (for viscoelastic disks the second-order law, as in
                      tools/plot_md.py; else the Haff law of the run's model)
  peak_E_over_E_HCS   the largest E / E_HCS, E_HCS the paper's HCS law at the same collision
                      count (results.h5's E_HCS_at_collisions), and C_peak where it is
  final_E_over_E0     E/E0 at the end
  flow_share_max      the largest flow energy / E (needs output.fields_grid), C_flow_max,
  flow_share_final    and its value at the end

and draws OUT_DIR/ensemble.png (E/E_HCS and flow share against C, one line per seed).
A seed whose directory holds a completed run is not run again; one holding a checkpoint
of an interrupted run is resumed (Ctrl-C stops the running seeds with their checkpoints, so
running the same command again continues where it stopped).

--jobs J runs up to J seeds at once, one core each; their progress lines on stderr then
carry the seed ("[seed 3] md ..."). Each run is the same bit for bit whatever J is (each
is one process with its own seed); only the order of the "seed K" lines follows the order
in which the seeds complete. (Runs side by side share the memory and the last-level cache;
at N = 1e5, where the engine mostly waits for memory, each may run slower than alone.)

usage: /usr/bin/python3 tools/md_ensemble.py CASE OUT_DIR [--seeds 1-8 | --seeds 1,4,7]
           [--set KEY=VALUE ...] [--jobs J] [--viscogas PATH] [--quiet]
"""
import argparse
import json
import math
import pathlib
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from case_runs import add_jobs_option, run_cases  # noqa: E402
from plot_md import second_order, text  # noqa: E402

HCS_TOLERANCE = 0.1  # the end of the HCS: E off the cooling law by more than this


def parse_seeds(spec):
    seeds = []
    for part in spec.split(","):
        if "-" in part:
            lo, hi = (int(v) for v in part.split("-", 1))
            if hi < lo:
                raise argparse.ArgumentTypeError(f"seed range {part}: end before start")
            seeds.extend(range(lo, hi + 1))
        else:
            seeds.append(int(part))
    if not seeds or min(seeds) < 0 or len(set(seeds)) != len(seeds):
        raise argparse.ArgumentTypeError(f"--seeds {spec}: give distinct seeds >= 0")
    return seeds


def measure(run_dir):
    with h5py.File(run_dir / "results.h5", "r") as f:
        s = f["series"]
        C, E, law = s["collisions"][:], s["E"][:], s["E_HCS_at_collisions"][:]
        flow = s["flow_energy"][:] if "flow_energy" in s else None
        model = text(f.attrs["collision_model"])
        delta = float(f.attrs["delta"])
    if model == "viscoelastic":
        reference = E[0] * second_order(C, delta)
    else:
        reference = law
    off = np.nonzero(np.abs(E / reference - 1) > HCS_TOLERANCE)[0]
    ratio = E / law
    k = int(np.argmax(ratio))
    m = {
        "C_end": float(C[-1]),
        "C_hcs_end": float(C[off[0]]) if off.size else None,
        "peak_E_over_E_HCS": float(ratio[k]),
        "C_peak": float(C[k]),
        "final_E_over_E0": float(E[-1] / E[0]),
    }
    if flow is not None:
        share = flow / E
        j = int(np.argmax(share))
        m.update(flow_share_max=float(share[j]), C_flow_max=float(C[j]),
                 flow_share_final=float(share[-1]))
    return m, (C, ratio, None if flow is None else flow / E)


# Quantities whose spread between seeds is over decades: summarised in log10.
LOG_QUANTITIES = {"peak_E_over_E_HCS", "final_E_over_E0"}


def statistics(per_seed):
    out = {}
    for key in per_seed[0]:
        values = [m[key] for m in per_seed if m.get(key) is not None]
        if not values:
            continue
        logs = key in LOG_QUANTITIES
        v = np.log10(values) if logs else np.array(values)
        row = {"n": len(values), "min": float(min(values)), "max": float(max(values))}
        mean = float(np.mean(v))
        std = float(np.std(v, ddof=1)) if len(v) > 1 else math.nan
        if logs:
            row.update(mean_log10=mean, std_log10=std)
        else:
            row.update(mean=mean, std=std)
        out[key] = row
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 usage=__doc__.split("usage: ")[1])
    ap.add_argument("case")
    ap.add_argument("out_dir", type=pathlib.Path)
    ap.add_argument("--seeds", type=parse_seeds, default=parse_seeds("1-4"))
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--viscogas", default=str(pathlib.Path(__file__).resolve().parents[1] / "build" / "viscogas"))
    ap.add_argument("--quiet", action="store_true", help="no progress from the runs")
    add_jobs_option(ap, "seeds")
    args = ap.parse_args()
    if any(kv.split("=", 1)[0].strip() == "seed" for kv in args.set):
        sys.exit("md_ensemble: the seeds come from --seeds, not --set seed=")
    args.out_dir.mkdir(parents=True, exist_ok=True)

    runs = [(args.set + [f"seed={seed}"], args.out_dir / f"seed-{seed}", f"seed {seed}")
            for seed in args.seeds]
    measured = {}  # index in args.seeds -> (measurements, curve)

    def report_seed(k, how):  # as each seed completes (in that order with --jobs > 1)
        m, curve = measured[k] = measure(runs[k][1])
        end = "not reached" if m["C_hcs_end"] is None else f"{m['C_hcs_end']:.0f}"
        print(f"seed {args.seeds[k]} ({how}): end of HCS at C = {end}, "
              f"peak E/E_HCS = {m['peak_E_over_E_HCS']:.3g} at C = {m['C_peak']:.0f}, "
              f"E/E0 = {m['final_E_over_E0']:.3g}"
              + (f", flow share max {m['flow_share_max']:.2f}" if "flow_share_max" in m else ""),
              flush=True)

    run_cases(args.viscogas, args.case, runs, args.quiet, "md_ensemble", args.jobs, report_seed)
    per_seed = [measured[k][0] for k in range(len(runs))]
    curves = [(seed, measured[k][1]) for k, seed in enumerate(args.seeds)]

    stats = statistics(per_seed)
    report = {"case": args.case, "set": args.set, "seeds": args.seeds,
              "hcs_tolerance": HCS_TOLERANCE,
              "per_seed": dict(zip((str(s) for s in args.seeds), per_seed)),
              "statistics": stats}
    (args.out_dir / "ensemble.json").write_text(json.dumps(report, indent=2) + "\n")

    print(f"\n{len(args.seeds)} seeds of {args.case}:")
    for key, row in stats.items():
        if "mean_log10" in row:
            print(f"  {key:20s} log10: {row['mean_log10']:.3g} +- {row['std_log10']:.2g}"
                  f"   (range {row['min']:.3g} .. {row['max']:.3g})")
        else:
            print(f"  {key:20s} {row['mean']:.4g} +- {row['std']:.2g}"
                  f"   (range {row['min']:.4g} .. {row['max']:.4g})")

    has_flow = all(c[2] is not None for _, c in curves)
    fig, axes = plt.subplots(1, 2 if has_flow else 1, figsize=(11 if has_flow else 6, 4.2),
                             squeeze=False)
    for seed, (C, ratio, share) in curves:
        mask = C > 0
        axes[0][0].loglog(C[mask], ratio[mask], lw=0.8, label=f"seed {seed}")
        if has_flow:
            axes[0][1].semilogx(C[mask], share[mask], lw=0.8, label=f"seed {seed}")
    axes[0][0].set_xlabel("collisions per particle")
    axes[0][0].set_ylabel(r"$E/E_{HCS}$")
    axes[0][0].legend(fontsize=7)
    if has_flow:
        axes[0][1].set_xlabel("collisions per particle")
        axes[0][1].set_ylabel("flow energy / E")
    fig.suptitle(f"{args.case}: {len(args.seeds)} seeds", fontsize=10)
    fig.tight_layout()
    fig.savefig(args.out_dir / "ensemble.png", dpi=130)
    print(args.out_dir / "ensemble.json")
    print(args.out_dir / "ensemble.png")


if __name__ == "__main__":
    main()
