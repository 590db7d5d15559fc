#!/usr/bin/python3
"""The md's heat conductivity from its energy's Helfand moment (Green-Kubo), with the 2D tail.

usage: /usr/bin/python3 tools/md_green_kubo.py RUN_DIR [RUN_DIR ...] [--skip C] [--blocks B]
           [--max-lag TAU] [--reference TAU] [--json FILE]

The RUN_DIRs hold md runs of one elastic gas with output.heat_moment_interval > 0 (several
seeds, say). Each results.h5 has /heat_moment/G, the energy's Helfand moment
    G(t) = int_0^t J_E dt',   J_E = sum_i v_i e_i + sum over collisions (r_i - r_j) De_i
(md::HeatMoment, engine.hpp), sampled every `interval`. With the total momentum zero, J_E is
the heat current, and Helfand's form of the Green-Kubo relation (E. Helfand, Phys. Rev. 119,
1 (1960)) gives, per Cartesian component in 2D (box area A, k_B = 1),
    kappa_H(tau) = <[G_x(t + tau) - G_x(t)]^2> / (2 A T^2 tau)
                 = int_0^tau (1 - s/tau) C(s) ds,   C(s) = <J_x(s) J_x(0)> / (A T^2),
and the running Green-Kubo integral kappa(tau) = int_0^tau C(s) ds from the slope of the
mean square displacement between successive lags. Both tend to kappa as tau -> infinity,
if C is integrable; in 2D it is not: C falls as 1/t (the long-time tail; Alder & Wainwright,
Phys. Rev. A 1, 18 (1970)) until the box cuts the tail off.

Mode coupling (Ernst, Hauge & van Leeuwen, Phys. Rev. A 4, 2055 (1971); docs/md.md, "Why the
md is above Enskog", derives it) gives the tail in the periodic box of the runs, summed over
its wavevectors q = (2 pi / L) (i, j) != 0. The heat current's part of second order in the
fluctuations is (n T ds + dp) u: the heat mode carried by a shear mode, and a sound mode's
pressure carried by its own velocity (the sound field's energy flux, which does not oscillate:
a sound mode's pressure and velocity keep their phase). So
    C_tail(s) = (T c_p / (2 m A)) sum_q exp(-(D_T + nu) q^2 s)     (heat and shear modes)
              + (c^2 / (2 A)) sum_q exp(-2 Gamma q^2 s)            (two sounds)
(the angular factors 1/2 are exact per q in 2D, averaged over the two components; the heat mode
with a sound, and a shear mode with a sound, oscillate and are left out), continuum limit
[T c_p / (8 pi m (D_T + nu)) + c^2 / (16 pi Gamma)] / s. The second line is not to be left
out as oscillating: at phi = 0.2 it is 2.2 times the first. The tail
diverges at large q (times shorter than a mean free time, where the hydrodynamic modes mean
nothing), so the script compares differences: the rise of the md's running integral beyond
tau_ref (--reference, in mean free times) against mode coupling's, and fits the factor alpha
by which the md's exceeds it (alpha = 1: mode coupling). nu, D_T, c_p, the sound speed c and
damping Gamma are those of Enskog's theory with the converged Sonine factor
(md_transport.theory, sound_speed); the mean free time is 1/omega, omega = 2 n sigma g2
sqrt(pi T/m) (Henderson's g2).

Errors: each run is cut into --blocks pieces (default 8) of equal length after the first
--skip collisions per particle (default 50: the lattice start melts); the pieces' estimates
give the mean and its standard error (lags up to a fifth of a piece). kappa0 =
(2/sigma) sqrt(T/(pi m)).
"""
import argparse
import json
import math
import pathlib
import sys
import tomllib

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from results_h5 import open_run, text  # noqa: E402
from md_transport import henderson_g2, heat_capacity_p, sound_speed, theory  # noqa: E402


def read_run(run_dir, skip):
    """G after C = skip, its sample interval, and the gas (one run)."""
    with open_run(run_dir, "md", "md_green_kubo") as f:
        case = tomllib.loads(text(f.attrs["resolved_case"]))
        if "heat_moment" not in f:
            sys.exit(f"md_green_kubo: {run_dir} has no /heat_moment (output.heat_moment_interval "
                     "= 0 in its case)")
        h = f["heat_moment"]
        G = h["G"][:]
        dt, t0, area = (float(h.attrs[k]) for k in ("interval", "t0", "area"))
        s = f["series"]
        t, C, E = s["time"][:], s["collisions"][:], s["E"][:]
        n_disks = int(f.attrs["N"])
    gas = case["gas"]
    t_skip = float(np.interp(skip, C, t))
    first = int(math.ceil((t_skip - t0) / dt))
    if len(G) - first < 100:
        sys.exit(f"md_green_kubo: {run_dir}: fewer than 100 samples of G after C = {skip}")
    return {"run": str(run_dir), "G": G[first:], "dt": dt, "area": area, "T": float(E.mean()),
            "N": n_disks, "phi": gas["phi"], "sigma": gas["sigma"], "m": gas["mass"],
            "time": float(t[-1] - t_skip)}


