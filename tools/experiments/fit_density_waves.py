#!/usr/bin/python3
"""kappa from the heat part of density waves written by md_density_waves (a research aid).

usage: /usr/bin/python3 tools/experiments/fit_density_waves.py equilibrium FILE [FILE ...]
           [--from T] [--to T]
       /usr/bin/python3 tools/experiments/fit_density_waves.py heat_density FILE [FILE ...]
           [--from T] [--to T]
       /usr/bin/python3 tools/experiments/fit_density_waves.py temperature_wave FILE [FILE ...]
           [--from T]
       /usr/bin/python3 tools/experiments/fit_density_waves.py self_diffusion FILE [FILE ...]
           [--from TAU_MF]

equilibrium and temperature_wave fit
    a(t) = h exp(-lambda t) + exp(-g t) (s cos(w t) + b sin(w t))
(the heat mode and a damped sound wave, all six free) and give kappa = lambda n c_p / k^2 in
units of kappa0 = (2/sigma) sqrt(T/(pi m)) (sigma = m = T = 1; c_p: md_transport.heat_capacity_p):
  - equilibrium: a = F(k, t) / F(k, 0), the density's intermediate scattering function of
    each file (mean over origins, the x and y directions), per l = 1, 2 (heat_density files
    hold the same rho_k and may be given too); the heat part's weight should be 1 - 1/gamma =
    1 - 1/c_p. One value per file, then their mean and its standard error (weighted by run
    length when the runs differ in length: a run's variance goes as 1 / its length).
  - temperature_wave: a = the files' mean of 2/N Re rho_k (a temperature wave at uniform
    density starts the heat mode and sound of nearly equal amplitude); the error from a
    jackknife over 8 groups of files.
heat_density (md_density_waves heat_density) fits, per file, F(k, t) as `equilibrium` and the
heat density's correlation, which has no sound (see heat_density below).
self_diffusion (md_density_waves self_diffusion) prints the Helfand self-diffusion
coefficient D_H(tau) = <|r(t + tau) - r(t)|^2> / (4 tau) against tau in mean free times
(t_mf = 1/omega, Enskog's collision frequency), with the standard error over the files' 8
pieces each, and mode coupling's 2D tail for it in the same box. The tagged disk is carried
by the shear modes (Ernst, Hauge & van Leeuwen, Phys. Rev. Lett. 25, 1254 (1970)), so the
velocity autocorrelation's tail is
    C_x(s) = (T/m) (1/(2N)) sum_q exp(-(D + nu) q^2 s)     (q != 0 the box's wavevectors),
continuum limit (T/m) / (8 pi n (D + nu) s), and D_H(tau) = (1/tau) int_0^tau (tau - s) C_x(s) ds
gains (T/m)(1/(2N)) sum_q [(1 - exp(-b tau))/(b^2 tau)] (b = (D + nu) q^2) less at tau than at
infinity. nu is Enskog's Sonine-converged eta/(m n) (md_transport.theory), D the md's D_H at
the largest lag. It prints alpha, the md's rise of D_H from TAU_MF (default 20 t_mf) over mode
coupling's (1 if the tail is mode coupling's), at each lag, with its error from the pieces.
"""
import argparse
import math
import pathlib
import sys

import numpy as np
from scipy.optimize import curve_fit

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent.parent))
from md_transport import (compressibility, heat_capacity_p, heat_wave_in_time,  # noqa: E402
                          henderson_g2, kappa_wave_tail, sound_speed, standard_error, theory)

KAPPA0 = 2.0 / math.sqrt(math.pi)


def read(path):
    raw = np.fromfile(path, dtype=np.float64)
    n, phi, L, dt = raw[:4]
    return int(n), float(phi), float(L), float(dt), raw[4:]


def model(t, h, lam, s, g, w, b):
    return h * np.exp(-lam * t) + np.exp(-g * t) * (s * np.cos(w * t) + b * np.sin(w * t))


