"""The aircraft descriptions and scenarios shipped with the package, and the docs a hand-out
carries.

They live in the repository's top-level ``aircraft/``, ``scenarios/`` and ``docs/`` folders; a
built wheel carries them as ``ins_sim/aircraft/``, ``ins_sim/scenarios/`` and ``ins_sim/docs/``
(pyproject.toml maps the folders into the package; of docs/ only what a hand-out copies).
A bare name (``takeoff``, ``737``) means a packaged file.
"""

from pathlib import Path

from ins_sim.exceptions import InputError

PACKAGE_DIR = Path(__file__).resolve().parent.parent
KINDS = ("aircraft", "scenarios", "docs")
SUFFIXES = (".yaml", ".yml")


def folder(kind):
    """The folder of packaged files of ``kind`` (one of KINDS): inside the installed package,
    else beside it in a source checkout."""
    for candidate in (PACKAGE_DIR / kind, PACKAGE_DIR.parent / kind):
        if candidate.is_dir():
            return candidate
    raise InputError(
        kind, f"no packaged {kind} folder beside {PACKAGE_DIR}; the installation is incomplete"
    )


def names(kind):
    """Names (file stems) of the packaged files of ``kind``, sorted."""
    return sorted(p.stem for p in folder(kind).glob("*.yaml"))


def find(kind, name_or_path, relative_to=None):
    """The path of a YAML file of ``kind``.

    A path is taken as given (relative to ``relative_to`` when not absolute); where no such
    file exists and the path is the project's own ``KIND/NAME.yaml`` (as the README writes
    ``scenarios/takeoff.yaml``), the packaged file of that name. A bare name without a suffix
    or a folder is the packaged file NAME.yaml.
    """
    text = str(name_or_path)
    if text.endswith(SUFFIXES) or "/" in text:
        path = Path(text)
        if relative_to is not None and not path.is_absolute():
            path = Path(relative_to) / path
        shipped = folder(kind) / path.name
        if not path.exists() and Path(text).parent == Path(kind) and shipped.is_file():
            return shipped
        return path
    path = folder(kind) / f"{text}.yaml"
    if not path.is_file():
        what = "scenario" if kind == "scenarios" else kind
        raise InputError(
            text,
            f"no packaged {what} of this name; the packaged {kind} are "
            f"{', '.join(names(kind))} (or give a path to a .yaml file)",
        )
    return path
