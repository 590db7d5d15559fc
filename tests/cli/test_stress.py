#!/usr/bin/python3
"""The stress-* cases in cases/, each in a reduced form (docs/hydro.md and docs/md.md,
"Stress cases", give the full runs), with explicit and IMEX stepping for hydro. Each run
must end as its row below says (exit 0 and "completed", or exit 1 and the status's expected
beginning), and its outputs must hold up to its end: no NaN; nu and Theta positive; local
packing below the closure's limit (except the state a packing failure keeps, which passed
it); mass conserved to 1e-10 and momentum to 1e-13 of the mass (hydro); momentum zero to
round-off and disks never overlapping (md); the energy never increasing (from row to row by
no more than round-off, 1e-12, for fixed steps and md; by no more than the relative tolerance,
1e-4, for IMEX, whose error in the energy near a blow-up reaches 7e-5 per row on stress-8x8).

usage: test_stress.py VISCOGAS_BINARY [NAME_FILTER]"""
import json
import math
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np

RTOL = 1e-4
IMEX = ['--set', 'hydro.integrator="arkode_imex"', '--set', f'hydro.rtol={RTOL}',
        '--set', 'hydro.atol=1e-6']
COMPLETED = "completed"
NONFINITE = "failed: non-finite state"       # the density heat flux's blow-up in hot voids
PACKING = "failed: local packing"  # the guard, or a blow-up past hexagonal close packing
STALL = "failed: the time step collapsed"   # hydro.min_step_ratio
COLLAPSE = "failed: inelastic collapse"

# case, --set overrides of the reduced form, {stepping: expected status}
RUNS = [
    ("stress-gamma0.1", ["hydro.end.value=150"], {"explicit": COMPLETED, "imex": COMPLETED}),
    ("stress-gamma0.3", [], {"explicit": NONFINITE, "imex": STALL}),
    ("stress-eps0.5-hd", [], {"explicit": PACKING, "imex": STALL}),
    ("stress-eps0.5-md", ["md.end.value=100"], {"md": COMPLETED}),
    ("stress-eps0.5-md", ["md.end.value=100", "md.tc=0"], {"md": COLLAPSE}),
    ("stress-dense", ["hydro.end.value=100"], {"explicit": COMPLETED, "imex": COMPLETED}),
    ("stress-vacuum", ["hydro.end.value=500"], {"explicit": COMPLETED, "imex": COMPLETED}),
    ("stress-box4x", ["hydro.end.value=200"], {"explicit": COMPLETED, "imex": COMPLETED}),
    ("stress-shear0.99", ["hydro.end.value=3000"], {"explicit": COMPLETED, "imex": COMPLETED}),
    ("stress-collapse-k0.02", [], {"explicit": PACKING, "imex": PACKING}),
    ("stress-8x8", [], {"explicit": NONFINITE, "imex": STALL}),
    ("stress-long-16x16", [], {"explicit": COMPLETED}),
    ("stress-long-16x16", ["hydro.end.value=20000"], {"imex": COMPLETED}),
]
LIMITS = {"henderson": 1.0, "torquato": 0.82}  # physics::packing_limit


