#!/usr/bin/python3
"""Checks a report.html of tools/report.py against its runs: a section for each of the
paper's Figs. 1-5; every embedded figure's file (data-file) exists and is the PNG embedded;
every number in the table (data-run, data-key) is the value of that key in that run's
summary.json, as the report formats it; the provenance lists every run.

usage: check_report.py REPORT_HTML RUN_DIR..."""
import base64
import html
import json
import pathlib
import re
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "tools"))
import report  # noqa: E402


def main():
    page = pathlib.Path(sys.argv[1]).read_text()
    runs = report.load_runs(sys.argv[2:])
    by_case = {s["case"]: s for _, s in runs}
    fails = []
    for n in range(1, 6):
        if f"<h2>Fig. {n}:" not in page:
            fails.append(f"no section for Fig. {n}")
    imgs = re.findall(r'<img src="data:image/png;base64,([^"]+)" alt="[^"]*" data-file="([^"]+)">', page)
    if not imgs:
        fails.append("no figure")
    for data, file in imgs:
        path = pathlib.Path(html.unescape(file))
        if not path.exists():
            fails.append(f"figure {path} does not exist")
        elif base64.b64decode(data) != path.read_bytes():
            fails.append(f"figure {path} is not the one embedded")
    cells = re.findall(r"<td data-run='([^']*)' data-key='([^']*)'>([^<]*)</td>", page)
    if len(cells) < 10:
        fails.append(f"only {len(cells)} numbers in the table")
    for case, key, shown in cells:
        case, key = html.unescape(case), html.unescape(key)
        if case not in by_case:
            fails.append(f"{key}: run {case} is not among the runs")
            continue
        want = report.fmt(report.get(by_case[case], key))
        if html.unescape(shown) != html.unescape(want):
            fails.append(f"{case} {key}: the report says {shown}, summary.json {want}")
    for r, s in runs:
        if html.escape(str(r)) not in page:
            fails.append(f"run {r} missing from the provenance")
    for f in fails:
        print("FAIL", f)
    print(f"report: {len(imgs)} figures, {len(cells)} numbers checked" if not fails else "")
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
