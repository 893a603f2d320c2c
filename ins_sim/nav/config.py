"""How the navigator runs: its method, gravity model, vertical channel with its altimeter, start
and alignment time, as one frozen NavigatorConfig, checked once when it is made.

Every path to the navigator (``navigate``, the Monte Carlo, the grader's reference solutions,
the studies and the budget) builds a NavigatorConfig, so that one set of checks applies to all.
The choices are enums whose members are the kernels' integers (nav.earth compares the gravity
model's member, nav.navigator the method's) and whose lower-case names are what files and the
command line spell. ``settings`` writes a config as summary.json, grade.json and the Monte
Carlo's summary record it; ``from_settings`` reads it back.
"""

import enum
from dataclasses import dataclass, field, replace

from ins_sim.exceptions import InputError, Parameter
from ins_sim.files import checks
from ins_sim.nav.start import ALIGN_LIMITS_S, DEFAULT_ALIGN_S
from ins_sim.sensors.altimeter import Altimeter


class Choice(enum.IntEnum):
    """A setting chosen by name: its member is a small integer for the compiled kernels, its
    ``label`` the lower-case name written in files and typed on the command line."""

    @property
    def label(self):
        return self.name.lower()

    def __str__(self):
        return self.label

    def __format__(self, spec):
        return format(self.label, spec)

    @classmethod
    def labels(cls):
        """The labels of the members, in order."""
        return tuple(member.label for member in cls)

    @classmethod
    def of(cls, value, parameter):
        """The member ``value`` is (a member, or its label); InputError naming ``parameter``
        otherwise."""
        if isinstance(value, cls):
            return value
        for member in cls:
            if value == member.label:
                return member
        raise InputError(
            Parameter(parameter),
            f"unknown {cls.WHAT} {checks.shown(value)}; expected one of {', '.join(cls.labels())}",
        )


class Method(Choice):
    """The navigation algorithm: the manual's Euler step (nav.navigator) or nav.precise."""

    WHAT = enum.nonmember("method")
    MANUAL = 0
    PRECISE = 1


class Gravity(Choice):
    """The gravity model (nav.earth): the manual's eq. 2.1, WGS-84 Somigliana, JSBSim's."""

    WHAT = enum.nonmember("gravity model")
    MANUAL = 0
    SOMIGLIANA = 1
    JSBSIM = 2


class Vertical(Choice):
    """The vertical channel (nav.vertical): free (the manual's) or a baro-inertial loop."""

    WHAT = enum.nonmember("vertical mode")
    FREE = 0
    BARO2 = 1
    BARO3 = 2


class Init(Choice):
    """Where navigation starts (nav.start): the manual's alignment, or the truth's state."""

    WHAT = enum.nonmember("start")
    ALIGN = 0
    TRUTH = 1


@dataclass(frozen=True)
class NavigatorConfig:
    """The navigator's settings.

    method, gravity, vertical, init : Method, Gravity, Vertical, Init (or their labels)
    altimeter : sensors.altimeter.Altimeter
        The altimeter of the baro modes (its bias, noise, seed and the loops' time constant).
    align_s : float or None
        The alignment interval at the start of the log, s; None: the run's (run.json
        ``align_s``), DEFAULT_ALIGN_S for a log without one.
    lookahead : bool
        Method precise only: its coning and sculling slopes from the samples on both sides.
    """

    method: Method = Method.MANUAL
    gravity: Gravity = Gravity.MANUAL
    vertical: Vertical = Vertical.FREE
    altimeter: Altimeter = field(default_factory=Altimeter)
    init: Init = Init.ALIGN
    align_s: float | None = None
    lookahead: bool = False

    def __post_init__(self):
        def set_(key, value):
            object.__setattr__(self, key, value)

        for key, choice in (
            ("method", Method),
            ("gravity", Gravity),
            ("vertical", Vertical),
            ("init", Init),
        ):
            set_(key, choice.of(getattr(self, key), key))
        if not isinstance(self.altimeter, Altimeter):
            raise InputError(
                Parameter("altimeter"),
                f"expected a sensors.altimeter.Altimeter, found {checks.shown(self.altimeter)}",
            )
        if self.align_s is not None:
            set_(
                "align_s",
                checks.number(self.align_s, Parameter("align_s"), None, "s", *ALIGN_LIMITS_S),
            )
        if not isinstance(self.lookahead, bool):
            raise InputError(
                Parameter("lookahead"),
                f"expected True or False, found {checks.shown(self.lookahead)}",
            )
        if self.lookahead and self.method != Method.PRECISE:
            raise InputError(Parameter("lookahead"), "only the precise method looks ahead")

    @property
    def aided(self):
        """True for a baro-aided vertical channel (it needs altimeter heights)."""
        return self.vertical != Vertical.FREE

    @property
    def align_or_default_s(self):
        """The alignment time, s: align_s, else DEFAULT_ALIGN_S."""
        return DEFAULT_ALIGN_S if self.align_s is None else self.align_s

    def with_align_s(self, align_s):
        """This config with the alignment time ``align_s`` (s), checked."""
        return replace(self, align_s=align_s)

    def settings(self, **more):
        """The config as files record it: method, gravity, align_s, vertical and init by their
        labels, then ``more`` (a result's name and log), then the altimeter of a baro mode."""
        settings = {
            "method": self.method.label,
            "gravity": self.gravity.label,
            "align_s": self.align_or_default_s,
            "vertical": self.vertical.label,
            "init": self.init.label,
            **more,
        }
        if self.aided:
            settings["altimeter"] = self.altimeter.settings()
        if self.lookahead:
            settings["lookahead"] = True
        return settings

    @classmethod
    def from_settings(cls, settings, where):
        """The config ``settings`` records (the inverse of ``settings``; keys it does not know,
        such as a result's name, are left out); InputError naming ``where`` and the key for a
        value that is not a setting."""
        if not isinstance(settings, dict):
            raise InputError(
                where, f"navigator settings: expected a mapping, found {checks.shown(settings)}"
            )
        known = ("method", "gravity", "vertical", "init", "align_s", "lookahead")
        values = {key: settings[key] for key in known if key in settings}
        altimeter = settings.get("altimeter")
        try:
            if isinstance(altimeter, dict):
                values["altimeter"] = Altimeter(**altimeter)
            return cls(**values)
        except (InputError, TypeError) as exc:
            raise InputError(where, f"navigator settings: {exc}") from None
