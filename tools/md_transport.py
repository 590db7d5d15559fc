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
must hold the wave's index. A heat-mode run also holds the sound its start leaves at the same
k: that fit is of the heat mode and a damped sound wave together (heat_mode_fit).

It prints eta / eta0 (or kappa / kappa0) for each run, eta0 = (1/(2 sigma)) sqrt(m T0 / pi),
kappa0 = (2/sigma) sqrt(T0/(pi m)), their mean and its standard error at each wavenumber k
(runs of several k, by mode_index or N, are not averaged together; with two seeds or more
at each of several k it fits the means to a + b ln(1/k), the tail below), and these theories
at the gas's phi (Henderson's g2):
  - dense Enskog (D. M. Gass, J. Chem. Phys. 54, 1898 (1971)), hydro's transport model
    "enskog": eta/eta0 = 1/g2 + 2 phi + (1 + 8/pi) phi^2 g2,
    kappa/kappa0 = 1/g2 + 3 phi + (9/4 + 4/pi) phi^2 g2;
  - the paper's 1/g2 for both, hydro's "prl2004";
  - dense Enskog with Boltzmann's converged Sonine factors (tools/sonine_disks.py: eta0 and
    kappa0 are the first Sonine approximation, the converged values 1.02197 and 1.02972 times
    them) on Enskog's kinetic group, (1/g2)(1 + phi g2)^2 or (1/g2)(1 + 3 phi g2 / 2)^2; the
    collisional (8/pi) phi^2 g2 and (4/pi) phi^2 g2 do not depend on the Sonine order;
and the slope of the 2D long-time tail: in two dimensions the Green-Kubo integrals grow as
ln(1/k) (Alder & Wainwright, Phys. Rev. A 1, 18 (1970); mode coupling: Ernst, Hauge & van
Leeuwen, Phys. Rev. A 4, 2055 (1971)), so a wave of wavenumber k measures
    d eta / d ln(1/k)   = (T / (16 pi)) [1/nu + 1/(4 Gamma)]    (two shear modes, two sounds),
    d kappa / d ln(1/k) = T c_p / (4 pi m (D_T + nu))           (a shear mode and the heat mode)
                          + c^2 / (16 pi Gamma)                  (two sounds: their energy flux),
