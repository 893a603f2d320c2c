"""The matched filter's consistency on a real flight: JSBSim's ``turns`` (take-off, climb,
360 deg turns each way, a heading change and an S-turn), the tactical preset's biases and
noises, the default receiver's 1 Hz fixes, N = 200 realizations of ``montecarlo
--gnss-settings`` on a local Dask cluster of two workers (sensors and fixes drawn per
realization, montecarlo.realization).

At each time the averaged NEES of N runs (3 degrees of freedom each) lies inside its chi^2
95 % band (Bar-Shalom et al. 2001, section 5.4) with probability 0.95 for a consistent
filter; the issue's bar is 90 % of the times. The whitened innovations' autocorrelation at
lags 1-10 lies within its 95 % bound 1.96/sqrt(N K m). The preset's scale factors and misalignments
(300 ppm, 0.3 mrad) are left out of the matched model: montecarlo applies the same ones to
every run, which the averaged NEES's band does not describe (the last test checks the whole
preset otherwise). The attitude's whole-flight share is a strict
xfail: from the end of the alignment until the heading has converged from the alignment's
7.5 deg sigma (about 300 s, past the climb), its averaged NEES runs at 3.2-3.7 against the
band's 3.35, the excess traced to the large initial heading error (docs/filter.md, "Limits");
after 560 s it is inside at 96.6 % of the times."""

import json

import numpy as np
import pandas as pd
import pytest
from flights import flown

from ins_sim.analysis.consistency import share_inside
from ins_sim.app.montecarlo import monte_carlo
from ins_sim.nav.config import NavigatorConfig
from ins_sim.sensors.error_model import errors_from_mapping
from ins_sim.sensors.gnss import GnssSettings
from ins_sim.sensors.presets import PRESETS

pytestmark = [pytest.mark.slow, pytest.mark.xdist_group("turns")]
N_RUNS = 200
SEED = 19
CONVERGED_S = 560.0
"""Flight time (s from the log's start) after which the heading has converged."""
MATCHED = errors_from_mapping(
    {
        key: value
        for key, value in PRESETS["tactical"]["errors"].items()
        if "scale_factor" not in key and "misalignment" not in key
    },
    "test",
)


def _consistency(run_dir, out, errors, n_runs):
    result = monte_carlo(
        run_dir,
        n_runs,
        errors,
        seed=SEED,
        out=out,
        config=NavigatorConfig(gravity="jsbsim"),
        workers=2,
        report=False,
        gnss_settings=GnssSettings(),
    )
    table = pd.read_csv(out / "consistency.csv")
    return result.summary["consistency"], table


@pytest.fixture(scope="module")
def matched(tmp_path_factory):
    _, run_dir = flown("turns")
    return _consistency(run_dir, tmp_path_factory.mktemp("turns") / "mc", MATCHED, N_RUNS)


@pytest.mark.parametrize("name", ["nees_position", "nees_velocity", "nis_gnss"])
def test_the_averaged_nees_and_nis_inside_their_bands(matched, name):
    shares = matched[0]["share_inside"]
    assert shares[name] >= 0.9, json.dumps(shares)


def test_the_innovations_are_white(matched):
    """The whitened GNSS innovations' autocorrelation at lags 1-10 (montecarlo.consistency,
    pooled over the 200 runs): at most one lag outside its 95 % bound, none beyond 99.9 %."""
    white = matched[0]["whiteness"]
    rho, bound = np.abs(white["autocorrelation"]), white["bound"]
    assert white["lags"] == list(range(1, 11))
    assert np.sum(rho > bound) <= 1 and np.all(rho < bound * 3.29 / 1.96), white


def test_the_attitude_nees_inside_its_band_once_the_heading_has_converged(matched):
    _, table = matched
    later = table[table["t_s"] >= CONVERGED_S]
    band = (later["nees_low"], later["nees_high"])
    assert share_inside(later["nees_attitude"], band) >= 0.9


@pytest.mark.xfail(
    strict=True,
    reason="the heading's convergence from the fine alignment's 7.5 deg sigma: the attitude "
    "NEES at 3.2-3.7 against the band's 3.35 for about 300 s, inside 81 % of the whole flight "
    "(docs/filter.md, 'Limits')",
)
def test_the_attitude_nees_inside_its_band_over_the_whole_flight(matched):
    shares = matched[0]["share_inside"]
    assert shares["nees_attitude"] >= 0.9, json.dumps(shares)


def test_the_whole_preset_s_attitude_is_not_overconfident(tmp_path):
    """The whole preset, with its 300 ppm and 0.3 mrad, which the filter now carries as 18
    states (docs/filter.md, "State"): montecarlo gives every run the same scale factors and
    misalignments (sensors.presets fixes them), so the runs are not a draw from the filter's
    prior and the averaged NEES's band does not apply (a shared error does not average
    out). What must hold is that the attitude is not overconfident: its averaged NEES above
    the band at under 10 % of the times (0.2 % measured; 94 % without these states). The
    synthetic Monte Carlo that draws them per run (tests/test_filter_consistency.py) proves
    them consistent."""
    _, run_dir = flown("turns")
    errors = errors_from_mapping({"preset": "tactical"}, "test")
    _, table = _consistency(run_dir, tmp_path / "mc", errors, 50)
    above = float((table["nees_attitude"] > table["nees_high"]).mean())
    assert above < 0.1, above
