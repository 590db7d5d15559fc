#!/usr/bin/python3
"""The shear viscosity an md run measures, from the decay of its initial shear wave.

usage: /usr/bin/python3 tools/md_viscosity.py RUN_DIR [RUN_DIR ...] [--json FILE]

Each RUN_DIR holds an md run started with md.initial.kind = "shear_mode" (the case
md-shear-wave, for instance over several seeds: --set seed=2 ...). The wave u_y = a sin(k x)
solves the Navier-Stokes equations without advection and decays as

    d ln a / dt = -eta(T) k^2 / (m n),   eta(T) = eta(T0) sqrt(T / T0),

T the thermal part of E (E - m a^2 / 4). So ln a is fitted against s = int sqrt(T/T0) dt,
whose slope is -eta(T0) k^2 / (m n); the fit weights each row by a^2 (the thermal noise of a
is the same in every row) and takes the rows from C = 5 (the lattice has melted) until a has
fallen by e, or to ten times its noise sqrt(2 T / (m N)). a comes from the series' w_perp of
the wave's index (output.modes must hold it): a = w_perp sqrt(2 E / m).

It prints eta / eta0 for each run, eta0 = (1/(2 sigma)) sqrt(m T0 / pi), their mean and its
standard error, and two theories of the gas at its phi (Henderson's g2):
  - dense Enskog: 1/g2 + 2 phi + (1 + 8/pi) phi^2 g2 (D. M. Gass, J. Chem. Phys. 54, 1898
    (1971)), hydro's transport model "enskog";
  - the paper's 1/g2, hydro's transport model "prl2004".
An inelastic gas cools meanwhile; the fit follows its T all the same.
"""
import argparse
import json
import math
import pathlib
import sys
import tomllib

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from compare_md_hydro import open_run, text  # noqa: E402


def measure(run_dir):
    with open_run(run_dir, "md", "md_viscosity") as f:
        case = tomllib.loads(text(f.attrs["resolved_case"]))
        initial = case.get("md", {}).get("initial", {})
        if initial.get("kind") != "shear_mode":
            sys.exit(f"md_viscosity: {run_dir} did not start from a shear wave "
                     "(md.initial.kind = \"shear_mode\"; see the case md-shear-wave)")
        l = int(initial["mode_index"])
        s = f["series"]
        modes = list(s["mode_index"][:])
        if l not in modes:
            sys.exit(f"md_viscosity: {run_dir}: output.modes = {modes} lacks the wave's index {l}")
        t, C, E = s["time"][:], s["collisions"][:], s["E"][:]
        w = s["w_perp"][:, modes.index(l)]
        n_disks = int(f.attrs["N"])
        L = float(f.attrs["box_side_sigma"])
    gas = case["gas"]
    m, sigma, T0, phi = gas["mass"], gas["sigma"], gas["T0"], gas["phi"]
    k = 2.0 * math.pi * l / (L * sigma)
    n = n_disks / (L * sigma) ** 2
    a = w * np.sqrt(2.0 * E / m)
    T = E - 0.25 * m * a * a
    root = np.sqrt(T / T0)
    s_int = np.concatenate([[0.0], np.cumsum(0.5 * (root[1:] + root[:-1]) * np.diff(t))])
    start = int(np.argmax(C >= 5.0))
    noise = np.sqrt(2.0 * T / (m * n_disks))
    keep = np.zeros(len(t), bool)
    for i in range(start, len(t)):
        if a[i] < a[start] / math.e or a[i] < 10.0 * noise[i]:
            break
        keep[i] = True
    if keep.sum() < 5:
        sys.exit(f"md_viscosity: {run_dir}: fewer than 5 rows from C = 5 before the wave fell by "
                 "e or into its noise (a larger md.initial.amplitude, or rows more often: "
                 "md.series_interval)")
    slope = np.polyfit(s_int[keep], np.log(a[keep]), 1, w=a[keep])[0]  # weights a: a^2 in chi^2
    eta = -slope * m * n / (k * k)
    eta0 = 0.5 / sigma * math.sqrt(m * T0 / math.pi)
    return {"run": str(run_dir), "seed": case.get("seed"), "mode_index": l, "k": k,
            "phi": phi, "eta_over_eta0": eta / eta0,
            "fit_C": [float(C[keep][0]), float(C[keep][-1])],
            "fit_decay": float(a[keep][0] / a[keep][-1])}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+", metavar="RUN_DIR")
    ap.add_argument("--json", help="write the results here too")
    args = ap.parse_args()
    results = [measure(r) for r in args.runs]
    phis = {r["phi"] for r in results}
    if len(phis) != 1:
        sys.exit(f"md_viscosity: the runs differ in gas.phi ({sorted(phis)}): one gas at a time")
    phi = phis.pop()
    g2 = (1.0 - 7.0 * phi / 16.0) / (1.0 - phi) ** 2  # Henderson, Mol. Phys. 30, 971 (1975)
    enskog = 1.0 / g2 + 2.0 * phi + (1.0 + 8.0 / math.pi) * phi * phi * g2
    for r in results:
        print(f"{r['run']}: eta/eta0 = {r['eta_over_eta0']:.4f} (l = {r['mode_index']}, "
              f"k = {r['k']:.4f}/sigma; fit C = {r['fit_C'][0]:g}-{r['fit_C'][1]:g}, "
              f"a fell {r['fit_decay']:.2f}x)")
    values = np.array([r["eta_over_eta0"] for r in results])
    mean = float(values.mean())
    if len(values) > 1:
        err = float(values.std(ddof=1) / math.sqrt(len(values)))
        print(f"mean of {len(values)}: eta/eta0 = {mean:.4f} +- {err:.4f} (standard error)")
    else:
        err = None
        print(f"mean of 1: eta/eta0 = {mean:.4f} (one run: no standard error; several seeds "
              "give one)")
    print(f"theory at phi = {phi:g} (g2 = {g2:.5f}): dense Enskog {enskog:.4f} "
          f"(md/Enskog = {mean / enskog:.3f}), the paper's 1/g2 {1 / g2:.4f} "
          f"(md/paper = {mean * g2:.3f})")
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps(
            {"runs": results, "mean": mean, "standard_error": err, "phi": phi, "g2": g2,
             "enskog": enskog, "prl2004": 1.0 / g2}, indent=2) + "\n")
        print(f"wrote {args.json}")


if __name__ == "__main__":
    main()
