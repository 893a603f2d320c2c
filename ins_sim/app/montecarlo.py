"""``montecarlo``: N realizations of the sensor errors on one flight, run on Dask
(montecarlo.engine, montecarlo.realization), their statistics (montecarlo.statistics) beside
the covariance model (analysis.covariance), written into ``montecarlo-NAME/`` whole.

Files (docs/formats.md): ``stats.csv`` (statistics.py), ``runs.parquet`` (each realization's
end errors and once-per-run draws), ``summary.json`` (the settings and the statistics at the
marks), ``montecarlo.html`` and ``montecarlo.png`` (montecarlo.page). With GNSS settings
each realization runs the matched filter (nav.aided) on fixes drawn from its seed, and
``consistency.csv`` (montecarlo.consistency) holds the averaged NEES and NIS; stats.csv then
has no covariance-model columns (that model is of the plain navigator).
"""

import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ins_sim.analysis.covariance import covariance_model
from ins_sim.app.outcome import Outcome, Status, kept_lines, wrote_line
from ins_sim.exceptions import InputError, Parameter, named
from ins_sim.files import checks, imu_log, outputs, runs, tables
from ins_sim.inputs import aiding as run_aiding
from ins_sim.inputs import run as run_input
from ins_sim.montecarlo import consistency, engine, statistics
from ins_sim.montecarlo.realization import CONSISTENCY, DRAWN_COLUMNS, ERRORS, Aiding, Campaign
from ins_sim.nav.aided import FilterSettings, GnssNoise
from ins_sim.nav.config import Init, Method, NavigatorConfig
from ins_sim.nav.navigator import alignment_samples
from ins_sim.report import text
from ins_sim.sensors.altimeter import Altimeter, altimeter_m
from ins_sim.sensors.error_model import errors_to_mapping
from ins_sim.sensors.gnss import MAX_VEL_SIGMA_MPS, GnssSettings
from ins_sim.version import __version__

KIND = "ins_sim montecarlo"
OUTPUT_FILES = ("stats.csv", "runs.parquet", "summary.json")
CONSISTENCY_FILE = "consistency.csv"
REPORT_FILES = ("montecarlo.html", "montecarlo.png")
LONG_FLIGHT_S = 3600.0
"""Flights navigated longer than this are kept every LONG_STEP_S, the others every STEP_S."""
STEP_S, LONG_STEP_S = 1.0, 10.0
MAX_RUNS = 1_000_000


@dataclass(frozen=True)
class MonteCarloResult:
    """What a Monte Carlo wrote: its folder, stats.csv's table, summary.json's content, the
    paths written and how many realizations came from batches already on disk."""

    out_dir: Path
    stats: object
    summary: dict
    written: tuple
    resumed_runs: int
    kept: tuple = ()


def is_montecarlo_dir(path):
    """True for a Monte Carlo's output from before manifests (files.outputs)."""
    path = Path(path)
    if not path.is_dir():
        return False
    summary = path / "summary.json"
    try:
        return summary.is_file() and tables.read_json(summary).get("kind") == KIND
    except InputError:
        return False


def grid_rows(n_nav, rate_hz, step_s):
    """Navigation rows every step_s (rounded to samples), and the last row."""
    stride = max(1, int(round(step_s * rate_hz)))
    rows = np.arange(0, n_nav, stride)
    return rows if rows[-1] == n_nav - 1 else np.append(rows, n_nav - 1)


def receiver_of(inp, gnss_settings):
    """The GnssSettings of ``gnss_settings``: itself, or the settings run.json records under
    gnss.NAME for a name."""
    if isinstance(gnss_settings, GnssSettings):
        return gnss_settings
    if not isinstance(gnss_settings, str) or inp.run_dir is None:
        raise InputError(
            Parameter("gnss_settings"),
            f"expected a GNSS settings name run.json records, found {checks.shown(gnss_settings)}",
        )
    return run_aiding.recorded_receiver(inp, gnss_settings, "gnss_settings")[0]


