"""Reading declarative YAML files (scenarios, aircraft) into checked values.

A ``Section`` wraps one YAML mapping with the file and the dotted key path that lead to it;
each getter takes a key, checks its type and range and raises InputError naming the file,
the key and what was expected. ``done()`` rejects keys nobody asked for, so a misspelled key
fails instead of being ignored.
"""

import math
from pathlib import Path

import yaml

from ins_sim.exceptions import InputError
from ins_sim.files import checks
from ins_sim.files.bounded import read_settings_text
from ins_sim.files.intake import MAX_DEPTH, MAX_NUMBER_CHARS

_MISSING = object()
UNIT_SUFFIXES = tuple(
    "s m mps mps2 rad deg radps dps hz dph dprh dphrh mpsrh mps2rh ppm arcmin kmph kn".split()
)
"""The unit suffixes of key names, the closed list of the conventions charter
(ins_sim/__init__.py; docs/conventions.md)."""


class StrictLoader(yaml.SafeLoader):
    """YAML's safe loader that refuses aliases (``*name``, and so ``<<: *name`` merges, which
    can expand a small file into gigabytes), keys given twice in one mapping, nesting deeper
    than intake.MAX_DEPTH (the composer recurses per level) and numbers longer than
    intake.MAX_NUMBER_CHARS (Python takes an integer of thousands of digits slowly, then
    refuses it with a ValueError that is no YAML error)."""

    depth = 0

    def compose_node(self, parent, index):
        if self.check_event(yaml.AliasEvent):
            mark = self.peek_event().start_mark
            raise yaml.composer.ComposerError(None, None, "aliases (*name) are not allowed", mark)
        if self.depth >= MAX_DEPTH:
            mark = self.peek_event().start_mark
            raise yaml.composer.ComposerError(
                None, None, f"nested deeper than {MAX_DEPTH} levels", mark
            )
        self.depth += 1
        try:
            return super().compose_node(parent, index)
        finally:
            self.depth -= 1

    def _number(self, node, construct):
        if len(node.value) > MAX_NUMBER_CHARS:
            raise yaml.constructor.ConstructorError(
                None,
                None,
                f"a number of {len(node.value)} characters (at most {MAX_NUMBER_CHARS})",
                node.start_mark,
            )
        value = construct(self, node)
        if not math.isfinite(value):
            raise yaml.constructor.ConstructorError(
                None, None, f"{node.value} is not a finite number", node.start_mark
            )
        return value

    def construct_yaml_int(self, node):
        return self._number(node, yaml.SafeLoader.construct_yaml_int)

    def construct_yaml_float(self, node):
        return self._number(node, yaml.SafeLoader.construct_yaml_float)

    def construct_mapping(self, node, deep=False):
        seen = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=True)
            try:
                duplicate = key in seen
                seen.add(key)
            except TypeError:
                continue
            if duplicate:
                raise yaml.constructor.ConstructorError(
                    None, None, f"key {checks.shown(key)} is given twice", key_node.start_mark
                )
        return super().construct_mapping(node, deep)


StrictLoader.add_constructor("tag:yaml.org,2002:int", StrictLoader.construct_yaml_int)
StrictLoader.add_constructor("tag:yaml.org,2002:float", StrictLoader.construct_yaml_float)


def load_mapping(path):
    """The top-level mapping of a YAML file as a Section; InputError naming the file (and
    the line) if it is too large, not UTF-8, not YAML, uses aliases or repeats a key."""
    path = Path(path)
    text = read_settings_text(path)
    try:
        data = yaml.load(text, Loader=StrictLoader)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = path if mark is None else f"{path}:{mark.line + 1}"
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise InputError(where, f"not readable YAML: {problem}") from None
    if not isinstance(data, dict):
        raise InputError(path, "expected a mapping of keys at the top level")
    return Section(path, "", data)


class Section:
    """One mapping of a YAML file; ``prefix`` is its dotted key path ('' at the top)."""

    def __init__(self, path, prefix, data):
        self.path = path
        self.prefix = prefix
        self.data = data
        self.used = set()

    def key(self, name):
        """The dotted path of a key of this section, for messages."""
        return f"{self.prefix}{name}"

    def fail(self, name, problem):
        """Raise the InputError of key ``name``."""
        raise InputError(self.path, f"key {self.key(name)}: {problem}")

    def _get(self, name, default, unit=None):
        self.used.add(name)
        if name in self.data:
            return self.data[name]
        stem, _, suffix = name.rpartition("_")
        other_units = [
            k
            for k in self.data
            if suffix in UNIT_SUFFIXES and isinstance(k, str) and k.rpartition("_")[0] == stem
        ]
        if other_units:
            raise InputError(
                self.path,
                f"key {self.key(other_units[0])}: wrong unit; expected {self.key(name)}"
                + (f" in {unit}" if unit else ""),
            )
        if default is _MISSING:
            raise InputError(self.path, f"missing key {self.key(name)}")
        return default

    def number(self, name, unit, default=_MISSING, low=-math.inf, high=math.inf, why=""):
        """A finite number (int or float) in [low, high]; ``unit`` names the unit for messages."""
        value = self._get(name, default, unit)
        if value is None and default is None:
            return None
        return checks.number(value, self.path, f"key {self.key(name)}", unit, low, high, why)

    def integer(self, name, default=_MISSING, low=-math.inf):
        """An integer not below ``low``."""
        value = self._get(name, default)
        if isinstance(value, bool) or not isinstance(value, int):
            self.fail(name, f"expected an integer, found {checks.shown(value)}")
        if value < low:
            self.fail(name, f"{value} is below {low}")
        return value

    def seed(self, name):
        """A random seed (checks.check_seed)."""
        return checks.check_seed(self._get(name, _MISSING), self.path, f"key {self.key(name)}")

    def text(self, name, default=_MISSING, choices=None):
        """A name; YAML numbers such as 737 are taken as text."""
        value = self._get(name, default)
        if isinstance(value, bool) or not isinstance(value, (str, int)):
            self.fail(name, f"expected a name, found {checks.shown(value)}")
        value = str(value)
        if choices is not None and value not in choices:
            self.fail(name, f"{checks.shown(value)} is not one of {', '.join(choices)}")
        return value

    def vector(self, name, unit, default=_MISSING):
        """A list of three numbers."""
        value = self._get(name, default, unit)
        return checks.vector(value, self.path, f"key {self.key(name)}", unit)

    def section(self, name, default=_MISSING):
        """A nested mapping as a Section."""
        value = self._get(name, default)
        if not isinstance(value, dict):
            self.fail(name, f"expected a mapping of keys, found {checks.shown(value)}")
        return Section(self.path, f"{self.key(name)}.", value)

    def sections(self, name):
        """A non-empty list of mappings, as Sections keyed name[0], name[1], ..."""
        value = self._get(name, _MISSING)
        if not isinstance(value, list) or not value:
            self.fail(name, f"expected a non-empty list, found {checks.shown(value)}")
        out = []
        for k, item in enumerate(value):
            if not isinstance(item, dict):
                raise InputError(
                    self.path,
                    f"key {self.key(name)}[{k}]: expected a mapping of keys, found "
                    f"{checks.shown(item)}",
                )
            out.append(Section(self.path, f"{self.key(name)}[{k}].", item))
        return out

    def done(self):
        """Raise InputError for the first key of the mapping that was never read."""
        for name in self.data:
            if name not in self.used:
                expected = ", ".join(sorted(self.used))
                raise InputError(
                    self.path, f"unknown key {self.key(name)}; expected one of {expected}"
                )
