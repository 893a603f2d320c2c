"""How long a scenario is expected to fly, for ``fly``'s progress bar: an estimate of each
phase from its targets, re-estimated as the phases begin, so that the bar's length follows
the flight and fills when it ends.

Each phase's estimate (s) is its kind's ``estimate_s`` (flight.phases: a take-off's roll and
first climb, a climb's height over its rate, a level phase's duration, a turn's angle at the
rate of a coordinated turn), at most its ``max_s``; the constants here are those estimates'.
"""

ROLL_ACCEL_MPS2 = 2.0
"""Mean acceleration of a take-off roll, about 0.2 g (the 737 here: 86.6 m/s in 38 s)."""
INITIAL_CLIMB_MPS = 6.0
"""Climb rate from lift-off to the take-off's end height (the 737 here: 100 m in 16 s)."""
ROLL_IN_S = 5.0
"""Time to roll into and out of a turn."""


def phase_estimates_s(scenario):
    """Expected length (s) of each phase of a flight.scenario.Scenario, in order."""
    aircraft = scenario.aircraft
    height_m = scenario.start.elevation_m
    heading_deg = scenario.start.heading_deg
    estimates = []
    for phase in scenario.phases:
        estimate = phase.estimate_s(aircraft, height_m, heading_deg)
        estimates.append(min(estimate, phase.max_s) if phase.max_s else estimate)
        height_m = phase.height_after_m(height_m)
        heading_deg = phase.heading_after_deg(heading_deg)
    return estimates


class Timeline:
    """The expected length of a flight's log (s from its start), re-estimated at each call
    of flight.fly's progress callback: the time flown, what is left of the current phase's
    estimate, and the estimates of the phases to come; never more than the cut of
    ``duration_s`` (s after the alignment), never less than the time flown."""

    def __init__(self, scenario, duration_s=None):
        self.estimates_s = phase_estimates_s(scenario)
        self.settle_s = scenario.settle_s
        self.align_s = scenario.align_s
        self.cut_s = None if duration_s is None else scenario.align_s + duration_s
        self._number = 0
        self._phase_start_s = 0.0

    def expected_s(self, t_s, number):
        """Expected log length seen at simulation time ``t_s`` in phase ``number`` (1 for the
        first phase; 0 or less during the alignment)."""
        log_s = t_s - self.settle_s
        if number != self._number:
            self._number, self._phase_start_s = number, log_s
        if number <= 0:
            total = self.align_s + sum(self.estimates_s)
        else:
            left = max(self.estimates_s[number - 1] - (log_s - self._phase_start_s), 0.0)
            total = log_s + left + sum(self.estimates_s[number:])
        if self.cut_s is not None:
            total = min(total, self.cut_s)
        return max(total, log_s)
