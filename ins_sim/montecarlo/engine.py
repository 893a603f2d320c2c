"""The Monte Carlo's engine: Dask distributed. An embedded LocalCluster of worker processes
on 127.0.0.1 by default (no dashboard unless asked), or a running cluster by its scheduler's
address; the shared campaign (realization.Campaign) goes to the cluster once (``scatter``),
one task per realization, results taken as they complete and kept on disk in batches so that
an interrupted run resumes (``resume``).

Batches: realizations [b B, (b + 1) B) form batch b (B = BATCH_RUNS); when all of a batch
are in, ``batch-BBBBBB.npz`` (arrays ``runs``, ``series``, ``drawn``) is written atomically
into the batch folder, beside ``settings.json``, the fingerprint of what the realizations
depend on. A resumed run takes the batches of a folder whose fingerprint matches.
"""

import contextlib
import io
import logging
import re
import shutil
import signal
import threading
import uuid
from pathlib import Path

import numpy as np

from ins_sim.exceptions import InputError, Parameter, named
from ins_sim.files import atomic, tables
from ins_sim.montecarlo.realization import realize, reference_errors

BATCH_RUNS = 10
"""Realizations per batch file."""
SCHEDULER = re.compile(r"tcp://(\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9._-]+):([0-9]{1,5})\Z")
CONNECT_TIMEOUT_S = 10.0
"""How long to wait for a given scheduler to answer."""
LOCAL_HOST = "127.0.0.1"


def check_cluster(workers, scheduler):
    """InputError unless ``scheduler`` is None or tcp://HOST:PORT, and, without a scheduler,
    ``workers`` a positive int."""
    if scheduler is not None:
        found = SCHEDULER.fullmatch(scheduler)
        if not found or not 0 < int(found[2]) < 65536:
            raise InputError(
                Parameter("scheduler"), f"expected tcp://HOST:PORT, found {scheduler!r}"
            )
    elif isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise InputError(
            Parameter("workers"), f"expected a positive number of workers, found {workers!r}"
        )


@contextlib.contextmanager
def client_of(workers=None, scheduler=None, dashboard_port=None):
    """Yield a distributed.Client: of a LocalCluster of ``workers`` single-threaded worker
    processes bound to 127.0.0.1 (dashboard on 127.0.0.1:dashboard_port if given, else
    none), or of the running scheduler at ``scheduler`` ("tcp://HOST:PORT"). Everything
    started here is closed on leaving, Ctrl-C included."""
    from distributed import Client, LocalCluster

    check_cluster(workers, scheduler)
    if scheduler is not None:
        try:
            client = Client(scheduler, timeout=CONNECT_TIMEOUT_S)
        except (OSError, TimeoutError) as exc:
            raise InputError(
                Parameter("scheduler"), f"no Dask scheduler answers at {scheduler} ({exc})"
            ) from None
        try:
            yield client
        finally:
            client.close()
        return
    dashboard = None if dashboard_port is None else f"{LOCAL_HOST}:{int(dashboard_port)}"
    with _interrupts_ignored_by_children():
        cluster = LocalCluster(
            n_workers=workers,
            threads_per_worker=1,
            processes=True,
            host=LOCAL_HOST,
            scheduler_port=0,
            dashboard_address=dashboard,
            worker_dashboard_address=None,
            # without a dashboard the scheduler still serves its health page: on a free port
            scheduler_kwargs={"dashboard_address": dashboard or f"{LOCAL_HOST}:0"},
            silence_logs=logging.CRITICAL,
        )
    failed = False
    try:
        with Client(cluster) as client:
            yield client
    except BaseException:
        failed = True
        raise
    finally:
        # interrupted or failed: the scheduler's complaints of closing clients are noise
        logger = logging.getLogger("distributed")
        level = logger.level
        if failed:
            logger.setLevel(logging.CRITICAL + 1)
        try:
            cluster.close()
        finally:
            logger.setLevel(level)


