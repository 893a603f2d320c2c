"""The covariance model against the Monte Carlo on a real flight: cruise-1h (its first ten
minutes after the alignment: take-off, climb and the first turns, flown by JSBSim), the
tactical preset, N = 200 realizations on a local Dask cluster of two workers.

Bound: the sample standard deviation of N = 200 Gaussian errors has a relative standard error
of 1/sqrt(2 (N - 1)) = 5 %; each of the model's nine errors (position, velocity, attitude) at
two times must agree within three of them, 15 %. The model is linear; the tactical errors stay
in its range (attitude errors of arcminutes, position errors far below the Earth's radius).
"""

import math

import pytest
from flights import flown

from ins_sim.analysis.covariance import OUTPUTS
from ins_sim.app.montecarlo import monte_carlo
from ins_sim.nav.config import NavigatorConfig
from ins_sim.sensors.error_model import errors_from_mapping

N_RUNS = 200
BOUND = 3.0 / math.sqrt(2.0 * (N_RUNS - 1))


@pytest.mark.slow
@pytest.mark.xdist_group("cruise-1h")
def test_covariance_model_matches_the_monte_carlo_in_flight(tmp_path):
    _, run_dir = flown("cruise-1h")
    errors = errors_from_mapping({"preset": "tactical"}, "test")
    result = monte_carlo(
        run_dir,
        N_RUNS,
        errors,
        seed=11,
        preset="tactical",
        out=tmp_path / "mc",
        config=NavigatorConfig(gravity="jsbsim"),
        step_s=10.0,
        workers=2,
    )
    stats = result.stats
    checked = []
    for row in (len(stats) // 2, len(stats) - 1):
        for name in OUTPUTS:
            ratio = stats[f"{name}_std"].iloc[row] / stats[f"{name}_std_model"].iloc[row]
            checked.append((name, float(stats["nav_time_s"].iloc[row]), ratio))
    assert all(abs(ratio - 1.0) < BOUND for _, _, ratio in checked), checked
    # the page: self-contained, with the model beside the statistics
    html = (result.out_dir / "montecarlo.html").read_text()
    assert "data:image/png;base64," in html and 'src="http' not in html
    assert (result.out_dir / "montecarlo.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    ratios = result.summary["statistics"]["errors"]["north_m"]["std_ratio"]
    assert ratios[-1] == pytest.approx(checked[len(OUTPUTS)][2], rel=1e-3)