def fit(t, y, sel, k, n, phi, h0):
    th = theory(phi)
    cp = heat_capacity_p(phi)
    p0 = [h0, th["kappa_sonine"] * KAPPA0 / (n * cp) * k * k, -h0, th["sound_damping"] * k * k,
          sound_speed(phi) * k, 0.0]
    p, _ = curve_fit(model, t[sel], y[sel], p0=p0, maxfev=40000)
    return p, p[1] * n * cp / (k * k) / KAPPA0


def autocorrelation(z, lags):
    """<z(t0 + t) z*(t0)> over origins t0, for lags 0 .. lags - 1 samples (real part)."""
    fz = np.fft.fft(z, 2 * len(z))
    return np.fft.ifft(fz * np.conj(fz))[:lags].real / (len(z) - np.arange(lags))


def density_correlation(x, li, lags):
    """F(k, t) unnormalised: rho_k's autocorrelation (columns 0-3 of read_waves' rows, mode li),
    the mean of the x and y directions."""
    return sum(autocorrelation(x[:, li, c] + 1j * x[:, li, c + 1], lags) for c in (0, 2)) / 2


def mean_and_error(values, weights=None):
    """The mean and its standard error (md_transport.standard_error; nan for one value).
    weights (e.g. each run's length, if a value's variance goes as 1 / weight): the weighted
    mean, and as its error sqrt(sum w (x - mean)^2 / ((n - 1) sum w)), which for equal weights
    is the unweighted one's."""
    v = np.asarray(values)
    if weights is None or len(v) < 2 or np.ptp(weights) == 0:
        se = standard_error(v)
        return v.mean(), float("nan") if se is None else se
    w = np.asarray(weights, dtype=float)
    mean = float(np.sum(w * v) / np.sum(w))
    return mean, float(math.sqrt(np.sum(w * (v - mean) ** 2) / ((len(v) - 1) * np.sum(w))))


def read_waves(path):
    """N, phi, L, dt, T and the rows (sample, l, columns) of an `equilibrium` file (4 + 8 m
    doubles: columns rho_k x re, im, y re, im; T None) or a `heat_density` file (5 + 16 m: T,
    then rho_k's four columns and e_k's four). The two sizes never coincide."""
    raw = np.fromfile(path, dtype=np.float64)
    head = int(raw[0]), float(raw[1]), float(raw[2]), float(raw[3])
    if (len(raw) - 4) % 8 == 0:
        return (*head, None, raw[4:].reshape(-1, 2, 4))
    if (len(raw) - 5) % 16 == 0:
        return (*head, float(raw[4]), raw[5:].reshape(-1, 2, 8))
    sys.exit(f"fit_density_waves: {path} is neither an equilibrium nor a heat_density file")


def equilibrium(files, t_from, t_to):
    by_l = {1: [], 2: []}
    for path in files:
        N, phi, L, dt, _, x = read_waves(path)
        n = N / L**2
        lags = int(t_to / dt) + 1
        t = np.arange(lags) * dt
        for li, l in enumerate((1, 2)):
            k = 2 * math.pi * l / L
            F = density_correlation(x, li, lags)
            y = F / F[0]
            p, kappa = fit(t, y, t >= t_from, k, n, phi, 1 - 1 / heat_capacity_p(phi))
            by_l[l].append((kappa, p[0], p[4] / (sound_speed(phi) * k), F[0] / N, k, len(x) * dt))
    for l, v in by_l.items():
        v = np.array(v)
        kap, length = v[:, 0], v[:, 5]
        mean, se = mean_and_error(kap, length)  # a run's variance goes as 1 / its length
        cp = heat_capacity_p(phi)
        weighted = " (weighted by run length)" if np.ptp(length) > 0 else ""
        print(f"l = {l}, k = {v[0, 4]:.4f}: kappa/kappa0 per file {np.round(kap, 3).tolist()}, mean{weighted} "
              f"{mean:.3f} +- {se:.3f}; heat weight {v[:, 1].mean():.3f} (1 - 1/gamma = "
              f"{1 - 1 / cp:.3f}), sound frequency / c k {v[:, 2].mean():.3f}, S(k) {v[:, 3].mean():.3f}")


