"""Run by pvpython (ParaView 5.11): opens each .xdmf file given with ParaView's XDMF reader
and checks what a user sees: every snapshot a time step, the data in the x-y plane (z extent
0) spanning the box, the named arrays with a 3-component vector among them, and the point
set's vertices; then renders the last time step to a PNG beside the file (under xvfb-run).

usage: pvpython check_paraview.py BOX_SIDE_SIGMA FILE.xdmf:NAMES:STEPS ..."""
import sys

from paraview import servermanager
from paraview.simple import (ColorBy, GetActiveViewOrCreate, GetSources, Hide, OpenDataFile,
                             ResetCamera, SaveScreenshot, Show)

box = float(sys.argv[1])
fails = 0
for spec in sys.argv[2:]:
    path, names, steps = spec.split(":")
    r = OpenDataFile(path)
    times = list(r.TimestepValues) if r.TimestepValues else [0.0]
    r.UpdatePipeline(times[-1])
    d = servermanager.Fetch(r)
    b = d.GetBounds()
    arrays = {}
    for data in (d.GetCellData(), d.GetPointData()):
        for i in range(data.GetNumberOfArrays()):
            arrays[data.GetArrayName(i)] = data.GetArray(i).GetNumberOfComponents()
    problems = []
    if len(times) != int(steps):
        problems.append(f"{len(times)} time steps, expected {steps}")
    if b[4] != 0.0 or b[5] != 0.0:
        problems.append(f"z extent {b[4]}..{b[5]}: not the x-y plane")
    if not (0.0 <= b[0] and b[1] <= box * (1 + 1e-6) and b[1] > 0.9 * box * (1 - 2.0 / 20)):
        problems.append(f"x extent {b[0]}..{b[1]} against the box {box}")
    for n in names.split(","):
        if n not in arrays:
            problems.append(f"no array {n} (has {sorted(arrays)})")
    if 3 not in arrays.values():
        problems.append("no 3-component vector")
    if d.GetNumberOfCells() == 0:
        problems.append("no cells (nothing would render)")
    view = GetActiveViewOrCreate("RenderView")
    for other in GetSources().values():
        Hide(other, view)
    shown = Show(r, view)
    if d.GetCellData().GetNumberOfArrays() == 0:  # the disks: points
        shown.SetRepresentationType("Points")
        shown.PointSize = 2
    ColorBy(shown, ("CELLS" if d.GetCellData().GetNumberOfArrays() else "POINTS",
                    names.split(",")[0]))
    view.ViewTime = times[-1]
    ResetCamera(view)
    SaveScreenshot(path + ".png", view, ImageResolution=[400, 400])
    print(("FAIL " if problems else "ok   ") + path + ": " + (
        "; ".join(problems) if problems else
        f"{len(times)} steps, x-y bounds {b[0]:.4g}..{b[1]:.4g}, arrays {sorted(arrays)}"))
    fails += bool(problems)
sys.stdout.flush()
# (Debian's pvpython may then abort in its GL teardown under xvfb: the caller reads the lines.)
sys.exit(1 if fails else 0)
