"""Opening a viscogas run's results.h5 (layout: docs/outputs.md) in the tools: the checks
every script makes before it reads one, in one place.

Imported by plot_linear.py, plot_hydro.py, plot_md.py, compare_md_hydro.py,
compare_modes.py, md_transport.py and md_green_kubo.py.
"""
import pathlib
import sys

import h5py


def text(attr):
    """A string attribute as str (HDF5 fixed-length string attributes arrive as bytes)."""
    return attr.decode() if isinstance(attr, bytes) else str(attr)


def open_run(path, module, tool, plot_hint=False):
    """results.h5 of the run directory `path`, open for reading, if it is a run of `module`;
    otherwise an exit whose message names `tool`. With plot_hint the message of a run of
    another module names that module's plot script (for the plot_*.py scripts)."""
    h5path = pathlib.Path(path) / "results.h5"
    if not h5path.exists():
        sys.exit(f"{tool}: {h5path} not found (was output.hdf5 = false?)")
    f = h5py.File(h5path, "r")
    got = text(f.attrs.get("module", "?"))
    if got != module:
        f.close()
        hint = f": use tools/plot_{got}.py" if plot_hint else f", not {module}"
        sys.exit(f"{tool}: {h5path} holds a run of the {got} module{hint}")
    return f


def resolved_case(f):
    """The run's resolved case (the root attribute resolved_case) as a dict."""
    import tomllib
    return tomllib.loads(text(f.attrs["resolved_case"]))


def snapshot_titles(f, snaps):
    """A title per snapshot group in `snaps`: the value the case asked for, in its unit
    (output.snapshots, output.snapshot_unit), e.g. "C = 7500", not the step or row it was
    taken at (a little later)."""
    out = resolved_case(f).get("output", {})
    asked = out.get("snapshots", [])
    symbol = {"collisions": "C", "tau": "tau", "time": "t"}[out.get("snapshot_unit", "collisions")]
    return [f"{symbol} = {asked[q]:g}" if q < len(asked) else f"C = {g.attrs['collisions']:.0f}"
            for q, g in enumerate(snaps)]