def heat_density(files, t_from, t_to):
    """kappa from the heat density q_k = e_k - h rho_k, h = T (1 + Z) the enthalpy per disk.

    T n delta(s per disk) = delta e - h delta n: the entropy per disk, which thermodynamic
    fluctuations leave uncorrelated with the pressure, so as k -> 0 q_k carries the heat mode
    alone and C_q(t) = <q_k(t) q_k*(0)> / <|q_k|^2> = exp(-D_T k^2 t), D_T = kappa / (n c_p);
    its static value <|q_k|^2> / N -> T^2 c_p. At finite k a sound of order k^2 is left (the
    heat-and-sound fit gives its cos and sin amplitudes). Each file gives kappa from F(k, t) (as
    `equilibrium`: the same run) and from C_q, fitted to a exp(-lambda t) (a > 1, C_q(0) = 1:
    C_q decays more slowly before t_from than after) and to the heat-and-sound model. Then, for
    the files' mean C_q, kappa(t) = -(d ln C_q / dt) n c_p / k^2 over whole sound periods from
    t_from (over whole periods the sound drops out), beside mode coupling followed in time in
    this box (md_transport.heat_wave_in_time, with kappa_b set so that its Markov value is the
    one-exponential kappa) and fitted as the md's C_q: how much of kappa's box tail has built up
    within the window. Those bins end where C_q falls below 0.05 or a file's reaches zero."""
    by_l, curves = {1: [], 2: []}, {1: [], 2: []}
    gas = None
    for path in files:
        N, phi, L, dt, T, x = read_waves(path)
        if T is None:
            sys.exit(f"fit_density_waves: {path} is an equilibrium file (no e_k); heat_density "
                     "needs md_density_waves heat_density's")
        if gas not in (None, (N, phi, dt)):
            sys.exit("fit_density_waves: the files differ in N, phi or dt")
        gas = (N, phi, dt)
        n = N / L**2
        h = T * (1.0 + compressibility(phi)[0])
        cp = heat_capacity_p(phi)
        lags = int(t_to / dt) + 1
        t = np.arange(lags) * dt
        sel = t >= t_from
        for li, l in enumerate((1, 2)):
            k = 2 * math.pi * l / L
            F = density_correlation(x, li, lags)
            _, kappa_f = fit(t, F / F[0], sel, k, n, phi, 1 - 1 / cp)
            q = [x[:, li, c + 4] + 1j * x[:, li, c + 5] - h * (x[:, li, c] + 1j * x[:, li, c + 1])
                 for c in (0, 2)]
            C = sum(autocorrelation(qc, lags) for qc in q) / 2
            cq = C / C[0]
            curves[l].append(cq)
            lam0 = theory(phi)["kappa_sonine"] * KAPPA0 / (n * cp) * k * k
            a, lam = one_exponential(t[sel], cq[sel], lam0)
            p6, kappa_q6 = fit(t, cq, sel, k, n, phi, 1.0)
            by_l[l].append((kappa_f, lam * n * cp / (k * k) / KAPPA0, kappa_q6, a, p6[0], p6[2],
                            p6[5], C[0] / (N * T * T * cp)))
    N, phi, dt = gas
    n, cp = N / L**2, heat_capacity_p(phi)
    for l, v in by_l.items():
        v = np.array(v)
        k = 2 * math.pi * l / L
        to_kappa = n * cp / (k * k) / KAPPA0  # a decay rate in kappa/kappa0
        print(f"l = {l}, k = {k:.4f}, {len(v)} files, fitted {t_from:g} to {t_to:g}:")
        for col, name in ((0, "F(k, t)"), (1, "C_q, one exponential"), (2, "C_q, heat and sound")):
            mean, se = mean_and_error(v[:, col])
            print(f"  kappa/kappa0 from {name:22s} {mean:.3f} +- {se:.3f}   per file "
                  f"{np.round(v[:, col], 3).tolist()}")
        d, err = mean_and_error(v[:, 1] - v[:, 0])
        print(f"  C_q less F(k, t), file by file: {d:+.3f} +- {err:.3f}; <|q_k|^2>/(N T^2 c_p) = "
              f"{v[:, 7].mean():.3f}; C_q's one exponential a = {v[:, 3].mean():.4f}; heat and "
              f"sound: heat {v[:, 4].mean():.4f}, sound cos {v[:, 5].mean():+.4f}, sin "
              f"{v[:, 6].mean():+.4f}")
        t = np.arange(len(curves[l][0])) * dt
        kappa_1 = v[:, 1].mean()
        kappa_b = kappa_1 - kappa_wave_tail(phi, L, l)
        mc = heat_wave_in_time(phi, L, l, kappa_b, t[-1], dt)
        sel = t >= t_from
        _, lam = one_exponential(t[sel], mc[sel], kappa_1 / to_kappa)
        print(f"  mode coupling in time (kappa_b = {kappa_b:.3f}, Markov value {kappa_1:.3f}), "
              f"fitted the same way: {lam * to_kappa:.4f}")
        period = 2 * math.pi / (sound_speed(phi) * k)
        cur = np.array(curves[l])
        edges = t_from + period * np.arange(int((t[-1] - t_from) / period) + 1)
        for lo, hi in zip(edges[:-1], edges[1:]):
            i, j = int(round(lo / dt)), int(round(hi / dt))
            if cur[:, j].min() <= 0.0 or cur[:, j].mean() < 0.05:
                break  # the mean in the noise, or a file's C_q through zero: no rate
            r = np.log(cur[:, i] / cur[:, j]) / (t[j] - t[i]) * to_kappa
            mean, se = mean_and_error(r)
            r_mc = math.log(mc[i] / mc[j]) / (t[j] - t[i]) * to_kappa
            print(f"  kappa(t), t = {t[i]:7.1f} to {t[j]:7.1f} (one sound period): md {mean:.4f} "
                  f"+- {se:.4f}, mode coupling {r_mc:.4f}")


