#!/usr/bin/env bash
# tools/md_transport.py's heat-mode fit on synthetic data: a heat mode h exp(-lambda t) with a
# damped sound wave b exp(-gamma t) cos(omega t + p) on top (b/h = 0.12, as phi = 0.2, l = 2
# leaves; omega, gamma as there; 1% noise per row). The fit with the sound must recover
# lambda within 1%; a straight line through ln |a| misses it by more than 3% for some phase
# (by up to 11.5% here, 6% in the md), so the data do test the sound term. Then the
# ln(1/k) fit of the means at several wavenumbers (tail_fit), on an exact line. Last, mode
# coupling's kappa(k) and eta(k) summed over a periodic box (kappa_wave_tail, eta_wave_tail): in
# a large box their slopes in ln(1/k) are the closed forms of theory() (heat-shear or shear-shear
# pairs plus half the sound pairs' Green-Kubo weight: the sound pairs' phases drift apart in a
# wave). At k -> 0 the sums' angular couplings are the Green-Kubo ones: checked with the sound
# pairs' dephasing off, where their slope must be the full Green-Kubo weight. Then the md's rise
# at one mode index between two boxes beside mode coupling's (same_index_pairs). Last, the heat
# wave followed in time with the pairs' memory (heat_wave_in_time): without pairs it is one
# exponential, and with them its time integral is 1 / (k^2 kappa / (n c_p)) with kappa the
# Markov value kappa_b + kappa_wave_tail (the memory equation's Laplace transform at z = 0);
# started from the lattice's under-populated modes it decays a little more slowly at first.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
/usr/bin/python3 - "$root/tools" <<'PY'
import sys
import numpy as np
sys.path.insert(0, sys.argv[1])
from md_transport import heat_mode_fit
lam, om, gam = 0.0136, 0.139, 0.0106
rng = np.random.default_rng(3)
t = np.arange(4.0, 74.0, 0.5)  # C = 5 until the heat mode has fallen by e, as the tool's window
worst = 0.0  # the straight line's largest miss over the phases
for p in (0.0, 1.3, 2.6, 4.3):
    a = np.abs(np.exp(-lam * t) + 0.12 * np.exp(-gam * t) * np.cos(om * t + p))
    a *= 1.0 + 0.01 * rng.standard_normal(t.size)
    line = np.polyfit(t, np.log(a), 1, w=a)[0]
    worst = max(worst, abs(-line / lam - 1.0))
    slope, sound = heat_mode_fit(t, a, line, om, gam)
    print(f"phase {p}: fit {-slope / lam:.4f}, straight line {-line / lam:.4f}, sound {sound:.3f}")
    assert abs(-slope / lam - 1.0) < 0.01, ("fit with sound", -slope / lam)
    assert abs(sound - 0.12) < 0.02, ("sound fraction", sound)
assert worst > 0.03, ("a straight line would do as well; the test no longer tests", worst)
# The ln(1/k) fit of the means at several k (tail_fit): an exact line a + b ln(1/k) comes back.
from md_transport import tail_fit
by_k = [{"k": k, "mean": 1.2 + 0.05 * np.log(1 / k), "standard_error": 0.01}
        for k in (0.1, 0.05, 0.02)]
fit = tail_fit(by_k, 0.061, 1.3)
assert abs(fit["slope"] - 0.05) < 1e-12 and fit["chi2"] < 1e-20, fit
assert abs(fit["crossover_wavelength"] - 2 * np.pi / np.exp((1.2 - 1.3) / 0.05)) < 1e-9, fit
by_k[0]["standard_error"] = None
assert tail_fit(by_k, 0.061, 1.3) is None
import math
from md_transport import kappa_wave_tail, theory
th = theory(0.2)
for l1, l2 in ((2, 8), (4, 16)):
    slope = (kappa_wave_tail(0.2, 3000.0, l1) - kappa_wave_tail(0.2, 3000.0, l2)) / math.log(l2 / l1)
    print(f"kappa_wave_tail, L = 3000, l = {l1}..{l2}: slope {slope:.4f}, closed form "
          f"{th['kappa_tail_slope']:.4f} (heat-shear alone {th['kappa_tail_slope_heat_shear']:.4f})")
    assert abs(slope / th["kappa_tail_slope"] - 1) < 0.05, slope
from md_transport import eta_wave_tail
for l1, l2 in ((4, 16), (8, 32)):  # (2, 8): the box's discreteness at q ~ k still shows (-10%)
    slope = (eta_wave_tail(0.2, 3000.0, l1) - eta_wave_tail(0.2, 3000.0, l2)) / math.log(l2 / l1)
    print(f"eta_wave_tail, L = 3000, l = {l1}..{l2}: slope {slope:.4f}, closed form "
          f"{th['eta_tail_slope']:.4f} (shear pair {th['eta_tail_slope_shear']:.4f})")
    assert abs(slope / th["eta_tail_slope"] - 1) < 0.05, slope
