#!/usr/bin/python3
"""One HTML page for a set of runs: the reproduction of Brilliantov, Saluena, Schwager,
Poeschel, PRL 2004, "Transient structures in a granular gas".

    tools/report.py OUT_DIR... [--html FILE]

Each OUT_DIR is a run directory (it holds summary.json) or a directory of them (out/ after
tools/main.sh). The page has one section per figure of the paper (Figs. 1-5) with the plots
of the runs it fits (the PNGs that tools/plot_*.py wrote beside each run, embedded, so the
page needs no other file and no network), what the paper shows and what the runs show; a
table of the paper's numbers beside ours, each of ours read from a run's summary.json (the
cell names the run and the key: data-run, data-key); and every run's provenance. Default
output: report.html in the first OUT_DIR. Docs: docs/outputs.md, "The reproduction report".
"""
import argparse
import base64
import html
import json
import math
import pathlib
import sys

# The figures: which plot of which runs, what the paper shows.
FIGURES = [
    ("Fig. 1", "MD snapshots of the cooling gas",
     [("md", "fig1-snapshots.png")],
     "MD of 1e5 disks: clusters appear in the homogeneous gas, grow to the system size, and "
     "dissolve (snapshots at C = 200, 800, 7500, 20 000, 70 000 collisions per particle)."),
    ("Fig. 2", "Energy against time: the modified Haff law and the departure from it",
     [("md", "fig2-energy.png"), ("hydro", "fig2-energy.png")],
     "E/E0 follows the modified Haff law of viscoelastic particles, (1 + t/tau0)^(-5/3), "
     "while the gas is homogeneous, and lies above it once clusters and vortices form; MD "
     "(left) and hydro (right) agree."),
    ("Fig. 3", "Hydro density snapshots",
     [("hydro", "fig3-density.png")],
     "The hydrodynamic equations from random initial conditions: density inhomogeneities "
     "(clusters) appear and eventually dissolve."),
    ("Fig. 4", "One shear mode: linear theory against full hydro",
     [("linear", "fig4-shear.png"), ("hydro", "fig4-shear.png")],
     "A single shear mode with k below k_perp* first grows, then decays (Eq. 14); full "
     "hydro follows the closed form while the amplitude is small."),
    ("Fig. 5", "The shear mode drives the longitudinal modes",
     [("hydro", "fig5-modes.png")],
     "Through the nonlinear terms the shear mode excites w_par and the density mode rho_k "
     "at twice its wave number."),
]


def load_runs(dirs):
    runs = []
    for d in map(pathlib.Path, dirs):
        cands = [d] if (d / "summary.json").exists() else sorted(
            p for p in d.iterdir() if (p / "summary.json").exists())
        for r in cands:
            runs.append((r, json.load(open(r / "summary.json"))))
    return runs


def get(summary, key):
    v = summary
    for part in key.split("."):
        if isinstance(v, list):
            v = v[int(part)]
        else:
            v = v.get(part) if isinstance(v, dict) else None
        if v is None:
            return None
    return v


def fmt(v):
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "never"
    if isinstance(v, float):
        return f"{v:.6g}"
    return html.escape(str(v))


