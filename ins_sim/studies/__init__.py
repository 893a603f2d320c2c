"""The manual's study tasks (section 4.3), each a module with ``run(run_dir=None) -> StudyResult``.

Every study puts a simulation beside its closed form and writes a table (CSV), a figure
(PNG) and a markdown page with the derivation and the numbers (see ``page.py``).
"""

STUDIES = ("alignment", "latitude", "attitude", "vertical", "position", "budget", "outage")
USE_A_FLIGHT = ("attitude", "position", "budget", "outage")
"""The studies that take a run directory (a flight); the others work at rest, from the formulas."""
