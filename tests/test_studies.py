"""Each study's simulation against its closed form (manual section 4.3), within the stated
tolerances; and the ``study`` command's files."""

import math

import numpy as np
import pytest

from ins_sim import cli
from ins_sim.nav.attitude import attitude_matrix
from ins_sim.nav.vertical import VERTICAL_RATE_RADPS
from ins_sim.studies import alignment, attitude, position, vertical


def test_alignment_study_matches_first_order_theory():
    table = alignment.run().table
    # Linear theory: second-order terms stay under 0.1 % up to 3 mg and 0.3 deg/h.
    assert table["relative_difference"].max() < 1e-3
    null = table["relative_difference"].isna()
    assert null.sum() == 10 and table.loc[null, "max_abs_difference_arcmin"].max() < 1e-6


def test_position_study_follows_schuler():
    result = position.run(duration_s=3600.0)
    assert result.table["difference_of_peak"].max() < 0.01
    assert "Schuler period from the simulation" in result.markdown
    w_s = position.schuler_rate_radps()
    assert 2 * math.pi / w_s / 60 == pytest.approx(84.4, rel=0.002)


def test_vertical_study_grows_as_cosh_and_the_loops_bound_it():
    table = vertical.run(duration_s=1800.0).table
    assert table["difference_of_peak"].max() < 0.005
    assert 1 / VERTICAL_RATE_RADPS == pytest.approx(571.0, abs=1.0)
    last = table.groupby("vertical")["up_sim_m"].last().abs()
    assert last["free"] > 3e4 and last["baro2"] < 100.0 and last["baro3"] < 0.1


def test_attitude_study_poisson_equation():
    table = attitude.run().table
    assert table["poisson_relative_difference"].max() < 0.01
    # Leaving out the frame-rate error is wrong by more than 5 % after ten minutes.
    assert table["without_dw_x_relative_difference"].iloc[-1] > 0.05


def test_beta_from_a_known_small_rotation():
    L = attitude_matrix(np.array([0.3]), np.array([0.1]), np.array([-0.2]))
    beta = np.array([2e-6, -1e-6, 3e-6])
    hat = np.array([[0, beta[2], -beta[1]], [-beta[2], 0, beta[0]], [beta[1], -beta[0], 0]])
    np.testing.assert_allclose(attitude.beta_from((np.eye(3) + hat) @ L, L)[0], beta, rtol=1e-9)


def test_study_command_writes_table_figure_and_page(tmp_path, capsys):
    assert cli.main(["study", "alignment", "--out", str(tmp_path)]) == 0
    for name in ("alignment.csv", "alignment.png", "alignment.md"):
        assert (tmp_path / name).stat().st_size > 0
    assert "![alignment](alignment.png)" in (tmp_path / "alignment.md").read_text()
    assert "gyro bias z1" in capsys.readouterr().out


def test_latitude_study_against_closed_forms():
    from ins_sim.studies import latitude

    table = latitude.run(n_seeds=100).table
    biased = table[table["case"].str.contains("bias") & (table["dlat_theory_arcmin"].abs() > 1e-9)]
    rel = (biased["dlat_sim_arcmin"] - biased["dlat_theory_arcmin"]).abs() / biased[
        "dlat_theory_arcmin"
    ].abs()
    assert rel.max() < 0.01
    noisy = table[table["case"].str.contains("noise")]
    # 100 seeds: the spread's sampling error is 7 %; allow 3.5 sigma.
    ratio = noisy["dlat_sim_arcmin"] / noisy["dlat_theory_arcmin"]
    assert ratio.between(0.75, 1.25).all()
    nav = noisy[noisy["case"].str.startswith("navigation")]
    assert nav["per_seed_relative_difference"].max() < 0.01


@pytest.mark.xdist_group("cruise-1h")
def test_position_study_in_flight_follows_the_forced_schuler_pendulum():
    from flights import flown

    _, run_dir = flown("cruise-1h")  # cut short to 10 minutes of flight
    rows, _curves = position.flight_cases(run_dir)
    assert len(rows) >= 2 and max(r["difference_of_peak"] for r in rows) < 0.05
    assert min(r["horizontal_sim_m"] for r in rows if r["t_min"] >= 9.9) > 1000.0
