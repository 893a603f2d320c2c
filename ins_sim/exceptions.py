"""The error a user's bad input raises: one line naming the file, line, key or parameter, and
what was expected; and how text names a parameter.

A parameter is named by its Python name (``align_s``, ``altimeter.bias_m``, ``n_runs``): that
is what a notebook passes. While the command line runs a command it names parameters by its
flags instead (``--align-s``, ``--baro-bias-m``, ``--runs``): ins_sim.cli sets the naming with
``naming_parameters``, so the library below it never spells a flag.
"""

import contextlib
import contextvars
import unicodedata

MAX_PROBLEM_CHARS = 400
"""A message is one line of at most this many characters (a library's error text is cut)."""

_NAMING = contextvars.ContextVar("ins_sim_parameter_naming", default=None)


def named(parameter):
    """How text names the parameter ``parameter`` (its Python name): the name itself, or what
    the naming set by ``naming_parameters`` makes of it (the command line's flag)."""
    naming = _NAMING.get()
    return parameter if naming is None else naming(parameter)


@contextlib.contextmanager
def naming_parameters(naming):
    """Within the block, ``named`` names a parameter as ``naming(parameter)`` does."""
    token = _NAMING.set(naming)
    try:
        yield
    finally:
        _NAMING.reset(token)


class Parameter:
    """A parameter given as the ``where`` of an InputError (or of a check in files.checks):
    shown as ``named(name)`` when the message is read."""

    __slots__ = ("name",)

    def __init__(self, name):
        self.name = name

    def __str__(self):
        return named(self.name)

    def __repr__(self):
        return f"Parameter({self.name!r})"


JOINERS = frozenset("\u200c\u200d")
"""Zero-width non-joiner and joiner: format characters that Persian, Hindi and other scripts
write inside words; harmless on a terminal, so never escaped."""
CONTROL_CATEGORIES = frozenset(("Cc", "Cf", "Cs", "Co", "Zl", "Zp"))
"""Unicode categories of characters that act rather than show: controls (the terminal's
escape sequences), format characters (the bidirectional overrides), surrogates (an undecodable
byte of a file name), private use, line and paragraph separators."""


def is_control(char):
    """True for a character of CONTROL_CATEGORIES other than the JOINERS."""
    return char not in JOINERS and unicodedata.category(char) in CONTROL_CATEGORIES


def printable(text):
    """``text`` with every control character (is_control) written as its escape (ESC as
    ``\\x1b``, a right-to-left override as ``\\u202e``): a name or path shown on a terminal
    cannot act on it."""
    text = str(text)
    if not any(is_control(c) for c in text):
        return text
    return "".join(
        c.encode("unicode_escape", "backslashreplace").decode() if is_control(c) else c
        for c in text
    )


def _one_line(text):
    return printable(" ".join(str(text).split()))


class InputError(ValueError):
    """Bad user input (a file, a parameter, a scenario key). The command line prints the
    message on one line and exits with status 2.

    ``where`` is the file (``path`` or ``path:line``), a Parameter, or another short label;
    ``parameter`` is the name of the Parameter (None otherwise), ``problem`` what was wrong.
    """

    def __init__(self, where, problem):
        self.parameter = where.name if isinstance(where, Parameter) else None
        self._where = None if self.parameter is not None else _one_line(where)
        self.problem = _one_line(problem)
        if len(self.problem) > MAX_PROBLEM_CHARS:
            self.problem = self.problem[: MAX_PROBLEM_CHARS - 3] + "..."
        super().__init__(where, self.problem)

    @property
    def where(self):
        """The file, label or named parameter the problem is of, as text."""
        return named(self.parameter) if self.parameter is not None else self._where

    def __str__(self):
        return f"{self.where}: {self.problem}"

    def __reduce__(self):
        """Pickled as (where, problem): the error crosses processes (a Dask worker's)."""
        where = Parameter(self.parameter) if self.parameter is not None else self._where
        return (InputError, (where, self.problem))