def filter_settings(errors, receiver, gnss_sigma_m=None, gnss_vel_sigma_mps=None):
    """The matched filter of a receiver: the IMU model ``errors``, the receiver's white sigmas
    (or the given ones, m and m/s), lever arm and latency."""
    sigma_m = receiver.sigma_m if gnss_sigma_m is None else run_aiding.sigma_pair(gnss_sigma_m)
    vel = (
        receiver.vel_sigma_mps
        if gnss_vel_sigma_mps is None
        else run_aiding.positive_sigma(
            gnss_vel_sigma_mps, "gnss_vel_sigma_mps", "m/s", MAX_VEL_SIGMA_MPS
        )
    )
    for key, value in (("gnss_sigma_m", sigma_m), ("gnss_vel_sigma_mps", (vel,))):
        if not all(x > 0.0 for x in value):
            raise InputError(
                Parameter(key),
                f"the GNSS settings have a zero white sigma: give the filter's with {named(key)}",
            )
    noise = GnssNoise(
        sigma_h_m=sigma_m[0],
        sigma_v_m=sigma_m[1],
        vel_sigma_mps=vel,
        lever_arm_m=receiver.lever_arm_m,
        latency_s=receiver.latency_s,
    )
    return FilterSettings(errors=errors, gnss=noise)