# Without the dephasing the sound pairs count in full, their Green-Kubo weights (twice theory()'s
# wave slopes): a check of the sums' angular couplings and normalisation.
for name, tail in (("eta", eta_wave_tail), ("kappa", kappa_wave_tail)):
    d = [tail(0.2, 3000.0, l, split=True, dephase=False)[1] for l in (8, 32)]
    slope = (d[0] - d[1]) / math.log(4)
    full = 2 * th[name + "_tail_slope_sound"]
    print(f"{name}'s sound pair without dephasing: slope {slope:.5f}, Green-Kubo weight {full:.5f}")
    assert abs(slope / full - 1) < 0.05, slope
# same_index_pairs: one mode index in two boxes gives the md's rise (means' difference, its
# standard error) beside mode coupling's; indices in one box only give nothing.
from md_transport import same_index_pairs
runs = [{"mode_index": 1, "box_side_sigma": L, "ratio": v}
        for L, vs in ((198.0, (1.50, 1.54)), (396.0, (1.60, 1.62, 1.64))) for v in vs]
runs.append({"mode_index": 3, "box_side_sigma": 198.0, "ratio": 1.5})
(d,) = same_index_pairs(runs, "kappa", 0.2)
assert d["mode_index"] == 1 and d["runs"] == [2, 3], d
assert abs(d["md"] - 0.10) < 1e-12, d
assert abs(d["standard_error"] - math.hypot(0.02, 0.02 / math.sqrt(3))) < 1e-12, d
assert abs(d["mode_coupling"] - (kappa_wave_tail(0.2, 396.0, 1) - kappa_wave_tail(0.2, 198.0, 1))) < 1e-12
assert d["mode_coupling_not_dephased"] > d["mode_coupling"] > 0, d
from md_transport import heat_capacity_p, heat_wave_in_time
n, cp, kappa0 = 0.8 / math.pi, heat_capacity_p(0.2), 2 / math.sqrt(math.pi)
for L, l in ((99.08, 1), (99.08, 2)):  # at l = 2 some pairs outlive the wave
    a = (2 * math.pi * l / L) ** 2 / (n * cp)
    c = heat_wave_in_time(0.2, L, l, 1.45, 100.0, 0.5, q_max=0.05)  # no pair this short
    assert np.abs(c - np.exp(-a * 1.45 * kappa0 * 0.5 * np.arange(len(c)))).max() < 1e-12
    c = heat_wave_in_time(0.2, L, l, 1.45, 2000.0 / l**2, 0.25)
    integral = 0.25 * (c.sum() - 0.5 * (c[0] + c[-1]))
    markov = 1.45 + kappa_wave_tail(0.2, L, l)
    print(f"heat_wave_in_time, L = {L}, l = {l}: integral x k^2 kappa/(n c_p) - 1 = "
          f"{integral * a * markov * kappa0 - 1:.2e}")
    assert abs(integral * a * markov * kappa0 - 1) < 1e-4 and c[-1] < 1e-9
    # From the lattice's populations (heat density 1/c_p, sounds 1 - 1/c_p, refilling): with no
    # pair the same exponential; with pairs less memory at first, so a slower decay, by 0.3-2%
    # over the first lifetime (0.4% and 0.7% here), less later as the modes refill.
    c0 = heat_wave_in_time(0.2, L, l, 1.45, 100.0, 0.5, q_max=0.05, lattice=True)
    assert np.abs(c0 - np.exp(-a * 1.45 * kappa0 * 0.5 * np.arange(len(c0)))).max() < 1e-12
    cl = heat_wave_in_time(0.2, L, l, 1.45, 2000.0 / l**2, 0.25, lattice=True)
    assert (cl[1:] > c[1:]).all()
    t, life = 0.25 * np.arange(len(c)), 1.0 / (a * markov * kappa0)
    def rate_ratio(t0, t1):
        m = (t >= t0) & (t <= t1)
        return np.polyfit(t[m], np.log(cl[m]), 1)[0] / np.polyfit(t[m], np.log(c[m]), 1)[0]
    early, late = rate_ratio(4.0, life), rate_ratio(life, 2.0 * life)
    print(f"lattice start, l = {l}: rate / equilibrium's {early:.4f} (first lifetime), {late:.4f} (second)")
    assert 0.98 < early < 0.997 and early < late < 1.0
print("ok")
PY