def one_exponential(t, y, lam0):
    """(a, lambda) of a exp(-lambda t) fitted to y(t)."""
    (a, lam), _ = curve_fit(lambda tt, a, lam: a * np.exp(-lam * tt), t, y, p0=[1.0, lam0])
    return a, lam


def temperature_wave(files, t_from):
    data = [read(p) for p in files]
    N, phi, L, dt, _ = data[0]
    if any((d[0], d[1], d[3]) != (N, phi, dt) for d in data):
        sys.exit("fit_density_waves: the files differ in N, phi or dt")
    runs = np.array([d[4] for d in data])
    t = np.arange(runs.shape[1]) * dt
    k, n = 2 * math.pi / L, N / L**2
    sel = t >= t_from
    p, kappa = fit(t, runs.mean(axis=0), sel, k, n, phi, -0.1)
    groups = np.array_split(np.arange(len(runs)), 8)
    jk = [fit(t, np.delete(runs, g, axis=0).mean(axis=0), sel, k, n, phi, -0.1)[1] for g in groups]
    err = math.sqrt(7 / 8 * np.sum((np.array(jk) - np.mean(jk)) ** 2))
    print(f"{len(runs)} runs, N = {N}, k = {k:.4f}, fit from t = {t_from:g}: kappa/kappa0 = "
          f"{kappa:.3f} +- {err:.3f}; heat amplitude {p[0]:.4f}, sound {p[2]:.4f}, sound "
          f"frequency / c k {p[4] / (sound_speed(phi) * k):.3f}")


