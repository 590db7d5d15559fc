#!/usr/bin/python3
"""Compares hydro run directories with a reference run: the fields of every snapshot, every
time-series column and summary.json. Exit 1 (with what differs) unless they agree.

  compare_runs.py REF RUN... [--tolerance REL] [--fields-tolerance REL] [--fields-only]

The snapshot fields must agree to --fields-tolerance of their largest value (default 0: bit
for bit); the time series and summary.json to --tolerance relative (default 1e-12: their
sums over cells are taken in an order that depends on the number of ranks). Quantities that
are zero up to round-off are compared absolutely: the momentum to 1e-12 of the mass (the
same units), the relative mass drift to 1e-12. Not compared: wall times, the "parallel"
block, the command line, the case source, the version, and the "resumed" block.
--fields-only compares the snapshots alone (an extended run against an uninterrupted one:
the extended run's series keeps the row where its first part ended).
"""
import json
import math
import sys

import h5py
import numpy as np

SKIP = {"wall_time_s", "parallel", "command_line", "case_source", "viscogas_version", "resumed"}


def differ(a, b, tol):
    if isinstance(a, float) or isinstance(b, float):
        if a is None or b is None:
            return a is not b
        if math.isnan(a) and math.isnan(b):
            return False
        return abs(a - b) > tol * max(abs(a), abs(b))
    return a != b


def walk(a, b, path, tol, mass, out):
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            if k in SKIP:
                continue
            if k not in a or k not in b:
                out.append(f"{path}{k}: only in one")
                continue
            walk(a[k], b[k], f"{path}{k}.", tol, mass, out)
    elif isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        for q, (x, y) in enumerate(zip(a, b)):
            walk(x, y, f"{path}[{q}].", tol, mass, out)
    elif ("momentum" in path or "drift" in path) and isinstance(a, (int, float)) \
            and isinstance(b, (int, float)):
        scale = mass if "momentum" in path else 1.0
        if abs(a - b) > 1e-12 * scale:
            out.append(f"{path[:-1]}: {a!r} vs {b!r} (more than 1e-12 of {scale:.6g})")
    elif differ(a, b, tol):
        out.append(f"{path[:-1]}: {a!r} vs {b!r}")


def compare(ref, run, tol, fields_tol, fields_only):
    out = []
    sa = json.load(open(f"{ref}/summary.json"))
    sb = json.load(open(f"{run}/summary.json"))
    mass = sa["final"]["mass"]
    if not fields_only:
        walk(sa, sb, "summary.", tol, mass, out)
    with h5py.File(f"{ref}/results.h5") as fa, h5py.File(f"{run}/results.h5") as fb:
        for name in [] if fields_only else fa["series"]:
            x, y = fa["series"][name][()], fb["series"][name][()]
            if x.shape != y.shape:
                out.append(f"series/{name}: shapes {x.shape} vs {y.shape}")
                continue
            if name.startswith("momentum"):
                d = np.max(np.abs(x - y)) if x.size else 0.0
                if d > 1e-12 * mass:
                    out.append(f"series/{name}: differs by {d:.3g} (mass {mass:.6g})")
                continue
            scale = np.maximum(np.abs(x), np.abs(y))
            bad = np.abs(x - y) > tol * scale
            if np.any(bad):
                out.append(f"series/{name}: {np.count_nonzero(bad)} values differ, the largest "
                           f"relative difference {np.max(np.abs(x - y)[bad] / scale[bad]):.3g}")
        if set(fa["snapshots"]) != set(fb["snapshots"]):
            out.append("snapshots: not the same list")
        for s in fa["snapshots"]:
            for f in fa["snapshots"][s]:
                x, y = fa["snapshots"][s][f][()], fb["snapshots"][s][f][()]
                d = np.max(np.abs(x - y) / np.maximum(np.max(np.abs(x)), 1e-300))
                if x.shape != y.shape or d > fields_tol:
                    out.append(f"snapshots/{s}/{f}: differs by {d:.3g} of its largest value")
    return out


def main():
    args = sys.argv[1:]
    tol, fields_tol = 1e-12, 0.0
    fields_only = "--fields-only" in args
    if fields_only:
        args.remove("--fields-only")
    for flag in ("--tolerance", "--fields-tolerance"):
        if flag in args:
            q = args.index(flag)
            if flag == "--tolerance":
                tol = float(args[q + 1])
            else:
                fields_tol = float(args[q + 1])
            del args[q:q + 2]
    if len(args) < 2:
        sys.exit(__doc__)
    ref, runs = args[0], args[1:]
    failed = False
    for run in runs:
        out = compare(ref, run, tol, fields_tol, fields_only)
        print(f"{run} vs {ref}: " + ("the same" if not out else f"{len(out)} differences"))
        for line in out[:20]:
            print("  " + line)
        failed = failed or bool(out)
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