def number_rows(by_case):
    """(quantity, run case, key in summary.json, the paper's value, remark) per row; rows of
    runs not in the set are left out."""
    hydro_paper = "prl2004-hd"
    md = "md-quick" if "md-quick" in by_case else "prl2004-md"
    rows = [
        ("number density n (sigma^-2)", "linear-shear", "parameters.n", "0.254648",
         "from phi = 0.2 (physics.md s.1)"),
        ("contact value g2", "linear-shear", "parameters.g2", "1.425781", "Henderson's, phi = 0.2"),
        ("collision frequency omega0", "linear-shear", "parameters.omega0", "1.287057",
         "Enskog, T0 = 1"),
        ("mean free path l0 (sigma)", "linear-shear", "parameters.l0", "1.098796", ""),
        ("dissipation delta", "linear-shear", "parameters.delta", "gamma/C1 = 0.0500", ""),
        ("k_perp* = sqrt(2 q0 delta)", "linear-shear", "k_perp_star", "0.1316",
         "the paper's formula"),
        ("k_par*(0): root of det M_k", "linear-modes", "k_par_star.0.det_root",
         "(Eq. kparal below)", "docs/linear.md"),
        ("k_par*(0) by the paper's Eq. (kparal)", "linear-modes", "k_par_star.0.paper_eq_kparal",
         "the same formula", "0.24 of the root: docs/linear.md explains why"),
        ("shear mode k = 0.03: closed-form maximum w_max", "linear-shear",
         "modes.0.closed_form_maximum.w_max", "Eq. 14's maximum", "closed form (physics.md s.6)"),
        ("shear mode k = 0.03: tau of the maximum", "linear-shear",
         "modes.0.closed_form_maximum.tau_star", "5/k^2 - 5/(2 q0 delta)", ""),
        ("hydro: E leaves the Haff law by 10% (C)", hydro_paper,
         "milestones_collisions.hcs_energy_deviates_10pc", "end of the HCS in Fig. 2",
         "docs/hydro.md, Results"),
        ("hydro: clusters form (C)", hydro_paper, "milestones_collisions.clusters_form",
         "visible at 200, clear at 800 (Fig. 3)", ""),
        ("hydro: density variance peaks (C)", hydro_paper,
         "milestones_collisions.density_variance_peak", "large clusters at 800-7500", ""),
        ("hydro: clusters dissolved (C)", hydro_paper,
         "milestones_collisions.clusters_dissolved", "present at 20 000, gone at 70 000", ""),
        ("hydro: E/E_HCS at the end", hydro_paper, "final.E_over_E_HCS",
         "E above the Haff law (Fig. 2)", ""),
        ("MD: E leaves the Haff law by 10% (C)", md,
         "milestones_collisions.hcs_energy_deviates_10pc", "end of the HCS in Fig. 2",
         "against the paper's first-order law; fig2-energy.png marks it against second-order "
         "cooling (later); md-quick: N = 1e4, a tenth of the paper's"),
        ("MD: clusters form (C)", md, "milestones_collisions.clusters_form",
         "clusters in Fig. 1 at 800", "docs/md-vs-hydro.md"),
        ("MD: density variance peaks (C)", md, "milestones_collisions.density_variance_peak",
         "system-size clusters at 7500-20 000 (N = 1e5)", ""),
        ("MD: clusters dissolved (C)", md, "milestones_collisions.clusters_dissolved",
         "dissolved at 70 000 (Fig. 1)", ""),
        ("MD: E/E_HCS at the end (at equal C)", md, "final.E_over_E_HCS_collisions",
         "E above the Haff law (Fig. 2)",
         "at equal C, which the md counts with its clusters' extra collisions: "
         "docs/md-vs-hydro.md"),
    ]
    return [r for r in rows if r[1] in by_case]


def img(path):
    data = base64.b64encode(path.read_bytes()).decode()
    return (f'<img src="data:image/png;base64,{data}" alt="{html.escape(path.name)}" '
            f'data-file="{html.escape(str(path))}">')


def series(run_dir):
    """The run's time series (results.h5 /series) as a dict of arrays, or None."""
    try:
        import h5py
        import numpy as np
        with h5py.File(run_dir / "results.h5", "r") as f:
            return {k: np.asarray(v[:]) for k, v in f["series"].items()}
    except (OSError, KeyError, ImportError):
        return None


def clusters_sentence(s, paper):
    """When the run's clusters form, peak and dissolve, beside what the paper shows."""
    m = s.get("milestones_collisions", {})
    gone = m.get("clusters_dissolved")
    end = get(s, "final.collisions") or get(s, "final.collisions_per_particle")
    return (f"{s['case']}: clusters form at C = {fmt(m.get('clusters_form'))} and the "
            f"coarse-grained density variance peaks at C = {fmt(m.get('density_variance_peak'))}; "
            + (f"they are dissolved from C = {fmt(gone)}" if gone is not None
               else f"they are not dissolved by the run's end, C = {fmt(end)}")
            + f" (the paper: {paper})")