def self_diffusion(files, tau_ref_mf):
    pieces, gas = [], None
    for path in files:
        N, phi, L, dt, rows = read(path)
        if gas not in (None, (N, phi, dt)):
            sys.exit("fit_density_waves: the files differ in N, phi or dt")
        gas = (N, phi, dt)
        J = int(rows[0])
        lags = rows[1:1 + J]
        blocks = rows[1 + J:].reshape(8, 2, J)
        for sums, counts in blocks:
            pieces.append(np.where(counts > 0, sums / np.maximum(counts, 1), np.nan) / (4 * lags))
    dh = np.array(pieces)  # D_H per piece and lag
    g2 = henderson_g2(phi)
    n = N / L**2
    omega = 2.0 * n * g2 * math.sqrt(math.pi)  # Enskog's collision frequency (sigma = m = T = 1)
    d_enskog = 1.0 / (2.0 * n * g2 * math.sqrt(math.pi))  # first Sonine order
    th = theory(phi)
    nu = th["nu"]  # Sonine-converged Enskog
    mean = np.nanmean(dh, axis=0)
    se = np.nanstd(dh, axis=0, ddof=1) / np.sqrt(np.sum(np.isfinite(dh), axis=0))
    m = np.arange(-64, 65)
    qx, qy = np.meshgrid(2 * math.pi * m / L, 2 * math.pi * m / L)
    q2 = (qx**2 + qy**2).ravel()
    q2 = q2[q2 > 0]

    def mc(a):  # mode coupling's D_H(tau) up to a constant, D + nu = a
        b = a * q2
        return np.array([-np.sum((1 - np.exp(-b * t)) / (b * b * t)) / (2 * N) for t in lags])

    # D + nu two ways: Enskog's first Sonine order for both (as Erpenbeck & Wood, Phys. Rev. A 26,
    # 1648 (1982), compared hard disks), and the md's D at the largest lag with the
    # Sonine-converged nu
    a_enskog = d_enskog + th["eta"] * 0.5 / math.sqrt(math.pi) / n
    a_md = mean[-1] + nu
    mc_e, mc_m = mc(a_enskog), mc(a_md)
    iref = int(np.argmin(np.abs(lags * omega - tau_ref_mf)))
    rise = dh - dh[:, [iref]]
    print(f"{len(files)} files, {len(pieces)} pieces, N = {N}, phi = {phi}, L = {L:.1f}: "
          f"Enskog D = {d_enskog:.4f} (first Sonine order); D + nu = {a_enskog:.4f} (Enskog, first "
          f"order), {a_md:.4f} (the md's D, Sonine-converged nu); continuum tail d D_H / d ln tau "
          f"= {1 / (8 * math.pi * n * a_enskog):.4f}, {1 / (8 * math.pi * n * a_md):.4f}")
    print(f"rises from tau_ref = {lags[iref] * omega:.1f} t_mf; alpha = the md's rise over mode "
          f"coupling's in this box (E: Enskog's D + nu, md: the md's)")
    print("  tau/t_mf   D_H               D_H/D_E   rise md            MC (E)    alpha (E)       "
          "MC (md)   alpha (md)")
    for j in range(len(lags)):
        if j % 4 and j != len(lags) - 1:
            continue
        r = rise[:, j]
        r_mean = np.nanmean(r)
        r_se = np.nanstd(r, ddof=1) / math.sqrt(np.sum(np.isfinite(r)))
        de, dm = mc_e[j] - mc_e[iref], mc_m[j] - mc_m[iref]
        ae = f"{r_mean / de:5.2f} +- {r_se / abs(de):.2f}" if j > iref else ""
        am = f"{r_mean / dm:5.2f} +- {r_se / abs(dm):.2f}" if j > iref else ""
        print(f"  {lags[j] * omega:8.1f}   {mean[j]:.4f} +- {se[j]:.4f}   {mean[j] / d_enskog:.4f}"
              f"    {r_mean:+.4f} +- {r_se:.4f}   {de:+.4f}   {ae:14s}  {dm:+.4f}   {am}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("kind", choices=["equilibrium", "heat_density", "temperature_wave",
                                     "self_diffusion"])
    ap.add_argument("files", nargs="+")
    ap.add_argument("--from", dest="t_from", type=float, default=None,
                    help="fit from this time (default 4); self_diffusion: the reference lag in "
                    "mean free times (default 20)")
    ap.add_argument("--to", dest="t_to", type=float, default=300.0,
                    help="equilibrium, heat_density: the largest lag fitted (default 300)")
    args = ap.parse_args()
    if args.kind == "self_diffusion":
        self_diffusion(args.files, 20.0 if args.t_from is None else args.t_from)
    elif args.kind == "equilibrium":
        equilibrium(args.files, 4.0 if args.t_from is None else args.t_from, args.t_to)
    elif args.kind == "heat_density":
        heat_density(args.files, 4.0 if args.t_from is None else args.t_from, args.t_to)
    else:
        temperature_wave(args.files, 4.0 if args.t_from is None else args.t_from)


if __name__ == "__main__":
    main()
