#!/usr/bin/python3
"""Work-precision diagram of `viscogas bench work-precision`: trajectory error against wall
time, one panel per grid, one line per method (ARKODE methods joined across tolerances,
fixed-step methods as single points).

usage: viscogas bench work-precision > wp.txt
       /usr/bin/python3 tools/plot_work_precision.py wp.txt [wp.png]
"""
import pathlib
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# A row of the bench's table: grid, method, setting (two words), steps, F evals, final
# error, trajectory error, wall seconds.
ROW = re.compile(
    r"^\s*(\d+\^2)\s+(\w+)\s+(cfl|rtol)\s+(\S+)\s+(\d+)\s+(\d+)\s+(\S+)\s+(\S+)\s+(\S+)\s*$")


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    src = pathlib.Path(sys.argv[1])
    dst = pathlib.Path(sys.argv[2]) if len(sys.argv) == 3 else src.with_suffix(".png")
    rows = []
    for line in src.read_text().splitlines():
        m = ROW.match(line)
        if m:
            grid, method, kind, value = m.group(1), m.group(2), m.group(3), m.group(4)
            rows.append((grid, method, f"{kind} {value}", float(m.group(8)), float(m.group(9))))
    if not rows:
        sys.exit(f"plot_work_precision: no table rows in {src} (is it the bench's output?)")
    grids = list(dict.fromkeys(r[0] for r in rows))
    fig, axes = plt.subplots(1, len(grids), figsize=(5.5 * len(grids), 4.5), squeeze=False)
    for ax, grid in zip(axes[0], grids):
        for method in dict.fromkeys(r[1] for r in rows if r[0] == grid):
            pts = [r for r in rows if r[0] == grid and r[1] == method]
            t = [r[4] for r in pts]
            e = [r[3] for r in pts]
            ax.loglog(t, e, "o-" if len(pts) > 1 else "s", label=method)
            for r in pts:
                ax.annotate(r[2], (r[4], r[3]), fontsize=6, xytext=(3, 3),
                            textcoords="offset points")
        ax.set_xlabel("wall time (s), least of the runs")
        ax.set_ylabel("trajectory error (relative RMS, worst field and time)")
        ax.set_title(f"{grid} cells")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    # The problem as the bench's first line names it: "... physics from X to tau = T; ...".
    head = re.search(r"physics (.*?) to tau = (\S+);", src.read_text())
    problem = f"{head.group(1)}, tau = {head.group(2)}" if head else "density mode 0.99, tau = 50"
    fig.suptitle(f"prl2004-hd physics {problem} (viscogas bench work-precision)",
                 fontsize=9)
    fig.tight_layout()
    fig.savefig(dst, dpi=130)
    print(f"plot_work_precision: wrote {dst} ({len(rows)} runs, grids {', '.join(grids)})")


if __name__ == "__main__":
    main()
