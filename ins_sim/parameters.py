"""The parameters of the package's functions as the command line spells them: one table, so
that the command line (ins_sim.cli) defines its flags from it and maps the parameter an
InputError names to the flag a person typed, and so that a text quoting a command (a study's
"rerun" line) spells it as the command line does. Text that names a parameter to whoever
called the library uses exceptions.named instead, which gives the flag only while the command
line runs."""

SPELLED = {
    "n_runs": "runs",
    "nav_name": "nav",
    "outages": "outage",
    "altimeter.bias_m": "baro-bias-m",
    "altimeter.noise_m": "baro-noise-m",
    "altimeter.seed": "baro-seed",
    "altimeter.time_s": "baro-time-s",
}
"""Parameters whose flag is not their name with '-' for '_'."""


def flag(parameter):
    """The command line's flag of ``parameter`` (``align_s`` is ``--align-s``)."""
    return "--" + SPELLED.get(parameter, parameter.replace("_", "-"))
