"""examples/first_flight.ipynb runs from top to bottom in a fresh kernel (nbclient), in an
empty folder, and its last cell prints the horizontal error the command line would print."""

import re
from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

NOTEBOOK = Path(__file__).resolve().parent.parent / "examples" / "first_flight.ipynb"


@pytest.mark.slow
@pytest.mark.xdist_group("takeoff")
def test_the_first_flight_notebook_runs(tmp_path):
    nb = nbformat.read(NOTEBOOK, as_version=4)
    assert all(not cell.get("outputs") for cell in nb.cells if cell.cell_type == "code"), (
        "commit it with outputs cleared"
    )
    NotebookClient(
        nb, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}
    ).execute()
    assert (tmp_path / "runs" / "first-flight" / "truth.csv").is_file()
    last = "".join(o.get("text", "") for o in nb.cells[-1].outputs)
    error_m = float(
        re.search(r"horizontal error after \d+ s of navigation: ([0-9.]+) m", last).group(1)
    )
    assert 0.0 < error_m < 10.0
    assert any("image/png" in o.get("data", {}) for o in nb.cells[5].outputs)
    # the plot's time axis is the reports' navigation time, not the log's
    assert 'set_index("nav_time_s")' in nb.cells[5].source
    assert 'set_xlabel("navigation time, s")' in nb.cells[5].source