nu = eta/(m n), D_T = kappa/(n c_p), Gamma = [(eta + eta_b)/(m n) + (c_p - 1) D_T] / 2 the
sound damping (c_v = 1 per disk), c the adiabatic sound speed, from the Sonine-corrected
Enskog values (eta_b: hydro's enskog bulk viscosity). A pair of sound modes counts half as
much in a wave as in the Green-Kubo integral (there eta's is 1/(2 Gamma)): in a wave of
wavenumber k the pair's phases drift apart at c k cos(theta), which cuts it off below
q ~ sqrt(c k / Gamma) instead of q ~ k. eta_wave_tail and kappa_wave_tail sum the pairs over
a periodic box's own wavevectors at the wave's k instead; for runs at several k the tool
compares the md's rise with theirs, and for a mode index run in two boxes the rise between the
boxes (same_index_pairs: there the pairs' sums near q ~ k cancel, the ln(1/k) and the sounds'
dephasing are left). Those sums are Markov (each pair's memory integrated as if the wave stood
still); heat_wave_in_time follows kappa's pairs in time instead, for comparison with the md's
heat density (tools/experiments/fit_density_waves.py heat_density).
docs/md.md, "Why the md is above Enskog", derives both and compares (kappa's tail includes
the sound pair's energy flux; eta's sound pair is halved as kappa's is; eta_wave_tail
adds the wave terms).
"""
import argparse
import json
import math
import pathlib
import sys
import tomllib

import numpy as np
from scipy.optimize import curve_fit

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from results_h5 import open_run, text  # noqa: E402

KINDS = {"shear_mode": "eta", "heat_mode": "kappa"}
# Boltzmann's eta and kappa of elastic hard disks over the first Sonine approximation, converged
# (tools/sonine_disks.py --orders 8: 1.021970, 1.029722; order 7 differs by 1e-6; the test
# "cli: tools/sonine_disks.py ..." checks the script).
SONINE = {"eta": 1.02197, "kappa": 1.02972}


def henderson_g2(phi):
    return (1.0 - 7.0 * phi / 16.0) / (1.0 - phi) ** 2  # Henderson, Mol. Phys. 30, 971 (1975)


def compressibility(phi):
    """Z = P/(nT) and phi dZ/dphi of the elastic gas (Henderson's g2)."""
    g2 = henderson_g2(phi)
    dg2 = (2.0 * (1.0 - 7.0 * phi / 16.0) - 7.0 / 16.0 * (1.0 - phi)) / (1.0 - phi) ** 3
    return 1.0 + 2.0 * phi * g2, phi * (2.0 * g2 + 2.0 * phi * dg2)


def heat_capacity_p(phi):
    """c_p per disk of the elastic gas (physics::Gas::heat_capacity_p)."""
    z, phi_dz = compressibility(phi)
    return 1.0 + z * z / (z + phi_dz)


def sound_speed(phi):
    """Adiabatic sound speed over sqrt(T/m): c^2 = (T/m)(Z + phi Z' + Z^2/c_v), c_v = 1."""
    z, phi_dz = compressibility(phi)
    return math.sqrt(z + phi_dz + z * z)


def theory(phi):
    """eta/eta0 and kappa/kappa0 of the theories above, and the tail slopes, at phi (m = T = 1)."""
    g2 = henderson_g2(phi)
    out = {"eta": 1.0 / g2 + 2.0 * phi + (1.0 + 8.0 / math.pi) * phi * phi * g2,
           "kappa": 1.0 / g2 + 3.0 * phi + (2.25 + 4.0 / math.pi) * phi * phi * g2,
           "eta_sonine": SONINE["eta"] * (1.0 + phi * g2) ** 2 / g2 + 8.0 / math.pi * phi * phi * g2,
           "kappa_sonine": SONINE["kappa"] * (1.0 + 1.5 * phi * g2) ** 2 / g2
           + 4.0 / math.pi * phi * phi * g2}
    # In units m = sigma = T = 1: eta0 = 1/(2 sqrt(pi)), kappa0 = 2/sqrt(pi), n = 4 phi / pi.
    eta0, kappa0 = 0.5 / math.sqrt(math.pi), 2.0 / math.sqrt(math.pi)
    n, cp = 4.0 * phi / math.pi, heat_capacity_p(phi)
    eta, kappa = out["eta_sonine"] * eta0, out["kappa_sonine"] * kappa0
    eta_b = 16.0 / math.pi * phi * phi * g2 * eta0
    nu, d_t = eta / n, kappa / (n * cp)
    gamma = 0.5 * ((eta + eta_b) / n + (cp - 1.0) * d_t)
    c2 = sound_speed(phi) ** 2
    # the modes' rates (units sigma = m = T = 1): what mode coupling's sums need
    out["nu"], out["thermal_diffusivity"] = nu, d_t
    out["sound_damping"] = gamma  # Gamma: a sound wave decays as exp(-Gamma k^2 t)
    # d(coefficient)/d ln(1/k) of a wave, in units of eta0 or kappa0 (the docstring); the sound
    # pairs at half their Green-Kubo weight (dephased in a wave)
    out["eta_tail_slope_shear"] = 1.0 / (16.0 * math.pi * nu) / eta0
    out["eta_tail_slope_sound"] = 1.0 / (64.0 * math.pi * gamma) / eta0
    out["eta_tail_slope"] = out["eta_tail_slope_shear"] + out["eta_tail_slope_sound"]
    out["kappa_tail_slope_heat_shear"] = cp / (4.0 * math.pi * (d_t + nu)) / kappa0
    out["kappa_tail_slope_sound"] = c2 / (16.0 * math.pi * gamma) / kappa0
    out["kappa_tail_slope"] = out["kappa_tail_slope_heat_shear"] + out["kappa_tail_slope_sound"]
    return out


def box_pairs(L, l, q_max):
    """The pairs of a periodic box's wavevectors q, p = k - q that couple to the wave k = 2 pi l / L
    along x, both shorter than q_max (and not zero): (q_x, p_x, q^2, p^2, q_y p_y)."""
    k = 2.0 * math.pi * l / L
    i = np.arange(-int(q_max * L / (2.0 * math.pi)) - 2, int(q_max * L / (2.0 * math.pi)) + 3)
    qx, qy = [v.ravel() * 2.0 * math.pi / L for v in np.meshgrid(i, i)]
    px, py = k - qx, -qy
    q2, p2 = qx**2 + qy**2, px**2 + py**2
    ok = (q2 > 0) & (p2 > 0) & (q2 < q_max**2) & (p2 < q_max**2)
    return qx[ok], px[ok], q2[ok], p2[ok], (qy * py)[ok]


def sound_pair_memory(phi, q2, p2, dephase):
    """The time integral of two sound modes at q and p kept in phase, exp(-G t) cos(D t):
    G / (G^2 + D^2), G = Gamma (q^2 + p^2) their joint damping, D = c (|q| - |p|) the drift of
    their phases (D = 0 with dephase=False: the Green-Kubo weight). Units sigma = m = T = 1."""
    g = theory(phi)["sound_damping"] * (q2 + p2)
    d2 = sound_speed(phi) ** 2 * (np.sqrt(q2) - np.sqrt(p2)) ** 2 if dephase else 0.0
    return g / (g * g + d2)


def kappa_memory_terms(phi, L, l, q_max=0.6, dephase=True):
    """The heat current's pair memory in a periodic box of side L for the wave k = 2 pi l / L,
    as exponentials: M(t) = Re sum_j w_j exp(-g_j t) / L^2 (units sigma = m = T = 1; M in units
    of kappa per time), over box_pairs' q, p = k - q. Returns (w, g) of the heat-shear pairs,
    then (w, g) of the sound pairs:
      heat mode at q, shear mode at p:  w = c_p (1 - p_x^2/p^2),  g = D_T q^2 + nu p^2,
      sound along q, sound against p:   w = c^2 ((qhat_x - phat_x)/2)^2,
                                        g = Gamma (q^2 + p^2) - i c (|q| - |p|)
    (the sounds' phases drift apart at c (|q| - |p|); dephase=False drops that drift)."""
    th = theory(phi)
    cp, c = heat_capacity_p(phi), sound_speed(phi)
    qx, px, q2, p2, _ = box_pairs(L, l, q_max)
    w_hs = cp * (1.0 - px**2 / p2)
    g_hs = th["thermal_diffusivity"] * q2 + th["nu"] * p2
    w_s = c * c * (0.5 * (qx / np.sqrt(q2) - px / np.sqrt(p2))) ** 2
    drift = c * (np.sqrt(q2) - np.sqrt(p2)) if dephase else 0.0
    g_s = th["sound_damping"] * (q2 + p2) - 1j * drift
    return (w_hs, g_hs), (w_s, g_s)


def kappa_wave_tail(phi, L, l, q_max=0.6, split=False, dephase=True):
    """Mode coupling's part of the kappa a heat wave of index l measures in a periodic box of side
    L (units sigma = m = T = 1), in kappa0: the time integral of kappa_memory_terms' memory (|q|,
    |k - q| < q_max: a cutoff whose value only adds a constant), the two slow pairs of the heat
    current,
      heat mode at q, shear mode at p = k - q:  c_p (1 - p_x^2/p^2) / (D_T q^2 + nu p^2),
      sound along q, sound against p:           c^2 w G / (G^2 + c^2 (|q| - |p|)^2),
                                                 w = ((qhat_x - phat_x)/2)^2, G = Gamma (q^2 + p^2),
    over L^2. At k -> 0 it is the time integral of md_green_kubo's box tail; at finite k the sound
    pair's phases drift apart at c (|q| - |p|), which halves its slope in ln(1/k). split: the
    two pairs' parts separately (heat-shear, sound). dephase=False: the sounds keep their phases
    (the Green-Kubo weight at every k: a check of the couplings). This is the Markov limit, the
    memory integrated as if the wave did not decay meanwhile; heat_wave_in_time follows it in
    time."""
    kappa0 = 2.0 / math.sqrt(math.pi)
    (w_hs, g_hs), (w_s, g_s) = kappa_memory_terms(phi, L, l, q_max, dephase)
    parts = (np.sum(w_hs / g_hs) / (L * L) / kappa0, np.sum((w_s / g_s).real) / (L * L) / kappa0)
    return parts if split else sum(parts)


def heat_wave_in_time(phi, L, l, kappa_b, t_end, dt, q_max=0.6, step=0.05, lattice=False):
    """Mode coupling's heat wave in time: the heat density's correlation C(t) (C(0) = 1) of the
    wave k = 2 pi l / L in a periodic box of side L, from
        C'(t) = -(k^2 / (n c_p)) [kappa_b C(t) + int_0^t M(t - s) C(s) ds],
    M kappa_memory_terms' pair memory, kappa_b (in kappa0) the rest of kappa, taken as
    instantaneous. Not Markov: a pair whose memory lasts as long as the wave itself is counted
    as it builds up and while the wave decays. Each pair's convolution y_j = int exp(-g_j (t -
    s)) C(s) ds obeys y_j' = C - g_j y_j; all are stepped together by classical Runge-Kutta,
    `step` at most (0.05: the fastest pair, |g| ~ 1.3 at q_max = 0.6, is resolved). Returns C at
    t = 0, dt, 2 dt, ..., t_end (units sigma = m = T = 1).
    lattice=True: the slow modes start as on the md's lattice, whose density fluctuations are
    zero. The heat density is then at 1/c_p of its equilibrium size, each sound at 1 - 1/c_p
    (its pressure fluctuation, Z^2 T against c^2), the shear modes full. Each refills at twice
    its amplitude's damping rate (2 D_T q^2, 2 Gamma q^2), and a pair's memory counts the
    product of its two populations at the time it was excited: y_j' = P_j(t) C - g_j y_j."""
    n, cp = 4.0 * phi / math.pi, heat_capacity_p(phi)
    k = 2.0 * math.pi * l / L
    (w_hs, g_hs), (w_s, g_s) = kappa_memory_terms(phi, L, l, q_max)
    w = np.concatenate([w_hs, w_s]).astype(complex) / (L * L)
    g = np.concatenate([g_hs, g_s]).astype(complex)
    a = k * k / (n * cp)
    kb = kappa_b * 2.0 / math.sqrt(math.pi)
    if lattice:
        th = theory(phi)
        _, _, q2, p2, _ = box_pairs(L, l, q_max)
        heat, sound = 1.0 / cp, 1.0 - 1.0 / cp  # the lattice's populations, of equilibrium's
        d_t, gamma = th["thermal_diffusivity"], th["sound_damping"]

        def populations(t):  # heat at q, shear at p; then sound at q, sound at p
            return np.concatenate([1.0 - (1.0 - heat) * np.exp(-2.0 * d_t * q2 * t),
                                   (1.0 - (1.0 - sound) * np.exp(-2.0 * gamma * q2 * t))
                                   * (1.0 - (1.0 - sound) * np.exp(-2.0 * gamma * p2 * t))])
    else:
        def populations(t):
            return 1.0

    def rate(t, c, y):
        return -a * (kb * c + np.sum(w * y).real), populations(t) * c - g * y

    sub = max(1, math.ceil(dt / step - 1e-9))
    h = dt / sub
    c, y, t = 1.0, np.zeros_like(w), 0.0
    out = [c]
    for _ in range(int(round(t_end / dt))):
        for _ in range(sub):
            k1 = rate(t, c, y)
            k2 = rate(t + 0.5 * h, c + 0.5 * h * k1[0], y + 0.5 * h * k1[1])
            k3 = rate(t + 0.5 * h, c + 0.5 * h * k2[0], y + 0.5 * h * k2[1])
            k4 = rate(t + h, c + h * k3[0], y + h * k3[1])
            c += h / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0])
            y = y + h / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1])
            t += h
        out.append(c)
    return np.array(out)


