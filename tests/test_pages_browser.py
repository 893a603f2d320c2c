"""Every kind of HTML page the package writes, rendered by a real browser (Debian's
``chromium --headless``) at 1 280 px: no page is wider than the window, every image loads
at a nonzero size, and a screenshot of each is taken. The pages come from a stationary run
(make_run) through the command line: navigate (report.html), compare, grade, corrupt then
allan and montecarlo, and a class of three at rest graded (class-grades.html, with names
long enough to wrap). Skipped, saying so, where chromium is not installed (CI installs it,
.ci/run)."""

import csv
import json
import re
import shutil
import subprocess

import pytest

WINDOW_PX = (1280, 900)
BROWSERS = ("chromium", "chromium-browser", "google-chrome")
PROBE = """<script>
window.addEventListener("load", () => {
  const images = Array.from(document.images);
  const facts = {
    scroll_width: document.documentElement.scrollWidth,
    window_width: window.innerWidth,
    images: images.length,
    broken: images.filter(i => !i.complete || i.naturalWidth === 0).length,
  };
  const out = document.createElement("pre");
  out.id = "probe";
  out.textContent = JSON.stringify(facts);
  document.body.appendChild(out);
});
</script>"""
"""Added before </body> of a copy of each page: the facts the test reads from the DOM."""

BROWSER = next((shutil.which(b) for b in BROWSERS if shutil.which(b)), None)
pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(
        BROWSER is None, reason="chromium is not installed (apt-get install chromium)"
    ),
]


def _render(page, out_dir):
    """(facts the probe found, screenshot path) of ``page`` in the headless browser."""
    probed = out_dir / f"probed-{page.parent.name}-{page.name}"
    probed.write_text(page.read_text().replace("</body>", PROBE + "\n</body>"))
    common = [
        BROWSER,
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--hide-scrollbars",
        f"--window-size={WINDOW_PX[0]},{WINDOW_PX[1]}",
        "--virtual-time-budget=5000",
    ]
    dom = subprocess.run(
        [*common, "--dump-dom", probed.as_uri()], capture_output=True, text=True, timeout=120
    )
    found = re.search(r'<pre id="probe">([^<]*)</pre>', dom.stdout)
    assert found, f"{page}: the probe did not run ({dom.stderr[-400:]})"
    shot = out_dir / f"{page.parent.name}-{page.stem}.png"
    subprocess.run(
        [*common, f"--screenshot={shot}", probed.as_uri()], capture_output=True, timeout=120
    )
    return json.loads(found.group(1).replace("&quot;", '"')), shot


@pytest.fixture(scope="module")
def pages(tmp_path_factory, make_run):
    """The HTML pages written by the commands on a stationary run."""
    from ins_sim import cli

    tmp = tmp_path_factory.mktemp("pages")
    run = make_run(tmp / "still", duration_s=400.0)

    def ok(*argv):
        assert cli.main([str(a) for a in argv]) == 0, argv

    ok("navigate", run)
    ok("navigate", run, "--name", "b", "--gravity", "somigliana")
    navs = [run / "nav.csv", run / "nav-b.csv"]
    ok("compare", *navs, "--out", tmp / "cmp")
    ok("grade", run, navs[0], "--out", tmp / "grade")
    ok("corrupt", run, "--preset", "tactical", "--name", "tactical")
    ok("allan", run, "--imu", "tactical", "--out", tmp / "allan")
    ok(
        "montecarlo",
        run,
        "--runs",
        "2",
        "--preset",
        "tactical",
        "--workers",
        "1",
        "--out",
        tmp / "mc",
    )
    # a class of three at rest with long names that must wrap; one submission, one missing
    roster = tmp / "roster.txt"
    roster.write_text(
        "Иванова-Петрова Анна-Мария Александровна\nO'Brien & <Sons>, Seán\nThird Student\n",
        encoding="utf-8",
    )
    ok("class", run, "--roster", roster, "--seed", "4", "--out", tmp / "class")
    with open(tmp / "class" / "key" / "roster.csv", encoding="utf-8", newline="") as f:
        first = next(csv.DictReader(f))
    ok("navigate", tmp / "class" / "key" / first["run"], "--imu", first["imu"], "--out", tmp / "v")
    subs = tmp / "subs"
    subs.mkdir()
    shutil.copy(tmp / "v" / "nav.csv", subs / f"{first['student']}.csv")
    ok("grade", tmp / "class", subs, "--out", tmp / "class-grades")
    written = sorted(p for p in tmp.rglob("*.html") if not p.name.startswith("probed-"))
    return written, tmp


def test_every_page_fits_1280_px_and_its_images_load(pages):
    written, tmp = pages
    kinds = {p.name for p in written}
    assert {
        "report.html",
        "compare.html",
        "grade.html",
        "allan.html",
        "montecarlo.html",
        "class-grades.html",
    } <= kinds
    for page in written:
        facts, shot = _render(page, tmp)
        assert facts["scroll_width"] <= WINDOW_PX[0], (page, facts)
        assert facts["broken"] == 0, (page, facts)
        assert facts["images"] >= (page.name != "class-grades.html"), (page, facts)  # plots
        assert shot.is_file() and shot.stat().st_size > 1000, page
