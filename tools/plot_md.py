#!/usr/bin/python3
"""Plots of an md run (results.h5 in OUT_DIR):

  fig1-snapshots.png   per snapshot (one column each, paper Fig. 1): the disks, and below them
                       the density coarse-grained to boxes of ~10 sigma with the boxes' mean
                       velocity as arrows (the vortices); axes in sigma. A snapshot of the
                       square-lattice start shows a corner of it, disks to scale
  fig2-energy.png      E/E0 against collisions per particle with the HCS law of the run's
                       collision model (paper Fig. 2 left); the end of the HCS, where E first
                       deviates from the law by more than 10%, is marked by a dashed line.
                       For viscoelastic disks the second-order cooling law of physics.md s.4
                       (which the MD follows in the HCS, tests/md/test_md.cpp) is drawn too,
                       and the end of the HCS is measured against it.

usage: /usr/bin/python3 tools/plot_md.py OUT_DIR
"""
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from results_h5 import open_run, resolved_case, snapshot_titles, text  # noqa: E402


def second_order(C, delta):
    """T/T0 from d lnT/dC = -(1.2936 d' - 1.8521 d'^2), d' = 2^(1/10) delta (T/T0)^(1/10)."""
    lnT, c, out, h = 0.0, 0.0, [], 0.05
    for target in C:
        while c < target:
            dp = 2 ** 0.1 * delta * np.exp(0.1 * lnT)
            lnT -= h * (1.2936 * dp - 1.8521 * dp * dp)
            c += h
        out.append(np.exp(lnT))
    return np.array(out)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = pathlib.Path(sys.argv[1])
    made = []
    with open_run(out, "md", "plot_md", plot_hint=True) as f:
        case, model = text(f.attrs["case"]), text(f.attrs["collision_model"])
        L = float(f.attrs["box_side_sigma"])
        snaps = [f["snapshots"][k] for k in sorted(f["snapshots"])]
        if snaps:
            n_disks = float(f.attrs["N"])
            boxes = int(min(32, max(8, round(L / 10.0))))  # ~10 sigma, 8-32 per side
            cols = len(snaps)
            fig, axes = plt.subplots(2, cols, figsize=(3.0 * cols, 6.2), squeeze=False)
            size = max(0.2, 2e4 / n_disks)
            # A snapshot of the square lattice start (C = 0) drawn whole aliases into a moire
            # at this resolution: its top panel shows a corner, the disks to scale, instead.
            lattice = resolved_case(f).get("md", {}).get("initial", {}).get("kind") == "lattice"
            titles = snapshot_titles(f, snaps)
            for q, g in enumerate(snaps):
                x, y, vx, vy = g["x"][:], g["y"][:], g["vx"][:], g["vy"][:]
                top, bottom = axes[0, q], axes[1, q]
                corner = L if not (lattice and g.attrs["collisions"] == 0) else min(L, 20.0)
                if corner < L:
                    inside = (x < corner + 1) & (y < corner + 1)
                    top.add_collection(EllipseCollection(
                        np.ones(inside.sum()), np.ones(inside.sum()), np.zeros(inside.sum()),
                        units="xy", offsets=np.column_stack([x[inside], y[inside]]),
                        offset_transform=top.transData, facecolors="k"))
                    titles[q] += f": the lattice, a {corner:.0f} sigma corner"
                else:
                    top.scatter(x, y, s=size, c="k", marker=".", linewidths=0, rasterized=True)
                top.set_title(titles[q], fontsize=9)
                edges = np.linspace(0.0, L, boxes + 1)
                count, _, _ = np.histogram2d(y, x, bins=(edges, edges))
                px, _, _ = np.histogram2d(y, x, bins=(edges, edges), weights=vx)
                py, _, _ = np.histogram2d(y, x, bins=(edges, edges), weights=vy)
                nu = count / (n_disks / boxes**2)
                im = bottom.imshow(nu, origin="lower", extent=(0, L, 0, L), cmap="viridis",
                                   vmin=0.0, vmax=max(2.0, float(nu.max())))
                with np.errstate(invalid="ignore", divide="ignore"):
                    ux, uy = np.where(count > 0, px / count, 0.0), np.where(count > 0, py / count, 0.0)
                rms = np.sqrt(np.mean(vx**2 + vy**2))
                centres = 0.5 * (edges[1:] + edges[:-1])
                bottom.quiver(centres, centres, ux / rms, uy / rms, color="w", scale=4.0,
                              width=0.006)
                bottom.set_title("density, mean velocity", fontsize=8)
                for ax, side in ((top, corner), (bottom, L)):
                    ax.set_xlim(0, side)
                    ax.set_ylim(0, side)
                    ax.set_aspect("equal")
                    ax.tick_params(labelsize=7)
                    ax.set_xlabel(r"$x/\sigma$", fontsize=8)
                top.set_ylabel(r"$y/\sigma$", fontsize=8)
                bottom.set_ylabel(r"$y/\sigma$", fontsize=8)
            fig.colorbar(im, ax=list(axes[1]), shrink=0.8, label=r"$n/n_h$ (boxes of %.1f sigma)" % (L / boxes))
            fig.suptitle(f"{case}: {n_disks:.0f} disks, box {L:.1f} sigma (cf. paper Fig. 1)\n"
                         "arrows: box velocity / rms speed", fontsize=10)
            fig.savefig(out / "fig1-snapshots.png", dpi=130)
            made.append("fig1-snapshots.png")
            plt.close(fig)
        s = f["series"]
        C, E, law = s["collisions"][:], s["E"][:], s["E_HCS_at_collisions"][:]
        e0 = E[0]
        fig, ax = plt.subplots(figsize=(6, 4.2))
        mask = C > 0
        ax.loglog(C[mask], E[mask] / e0, label="MD")
        ax.loglog(C[mask], law[mask] / law[0], "k-.", label="HCS law of the paper" if model == "viscoelastic" else "Haff law")
        reference = law[mask] / law[0]
        if model == "viscoelastic":
            reference = second_order(C[mask], float(f.attrs["delta"]))
            ax.loglog(C[mask], reference, "r:", label="second-order cooling")
        dev = np.nonzero(np.abs(E[mask] / e0 / reference - 1) > 0.1)[0]
        if dev.size:
            ax.axvline(C[mask][dev[0]], color="grey", ls="--", lw=0.8, label=f"end of HCS (10%): C = {C[mask][dev[0]]:.0f}")
        ax.set_xlabel("collisions per particle")
        ax.set_ylabel(r"$E/E_0$")
        ax.legend(fontsize=8)
        ax.set_title(f"{case}: energy (cf. paper Fig. 2, left)", fontsize=9)
        fig.tight_layout()
        fig.savefig(out / "fig2-energy.png", dpi=130)
        made.append("fig2-energy.png")
        plt.close(fig)
    for m in made:
        print(out / m)


if __name__ == "__main__":
    main()
