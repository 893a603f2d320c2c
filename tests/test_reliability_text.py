"""Issue 21, kinds 3 and 7: text that cannot act, and names of any script. Names and paths
reach a terminal with control characters escaped; a CSV cell a spreadsheet would take for a
formula is neutralised as OWASP's "CSV Injection" page says (a leading single quote before
``=``, ``+``, ``-``, ``@``, tab and carriage return); a dollar sign in a title is drawn as a
dollar sign, not read as mathtext; a Persian name with a zero-width non-joiner is a name."""

import csv
import io
import json
import subprocess
import sys

import pytest

from ins_sim.exceptions import InputError, printable
from ins_sim.practicum import classroom
from ins_sim.report.plots import new_figure, png_bytes

FORMULAS = ['=HYPERLINK("http://x","open")', "+Ivan+2", "@SUM(a1)", "-Anna"]
PERSIAN = "مهرداد نیک\u200cپور"
"""Nik-pur: the ZWNJ keeps the two parts of the family name apart, as Persian writes it."""


@pytest.fixture
def rest(tmp_path, make_run):
    return make_run(tmp_path / "rest")


def test_printable_escapes_what_acts_and_keeps_what_shows():
    assert printable("a\x1b[2Jb\u202ec") == "a\\x1b[2Jb\\u202ec"
    assert printable(PERSIAN) == PERSIAN
    assert printable("Иванов Seán ×2") == "Иванов Seán ×2"


def test_names_with_formulas_are_neutralised_in_every_table(rest, tmp_path, run_cli):
    roster = tmp_path / "roster.txt"
    roster.write_text("\n".join([*FORMULAS, PERSIAN]) + "\n", encoding="utf-8")
    out = tmp_path / "class"
    assert run_cli("class", rest, "--roster", roster, "--out", out)[0] == 0
    raw = (out / "key" / "roster.csv").read_text(encoding="utf-8").splitlines()
    cells = [next(csv.reader([line])) for line in raw[1:]]
    assert [row[0] for row in cells] == ["'" + n for n in FORMULAS] + [PERSIAN]
    subs = tmp_path / "subs"
    subs.mkdir()
    (subs / "\x1b[2Jintruder.txt").write_text("1 2 3 4\n")
    status, printed, _ = run_cli("grade", out, subs)
    assert status == 0, "the class folder reads its own roster back"
    assert "\x1b" not in printed and "\\x1b[2Jintruder.txt" in printed
    with open(out / "grades" / "class-grades.csv", encoding="utf-8", newline="") as f:
        table = list(csv.reader(f))[1:]
    assert [row[0] for row in table] == ["'" + n for n in FORMULAS] + [PERSIAN]
    for row in table:
        assert not any(cell.startswith(("=", "+", "-", "@")) for cell in row), row


@pytest.mark.parametrize(
    "name, problem",
    [
        ("Nik\u200c", "the name holds a joiner ('\\u200c') outside a word"),
        ("\u200dAli", "the name holds a joiner ('\\u200d') outside a word"),
        ("Ali\u202eReza", "the name holds the control character '\\u202e'"),
        ("Ali\x1b[2J", "the name holds the control character '\\x1b'"),
        ("12345", "the name holds no letter"),
    ],
)
def test_a_roster_refuses_what_is_no_name(tmp_path, name, problem):
    roster = tmp_path / "roster.txt"
    roster.write_text(f"{PERSIAN}\nनमस्ते\n{name}\n", encoding="utf-8")
    with pytest.raises(InputError) as caught:
        classroom.read_roster(roster)
    assert str(caught.value) == f"{roster}:3: {problem}"


def test_a_closed_stdout_ends_quietly(tmp_path):
    """``ins-sim stationary ... | head -0``: the reader is gone before the command prints."""
    run = subprocess.Popen(
        [sys.executable, "-m", "ins_sim", "stationary", "--out", tmp_path / "r"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    run.stdout.close()
    err = run.stderr.read()
    assert run.wait(timeout=120) == 0 and err == ""
    assert (tmp_path / "r" / "imu.txt").is_file()


def test_a_dollar_in_a_title_is_drawn_as_a_dollar():
    """A title with two dollar signs is drawn exactly as matplotlib's own escaped dollars
    (``\\$``) draw it, whereas mathtext would draw the text between them in italics."""

    def drawn(title, by_matplotlib=False):
        fig = new_figure((3, 1), {"left": 0.1, "right": 0.9, "top": 0.7, "bottom": 0.2})
        fig.add_subplot().set_title(title)
        if not by_matplotlib:
            return png_bytes(fig)
        buffer = io.BytesIO()
        fig.savefig(buffer, format="png", metadata={"Software": None})
        return buffer.getvalue()

    assert drawn("cost $5 and $6 x") == drawn(r"cost \$5 and \$6 x", by_matplotlib=True)
    assert drawn(r"a $\frac{1}{$ b") == drawn(r"a \$\frac{1}{\$ b", by_matplotlib=True)
    assert drawn("cost $5 and $6 x") != drawn("cost $5 and $6 x", by_matplotlib=True)


def test_a_scenario_title_with_dollars_makes_its_report(rest, run_cli):
    settings = json.loads((rest / "run.json").read_text())
    settings["scenario"] = r"budget $\frac{1}{$ run"
    (rest / "run.json").write_text(json.dumps(settings))
    status, _, err = run_cli("navigate", rest)
    assert status == 0, err
    assert (rest / "report.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert json.loads((rest / "summary.json").read_text())["scenario"] == settings["scenario"]
