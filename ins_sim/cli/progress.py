"""Progress bars on a terminal (tqdm): the simulated time of a flight against the scenario's
expected length, and the runs of a Monte Carlo."""

PROGRESS_AFTER_S = 2.0
"""A progress bar appears only for runs that have already taken this much wall time."""
BAR_FORMAT = (
    "{desc:<22} {percentage:3.0f}%|{bar}| {n:.0f}/{total:.0f} s flown [{elapsed}<{remaining}]"
)
"""The bar: phase, share of the expected log, simulated seconds, wall time spent and left."""


def flight_bar(stream, scenario, duration_s=None, delay_s=PROGRESS_AFTER_S):
    """(show, close) for flight.fly's progress callback: a tqdm bar on ``stream``, shown once
    ``delay_s`` of wall time have passed, of the simulated time against the scenario's
    expected length (flight.timeline.Timeline), with tqdm's estimate of the wall time left;
    close(end_s) fills it to the log's length."""
    from tqdm import tqdm

    from ins_sim.flight.timeline import Timeline

    timeline = Timeline(scenario, duration_s)
    bar = tqdm(
        total=timeline.expected_s(scenario.settle_s, 0),
        file=stream,
        delay=delay_s,
        bar_format=BAR_FORMAT,
        dynamic_ncols=True,
    )

    def show(t_s, phase, number, total):
        bar.total = timeline.expected_s(t_s, number)
        bar.set_description_str(phase[:22], refresh=False)
        bar.update(t_s - scenario.settle_s - bar.n)

    def close(end_s=None):
        if end_s is not None:
            bar.total = end_s
            bar.set_description_str("flown", refresh=False)
            bar.update(end_s - bar.n)
        bar.close()

    return show, close


def count_bar(stream):
    """A progress callback (done, total) drawing a tqdm bar of runs on ``stream``, and its
    close."""
    from tqdm import tqdm

    bar = []

    def show(done, total):
        if not bar:
            bar.append(tqdm(total=total, unit="run", file=stream, leave=False, dynamic_ncols=True))
        bar[0].update(done - bar[0].n)

    def close():
        if bar:
            bar[0].close()

    return show, close
