#!/usr/bin/python3
"""The md's shear viscosity or heat conductivity, from the decay of its initial wave.

usage: /usr/bin/python3 tools/md_transport.py RUN_DIR [RUN_DIR ...] [--json FILE]

The RUN_DIRs hold md runs of one gas and one kind of start (several seeds, say):
  - md.initial.kind = "shear_mode" (the case md-shear-wave): the wave u_y = a sin(k x) solves
    the Navier-Stokes equations without advection and decays as
        d ln a / dt = -eta(T) k^2 / (m n);
    a = w_perp sqrt(2 E / m) from the series, T = E - m a^2 / 4 (the wave's heat raises it).
  - md.initial.kind = "heat_mode" (md-sound-wave with --set md.initial.kind=heat_mode): a
    temperature wave at uniform pressure, the heat mode of the elastic gas, decays as
        d ln a / dt = -kappa(T) k^2 / (n c_p),
    a = |rho_k| from the series, c_p = 1 + Z^2 / (Z + phi Z') per disk (Z = 1 + 2 phi g2:
    physics::Gas::heat_capacity_p).
eta and kappa grow as sqrt(T), so ln a is fitted against s = int sqrt(T/T0) dt, whose slope
is -eta(T0) k^2/(m n) or -kappa(T0) k^2/(n c_p). The fit weights each row by a^2 (the
thermal noise of a is the same in every row) and takes the rows from C = 5 (the lattice has
melted) until a has fallen by e, or to four times its noise sqrt(2 T / (m N)). output.modes
must hold the wave's index.

It prints eta / eta0 (or kappa / kappa0) for each run, eta0 = (1/(2 sigma)) sqrt(m T0 / pi),
kappa0 = (2/sigma) sqrt(T0/(pi m)), their mean and its standard error, and two theories at
the gas's phi (Henderson's g2):
  - dense Enskog (D. M. Gass, J. Chem. Phys. 54, 1898 (1971)), hydro's transport model
    "enskog": eta/eta0 = 1/g2 + 2 phi + (1 + 8/pi) phi^2 g2,
    kappa/kappa0 = 1/g2 + 3 phi + (9/4 + 4/pi) phi^2 g2;
  - the paper's 1/g2 for both, hydro's "prl2004".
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

KINDS = {"shear_mode": "eta", "heat_mode": "kappa"}


def henderson_g2(phi):
    return (1.0 - 7.0 * phi / 16.0) / (1.0 - phi) ** 2  # Henderson, Mol. Phys. 30, 971 (1975)


def heat_capacity_p(phi):
    """c_p per disk of the elastic gas (physics::Gas::heat_capacity_p)."""
    g2 = henderson_g2(phi)
    dg2 = (2.0 * (1.0 - 7.0 * phi / 16.0) - 7.0 / 16.0 * (1.0 - phi)) / (1.0 - phi) ** 3
    z, phi_dz = 1.0 + 2.0 * phi * g2, phi * (2.0 * g2 + 2.0 * phi * dg2)
    return 1.0 + z * z / (z + phi_dz)


def measure(run_dir):
    with open_run(run_dir, "md", "md_transport") as f:
        case = tomllib.loads(text(f.attrs["resolved_case"]))
        initial = case.get("md", {}).get("initial", {})
        kind = initial.get("kind", "lattice")
        if kind not in KINDS:
            sys.exit(f"md_transport: {run_dir} did not start from a shear or heat wave "
                     "(md.initial.kind = \"shear_mode\" or \"heat_mode\"; see the cases "
                     "md-shear-wave and md-sound-wave)")
        l = int(initial["mode_index"])
        s = f["series"]
        modes = list(s["mode_index"][:])
        if l not in modes:
            sys.exit(f"md_transport: {run_dir}: output.modes = {modes} lacks the wave's index {l}")
        t, C, E = s["time"][:], s["collisions"][:], s["E"][:]
        w = s["w_perp" if kind == "shear_mode" else "rho_k"][:, modes.index(l)]
        n_disks = int(f.attrs["N"])
        L = float(f.attrs["box_side_sigma"])
    gas = case["gas"]
    m, sigma, T0, phi = gas["mass"], gas["sigma"], gas["T0"], gas["phi"]
    k = 2.0 * math.pi * l / (L * sigma)
    n = n_disks / (L * sigma) ** 2
    if kind == "shear_mode":
        a = w * np.sqrt(2.0 * E / m)
        T = E - 0.25 * m * a * a
    else:
        a, T = w, E
    root = np.sqrt(T / T0)
    s_int = np.concatenate([[0.0], np.cumsum(0.5 * (root[1:] + root[:-1]) * np.diff(t))])
    start = int(np.argmax(C >= 5.0))
    noise = np.sqrt(2.0 * T / (m * n_disks)) if kind == "shear_mode" else math.sqrt(2.0 / n_disks)
    keep = np.zeros(len(t), bool)
    for i in range(start, len(t)):
        if a[i] < a[start] / math.e or a[i] < 4.0 * np.broadcast_to(noise, t.shape)[i]:
            break
        keep[i] = True
    if keep.sum() < 5:
        sys.exit(f"md_transport: {run_dir}: fewer than 5 rows from C = 5 before the wave fell by "
                 "e or into its noise (a larger md.initial.amplitude, or rows more often: "
                 "md.series_interval)")
    slope = np.polyfit(s_int[keep], np.log(a[keep]), 1, w=a[keep])[0]  # weights a: a^2 in chi^2
    if kind == "shear_mode":
        value = -slope * m * n / (k * k) / (0.5 / sigma * math.sqrt(m * T0 / math.pi))
    else:
        value = -slope * n * heat_capacity_p(phi) / (k * k) / (2.0 / sigma * math.sqrt(T0 / (math.pi * m)))
    return {"run": str(run_dir), "seed": case.get("seed"), "kind": kind, "mode_index": l,
            "k": k, "phi": phi, "ratio": value,
            "fit_C": [float(C[keep][0]), float(C[keep][-1])],
            "fit_decay": float(a[keep][0] / a[keep][-1])}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+", metavar="RUN_DIR")
    ap.add_argument("--json", help="write the results here too")
    args = ap.parse_args()
    results = [measure(r) for r in args.runs]
    for what in ("phi", "kind"):
        values = {r[what] for r in results}
        if len(values) != 1:
            sys.exit(f"md_transport: the runs differ in {what} ({sorted(values)}): one gas and "
                     "one kind of wave at a time")
    phi, kind = results[0]["phi"], results[0]["kind"]
    coef = KINDS[kind]
    g2 = henderson_g2(phi)
    if coef == "eta":
        enskog = 1.0 / g2 + 2.0 * phi + (1.0 + 8.0 / math.pi) * phi * phi * g2
    else:
        enskog = 1.0 / g2 + 3.0 * phi + (2.25 + 4.0 / math.pi) * phi * phi * g2
    for r in results:
        print(f"{r['run']}: {coef}/{coef}0 = {r['ratio']:.4f} (l = {r['mode_index']}, "
              f"k = {r['k']:.4f}/sigma; fit C = {r['fit_C'][0]:g}-{r['fit_C'][1]:g}, "
              f"a fell {r['fit_decay']:.2f}x)")
    values = np.array([r["ratio"] for r in results])
    mean = float(values.mean())
    if len(values) > 1:
        err = float(values.std(ddof=1) / math.sqrt(len(values)))
        print(f"mean of {len(values)}: {coef}/{coef}0 = {mean:.4f} +- {err:.4f} (standard error)")
    else:
        err = None
        print(f"mean of 1: {coef}/{coef}0 = {mean:.4f} (one run: no standard error; several "
              "seeds give one)")
    print(f"theory at phi = {phi:g} (g2 = {g2:.5f}): dense Enskog {enskog:.4f} "
          f"(md/Enskog = {mean / enskog:.3f}), the paper's 1/g2 {1 / g2:.4f} "
          f"(md/paper = {mean * g2:.3f})")
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps(
            {"coefficient": coef, "runs": results, "mean": mean, "standard_error": err,
             "phi": phi, "g2": g2, "enskog": enskog, "prl2004": 1.0 / g2}, indent=2) + "\n")
        print(f"wrote {args.json}")


if __name__ == "__main__":
    main()
