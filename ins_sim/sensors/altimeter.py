"""The altimeter of the baro-aided vertical channel (nav.vertical): the true height of
``truth.csv`` at each log sample plus a constant bias and seeded white noise."""

from dataclasses import asdict, dataclass

import numpy as np

from ins_sim.constants import BARO_LOOP_TIME_S, BARO_TIME_LIMITS_S
from ins_sim.exceptions import Parameter
from ins_sim.files import checks
from ins_sim.files.tables import rows_at

BARO_MAX_M = 1e4
"""Largest altimeter bias or noise, m."""


@dataclass(frozen=True)
class Altimeter:
    """An altimeter: truth height plus ``bias_m`` and white noise of sigma ``noise_m`` (seeded
    with ``seed``), mixed into the vertical channel with the loop time constant ``time_s``.
    Each value is checked when the altimeter is made (InputError naming ``altimeter.KEY``)."""

    bias_m: float = 0.0
    noise_m: float = 0.0
    seed: int = 0
    time_s: float = BARO_LOOP_TIME_S

    def __post_init__(self):
        def check(key, unit, low, high):
            value = checks.number(
                getattr(self, key), Parameter(f"altimeter.{key}"), None, unit, low, high
            )
            object.__setattr__(self, key, value)

        check("bias_m", "m", -BARO_MAX_M, BARO_MAX_M)
        check("noise_m", "m", 0.0, BARO_MAX_M)
        check("time_s", "s", *BARO_TIME_LIMITS_S)
        checks.check_seed(self.seed, Parameter("altimeter.seed"))

    def settings(self):
        """The altimeter as recorded in summary.json."""
        return asdict(self)


def altimeter_m(truth, t_s, altimeter=Altimeter(), where="truth"):
    """Altimeter heights (n,) at the times t_s (m): truth's alt_m at the same sample time (to
    0.1 ms, tables.rows_at) plus the bias and white noise drawn as standard_normal(n) from
    Generator(PCG64(SeedSequence(seed))). InputError naming ``where`` for a log time the truth
    lacks."""
    rows = rows_at(truth, t_s, where, "truth", "the baro modes need truth at every log sample")
    heights = truth["alt_m"].to_numpy(dtype=float)[rows] + altimeter.bias_m
    if altimeter.noise_m > 0.0:
        rng = np.random.Generator(np.random.PCG64(np.random.SeedSequence(altimeter.seed)))
        heights = heights + altimeter.noise_m * rng.standard_normal(len(heights))
    return heights