@contextlib.contextmanager
def _interrupts_ignored_by_children():
    """SIGINT ignored while the cluster's worker processes are started, so that they inherit
    the ignoring: a Ctrl-C reaches this process alone, which then closes the cluster. The
    handler is restored once they run (main thread only; elsewhere nothing changes)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def batch_of(run):
    """The batch of realization ``run``."""
    return run // BATCH_RUNS


def batch_runs(batch, n_runs):
    """The realizations of batch ``batch`` among n_runs."""
    return range(batch * BATCH_RUNS, min((batch + 1) * BATCH_RUNS, n_runs))


class Batches:
    """The batch folder of one Monte Carlo output (``.NAME.batches`` beside it)."""

    SETTINGS = "settings.json"

    def __init__(self, out_dir, fingerprint):
        out_dir = Path(out_dir)
        self.folder = out_dir.parent / f".{out_dir.name}.batches"
        self.fingerprint = fingerprint

    def path(self, batch):
        return self.folder / f"batch-{batch:06d}.npz"

    def start(self, resume):
        """Prepare the folder: with ``resume`` keep its batches if its fingerprint matches
        (InputError if it does not), else begin empty."""
        settings = self.folder / self.SETTINGS
        if resume and settings.is_file():
            if tables.read_json(settings) != self.fingerprint:
                raise InputError(
                    self.folder,
                    "holds batches of a Monte Carlo with other settings (log, truth, errors, "
                    f"seed, navigation or grid); run without {named('resume')} to start over",
                )
            return
        shutil.rmtree(self.folder, ignore_errors=True)
        self.folder.mkdir(parents=True)
        tables.write_json(settings, self.fingerprint)

    def load(self, n_runs, shape):
        """{batch: (series, drawn)} of the complete batches on disk among n_runs realizations
        whose series have ``shape`` (grid, errors); unreadable files count as absent."""
        found = {}
        for batch in range(batch_of(n_runs - 1) + 1):
            path = self.path(batch)
            if not path.is_file():
                continue
            expected = list(batch_runs(batch, n_runs))
            try:
                with np.load(path, allow_pickle=False) as data:
                    runs, series, drawn = data["runs"], data["series"], data["drawn"]
            except (OSError, ValueError, KeyError):
                continue
            if runs.tolist() == expected and series.shape == (len(expected), *shape):
                found[batch] = (series, drawn)
        return found

    def write(self, batch, runs, series, drawn):
        buffer = io.BytesIO()
        np.savez(buffer, runs=np.asarray(runs, dtype=np.int64), series=series, drawn=drawn)
        atomic.write_bytes(self.path(batch), buffer.getvalue())

    def remove(self):
        shutil.rmtree(self.folder, ignore_errors=True)


def run_realizations(
    client, campaign, errors, seed, n_runs, batches, series, drawn, progress, meanwhile=None
):
    """Fill series (n_runs, G, E) and drawn (n_runs, D) with every realization: those of the
    batches already on disk, and the rest computed on the cluster, each batch written as it
    completes. ``progress(done, total)`` after each realization. ``meanwhile()``, if given,
    runs here once the tasks are submitted, while the workers compute. Returns (number taken
    from disk, the reference errors of the ideal log, what ``meanwhile`` returned or None)."""
    from distributed import as_completed

    on_disk = batches.load(n_runs, series.shape[1:])
    for batch, (batch_series, batch_drawn) in on_disk.items():
        rows = list(batch_runs(batch, n_runs))
        series[rows] = batch_series
        drawn[rows] = batch_drawn
    todo = [k for k in range(n_runs) if batch_of(k) not in on_disk]
    done_before = n_runs - len(todo)
    if progress is not None:
        progress(done_before, n_runs)
    shared = client.scatter(campaign, hash=False)
    tag = uuid.uuid4().hex[:8]
    futures = {
        client.submit(
            realize, shared, errors, (seed, k), pure=False, key=f"ins_sim-realize-{tag}-{k}"
        ): k
        for k in todo
    }
    ideal = client.submit(reference_errors, shared, pure=False)
    missing = {}
    for k in todo:
        missing.setdefault(batch_of(k), set()).add(k)
    done = done_before
    try:
        aside = None if meanwhile is None else meanwhile()
        for future in as_completed(futures):
            k = futures[future]
            series[k], drawn[k] = future.result()
            future.release()
            batch = batch_of(k)
            missing[batch].discard(k)
            if not missing[batch]:
                rows = list(batch_runs(batch, n_runs))
                batches.write(batch, rows, series[rows], drawn[rows])
            done += 1
            if progress is not None:
                progress(done, n_runs)
        return done_before, ideal.result(), aside
    finally:
        client.cancel(list(futures) + [ideal])
