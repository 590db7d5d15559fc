#!/usr/bin/python3
"""Fig. 4-style plot of a linear run: reduced mode amplitudes against tau.

CVODE solution as full lines, the exact reference (closed form or matrix exponential)
dashed, one colour per wavenumber.

usage: /usr/bin/python3 tools/plot_linear.py OUT_DIR [--png FILE]
"""
import argparse
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from results_h5 import open_run, text  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out_dir", type=pathlib.Path)
    ap.add_argument("--png", type=pathlib.Path, default=None)
    args = ap.parse_args()
    with open_run(args.out_dir, "linear", "plot_linear", plot_hint=True) as f:
        system = text(f.attrs["system"])
        kperp = f.attrs["k_perp_star"]
        case = text(f.attrs["case"])
        modes = [f["modes"][name] for name in sorted(f["modes"])]
        ref_kind = text(modes[0].attrs["reference_kind"]) if modes else "none"
        fig, ax = plt.subplots(figsize=(7, 4.5))
        colours = plt.cm.viridis(np.linspace(0, 0.9, len(modes)))
        for g, c in zip(modes, colours):
            tau = g["tau"][:]
            state = g["state"][:]
            amp = np.abs(state[:, 0]) if system == "shear" else np.linalg.norm(state, axis=1)
            ax.plot(tau, amp, color=c, lw=1.6, label=f"k = {g.attrs['k']:.3g}")
            if "reference" in g:
                ref = g["reference"][:]
                ramp = np.abs(ref[:, 0]) if system == "shear" else np.linalg.norm(ref, axis=1)
                ax.plot(tau, ramp, color="k", lw=0.9, ls="--")
    ax.set_yscale("log")
    top = max(ln.get_ydata().max() for ln in ax.get_lines())
    ax.set_ylim(1e-6, 10 * top)
    ax.set_xlabel(r"$\tau$ (units $\tau_c(t)/2$)")
    if system == "shear":
        ax.set_ylabel(r"$|w_{k,\perp}(\tau)| / |w_{k,\perp}(0)|$")
        title = rf"{case}: shear modes, $k_\perp^* = {kperp:.4f}$; dashed: closed form (paper Eq. 14)"
    else:
        ax.set_ylabel(r"$|(\rho_k, \theta_k, W_k)|$")
        title = f"{case}: 3x3 modes; dashed: reference ({ref_kind})"
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=8, ncol=2)
    fig.tight_layout()
    png = args.png or args.out_dir / ("fig4-shear.png" if system == "shear" else "modes.png")
    fig.savefig(png, dpi=130)
    print(png)


if __name__ == "__main__":
    main()
