#!/usr/bin/python3
"""Plots of an md run (results.h5 in OUT_DIR):

  fig1-snapshots.png   disk positions at the snapshot collision counts (paper Fig. 1)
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
import numpy as np  # noqa: E402

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from results_h5 import open_run, text  # noqa: E402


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
            cols = min(len(snaps), 3)
            rows = (len(snaps) + cols - 1) // cols
            fig, axes = plt.subplots(rows, cols, figsize=(3.3 * cols, 3.3 * rows), squeeze=False)
            size = max(0.2, 2e4 / float(f.attrs["N"]))
            for ax, g in zip(axes.flat, snaps):
                ax.scatter(g["x"][:], g["y"][:], s=size, c="k", marker=".", linewidths=0)
                ax.set_xlim(0, L)
                ax.set_ylim(0, L)
                ax.set_aspect("equal")
                ax.set_xticks([])
                ax.set_yticks([])
                ax.set_title(f"C = {g.attrs['collisions']:.0f}", fontsize=9)
            for ax in list(axes.flat)[len(snaps):]:
                ax.axis("off")
            fig.suptitle(f"{case}: disks (cf. paper Fig. 1)", fontsize=10)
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
