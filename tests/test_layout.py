"""The package's layout (the charter in ins_sim/__init__.py): each module may import only from
the layers below its own, the subpackages form no cycle, only flight/jsbsim_fdm.py imports
jsbsim, no module below the command line spells one of the command line's flags, the command
line's modules stay small, and ``--help`` and ``--version`` load nothing heavy. Imports are
read from the source with ast; the flags and the start-up are those of the real program."""

import ast
import re
import subprocess
import sys
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "ins_sim"
LAYERS = {
    "version": 0,
    "constants": 0,
    "exceptions": 0,
    "parameters": 0,
    "files": 0,
    "sensors": 1,
    "nav": 2,
    "flight": 3,
    "scoring": 3,
    "analysis": 3,
    "inputs": 4,
    "report": 4,
    "live": 4,
    "studies": 5,
    "practicum": 5,
    "montecarlo": 5,
    "app": 6,
    "api": 7,
    "cli": 8,
    "__main__": 9,
}
"""Layer of each top-level module and subpackage; ``ins_sim/__init__.py`` (the charter) may
import only ``version`` at its top and load ``api`` lazily, inside a function."""
JSBSIM_MODULE = "flight/jsbsim_fdm.py"
FLAG_OWNERS = ("cli", "parameters")
"""The units that may spell the command line's flags: the command line, and the table of its
flags' spelling (parameters.py)."""
MAX_CLI_LINES = 300
HEAVY = ("numba", "pandas", "matplotlib", "jsbsim", "dask", "distributed")
"""What ``ins-sim --help`` and ``--version`` must not import."""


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
        assert all(
            inner or unit == "version" for _, unit, _, inner in imports_of(path) if unit is not None
        )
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


def program_flags():
    """Every flag of every command of the real command line (its parsers, each configured)."""
    from ins_sim import cli

    flags = set()
    for name in cli.COMMANDS:
        parser = cli.build_parser("ins-sim", chosen=name)
        commands = next(a for a in parser._actions if a.dest == "command")
        for action in commands.choices[name]._actions:
            flags.update(s for s in action.option_strings if s.startswith("--"))
    return flags - {"--help"}


FLAG = re.compile(r"--[a-z][a-z0-9-]*")


def flags_spelled(path, flags):
    """(line, flag) of each of ``flags`` spelled in a string of ``path``, docstrings aside."""
    tree = ast.parse(path.read_text(), filename=str(path))
    docstrings = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
            body = node.body
            if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant):
                docstrings.add(id(body[0].value))
        if isinstance(node, (ast.Module, ast.ClassDef)):  # an attribute's docstring
            for before, after in zip(node.body, node.body[1:]):
                if isinstance(before, (ast.Assign, ast.AnnAssign)) and isinstance(after, ast.Expr):
                    docstrings.add(id(after.value))
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Constant) and isinstance(node.value, str):
            if id(node) in docstrings:
                continue
            found += [(node.lineno, f) for f in FLAG.findall(node.value) if f in flags]
    return found


def test_no_module_below_the_command_line_spells_its_flags():
    flags = program_flags()
    assert {"--gravity", "--runs", "--baro-bias-m", "--lat-deg", "--force"} <= flags
    spelled = [
        f"{path.relative_to(PACKAGE)}:{line} {f}"
        for path in SOURCES
        if unit_of(path) not in FLAG_OWNERS
        for line, f in flags_spelled(path, flags)
    ]
    assert not spelled, f"flags spelled below the command line: {spelled}"


def test_the_flag_checker_sees_a_flag_and_skips_docstrings(tmp_path):
    """A flag in a message is found; one in a docstring, and another program's, are not."""
    source = tmp_path / "probe.py"
    source.write_text(
        '"""Navigate with --gravity jsbsim."""\n\n'
        "def f():\n"
        '    """--gravity."""\n'
        '    raise ValueError(f"give {1} --gravity jsbsim")\n\n'
        'FGFS = "--aircraft=c172p"\n'
    )
    assert flags_spelled(source, {"--gravity", "--aircraft-x"}) == [(5, "--gravity")]


def test_command_line_modules_are_small():
    long = {
        str(p.relative_to(PACKAGE)): n
        for p in SOURCES
        if unit_of(p) == "cli" and (n := len(p.read_text().splitlines())) > MAX_CLI_LINES
    }
    assert not long, f"modules of the command line over {MAX_CLI_LINES} lines: {long}"


def heavy_imports(*args):
    """The heavy modules (HEAVY) that ``python -X importtime -m ins_sim ARGS`` imports."""
    done = subprocess.run(
        [sys.executable, "-X", "importtime", "-m", "ins_sim", *args],
        capture_output=True,
        text=True,
        check=True,
    )
    imported = {line.rsplit("|", 1)[-1].strip() for line in done.stderr.splitlines() if "|" in line}
    return sorted(name for name in imported if name.split(".")[0] in HEAVY), done.stdout


@pytest.mark.parametrize("args", [("--help",), ("--version",)], ids=lambda a: a[0])
def test_help_and_version_import_nothing_heavy(args):
    heavy, out = heavy_imports(*args)
    assert out.strip(), "the command printed nothing"
    assert not heavy, f"{' '.join(args)} imports {heavy}"


def test_the_import_check_sees_a_heavy_import():
    """A command's help, which configures its parser, does import numpy's neighbours: the
    check reads real imports (it can fail)."""
    heavy, _ = heavy_imports("navigate", "--help")
    assert "numba" in heavy
