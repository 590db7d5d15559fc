#!/usr/bin/python3
"""Plots of a hydro run (results.h5 in OUT_DIR), each only if the run has what it needs:

  fig3-density.png   density snapshots nu = n/n_h (paper Fig. 3), if snapshots were taken and
                     the run started from thermal fluctuations; axes in sigma
  fig2-energy.png    E/E0 against collisions per particle, with the modified Haff law
                     (paper Fig. 2 right), E/E_HCS (the departure from it) and the density
                     variance (clusters form, dissolve), if the run started from thermal
                     fluctuations
  fig4-shear.png     reduced shear amplitude w_perp (l = 1) against tau, with the closed form
                     of the linear theory (paper Eq. 14, Fig. 4), if the run started as a shear mode
  fig5-modes.png     the signed w_par and rho_k of the recorded wave indices l (k = 2 pi l / L)
                     against tau (paper Fig. 5), if the run started as a shear mode

usage: /usr/bin/python3 tools/plot_hydro.py OUT_DIR
"""
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from results_h5 import open_run, snapshot_titles, text  # noqa: E402


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = pathlib.Path(sys.argv[1])
    made = []
    with open_run(out, "hydro", "plot_hydro", plot_hint=True) as f:
        case = text(f.attrs["case"])
        s = f["series"]
        C, tau = s["collisions"][:], s["tau"][:]
        delta, q0 = float(f.attrs["delta"]), float(f.attrs["q0"])
        model = text(f.attrs["collision_model"])
        snaps = [f["snapshots"][k] for k in sorted(f["snapshots"])]
        resolved = text(f.attrs["resolved_case"])
        thermal = 'kind = "thermal_' in resolved
        shear = 'kind = "shear_mode"' in resolved
        side = float(f.attrs["box_side_sigma"])
        if snaps and thermal:
            n = len(snaps)
            cols = min(n, 3)
            rows = (n + cols - 1) // cols
            fig, axes = plt.subplots(rows, cols, figsize=(3.2 * cols, 3.0 * rows), squeeze=False)
            vmax = max(float(g["nu"][:].max()) for g in snaps)
            for ax, g, title in zip(axes.flat, snaps, snapshot_titles(f, snaps)):
                im = ax.imshow(g["nu"][:], origin="lower", cmap="viridis", vmin=0, vmax=vmax,
                               extent=(0, side, 0, side))
                ax.set_title(title, fontsize=9)
                ax.set_xlabel(r"$x/\sigma$", fontsize=8)
                ax.set_ylabel(r"$y/\sigma$", fontsize=8)
                ax.tick_params(labelsize=7)
            for ax in list(axes.flat)[n:]:
                ax.axis("off")
            fig.colorbar(im, ax=axes, shrink=0.8, label=r"$n/n_h$")
            fig.suptitle(f"{case}: density, box {side:.1f} sigma (cf. paper Fig. 3)", fontsize=10)
            fig.savefig(out / "fig3-density.png", dpi=120)
            made.append("fig3-density.png")
            plt.close(fig)

        if thermal:  # the clustering gas of the paper's Fig. 2
            e0 = s["E_over_E0"][:]
            fig, (a1, a3, a2) = plt.subplots(1, 3, figsize=(14, 4))
            mask = C > 0
            a1.loglog(C[mask], e0[mask], label="hydro")
            if model == "viscoelastic":
                # Modified Haff law in collisions per particle: T/T0 = (1 + 4 q0 delta C / 5)^(-10).
                a1.loglog(C[mask], (1 + 0.8 * q0 * delta * C[mask]) ** -10, "k-.", label="modified Haff law")
            a1.set_xlabel("collisions per particle (average temperature)")
            a1.set_ylabel(r"$E/E_0$")
            a1.legend()
            a3.semilogx(C[mask], s["E_over_E_HCS"][:][mask])
            a3.axhline(1.0, color="k", lw=0.6, ls=":")
            a3.set_xlabel("collisions per particle")
            a3.set_ylabel(r"$E/E_{HCS}$ (1: the homogeneous cooling state)")
            a2.semilogx(C[mask], s["density_variance"][:][mask])
            a2.set_xlabel("collisions per particle")
            a2.set_ylabel(r"var$(n/n_h)$")
            fig.suptitle(f"{case}: energy (cf. paper Fig. 2, right) and density variance", fontsize=10)
            fig.tight_layout()
            fig.savefig(out / "fig2-energy.png", dpi=120)
            made.append("fig2-energy.png")
            plt.close(fig)

        if "mode_index" in s:
            idx = s["mode_index"][:].astype(int)
            L = float(f.attrs["box_side_reduced"])
            wperp, wpar, rho = s["w_perp"][:], s["w_par"][:], s["rho_k"][:]
            if shear and idx[0] == 1:
                k = 2 * np.pi / L
                a = wperp[0, 0]
                closed = a * (1 + 0.4 * q0 * delta * tau) ** 5 * np.exp(-k * k * tau)
                fig, ax = plt.subplots(figsize=(6, 4))
                ax.semilogy(tau, wperp[:, 0], label="hydro")
                ax.semilogy(tau, closed, "k--", label="linear theory, Eq. (14)")
                ax.set_xlabel(r"$\tau$")
                ax.set_ylabel(r"$w_{k,\perp}$")
                ax.set_title(f"{case}: shear mode, k = {k:.4g} (cf. paper Fig. 4)", fontsize=9)
                ax.legend()
                fig.tight_layout()
                fig.savefig(out / "fig4-shear.png", dpi=120)
                made.append("fig4-shear.png")
                plt.close(fig)
        if "mode_index" in s and shear and "w_par_sin" in s:
            # Signed: of each mode the part (cos or sin) that carries it (the larger one).
            def signed(name, q):
                c, sn = s[name + "_cos"][:, q], s[name + "_sin"][:, q]
                return sn if np.nanmax(np.abs(sn)) >= np.nanmax(np.abs(c)) else c
            fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
            for q, l in enumerate(idx):
                a1.plot(tau, signed("w_par", q), label=f"l = {l}")
                a2.plot(tau, signed("rho_k", q), label=f"l = {l}")
            a1.set_ylabel(r"$w_{k,\parallel}$ (signed)")
            a2.set_ylabel(r"$\rho_k$ (signed)")
            for ax in (a1, a2):
                ax.set_xlabel(r"$\tau$")
                ax.axhline(0.0, color="k", lw=0.5)
                ax.legend(title="k = 2 pi l / L")
            fig.suptitle(f"{case}: longitudinal and density modes (cf. paper Fig. 5)", fontsize=10)
            fig.tight_layout()
            fig.savefig(out / "fig5-modes.png", dpi=120)
            made.append("fig5-modes.png")
            plt.close(fig)
    for m in made:
        print(out / m)


if __name__ == "__main__":
    main()
