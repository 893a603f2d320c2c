"""``compare``: several navigation results of one flight side by side. The results are loaded
with their truth and checked to be of one flight (scoring.compare), scored as ``navigate``
scores, drawn and tabled (report.compare_page), and written as compare.html, compare.png and
compare.json in one step."""

from pathlib import Path

from ins_sim.app.outcome import Outcome, wrote_line
from ins_sim.exceptions import InputError
from ins_sim.files import atomic, tables
from ins_sim.report import compare_page, text
from ins_sim.scoring.compare import check_same_flight, labels_of, load, score_all

COMPARE_FILES = {"html": "compare.html", "png": "compare.png", "json": "compare.json"}
DEFAULT_OUT = "compare"
"""Folder, inside the first result's folder, that ``compare`` writes by default."""


def run(paths, *, labels=None, out=None, log=None):
    """Compare the results at ``paths`` (run directories or navigation CSVs, two or more);
    write compare.html, compare.png and compare.json into ``out`` (default: DEFAULT_OUT in
    the first result's folder); ``log`` True, False or None (each panel by the spread of its
    results, report.compare_page.compare_figure)."""
    if len(paths) < 2:
        raise InputError("compare", "give two results or more to compare")
    results = [load(p) for p in paths]
    check_same_flight(results)
    names = labels_of(results, labels)
    scored = score_all(results)
    page_text, png, rows = compare_page.build(names, results, scored, log=log)
    document = {
        "results": [
            {
                "label": label,
                "nav_csv": str(r.nav_path),
                "truth_csv": str(r.truth_path),
                "navigation": r.navigation,
                **s.summary,
            }
            for label, r, s in zip(names, results, scored)
        ]
    }
    out_dir = Path(out) if out is not None else results[0].nav_path.parent / DEFAULT_OUT
    files = {
        out_dir / COMPARE_FILES["html"]: page_text.encode("utf-8"),
        out_dir / COMPARE_FILES["png"]: png,
        out_dir / COMPARE_FILES["json"]: tables.json_bytes(document),
    }
    atomic.write_files(files)  # the three as one step: a kill leaves the earlier set whole
    header = compare_page.TABLE_HEADER
    lines = [
        f"{len(results)} results of {compare_page.scenario_of(results)}:",
        *text.text_table(header, rows),
        wrote_line(files),
    ]
    return Outcome(lines, files)