def eta_wave_tail(phi, L, l, q_max=0.6, split=False, dephase=True):
    """Mode coupling's part of the eta a shear wave u_y(x) of index l measures in a periodic box
    of side L (units sigma = m = T = 1), in eta0: the stress rho u_x u_y of two modes at q and
    p = k - q, their velocity correlations <u_i u_j> = (T / (rho V)) P_ij paired both ways,
    summed over the box's wavevectors (|q|, |p| < q_max) over L^2:
      two shear modes (P = 1 - qhat qhat):  [P_xx(q) P_yy(p) + P_xy(q) P_xy(p)] / (nu (q^2 + p^2)),
      two sounds (P = qhat qhat):           [P_xx(q) P_yy(p) + P_xy(q) P_xy(p)] G / (2 (G^2 + D^2)),
                                            G = Gamma (q^2 + p^2), D = c (|q| - |p|)
    (of a standing sound's cos(c q t) cos(c p t) the difference frequency D; the sum frequency
    c (|q| + |p|) averages out). At k -> 0 the angular average of the couplings is 1/4 and this is
    the Green-Kubo integral's tail (T / (32 pi t)) [1/nu + 1/(2 Gamma)] up to t ~ 1 / (nu k^2); at
    finite k the sounds dephase, and the sound pair's slope in ln(1/k) is half of that. split: the
    two pairs' parts separately (shear, sound). dephase=False: D = 0 (the Green-Kubo weight at
    every k: a check of the couplings)."""
    nu, eta0 = theory(phi)["nu"], 0.5 / math.sqrt(math.pi)
    qx, px, q2, p2, qy_py = box_pairs(L, l, q_max)
    # P_xx(q) P_yy(p) + P_xy(q) P_xy(p) times q^2 p^2: transverse q_y^2 p_x^2 + q_x q_y p_x p_y,
    # longitudinal q_x^2 p_y^2 + the same cross term
    cross = qx * px * qy_py
    qy2, py2 = q2 - qx**2, p2 - px**2
    shear = np.sum((qy2 * px**2 + cross) / (q2 * p2) / (nu * (q2 + p2)))
    sound = np.sum((qx**2 * py2 + cross) / (q2 * p2)
                   * 0.5 * sound_pair_memory(phi, q2, p2, dephase))
    parts = (shear / (L * L) / eta0, sound / (L * L) / eta0)
    return parts if split else sum(parts)


