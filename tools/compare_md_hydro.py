#!/usr/bin/python3
"""The same gas by MD and by hydro, compared at equal physical time.

usage: /usr/bin/python3 tools/compare_md_hydro.py MD_DIR HYDRO_DIR [--png FILE] [--json FILE]

MD_DIR holds an md run and HYDRO_DIR a hydro run (results.h5 in each) of the same gas:
the same gas.* and collision.* keys (else it refuses, naming the keys). It names hydro's
transport model (prl2004 makes the vortex phase last ~10x longer than the md's; enskog
follows the md: docs/md-vs-hydro.md). It prints, and
writes to --json (default HYDRO_DIR/../compare-md-hydro.json):

  - at physical times t = 10, 100, ... (decades within both runs): E/E0, E/E_HCS(t) (the
    HCS law at the same time, physics.md s.3) and the collisions per particle C of each;
  - the peak of E/E_HCS(t) in each, and where;
  - the cluster milestones of each (summary.json milestones_collisions, from the density
    variance coarse-grained to the same boxes on both sides, output.coarse_grain): when
    clusters form, peak (and the peak variance) and dissolve, in C and in physical time;
  - the density variance of each at the md run's snapshots (md: of its coarse-grained
    field nu, if output.fields_grid was set), at the snapshot's time.

Why time and not C: the two C are not the same clock. The md counts every collision;
hydro, like the paper's hydro run ("the number of collisions was computed using the
average temperature", Fig. 3), integrates the collision frequency of the mean temperature,
which misses the extra collisions in dense clusters. So "70 000 collisions per particle"
is a different physical time in each. It draws --png (default
HYDRO_DIR/../compare-md-hydro.png): E/E_HCS(t) and C(t) of both.
"""
import argparse
import json
import pathlib
import sys
import tomllib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from results_h5 import open_run, text  # noqa: E402


def gas_keys(f):
    """The resolved case's gas.* and collision.* keys, flattened, without the closure of the
    hydro's Enskog terms (gas.pair_correlation: the md has no such key)."""
    case = tomllib.loads(text(f.attrs["resolved_case"]))
    return {f"{section}.{k}": v for section in ("gas", "collision")
            for k, v in case.get(section, {}).items() if f"{section}.{k}" != "gas.pair_correlation"}


