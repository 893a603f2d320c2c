"""What a command ends with: the lines it prints, the files it wrote and its exit status, each
status named once here."""

import enum
from dataclasses import dataclass
from pathlib import Path


class Status(enum.IntEnum):
    """A command's exit status."""

    OK = 0
    FLIGHT_FAILED = 1
    """A flight crashed, left the envelope or missed a phase's target (nothing written)."""
    NOT_READY = 1
    """``check`` found a trajectory not ready to hand in (the lines say why)."""
    BAD_INPUT = 2
    """Bad input or a file that cannot be written (one line naming it; nothing written)."""
    INTERRUPTED = 130
    """Ctrl-C or SIGTERM (128 + SIGINT, the shells' convention)."""


@dataclass(frozen=True)
class Outcome:
    """A use case's result: ``lines`` for standard output, the paths ``written``, the exit
    ``status`` and, when it failed, the ``problem`` (one line for standard error)."""

    lines: tuple = ()
    written: tuple = ()
    status: Status = Status.OK
    problem: str | None = None

    def __post_init__(self):
        object.__setattr__(self, "lines", tuple(self.lines))
        object.__setattr__(self, "written", tuple(Path(p) for p in self.written))


def wrote_line(written):
    """The line that lists the files a command wrote."""
    return f"wrote {', '.join(str(p) for p in written)}"


KEPT_SHOWN = 6
"""Entries a kept_lines names before "and N more"."""


def kept_lines(folder, kept):
    """The line, if any, that says what of an output folder a command kept because it did not
    write it (files.outputs: a folder's other files are kept)."""
    if not kept:
        return []
    shown = ", ".join(kept[:KEPT_SHOWN])
    more = f" and {len(kept) - KEPT_SHOWN} more" if len(kept) > KEPT_SHOWN else ""
    return [f"kept what {folder} holds besides: {shown}{more}"]