def check_hydro(d, j, case_text, energy_tolerance):
    s = h5py.File(os.path.join(d, "results.h5"), "r")["series"]
    cols = {k: s[k][:] for k in s.keys()}
    for k, v in cols.items():
        assert np.all(np.isfinite(v)), f"series/{k} holds a non-finite value"
    assert np.all(cols["nu_min"] > 0) and np.all(cols["theta_min"] > 0), "nu or Theta <= 0"
    phi = float(case_value(case_text, "phi"))
    limit = LIMITS[case_value(case_text, "pair_correlation", "henderson").strip('"')]
    guard = j["status"].startswith("failed: local packing past the model's limit")
    nu_max = cols["nu_max"][:-1] if guard else cols["nu_max"]
    assert np.all(nu_max * phi < limit), f"local packing {nu_max.max() * phi} >= {limit}"
    m = cols["mass"]
    assert np.abs(m / m[0] - 1).max() < 1e-10, f"mass drifts by {np.abs(m / m[0] - 1).max()}"
    p = max(np.abs(cols["momentum_x"]).max(), np.abs(cols["momentum_y"]).max())
    assert p < 1e-13 * m[0], f"momentum {p} of mass {m[0]}"
    e = cols["E_over_E0"]
    # The extremes over every step include the recorded rows' and come from sound states; the
    # summary's final row is the series' last; a failed run keeps its last sound state.
    ex = j["extremes_over_run"]
    assert ex["nu_max"] >= cols["nu_max"].max() and ex["theta_min"] <= cols["theta_min"].min()
    assert ex["theta_min"] > 0 and ex["nu_min"] > 0 and math.isfinite(ex["nu_max"])
    assert j["final"]["collisions"] == cols["collisions"][-1], "final is not the last row"
    if j["status"] != COMPLETED:
        f = h5py.File(os.path.join(d, "results.h5"), "r")["failure"]
        for k in ("nu", "theta", "wx", "wy"):
            assert np.all(np.isfinite(f[k][:])), f"failure/{k} is not finite"
        assert f[k].shape == (int(case_value(case_text, "ny")), int(case_value(case_text, "nx")))
        assert f["nu"][:].min() > 0 and f["theta"][:].min() > 0, "failure/ holds nu or Theta <= 0"
        assert f.attrs["collisions"] == cols["collisions"][-1], "failure/ is not the last row"
    rise = (np.diff(e) / e[:-1]).max()
    assert rise <= energy_tolerance, f"the energy increases by {rise:.3g} in a row"
    return f"C = {cols['collisions'][-1]:.6g}, phi_max = {cols['nu_max'].max() * phi:.4g}, " \
           f"Theta_min = {cols['theta_min'].min():.3g}"


def check_md(d, j):
    s = h5py.File(os.path.join(d, "results.h5"), "r")["series"]
    e, px, py = s["E"][:], s["momentum_x"][:], s["momentum_y"][:]
    for v in (e, px, py, s["time"][:], s["collisions"][:]):
        assert np.all(np.isfinite(v)), "a non-finite value in the series"
    assert np.all(np.diff(e) <= 1e-12 * e[:-1]), "the energy increases"
    assert max(np.abs(px).max(), np.abs(py).max()) < 1e-9, "momentum not zero"
    assert j["min_separation_over_sigma"] > 1 - 1e-9, "disks overlap"
    assert np.all(np.diff(s["time"][:]) >= 0), "the clock runs backwards"
    tc = j.get("tc_model", {}).get("elastic_collisions")
    return f"C = {s['collisions'][-1]:.6g}, E/E0 = {e[-1] / e[0]:.4g}" + \
           (f", {tc} collisions made elastic by the TC model" if tc is not None else "")


def case_value(text, key, default=None):
    for line in text.splitlines():
        k, _, v = line.partition("=")
        if k.strip() == key:
            return v.split("#")[0].strip()
    return default


def main():
    binary = sys.argv[1]
    only = sys.argv[2] if len(sys.argv) > 2 else ""
    fails = 0
    with tempfile.TemporaryDirectory() as tmp:
        for case, sets, expect in RUNS:
            if only not in case:
                continue
            for stepping, status in expect.items():
                d = os.path.join(tmp, f"{case}-{stepping}-{len(sets)}")
                args = [binary, "run", case, "--out", d, "--quiet"]
                for s in sets:
                    args += ["--set", s]
                if stepping == "imex":
                    args += IMEX
                r = subprocess.run(args, capture_output=True, text=True, timeout=300)
                name = f"{case} {' '.join(sets)} ({stepping})"
                try:
                    j = json.load(open(os.path.join(d, "summary.json")))
                    want_rc = 0 if status == COMPLETED else 1
                    assert r.returncode == want_rc, f"exit {r.returncode}, expected {want_rc}"
                    assert j["status"].startswith(status), f"status {j['status'][:200]!r}"
                    text = open(os.path.join(d, "case.toml")).read()
                    what = check_md(d, j) if stepping == "md" else check_hydro(
                        d, j, text, RTOL if stepping == "imex" else 1e-12)
                    print(f"ok   {name}: {j['status'][:60]}; {what}")
                except (AssertionError, OSError, KeyError, ValueError) as e:
                    print(f"FAIL {name}: {e}\n{r.stderr[-800:]}")
                    fails += 1
    print("stress: ok" if fails == 0 else f"stress: {fails} failed")
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