def monte_carlo(
    run_dir,
    n_runs,
    errors,
    *,
    seed=0,
    preset=None,
    name=None,
    out=None,
    config=None,
    step_s=None,
    workers=1,
    scheduler=None,
    client=None,
    dashboard_port=None,
    resume=False,
    report=True,
    progress=None,
    force=False,
    gnss_settings=None,
    gnss_sigma_m=None,
    gnss_vel_sigma_mps=None,
):
    """Run a Monte Carlo of the sensor errors ``errors`` on a run and write its results.

    Parameters
    ----------
    run_dir : str or Path
        A run directory with imu.txt (the ideal log), run.json and truth.csv.
    n_runs : int
        Number of realizations (at least 2); realization k uses the seed (seed, k).
    errors : sensors.error_model.SensorErrors
        The sensor-error settings.
    seed : int
        The campaign's seed S.
    preset, name : str or None
        The preset the settings came from (recorded), and the result's name (default the
        preset, else "custom"): the folder montecarlo-NAME in the run directory.
    out : str, Path or None
        The folder to write instead.
    config : nav.config.NavigatorConfig or None
        The navigator's settings (the manual's method; default NavigatorConfig()); the baro
        modes' altimeter gives its bias (m), white noise (sigma per sample, m; drawn per
        realization, montecarlo.realization) and loop time constant (s); its seed is not used.
    step_s : float or None
        The statistics' time step, s (default 1 s, 10 s for flights longer than an hour).
    workers, scheduler, client, dashboard_port
        The cluster: a LocalCluster of ``workers`` processes on 127.0.0.1 (dashboard on
        127.0.0.1:dashboard_port if given), or the scheduler at "tcp://HOST:PORT", or a
        distributed.Client of the caller's.
    force : bool
        Replace files of someone else's in the output folder where the outputs go (files.outputs:
        other files there are kept).
    resume : bool
        Take the batches an interrupted run of the same settings left.
    report : bool
        Write montecarlo.html and montecarlo.png (the statistics' files are always written).
    progress : callable or None
        progress(done, total) after each realization.
    gnss_settings : sensors.gnss.GnssSettings, str or None
        Aid every realization with GNSS: a receiver's settings, or the NAME of those run.json
        records under gnss.NAME; realization k draws its fixes from (S, k) (montecarlo.
        realization) and runs the matched filter (nav.aided, the IMU model ``errors``, the
        receiver's white sigmas, lever arm and latency) from its fine alignment.
    gnss_sigma_m, gnss_vel_sigma_mps : (H, V) m, float m/s or None
        The filter's white GNSS sigmas instead of the receiver's (a mismatched filter).

    Returns
    -------
    MonteCarloResult
    """
    n_runs = checks.check_seed(n_runs, Parameter("n_runs"), "number of runs")
    if not 2 <= n_runs <= MAX_RUNS:
        raise InputError(Parameter("n_runs"), f"expected 2 to {MAX_RUNS} runs, found {n_runs}")
    seed = checks.check_seed(seed, Parameter("seed"))
    name = checks.check_name(name or preset or "custom", Parameter("name"), "Monte Carlo name")
    config = config or NavigatorConfig()
    if config.method != Method.MANUAL or config.init != Init.ALIGN:
        raise InputError(
            Parameter("config"),
            "the Monte Carlo (and its covariance model) is of the manual's method from its "
            "alignment",
        )
    if client is None:
        engine.check_cluster(workers, scheduler, dashboard_port)
        if scheduler is not None:
            engine.check_scheduler(scheduler)
    inp = run_input.resolve(run_dir, align_s=config.align_s)
    if inp.truth_path is None:
        raise InputError(run_dir, f"a Monte Carlo scores against {runs.TRUTH_NAME}: none here")
    config = config.with_align_s(inp.align_s)
    receiver = settings_filter = None
    if gnss_settings is not None:
        receiver = receiver_of(inp, gnss_settings)
        settings_filter = filter_settings(errors, receiver, gnss_sigma_m, gnss_vel_sigma_mps)
    elif gnss_sigma_m is not None or gnss_vel_sigma_mps is not None:
        raise InputError(
            Parameter("gnss_sigma_m" if gnss_sigma_m is not None else "gnss_vel_sigma_mps"),
            f"the filter's GNSS sigmas need {named('gnss_settings')}",
        )
    out_dir = Path(out) if out is not None else Path(run_dir) / f"montecarlo-{name}"
    planned = [*OUTPUT_FILES, *(REPORT_FILES if report else ())]
    if receiver is not None:
        planned.append(CONSISTENCY_FILE)
    inputs = [inp.imu_path, inp.truth_path, Path(run_dir) / runs.SETTINGS_NAME]
    outputs.check_target(out_dir, "montecarlo", planned, inputs, force, earlier=is_montecarlo_dir)
    log = imu_log.read_log(inp.imu_path, rate_hz=inp.rate_hz)
    truth = tables.read_csv(inp.truth_path)
    at_samples = truth.iloc[
        tables.rows_at(truth, log.t_s, inp.truth_path, "truth", "the model follows every sample")
    ].reset_index(drop=True)
    n_align = alignment_samples(inp.align_s, inp.rate_hz)
    n_nav = len(log) - n_align
    if n_nav < 2:
        raise InputError(inp.imu_path, f"holds nothing after the {inp.align_s:g} s alignment")
    duration_s = float(log.t_s[-1] - log.t_s[n_align])
    if step_s is None:
        step_s = LONG_STEP_S if duration_s > LONG_FLIGHT_S else STEP_S
    step_s = checks.number(step_s, Parameter("step_s"), None, "s", 1.0 / inp.rate_hz, duration_s)
    grid = grid_rows(n_nav, inp.rate_hz, step_s)
    heights = None
    altimeter = config.altimeter
    if config.aided:
        base = Altimeter(bias_m=altimeter.bias_m, time_s=altimeter.time_s)
        heights = altimeter_m(truth, log.t_s, base, where=inp.truth_path)
    campaign = Campaign(
        log=log,
        start=inp.start,
        rate_hz=inp.rate_hz,
        config=config,
        altimeter_m=heights,
        grid=grid,
        truth_rows=at_samples.iloc[n_align + grid].reset_index(drop=True),
        where=str(inp.imu_path),
        aiding=None
        if receiver is None
        else Aiding(
            receiver=receiver,
            settings=settings_filter,
            truth=truth,
            truth_samples=at_samples,
            increments=inp.increments,
        ),
    )
    navigation = config.settings()
    if receiver is not None:
        navigation = {
            **navigation,
            "method": Method.PRECISE.label,
            "filter": settings_filter.settings(),
            "gnss_settings": receiver.mapping(),
        }
    fingerprint = {
        "imu_sha256": runs.file_digest(inp.imu_path),
        "truth_sha256": runs.file_digest(inp.truth_path),
        "errors": errors_to_mapping(errors),
        "seed": seed,
        "navigation": navigation,
        "step_s": step_s,
        "ins_sim": __version__,
    }

    def model_of():
        """The covariance model, computed while the workers run the realizations."""
        return covariance_model(
            log,
            at_samples,
            inp.align_s,
            inp.rate_hz,
            errors,
            grid,
            vertical=config.vertical.label,
            baro_bias_m=altimeter.bias_m,
            baro_noise_m=altimeter.noise_m if config.aided else 0.0,
            baro_time_s=altimeter.time_s,
        )

    batches = engine.Batches(out_dir, fingerprint)
    batches.start(resume)
    try:
        columns = len(ERRORS) + (len(CONSISTENCY) if receiver is not None else 0)
        series = np.empty((n_runs, len(grid), columns))
        drawn = np.empty((n_runs, len(DRAWN_COLUMNS)))
        meanwhile = model_of if receiver is None else None
        if client is not None:
            resumed, ideal, model = engine.run_realizations(
                client, campaign, errors, seed, n_runs, batches, series, drawn, progress, meanwhile
            )
        else:
            with engine.client_of(workers, scheduler, dashboard_port) as own:
                resumed, ideal, model = engine.run_realizations(
                    own, campaign, errors, seed, n_runs, batches, series, drawn, progress, meanwhile
                )
        extra, series = series[:, :, len(ERRORS) :], series[:, :, : len(ERRORS)]
        t_grid = log.t_s[n_align + grid]
        stats = statistics.statistics(series, t_grid, t_grid - log.t_s[n_align], ideal, model)
        summary = {
            "kind": KIND,
            "scenario": inp.settings.get("scenario"),
            "run": str(Path(run_dir)),
            "imu": inp.imu_path.name,
            "runs": n_runs,
            "seed": seed,
            "preset": preset,
            "name": name,
            "errors": errors_to_mapping(errors),
            "navigation": navigation,
            "step_s": step_s,
            "model_sensor_states": None if model is None else list(model.groups),
            "statistics": statistics.summary_of(stats),
        }
        if receiver is not None:
            averaged = consistency.table(extra, log.t_s[n_align])
            checked = tables.as_written(averaged, consistency.decimals())
            summary["consistency"] = consistency.summary_of(
                checked, n_runs, errors, consistency.whiteness(extra)
            )
        files = {
            "stats.csv": tables.format_csv(stats, statistics.decimals()),
            "runs.parquet": statistics.parquet_bytes(statistics.runs_table(series, drawn)),
            "summary.json": tables.json_bytes(summary),
        }
        if receiver is not None:
            files[CONSISTENCY_FILE] = tables.format_csv(averaged, consistency.decimals())
        if report:
            from ins_sim.montecarlo import page  # matplotlib loads only for a report
            from ins_sim.report.plots import png_bytes

            title = (
                f"{inp.settings.get('scenario') or 'run'}: Monte Carlo of {n_runs} runs ({name})"
            )
            png = png_bytes(page.figure(stats, series, title))
            files["montecarlo.html"] = page.html_page(summary, png, title).encode("utf-8")
            files["montecarlo.png"] = png
        with outputs.folder(
            out_dir,
            "montecarlo",
            force=force,
            inputs=inputs,
            earlier=is_montecarlo_dir,
            planned=planned,
        ) as (tmp, written):
            for file_name, data in files.items():
                (tmp / file_name).write_bytes(data)
        batches.remove()
    finally:
        batches.release()
    return MonteCarloResult(
        out_dir=out_dir,
        stats=stats,
        summary=summary,
        written=tuple(out_dir / f for f in files),
        resumed_runs=resumed,
        kept=tuple(written.kept),
    )