def log_interp(x, xs, ys):
    """ys at x, linear in log x and log y (both series positive)."""
    return float(np.exp(np.interp(np.log(x), np.log(xs), np.log(ys))))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("md_dir", type=pathlib.Path)
    ap.add_argument("hydro_dir", type=pathlib.Path)
    ap.add_argument("--png", type=pathlib.Path, default=None)
    ap.add_argument("--json", type=pathlib.Path, default=None)
    args = ap.parse_args()
    png = args.png or args.hydro_dir.parent / "compare-md-hydro.png"
    out_json = args.json or args.hydro_dir.parent / "compare-md-hydro.json"
    md, hd = (open_run(args.md_dir, "md", "compare_md_hydro"),
              open_run(args.hydro_dir, "hydro", "compare_md_hydro"))
    km, kh = gas_keys(md), gas_keys(hd)
    differ = sorted(k for k in set(km) | set(kh) if km.get(k) != kh.get(k))
    if differ:
        sys.exit("compare_md_hydro: the two runs are not of the same gas ("
                 + ", ".join(f"{k} = {km.get(k)} against {kh.get(k)}" for k in differ) + ")")

    ms, hs = md["series"], hd["series"]
    # Rows after the first (t = 0), so that logarithms are defined.
    mt, mC = ms["time"][1:], ms["collisions"][1:]
    mE = ms["E"][1:] / ms["E"][0]
    mR = mE / ms["E_HCS_at_time"][1:]
    ht, hC, hE, hR = (hs[k][1:] for k in ("time", "collisions", "E_over_E0", "E_over_E_HCS"))
    hvar = hs["density_variance"][1:]
    t_lo, t_hi = max(mt[0], ht[0]), min(mt[-1], ht[-1])

    rows = []
    t = 10.0 ** np.ceil(np.log10(t_lo))
    while t <= t_hi:
        rows.append({"time": t,
                     "md": {"E_over_E0": log_interp(t, mt, mE), "E_over_E_HCS": log_interp(t, mt, mR),
                            "collisions": float(np.interp(t, mt, mC))},
                     "hydro": {"E_over_E0": log_interp(t, ht, hE), "E_over_E_HCS": log_interp(t, ht, hR),
                               "collisions": float(np.interp(t, ht, hC))}})
        t *= 10.0
    # hydro's transport model decides how long the vortex phase lasts (docs/md-vs-hydro.md).
    tr = tomllib.loads(text(hd.attrs["resolved_case"]))["hydro"]["transport"]
    transport = tr["model"] + "".join(  # with hydro.transport.eta_scale, kappa_scale if not 1
        f", {c} x {tr[c + '_scale']:g}" for c in ("eta", "kappa") if tr.get(c + "_scale", 1.0) != 1.0)
    print(f"{args.md_dir} (md) against {args.hydro_dir} (hydro, transport model {transport}), "
          "at equal physical time t "
          "(units sigma sqrt(m/T0)):")
    print(f"{'t':>9} | {'md E/E0':>10} {'E/E_HCS':>9} {'C':>8} | {'hydro E/E0':>10} {'E/E_HCS':>9} {'C':>8}")
    for r in rows:
        a, b = r["md"], r["hydro"]
        print(f"{r['time']:9.0e} | {a['E_over_E0']:10.3e} {a['E_over_E_HCS']:9.3g} {a['collisions']:8.0f} |"
              f" {b['E_over_E0']:10.3e} {b['E_over_E_HCS']:9.3g} {b['collisions']:8.0f}")

    peaks = {}
    for name, t_, C_, R_ in (("md", mt, mC, mR), ("hydro", ht, hC, hR)):
        k = int(np.argmax(R_))
        peaks[name] = {"E_over_E_HCS": float(R_[k]), "time": float(t_[k]), "collisions": float(C_[k])}
    ends = {"md": {"time": float(mt[-1]), "collisions": float(mC[-1])},
            "hydro": {"time": float(ht[-1]), "collisions": float(hC[-1])}}
    for name in ("md", "hydro"):
        p, e = peaks[name], ends[name]
        print(f"{name}: E/E_HCS(t) peaks at {p['E_over_E_HCS']:.3g} at t = {p['time']:.3g} "
              f"(C = {p['collisions']:.0f}); the run ends at t = {e['time']:.3g}, C = {e['collisions']:.0f}")

    # The cluster milestones, coarse-grained at one physical scale on both sides.
    summaries = {name: json.loads((d / "summary.json").read_text())
                 for name, d in (("md", args.md_dir), ("hydro", args.hydro_dir))}
    cg = {name: s_.get("coarse_grain", {}).get("boxes_per_side") for name, s_ in summaries.items()}
    milestones = {}
    print(f"cluster milestones (density variance over {cg['md']} x {cg['md']} boxes in md, "
          f"{cg['hydro']} x {cg['hydro']} in hydro; collisions per particle C, time t):")
    if cg["md"] != cg["hydro"]:
        print("  note: the two runs were coarse-grained to different boxes (output.coarse_grain)")
    for key in ("clusters_form", "density_variance_peak", "clusters_dissolved"):
        row = {}
        for name, t_, C_ in (("md", ms["time"][:], ms["collisions"][:]),
                             ("hydro", hs["time"][:], hs["collisions"][:])):
            c = summaries[name].get("milestones_collisions", {}).get(key)
            row[name] = None if c is None else {"collisions": c, "time": float(np.interp(c, C_, t_))}
        milestones[key] = row
        cells = [("never (or not known)" if v is None
                  else f"C = {v['collisions']:.4g}, t = {v['time']:.3g}") for v in row.values()]
        print(f"  {key:<24} md {cells[0]:<28} hydro {cells[1]}")
    for name in ("md", "hydro"):
        v = summaries[name].get("milestones_collisions", {}).get("density_variance_peak_value")
        milestones.setdefault("density_variance_peak_value", {})[name] = v
    peak = ["not known" if v is None else f"{v:.3g}"
            for v in milestones["density_variance_peak_value"].values()]
    print(f"  {'peak variance':<24} md {peak[0]:<28} hydro {peak[1]}")

    variance = []
    for key in sorted(md["snapshots"]):
        s = md["snapshots"][key]
        if "nu" not in s:
            continue
        t = float(s.attrs["time"])
        row = {"md_collisions": float(s.attrs["collisions"]), "time": t,
               "md": float(np.var(s["nu"][:]))}
        if ht[0] <= t <= ht[-1]:
            row["hydro"] = log_interp(t, ht, hvar)
            row["hydro_collisions"] = float(np.interp(t, ht, hC))
        variance.append(row)
    if variance:
        print("density variance at the md snapshots (md: its coarse-grained nu; hydro: at the same t):")
        for v in variance:
            h = (f"hydro {v['hydro']:.3g} (C = {v['hydro_collisions']:.0f})" if "hydro" in v
                 else "hydro: outside its run")
            print(f"  md C = {v['md_collisions']:.0f}, t = {v['time']:.3g}: md {v['md']:.3g}, {h}")

    out_json.write_text(json.dumps({"md_dir": str(args.md_dir), "hydro_dir": str(args.hydro_dir),
                                    "hydro_transport_model": tr["model"],
                                    "hydro_transport_scales": {c: tr.get(c + "_scale", 1.0)
                                                               for c in ("eta", "kappa")},
                                    "at_time": rows, "peak_E_over_E_HCS": peaks, "ends": ends,
                                    "cluster_milestones": milestones,
                                    "density_variance": variance}, indent=2) + "\n")
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.2))
    ax1.loglog(mt, mR, label="md")
    ax1.loglog(ht, hR, label="hydro")
    ax1.set_xlabel("t  [sigma sqrt(m/T0)]")
    ax1.set_ylabel("E / E_HCS(t)")
    ax1.legend()
    ax2.loglog(mt, mC, label="md: every collision")
    ax2.loglog(ht, hC, label="hydro: at the mean temperature")
    ax2.set_xlabel("t  [sigma sqrt(m/T0)]")
    ax2.set_ylabel("collisions per particle C")
    ax2.legend()
    fig.suptitle(f"{text(md.attrs['case'])} against {text(hd.attrs['case'])} (transport model "
                 f"{transport}), equal physical time")
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    print(f"wrote {png} and {out_json}")


if __name__ == "__main__":
    main()
