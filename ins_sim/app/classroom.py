"""``class``: a class of variants, a hand-out per student and the teacher's key
(practicum.classroom); a scenario is flown here, and a flight that fails ends the command."""

from pathlib import Path

from ins_sim.app.outcome import Outcome, Status, kept_lines
from ins_sim.practicum.classroom import make_class


def run(source, *, out, **options):
    """Make the class folder ``out`` from ``source`` (a run directory or a scenario) with the
    options of practicum.classroom.make_class (students, roster, preset, seed,
    heading_step_deg, duration_s, force)."""
    from ins_sim.flight.jsbsim_fdm import FlightModelError
    from ins_sim.flight.pilot import FlightError

    out = Path(out)
    try:
        lines, kept = make_class(source, out, **options)
    except (FlightError, FlightModelError) as exc:
        return Outcome(status=Status.FLIGHT_FAILED, problem=f"{source}: {exc}")
    said = f"wrote {out}: hand-outs in {out / 'handouts'}, the teacher's key in {out / 'key'}"
    return Outcome([*lines, said, *kept_lines(out, kept)], [out])