def end_lines(summary):
    """What the command prints: the statistics at the end of navigation, one error a line."""
    rows = statistics.end_rows(summary["statistics"])
    header = ["error", "unit", "mean", "std", "model std", "std/model", "|e| 95%", "|e| 99%"]
    t_end = summary["statistics"]["at_nav_time_s"][-1]
    table = text.text_table(header, [[str(x) for x in row] for row in rows], left_columns=0)
    lines = [f"at the end of navigation ({t_end:g} s), {summary['runs']} runs:", *table]
    if "consistency" in summary:
        lines += consistency.lines(summary["consistency"])
    return lines


def run(run_dir=None, *, n_runs, errors, progress=None, **settings):
    """The ``montecarlo`` command: monte_carlo (``settings`` are its keyword parameters) of
    the run (default: the newest), its pace and the statistics at the end; Ctrl-C keeps the
    completed batches for ``resume`` and ends with Status.INTERRUPTED."""
    run_dir = runs.latest_run() if run_dir is None else run_dir
    done = [0]

    def counted(number, total):
        done[0] = number
        if progress is not None:
            progress(number, total)

    wall0 = time.perf_counter()
    try:
        result = monte_carlo(run_dir, n_runs, errors, progress=counted, **settings)
    except KeyboardInterrupt:
        return Outcome(
            status=Status.INTERRUPTED,
            problem=f"interrupted after {done[0]} of {n_runs} runs; the completed batches are "
            f"kept: run the same command with {named('resume')} to go on",
        )
    wall_s = time.perf_counter() - wall0
    computed = n_runs - result.resumed_runs
    lines = [
        f"{n_runs} runs ({result.resumed_runs} from earlier batches) in {wall_s:.1f} s: "
        f"{computed / wall_s:.2f} runs/s",
        *end_lines(result.summary),
        wrote_line(result.written),
        *kept_lines(result.out_dir, list(result.kept)),
    ]
    return Outcome(lines, result.written)