def lags_for(max_samples, max_lag):
    """Log-spaced integer lags (in samples), from 1 to max_lag."""
    top = max(2, min(max_lag, max_samples))
    return np.unique(np.round(np.geomspace(1, top, 40)).astype(int))


def block_msd(G, lags):
    """Mean over origins and the two components of [G(t + lag) - G(t)]^2, per lag."""
    return np.array([np.mean((G[l:] - G[:-l]) ** 2) for l in lags])


def tail_running(tau, L, terms, n_max=256):
    """Mode coupling's running integral int_0^tau C_tail(s) ds in the periodic box, up to a
    constant: -sum over terms (a, prefactor) of prefactor sum_q exp(-b tau) / b, b = a q^2
    (the tau-independent sum of 1/b diverges at large q, so only differences in tau mean
    anything)."""
    i = np.arange(-n_max, n_max + 1)
    q2 = ((2.0 * math.pi / L) ** 2 * (i[:, None] ** 2 + i[None, :] ** 2)).ravel()
    q2 = q2[q2 > 0]
    return sum(np.array([-prefactor * np.sum(np.exp(-a * q2 * t) / (a * q2)) for t in tau])
               for a, prefactor in terms)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+", metavar="RUN_DIR")
    ap.add_argument("--skip", type=float, default=50.0,
                    help="collisions per particle left out at the start (default 50)")
    ap.add_argument("--blocks", type=int, default=8, help="pieces per run (default 8)")
    ap.add_argument("--max-lag", type=float, default=None,
                    help="largest lag (physical time; default a fifth of a piece)")
    ap.add_argument("--reference", type=float, default=10.0,
                    help="tau_ref in mean free times (default 10)")
    ap.add_argument("--json", help="write the results here too")
    args = ap.parse_args()
    runs = [read_run(r, args.skip) for r in args.runs]
    for what in ("phi", "N", "dt", "sigma", "m"):
        if len({r[what] for r in runs}) != 1:
            sys.exit(f"md_green_kubo: the runs differ in {what}: one gas, box and sample interval "
                     "at a time")
    r0 = runs[0]
    phi, sigma, m, dt, area = r0["phi"], r0["sigma"], r0["m"], r0["dt"], r0["area"]
    T = float(np.mean([r["T"] for r in runs]))
    L, n = math.sqrt(area), r0["N"] / area
    g2 = henderson_g2(phi)
    omega = 2.0 * n * sigma * g2 * math.sqrt(math.pi * T / m)  # Enskog collision frequency
    t_mf = 1.0 / omega
    kappa0 = 2.0 / sigma * math.sqrt(T / (math.pi * m))

    piece = min(len(r["G"]) for r in runs) // args.blocks
    max_lag = piece // 5 if args.max_lag is None else int(args.max_lag / dt)
    if max_lag < 2 or max_lag > piece // 2:
        sys.exit(f"md_green_kubo: pieces of {piece * dt:.4g} time units are too short for lags "
                 f"up to {max_lag * dt:.4g} (fewer --blocks or a longer run)")
    lags = lags_for(piece, max_lag)
    tau = lags * dt
    # Each piece: kappa_H(tau) / kappa0 and the running integral between successive lags.
    kh = []
    for r in runs:
        for b in range(args.blocks):
            msd = block_msd(r["G"][b * piece:(b + 1) * piece + 1], lags)
            kh.append(msd / (2.0 * area * r["T"] ** 2 * tau) / kappa0)
    kh = np.array(kh)
    msd_over = kh * tau  # = msd / (2 A T^2 kappa0)
    running = np.diff(msd_over, axis=1) / np.diff(tau)
    tau_mid = np.sqrt(tau[1:] * tau[:-1])
    pieces = len(kh)
    se = lambda v: v.std(axis=0, ddof=1) / math.sqrt(pieces)  # noqa: E731

    # Mode coupling in this box, with Enskog's Sonine-converged coefficients (units m = sigma
    # = T = 1 in theory(): scaled to the gas here).
    th = theory(phi)
    cp = heat_capacity_p(phi)
    rate = math.sqrt(T / m) * sigma  # a diffusivity of theory() (sigma = m = T = 1) here
    a = (th["nu"] + th["thermal_diffusivity"]) * rate  # nu + D_T
    gamma = th["sound_damping"] * rate
    c2 = sound_speed(phi) ** 2 * T / m
    heat_shear = (a, T * cp / (2.0 * m * area) / kappa0)
    sound = (2.0 * gamma, c2 / (2.0 * area) / kappa0)
    mc = tail_running(tau_mid, L, [heat_shear, sound])
    i_ref = int(np.argmin(np.abs(tau_mid - args.reference * t_mf)))
    d_md = running - running[:, [i_ref]]
    d_mc = mc - mc[i_ref]
    use = tau_mid > tau_mid[i_ref]
    # alpha, per piece: weighted least squares of d_md = alpha d_mc over the windows beyond
    # tau_ref, weights 1/variance of d_md (from the pieces' scatter).
    w = np.zeros_like(d_mc)
    if use.any():
        w[use] = 1.0 / np.maximum(d_md[:, use].var(axis=0, ddof=1), 1e-300)
        alpha = (d_md * (w * d_mc)).sum(axis=1) / (w * d_mc * d_mc).sum()
    else:
        alpha = np.full(pieces, np.nan)

    c_hs = T * cp / (8.0 * math.pi * m * a) / kappa0
    c_ss = c2 / (16.0 * math.pi * gamma) / kappa0
    c_inf = c_hs + c_ss
    print(f"{len(runs)} runs, N = {r0['N']}, phi = {phi:g}, L = {L:.4g} sigma, T = {T:.6g}; "
          f"{pieces} pieces of {piece * dt:.4g} time units ({piece * dt / t_mf:.4g} mean free "
          f"times t_mf = {t_mf:.4g}); G every {dt:g}")
    print(f"theory (kappa / kappa0): dense Enskog {th['kappa']:.4f}, with the converged Sonine "
          f"factor {th['kappa_sonine']:.4f}; mode coupling's tail in an infinite box "
          f"C(s) = {c_inf:.4f} kappa0 / s (heat and shear modes {c_hs:.4f}, two sounds {c_ss:.4f}): "
          f"the running integral +{c_inf:.4f} per factor e in tau")
    print("  tau/t_mf  kappa_H/kappa0      | window tau/t_mf  running/kappa0     rise from tau_ref: "
          "md, mode coupling (this box)")
    for q in range(len(tau)):
        line = f"{tau[q] / t_mf:9.2f}  {kh[:, q].mean():.4f} +- {se(kh[:, q]):.4f}"
        if q < len(tau_mid):
            mark = "  <- tau_ref" if q == i_ref else ""
            line += (f"  | {tau[q] / t_mf:7.2f}-{tau[q + 1] / t_mf:<8.2f} "
                     f"{running[:, q].mean():.4f} +- {se(running[:, q]):.4f}   "
                     f"{d_md[:, q].mean():+.4f} +- {se(d_md[:, q]):.4f}, {d_mc[q]:+.4f}{mark}")
        print(line)
    a_mean, a_se = float(np.mean(alpha)), float(np.std(alpha, ddof=1) / math.sqrt(pieces))
    print(f"the md's tail over mode coupling's, from the running integral's rise beyond "
          f"tau_ref = {tau_mid[i_ref] / t_mf:.3g} t_mf: alpha = {a_mean:.3f} +- {a_se:.3f} "
          "(1: mode coupling)")
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps(
            {"runs": [r["run"] for r in runs], "N": r0["N"], "phi": phi, "box_side": L, "T": T,
             "mean_free_time": t_mf, "pieces": pieces, "piece_time": piece * dt,
             "tau": tau.tolist(), "kappa_H": kh.mean(axis=0).tolist(),
             "kappa_H_error": se(kh).tolist(), "window": [tau[:-1].tolist(), tau[1:].tolist()],
             "running": running.mean(axis=0).tolist(), "running_error": se(running).tolist(),
             "rise_from_ref": d_md.mean(axis=0).tolist(), "rise_error": se(d_md).tolist(),
             "mode_coupling_rise": d_mc.tolist(), "tau_ref": float(tau_mid[i_ref]),
             "alpha": a_mean, "alpha_error": a_se,
             "mode_coupling_tail": {"heat_shear": c_hs, "sound": c_ss}, "enskog": th["kappa"],
             "enskog_sonine": th["kappa_sonine"]}, indent=2) + "\n")
        print(f"wrote {args.json}")


if __name__ == "__main__":
    main()
