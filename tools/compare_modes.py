#!/usr/bin/python3
"""Fourier modes of md runs against hydro runs of the same gas, at equal physical time.

usage: /usr/bin/python3 tools/compare_modes.py --md MD_DIR [MD_DIR ...]
           --hydro HYDRO_DIR [HYDRO_DIR ...] [--mode L] [--png FILE] [--json FILE]

For a wave started in both (md-sound-wave and hd-sound-wave, md-shear-wave and a hydro
shear_mode case): the md runs are seeds of one case, averaged; each hydro run is one
transport model or grid. All must be of the same gas (gas.* and collision.* keys). Both
modules write the mode amplitudes of output.modes in their series (docs/outputs.md). This
compares mode L (default: md.initial.mode_index of the first md run) in physical units:
  |rho_k|   the relative density amplitude;
  |u_par|   the longitudinal velocity amplitude, md: w_par sqrt(2 E/m), hydro: w_par v_T,h;
  |u_perp|  the same for the shear velocity.
It prints them at a dozen times, then rms(hydro - md) / rms(md) of each that hydro holds
(the md's mean; each md seed alone in brackets: its scatter). The md's amplitudes carry
thermal noise of ~sqrt(2/N) (0.014 at N = 1e4), and the mean of |.| over seeds does not
average it away: late in a decay the md stays at that floor while hydro falls below it. It draws --png (default
HYDRO_DIR/../compare-modes.png: the three against t) and writes --json
(default .../compare-modes.json).
"""
import argparse
import json
import pathlib
import sys
import tomllib

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from compare_md_hydro import gas_keys  # noqa: E402
from results_h5 import open_run, text  # noqa: E402

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

QUANTITIES = ("rho", "u_par", "u_perp")


def read(path, module, mode):
    f = open_run(path, module, "compare_modes")
    case = tomllib.loads(text(f.attrs["resolved_case"]))
    s = f["series"]
    modes = list(s["mode_index"][:]) if "mode_index" in s else []
    if mode not in modes:
        sys.exit(f"compare_modes: {path}: output.modes = {modes} lacks mode {mode}")
    j = modes.index(mode)
    m = case["gas"]["mass"]
    t = s["time"][:]
    if module == "md":
        speed = np.sqrt(2.0 * s["E"][:] / m)  # the md's w is u over sqrt(2 E/m)
    else:
        speed = np.sqrt(2.0 * case["gas"]["T0"] * s["T_h_over_T0"][:] / m)  # v_T,h
    run = {"path": str(path), "case": text(f.attrs["case"]), "keys": gas_keys(f), "t": t,
           "rho": s["rho_k"][:, j], "u_par": s["w_par"][:, j] * speed,
           "u_perp": s["w_perp"][:, j] * speed, "resolved": case}
    f.close()
    return run


def rms_ratio(x, ref):
    return float(np.sqrt(np.mean((x - ref) ** 2)) / np.sqrt(np.mean(ref ** 2)))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--md", nargs="+", required=True, type=pathlib.Path, metavar="MD_DIR")
    ap.add_argument("--hydro", nargs="+", required=True, type=pathlib.Path, metavar="HYDRO_DIR")
    ap.add_argument("--mode", type=int, help="wave index l (default: the md's md.initial.mode_index)")
    ap.add_argument("--png", type=pathlib.Path)
    ap.add_argument("--json", type=pathlib.Path)
    args = ap.parse_args()

    mode = args.mode
    if mode is None:
        f = open_run(args.md[0], "md", "compare_modes")
        case = tomllib.loads(text(f.attrs["resolved_case"]))
        mode = int(case.get("md", {}).get("initial", {}).get("mode_index", 1))
        f.close()
    mds = [read(p, "md", mode) for p in args.md]
    hds = [read(p, "hydro", mode) for p in args.hydro]
    for r in mds[1:] + hds:
        if r["keys"] != mds[0]["keys"]:
            diff = sorted(k for k in set(r["keys"]) | set(mds[0]["keys"])
                          if r["keys"].get(k) != mds[0]["keys"].get(k))
            sys.exit(f"compare_modes: {r['path']} is not of the same gas as {mds[0]['path']} "
                     f"({', '.join(diff)} differ)")

    t_end = min([r["t"][-1] for r in mds + hds])
    t = mds[0]["t"][mds[0]["t"] <= t_end]
    mean = {q: np.mean([np.interp(t, r["t"], r[q]) for r in mds], axis=0) for q in QUANTITIES}
    at = {r["path"]: {q: np.interp(t, r["t"], r[q]) for q in QUANTITIES} for r in hds}

    def label(r):
        return f"{r['case']} ({r['resolved']['hydro']['transport']['model']})"

    print(f"mode l = {mode}: the mean of {len(mds)} md run(s) against {len(hds)} hydro run(s), "
          "at equal physical time t")
    head = f"{'t':>7} | {'md rho':>7} {'u_par':>7} {'u_perp':>7}"
    for i, r in enumerate(hds):
        head += f" | h{i + 1} rho {'u_par':>7} {'u_perp':>7}"
    print(head)
    for tt in np.linspace(t[0], t[-1], 12):
        i = int(np.argmin(np.abs(t - tt)))
        row = f"{t[i]:7.3g} | {mean['rho'][i]:7.4f} {mean['u_par'][i]:7.4f} {mean['u_perp'][i]:7.4f}"
        for r in hds:
            v = at[r["path"]]
            row += f" | {v['rho'][i]:7.4f} {v['u_par'][i]:7.4f} {v['u_perp'][i]:7.4f}"
        print(row)
    results = []
    for i, r in enumerate(hds):
        entry = {"hydro_dir": r["path"], "label": label(r), "rms_over_md": {}, "per_md_run": {}}
        parts = []
        for q in QUANTITIES:
            if max(np.max(np.abs(at[h["path"]][q])) for h in hds) < 1e-9:
                continue  # no hydro run holds it: only the md's thermal noise
            entry["rms_over_md"][q] = rms_ratio(at[r["path"]][q], mean[q])
            entry["per_md_run"][q] = [rms_ratio(at[r["path"]][q], np.interp(t, m["t"], m[q]))
                                      for m in mds]
            seeds = entry["per_md_run"][q]
            parts.append(f"{q} {entry['rms_over_md'][q]:.3f} "
                         f"[{min(seeds):.2f}-{max(seeds):.2f}]")
        results.append(entry)
        print(f"h{i + 1} = {r['path']}, {label(r)}: rms(hydro - md)/rms(md): " + ", ".join(parts))

    base = args.hydro[0].parent
    out_json = args.json or base / "compare-modes.json"
    out_json.write_text(json.dumps({"mode": mode, "md_dirs": [r["path"] for r in mds],
                                    "hydro": results}, indent=2) + "\n")
    png = args.png or base / "compare-modes.png"
    fig, axes = plt.subplots(1, 3, figsize=(14, 4))
    for ax, q in zip(axes, QUANTITIES):
        for m in mds:
            ax.plot(m["t"], m[q], color="0.75", lw=0.6)
        ax.plot(t, mean[q], color="k", lw=1.5, label=f"md, mean of {len(mds)}")
        for r in hds:
            ax.plot(r["t"], r[q], lw=1.2, label=label(r))
        ax.set_xlabel("t  [sigma sqrt(m/T0)]")
        ax.set_title(f"|{q}| of mode l = {mode}")
        ax.set_xlim(0, t_end)
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    print(f"wrote {png} and {out_json}")


if __name__ == "__main__":
    main()