WAVE_TAIL = {"eta": eta_wave_tail, "kappa": kappa_wave_tail}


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
    sound = None
    if kind == "heat_mode":
        # The sound's frequency c k and damping Gamma k^2 (theory() is in units sigma = m = T = 1).
        v = math.sqrt(T0 / m)
        slope, sound = heat_mode_fit(s_int[keep], a[keep], slope, k * v * sound_speed(phi),
                                     theory(phi)["sound_damping"] * sigma * v * k * k)
    if kind == "shear_mode":
        value = -slope * m * n / (k * k) / (0.5 / sigma * math.sqrt(m * T0 / math.pi))
    else:
        value = -slope * n * heat_capacity_p(phi) / (k * k) / (2.0 / sigma * math.sqrt(T0 / (math.pi * m)))
    return {"run": str(run_dir), "seed": case.get("seed"), "kind": kind, "mode_index": l,
            "k": k, "box_side_sigma": L, "phi": phi, "ratio": value,
            "fit_C": [float(C[keep][0]), float(C[keep][-1])],
            "fit_decay": float(a[keep][0] / a[keep][-1]), "sound_fraction": sound}


def heat_mode_fit(s, a, linear_slope, om, gam):
    """The heat mode's decay rate from |rho_k| with the sound the start leaves (docs/md.md,
    "Heat conductivity from the heat mode"): a start that is the heat mode only to first order
    leaves a sound wave at the same k (2-3% of the heat mode's amplitude; 5-11% before the
    start had the mode's own flow), which makes |rho_k| oscillate about the heat mode's
    exponential. A straight line through ln |rho_k| then depends on where the window ends (it
    was 6% too steep at phi = 0.2, l = 2, with the start without the flow). Fitted instead:
        |rho_k| = | h exp(-lambda s) + b exp(-Gamma k^2 s) cos(c k s + p) |,
    with h, lambda, b, p free and the sound's frequency c k and damping Gamma k^2 from theory
    (sound_speed; theory(): Gamma with the Sonine-corrected Enskog coefficients). s is the
    time here (a heat mode does not heat). Returns (-lambda, b/h)."""

    def model(x, h, lam, b, p):
        wave = h * np.exp(-lam * x) + b * np.exp(-gam * x) * np.cos(om * x + p)
        return np.log(np.abs(wave) + 1e-300)

    best = None
    for p0 in np.linspace(0.0, 2.0 * math.pi, 8, endpoint=False):
        try:
            par, _ = curve_fit(model, s, np.log(a), p0=[a[0], -linear_slope, 0.05 * a[0], p0],
                               sigma=1.0 / a, maxfev=20000)
        except RuntimeError:
            continue
        chi2 = float(np.sum(((model(s, *par) - np.log(a)) * a) ** 2))
        if best is None or chi2 < best[0]:
            best = (chi2, par)
    if best is None:
        sys.exit("md_transport: the heat-mode fit with sound did not converge")
    h, lam, b, _ = best[1]
    return -lam, abs(b / h)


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
    th = theory(phi)
    enskog, sonine, tail = th[coef], th[coef + "_sonine"], th[coef + "_tail_slope"]
    for r in results:
        print(f"{r['run']}: {coef}/{coef}0 = {r['ratio']:.4f} (l = {r['mode_index']}, "
              f"k = {r['k']:.4f}/sigma; fit C = {r['fit_C'][0]:g}-{r['fit_C'][1]:g}, "
              f"a fell {r['fit_decay']:.2f}x"
              + ("" if r["sound_fraction"] is None else f"; sound {r['sound_fraction']:.3f} of it")
              + ")")
    # One mean per wavenumber: the coefficient grows as ln(1/k) (the tail), so runs of
    # different k (mode_index or N) are not averaged together.
    groups = {}
    for r in results:
        groups.setdefault(round(r["k"], 12), []).append(r)
    by_k = []
    for k in sorted(groups, reverse=True):
        v = np.array([r["ratio"] for r in groups[k]])
        err = standard_error(v)
        g = {"k": k, "runs": len(v), "mean": float(v.mean()), "standard_error": err}
        # mode coupling in these runs' boxes (the mean over the runs)
        boxes = [(r["box_side_sigma"], r["mode_index"]) for r in groups[k]]
        tail_of = {b: WAVE_TAIL[coef](phi, *b) for b in set(boxes)}
        g["mode_coupling"] = float(np.mean([tail_of[b] for b in boxes]))
        by_k.append(g)
    for g in by_k:
        m, err = g["mean"], g["standard_error"]
        at = f" at k = {g['k']:.4f}/sigma" if len(by_k) > 1 else ""
        if err is None:
            print(f"mean of 1{at}: {coef}/{coef}0 = {m:.4f} (one run: no standard error; several "
                  "seeds give one)")
        else:
            print(f"mean of {g['runs']}{at}: {coef}/{coef}0 = {m:.4f} +- {err:.4f} (standard error)")
    print(f"theory at phi = {phi:g} (g2 = {g2:.5f}): dense Enskog {enskog:.4f}, the paper's 1/g2 "
          f"{1 / g2:.4f}, with the converged Sonine factor {sonine:.4f}")
    for g in by_k:
        at = f"k = {g['k']:.4f}: " if len(by_k) > 1 else ""
        print(f"  {at}md/Enskog = {g['mean'] / enskog:.3f}, md/paper = {g['mean'] * g2:.3f}, "
              f"md/Sonine-converged = {g['mean'] / sonine:.3f}")
    parts = (f" (heat and shear modes {th['kappa_tail_slope_heat_shear']:.4f}, two sounds "
             f"{th['kappa_tail_slope_sound']:.4f})" if coef == "kappa" else
             f" (two shear modes {th['eta_tail_slope_shear']:.4f}, two sounds "
             f"{th['eta_tail_slope_sound']:.4f})")
    print(f"the 2D long-time tail: d({coef}/{coef}0)/d ln(1/k) = {tail:.4f}{parts}, "
          f"{100 * tail / sonine:.1f}% of it per factor e in k (mode coupling)")
    fit = tail_fit(by_k, tail, sonine) if len(by_k) > 1 else None
    if fit is not None:
        print(f"measured: {coef}/{coef}0 = a + b ln(1/k) over {len(by_k)} wavenumbers: "
              f"b = {fit['slope']:.4f} +- {fit['slope_error']:.4f} (mode coupling {tail:.4f}), "
              f"chi^2 = {fit['chi2']:.2f} for {len(by_k) - 2}; the line meets the Sonine-converged "
              f"value at the wavelength {fit['crossover_wavelength']:.3g} sigma")
    elif len(by_k) > 1:
        print("(the ln(1/k) fit needs at least two seeds at each wavenumber)")
    if len(by_k) > 1:
        # Mode coupling's coefficient at each k in the runs' own boxes (eta_wave_tail,
        # kappa_wave_tail), relative to the shortest wave's: what the md's rise should be if the
        # tail were only mode coupling's.
        ref = by_k[0]
        pairs = "heat-shear and sound pairs" if coef == "kappa" else "shear and sound pairs"
        print(f"mode coupling in the runs' boxes ({pairs}, {coef}_wave_tail), "
              f"against the md, both from k = {ref['k']:.4f}:")
        for g in by_k[1:]:
            d_mc = g["mode_coupling"] - ref["mode_coupling"]
            d_md = g["mean"] - ref["mean"]
            err = (math.hypot(g["standard_error"], ref["standard_error"])
                   if g["standard_error"] is not None and ref["standard_error"] is not None else None)
            print(f"  k = {g['k']:.4f}: md {d_md:+.4f}" + (f" +- {err:.4f}" if err else "")
                  + f", mode coupling {d_mc:+.4f}")
        if fit is not None:
            y = np.array([g["mean"] - g["mode_coupling"] for g in by_k])
            w = 1.0 / np.array([g["standard_error"] for g in by_k]) ** 2
            bare = float(np.sum(w * y) / np.sum(w))
            chi2 = float(np.sum(w * (y - bare) ** 2))
            fit["mode_coupling_chi2"] = chi2
            print(f"  the md less mode coupling, one constant for all k: chi^2 = {chi2:.2f} for "
                  f"{len(by_k) - 1}")
    same_l = same_index_pairs(results, coef, phi)
    if same_l:
        # At one mode index in two boxes the shear and heat-shear pairs' sums near q ~ k have the
        # same shape (all their rates scale as 1/L^2) and cancel from the difference: what is
        # left is the ln(1/k) between the boxes, and the sound pair (its dephasing at c k does
        # not scale so). docs/md.md, "Where that leaves kappa's tail".
        print("the same mode index in two boxes (md rise against mode coupling's, dephased and "
              "not):")
        for d in same_l:
            err = "" if d["standard_error"] is None else f" +- {d['standard_error']:.4f}"
            print(f"  l = {d['mode_index']}, L = {d['box_side_sigma'][0]:.1f} -> "
                  f"{d['box_side_sigma'][1]:.1f} sigma (k = {d['k'][0]:.4f} -> {d['k'][1]:.4f}): "
                  f"md {d['md']:+.4f}{err}, mode coupling {d['mode_coupling']:+.4f}, "
                  f"not dephased {d['mode_coupling_not_dephased']:+.4f}")
    single = by_k[0] if len(by_k) == 1 else {"mean": None, "standard_error": None}
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps(
            {"coefficient": coef, "runs": results, "mean": single["mean"],
             "standard_error": single["standard_error"], "by_k": by_k, "tail_fit": fit,
             "phi": phi, "g2": g2, "enskog": enskog, "prl2004": 1.0 / g2,
             "enskog_sonine": sonine, "tail_slope": tail, "same_index_pairs": same_l},
            indent=2) + "\n")
        print(f"wrote {args.json}")


