#!/usr/bin/python3
"""Checks every .xdmf file of run directories against its HDF5 file (io/xdmf.hpp): each
referenced dataset exists with the stated dimensions; the mesh is one node thick in z (the
x-y plane) with as many cells as the cell data; its spacing times the cells spans the box
(summary.json's box side, in sigma); points have positions and vectors of 3 components;
every grid's Time is its snapshot's collisions per particle (fields-time.xdmf: physical
time), and its Information items agree with the snapshot's attributes.

usage: check_xdmf.py RUN_DIR..."""
import json
import math
import pathlib
import sys
import xml.etree.ElementTree as ET

import h5py


def dims(e):
    return tuple(int(v) for v in e.get("Dimensions").split())


def check_file(path, box, fail):
    root = ET.parse(path).getroot()
    info = {i.get("Name"): i.get("Value") for i in root.find("Domain").findall("Information")}
    if info.get("length_unit") != "sigma":
        fail(f"{path.name}: length unit {info.get('length_unit')!r}")
    by_time = path.name == "fields-time.xdmf"
    grids = root.find("Domain").find("Grid").findall("Grid")
    h5 = None
    for g in grids:
        items = g.iter("DataItem")
        group = None
        for d in items:
            if d.get("Format") != "HDF":
                continue
            file, _, dataset = d.text.strip().partition(":")
            h5 = h5 or h5py.File(path.parent / file, "r")
            if dataset not in h5:
                fail(f"{path.name} {g.get('Name')}: no dataset {dataset}")
                continue
            if h5[dataset].shape != dims(d):
                fail(f"{path.name}: {dataset} has shape {h5[dataset].shape}, the XDMF says {dims(d)}")
            if dataset.startswith("/snapshots/"):
                group = dataset.rsplit("/", 1)[0]
        if group is None:
            fail(f"{path.name} {g.get('Name')}: no snapshot data")
            continue
        attrs = h5[group].attrs
        t = float(g.find("Time").get("Value"))
        want = attrs["time"] if by_time and "time" in attrs else attrs["collisions"]
        gi = {i.get("Name"): float(i.get("Value")) for i in g.findall("Information")}
        if by_time:
            want = gi["time"]
        if not math.isclose(t, want, rel_tol=1e-12, abs_tol=1e-300):
            fail(f"{path.name} {g.get('Name')}: Time {t}, the snapshot's {want}")
        for k in ("collisions", "tau", "time"):
            if k in attrs and not math.isclose(gi.get(k, math.nan), attrs[k], rel_tol=1e-12, abs_tol=1e-300):
                fail(f"{path.name} {g.get('Name')}: Information {k} {gi.get(k)} != {attrs[k]}")
        topo = g.find("Topology")
        kind = topo.get("TopologyType")
        attributes = g.findall("Attribute")
        if kind == "3DCoRectMesh":
            nz, ny, nx = dims(topo)
            if nz != 1:
                fail(f"{path.name}: the mesh is {nz} nodes thick in z, not 1 (x-y plane)")
            origin, step = g.find("Geometry").findall("DataItem")
            dx, dy = (float(v) for v in step.text.split()[:2])
            for side, n in ((dx, nx - 1), (dy, ny - 1)):
                if not math.isclose(side * n, box, rel_tol=1e-9):
                    fail(f"{path.name}: {n} cells of {side} span {side * n}, the box {box} sigma")
            for a in attributes:
                d = dims(a.find("DataItem"))
                want = (ny - 1, nx - 1) + ((3,) if a.get("AttributeType") == "Vector" else ())
                if a.get("Center") != "Cell" or d != want:
                    fail(f"{path.name}: attribute {a.get('Name')} {a.get('Center')} {d}, want Cell {want}")
        elif kind == "Polyvertex":
            n = int(topo.get("NumberOfElements"))
            if dims(g.find("Geometry").find("DataItem")) != (n, 3):
                fail(f"{path.name}: positions are not ({n}, 3)")
            for a in attributes:
                d = dims(a.find("DataItem"))
                want = (n, 3) if a.get("AttributeType") == "Vector" else (n,)
                if a.get("Center") != "Node" or d != want:
                    fail(f"{path.name}: attribute {a.get('Name')} {d}, want Node {want}")
        else:
            fail(f"{path.name}: topology {kind}")
        if not any(a.get("AttributeType") == "Vector" for a in attributes):
            fail(f"{path.name} {g.get('Name')}: no vector attribute")
    return len(grids)


def main():
    fails = []
    for run in map(pathlib.Path, sys.argv[1:]):
        s = json.load(open(run / "summary.json"))
        box = s["grid"]["box_side_sigma"] if s["module"] == "hydro" else s["box_side_sigma"]
        files = sorted(run.glob("*.xdmf"))
        if not files:
            fails.append(f"{run}: no .xdmf file")
        for f in files:
            n = check_file(f, box, lambda m: fails.append(f"{run}: {m}"))
            print(f"{run.name}/{f.name}: {n} grids")
    for m in fails:
        print("FAIL", m)
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
