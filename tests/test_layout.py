"""The package's imports go one way (the charter in ins_sim/__init__.py): each module may
import only from its own layer or those below, the subpackages form no cycle, and only
flight/jsbsim_fdm.py imports jsbsim. Read from the source with ast, nothing imported."""

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "ins_sim"
LAYERS = {
    "constants": 0,
    "exceptions": 0,
    "files": 0,
    "nav": 1,
    "sensors": 2,
    "flight": 3,
    "scoring": 3,
    "report": 4,
    "live": 4,
    "studies": 5,
    "practicum": 5,
    "montecarlo": 5,
    "api": 5,
    "cli": 6,
    "__main__": 7,
}
"""Layer of each top-level module and subpackage; ``ins_sim/__init__.py`` (the charter) may
only load ``api`` lazily, inside a function."""
JSBSIM_MODULE = "flight/jsbsim_fdm.py"


def unit_of(path):
    """The top-level module or subpackage a source file belongs to."""
    return path.relative_to(PACKAGE).parts[0].removesuffix(".py")


def imports_of(path):
    """(line, imported top-level unit of ins_sim or None, root module name, inside a function)."""
    tree = ast.parse(path.read_text(), filename=str(path))
    found = []

    def visit(node, in_function):
        for child in ast.iter_child_nodes(node):
            inner = in_function or isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef))
            if isinstance(child, ast.Import):
                for alias in child.names:
                    parts = alias.name.split(".")
                    found.append(
                        (
                            child.lineno,
                            parts[1] if parts[0] == "ins_sim" and len(parts) > 1 else None,
                            parts[0],
                            inner,
                        )
                    )
            elif isinstance(child, ast.ImportFrom) and child.level == 0 and child.module:
                parts = child.module.split(".")
                if parts[0] == "ins_sim" and len(parts) == 1:
                    for alias in child.names:
                        found.append(
                            (
                                child.lineno,
                                alias.name if alias.name in LAYERS else None,
                                "ins_sim",
                                inner,
                            )
                        )
                else:
                    found.append(
                        (child.lineno, parts[1] if parts[0] == "ins_sim" else None, parts[0], inner)
                    )
            visit(child, inner)

    visit(tree, False)
    return found


SOURCES = sorted(PACKAGE.rglob("*.py"))


def test_every_unit_has_a_layer():
    units = {unit_of(p) for p in SOURCES if p.name != "__init__.py" or p.parent != PACKAGE}
    assert units <= set(LAYERS), f"modules without a layer: {sorted(units - set(LAYERS))}"


@pytest.mark.parametrize("path", SOURCES, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_imports_go_one_way(path):
    if path == PACKAGE / "__init__.py":
        assert all(inner for _, unit, _, inner in imports_of(path) if unit is not None)
        return
    own = unit_of(path)
    for line, unit, _, _ in imports_of(path):
        if unit is None or unit == own:
            continue
        assert LAYERS[unit] < LAYERS[own] or (
            LAYERS[unit] == 0 and LAYERS[own] == 0 and unit != "files"
        ), (
            f"{path.relative_to(PACKAGE)}:{line} imports ins_sim.{unit} (layer {LAYERS[unit]}) "
            f"from {own} (layer {LAYERS[own]})"
        )


def test_no_cycle_between_subpackages():
    edges = {}
    for path in SOURCES:
        if path == PACKAGE / "__init__.py":
            continue
        for _, unit, _, _ in imports_of(path):
            if unit is not None and unit != unit_of(path):
                edges.setdefault(unit_of(path), set()).add(unit)

    def reaches(start, goal, seen=()):
        return any(
            n == goal or (n not in seen and reaches(n, goal, seen + (n,)))
            for n in edges.get(start, ())
        )

    cycles = sorted(u for u in edges if reaches(u, u))
    assert not cycles, f"subpackages in an import cycle: {cycles}"


def test_only_one_module_imports_jsbsim():
    importers = sorted(
        str(p.relative_to(PACKAGE))
        for p in SOURCES
        if any(root == "jsbsim" for _, _, root, _ in imports_of(p))
    )
    assert importers == [JSBSIM_MODULE]


def test_the_checker_sees_a_wrong_import(tmp_path):
    """The parser finds an upward import where one is written (the test can fail)."""
    source = tmp_path / "probe.py"
    source.write_text(
        "import os\n\ndef f():\n    from ins_sim.report import plots\n\nfrom ins_sim.nav import "
        "earth\n"
    )
    assert imports_of(source) == [
        (1, None, "os", False),
        (4, "report", "ins_sim", True),
        (6, "nav", "ins_sim", False),
    ]