def standard_error(v):
    """The standard error of the mean of the values v (None for fewer than two)."""
    return float(v.std(ddof=1) / math.sqrt(len(v))) if len(v) > 1 else None


def same_index_pairs(results, coef, phi):
    """For each mode index run in several boxes: the md's rise from each box to the next larger
    one (the difference of the seeds' means, its standard error when both have two seeds or
    more) beside mode coupling's (WAVE_TAIL), with and without the sounds' dephasing."""
    boxes = {}
    for r in results:
        boxes.setdefault(r["mode_index"], {}).setdefault(r["box_side_sigma"], []).append(r)
    out = []
    tail = WAVE_TAIL[coef]
    for l in sorted(boxes):
        sides = sorted(boxes[l])
        for a, b in zip(sides, sides[1:]):
            va = np.array([r["ratio"] for r in boxes[l][a]])
            vb = np.array([r["ratio"] for r in boxes[l][b]])
            ea, eb = standard_error(va), standard_error(vb)
            err = math.hypot(ea, eb) if ea is not None and eb is not None else None
            out.append({"mode_index": l, "box_side_sigma": [a, b],
                        "k": [2.0 * math.pi * l / a, 2.0 * math.pi * l / b],
                        "runs": [len(va), len(vb)], "md": float(vb.mean() - va.mean()),
                        "standard_error": err,
                        "mode_coupling": float(tail(phi, b, l) - tail(phi, a, l)),
                        "mode_coupling_not_dephased":
                            float(tail(phi, b, l, dephase=False) - tail(phi, a, l, dephase=False))})
    return out


def tail_fit(by_k, tail, sonine):
    """Weighted least squares of the means against ln(1/k): slope and its error, chi^2, and the
    wavelength 2 pi / k_c where the line reaches the Sonine-converged value (None without a
    standard error at every k)."""
    if any(g["standard_error"] is None for g in by_k):
        return None
    k = np.array([g["k"] for g in by_k])
    y = np.array([g["mean"] for g in by_k])
    w = 1.0 / np.array([g["standard_error"] for g in by_k]) ** 2
    X = np.vstack([np.ones_like(k), np.log(1.0 / k)]).T
    cov = np.linalg.inv(X.T @ (w[:, None] * X))
    a, b = cov @ X.T @ (w * y)
    chi2 = float(np.sum(w * (a + b * np.log(1.0 / k) - y) ** 2))
    kc = math.exp((a - sonine) / b) if b > 0 else None
    return {"slope": float(b), "slope_error": float(math.sqrt(cov[1, 1])), "intercept": float(a),
            "chi2": chi2, "mode_coupling_slope": tail,
            "crossover_wavelength": 2.0 * math.pi / kc if kc else float("nan")}


if __name__ == "__main__":
    main()
