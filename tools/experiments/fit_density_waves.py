#!/usr/bin/python3
"""kappa from the heat part of density waves written by md_density_waves (a research aid).

usage: /usr/bin/python3 tools/experiments/fit_density_waves.py equilibrium FILE [FILE ...]
           [--from T] [--to T]
       /usr/bin/python3 tools/experiments/fit_density_waves.py temperature_wave FILE [FILE ...]
           [--from T]

Both fit  a(t) = h exp(-lambda t) + exp(-g t) (s cos(w t) + b sin(w t))  (the heat mode and
a damped sound wave, all six free) and give kappa = lambda n c_p / k^2 in units of kappa0 =
(2/sigma) sqrt(T/(pi m)) (sigma = m = T = 1; c_p: md_transport.heat_capacity_p):
  - equilibrium: a = F(k, t) / F(k, 0), the density's intermediate scattering function of
    each file (mean over origins, the x and y directions), per l = 1, 2; the heat part's
    weight should be 1 - 1/gamma = 1 - 1/c_p. One value per file, then their mean and its
    standard error.
  - temperature_wave: a = the files' mean of 2/N Re rho_k (a temperature wave at uniform
    density starts the heat mode and sound of nearly equal amplitude); the error from a
    jackknife over 8 groups of files.
"""
import argparse
import math
import pathlib
import sys

import numpy as np
from scipy.optimize import curve_fit

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent.parent))
from md_transport import heat_capacity_p, sound_speed, theory  # noqa: E402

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


def equilibrium(files, t_from, t_to):
    by_l = {1: [], 2: []}
    for path in files:
        N, phi, L, dt, rows = read(path)
        x = rows.reshape(-1, 2, 4)
        n = N / L**2
        lags = int(t_to / dt) + 1
        t = np.arange(lags) * dt
        for li, l in enumerate((1, 2)):
            k = 2 * math.pi * l / L
            F = np.zeros(lags)
            for c in (0, 2):  # along x, along y
                z = x[:, li, c] + 1j * x[:, li, c + 1]
                fz = np.fft.fft(z, 2 * len(z))
                F += np.fft.ifft(fz * np.conj(fz))[:lags].real / (len(z) - np.arange(lags)) / 2
            y = F / F[0]
            p, kappa = fit(t, y, t >= t_from, k, n, phi, 1 - 1 / heat_capacity_p(phi))
            by_l[l].append((kappa, p[0], p[4] / (sound_speed(phi) * k), F[0] / N, k))
    for l, v in by_l.items():
        v = np.array(v)
        kap = v[:, 0]
        se = kap.std(ddof=1) / math.sqrt(len(kap)) if len(kap) > 1 else float("nan")
        cp = heat_capacity_p(phi)
        print(f"l = {l}, k = {v[0, 4]:.4f}: kappa/kappa0 per file {np.round(kap, 3).tolist()}, mean "
              f"{kap.mean():.3f} +- {se:.3f}; heat weight {v[:, 1].mean():.3f} (1 - 1/gamma = "
              f"{1 - 1 / cp:.3f}), sound frequency / c k {v[:, 2].mean():.3f}, S(k) {v[:, 3].mean():.3f}")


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


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("kind", choices=["equilibrium", "temperature_wave"])
    ap.add_argument("files", nargs="+")
    ap.add_argument("--from", dest="t_from", type=float, default=4.0,
                    help="fit from this time (default 4)")
    ap.add_argument("--to", dest="t_to", type=float, default=300.0,
                    help="equilibrium: the largest lag fitted (default 300)")
    args = ap.parse_args()
    if args.kind == "equilibrium":
        equilibrium(args.files, args.t_from, args.t_to)
    else:
        temperature_wave(args.files, args.t_from)


if __name__ == "__main__":
    main()