def observed(fig, runs):
    """Sentences on what the runs show for a figure, against what the paper shows: from
    their summaries and, for the shear-mode figures, their time series."""
    words = []
    for r, s in runs:
        m = s.get("milestones_collisions", {})
        if fig == "Fig. 1" and m:
            words.append(f"{s['N']:.0f} disks, a {1e5 / s['N']:.0f}th of the paper's; "
                         + clusters_sentence(s, "clusters at 200, filaments at 800, "
                                                "system-size bands at 7 500-20 000, a "
                                                "homogeneous density at 70 000"))
        if fig == "Fig. 3" and m:
            words.append(clusters_sentence(s, "visible at 200, clear at 800, present at "
                                              "20 000, gone at 70 000"))
        if fig == "Fig. 2" and m:
            late = get(s, "final.E_over_E_HCS") or get(s, "final.E_over_E_HCS_collisions")
            law = ("the paper's first-order Haff law (the plot marks it against second-order "
                   "cooling)" if s["module"] == "md" else "the modified Haff law")
            words.append(f"{s['case']}: E leaves {law} by 10% at C = "
                         f"{fmt(m.get('hcs_energy_deviates_10pc'))}; at the end E is "
                         f"{fmt(late)} times the law's value"
                         + (", above it as in the paper" if late and late > 1 else
                            ", not above it, unlike the paper"))
        if fig == "Fig. 4" and s["module"] == "linear":
            mode = (s.get("modes") or [{}])[0]
            peak = mode.get("closed_form_maximum", {})
            words.append(f"{s['case']}: k_perp* = {fmt(s.get('k_perp_star'))} (the paper's "
                         f"sqrt(2 q0 delta)); the k = {fmt(mode.get('k'))} mode grows "
                         f"{fmt(peak.get('w_max'))}-fold to its maximum at tau = "
                         f"{fmt(peak.get('tau_star'))}; CVODE and the closed form differ by "
                         f"at most {fmt(mode.get('max_relative_deviation'))}")
        if fig in ("Fig. 4", "Fig. 5") and s["module"] == "hydro":
            t = series(r)
            if t is None or "w_perp" not in t or t["w_perp"].ndim != 2:
                continue
            if fig == "Fig. 4":
                w = t["w_perp"][:, 0]
                i = int(w.argmax())
                words.append(f"{s['case']}: the shear mode (l = 1) "
                             + (f"grows {w[i] / w[0]:.3g}-fold to its maximum at tau = "
                                f"{t['tau'][i]:.4g}, then decays" if i > 0 else
                                "decays from the start (k above k_perp*)")
                             + f" to {w[-1] / w[0]:.3g} of its start at tau = "
                               f"{t['tau'][-1]:.4g}")
            else:
                l = list(t["mode_index"])
                if 2.0 in l:
                    q = l.index(2.0)
                    wp, rho = t["w_par"][:, q], t["rho_k"][:, q]
                    words.append(f"{s['case']}: at twice the shear mode's wave number (l = 2) "
                                 f"w_par reaches {wp.max():.3g} at tau = "
                                 f"{t['tau'][wp.argmax()]:.4g} and the density mode rho_k "
                                 f"{rho.max():.3g} at tau = {t['tau'][rho.argmax()]:.4g}, from "
                                 f"zero at the start; at l = 1 both stay at round-off "
                                 f"({t['rho_k'][:, l.index(1.0)].max():.1g})" if 1.0 in l else "")
    words = [w for w in words if w]
    return "; ".join(words) + "." if words else ""


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dirs", nargs="+")
    ap.add_argument("--html", type=pathlib.Path, default=None)
    a = ap.parse_args()
    runs = load_runs(a.dirs)
    if not runs:
        sys.exit("report: no run directory (with summary.json) in " + " ".join(a.dirs))
    by_case = {s["case"]: (r, s) for r, s in runs}
    out = a.html or pathlib.Path(a.dirs[0]) / "report.html"
    h = ["<!DOCTYPE html><html><head><meta charset='utf-8'><title>viscogas: the reproduction"
         "</title><style>body{font-family:sans-serif;max-width:1100px;margin:auto}"
         "img{max-width:100%;border:1px solid #ccc;margin:4px 0}td,th{border:1px solid #ccc;"
         "padding:3px 6px}table{border-collapse:collapse}</style></head><body>",
         "<h1>Transient structures in a granular gas: the reproduction</h1>",
         "<p>Brilliantov, Salue&ntilde;a, Schwager, P&ouml;schel, PRL 2004. Runs: "
         + ", ".join(html.escape(s["case"]) for _, s in runs) + ".</p>"]
    figures_used = []
    for fig, title, wants, paper in FIGURES:
        h.append(f"<h2>{fig}: {html.escape(title)}</h2><p><b>The paper:</b> {html.escape(paper)}</p>")
        shown = []
        for module, png in wants:
            for r, s in runs:
                if s["module"] == module and (r / png).exists():
                    shown.append((r, s))
                    h.append(f"<p>{html.escape(s['case'])} ({html.escape(str(r / png))}):</p>"
                             + img(r / png))
                    figures_used.append(str(r / png))
        if shown:
            h.append(f"<p><b>What the runs show:</b> {html.escape(observed(fig, shown))}</p>")
        else:
            h.append("<p><b>No run in this set draws this figure.</b></p>")
    h.append("<h2>The paper's numbers and ours</h2><table><tr><th>quantity</th><th>ours</th>"
             "<th>run</th><th>the paper</th><th>remark</th></tr>")
    for label, case, key, paper, remark in number_rows(by_case):
        v = get(by_case[case][1], key)
        h.append(f"<tr><td>{html.escape(label)}</td><td data-run='{html.escape(case)}' "
                 f"data-key='{html.escape(key)}'>{fmt(v)}</td><td>{html.escape(case)}</td>"
                 f"<td>{html.escape(paper)}</td><td>{html.escape(remark)}</td></tr>")
    h.append("</table><h2>Provenance</h2><table><tr><th>run</th><th>status</th>"
             "<th>viscogas</th><th>command</th><th>wall s</th></tr>")
    for r, s in runs:
        h.append(f"<tr><td>{html.escape(str(r))}</td><td>{html.escape(str(s.get('status')))}</td>"
                 f"<td>{html.escape(str(s.get('viscogas_version')))}</td>"
                 f"<td>{html.escape(str(s.get('command_line')))}</td>"
                 f"<td>{fmt(s.get('wall_time_s'))}</td></tr>")
    h.append("</table></body></html>")
    out.write_text("\n".join(h))
    print(out)


if __name__ == "__main__":
    main()
