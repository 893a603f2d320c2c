"""The Monte Carlo's engine: Dask distributed. An embedded LocalCluster of worker processes
on 127.0.0.1 by default (no dashboard unless asked), or a running cluster by its scheduler's
address; the shared campaign (realization.Campaign) goes to the cluster once (``scatter``),
one task per realization, results taken as they complete and kept on disk in batches so that
an interrupted run resumes (``resume``).

Batches: realizations [b B, (b + 1) B) form batch b (B = BATCH_RUNS); when all of a batch
are in, ``batch-BBBBBB.npz`` (arrays ``runs``, ``series``, ``drawn``) is written atomically
into the campaign's batch folder ``.NAME.batches/KEY/`` beside the output, KEY the SHA-256 of
the fingerprint of what the realizations depend on (log, truth, errors, seed, navigation,
grid), which ``settings.json`` holds. A campaign locks its folder while it runs (fcntl.flock):
two campaigns of the same output never share batches, and a second one of the same settings
is refused while the first runs. A resumed run takes the batches of its own folder; one that
cannot be read whole counts as absent and is computed again.

A given scheduler is first asked for its handshake (check_scheduler): a Dask scheduler speaks
first on a new connection, framed as distributed's protocol frames it; a peer that is silent
past CONNECT_TIMEOUT_S, or answers anything else (an HTTP service, an SSH server), is refused
in one line before distributed.Client is given the address.
"""

import asyncio
import concurrent.futures
import contextlib
import fcntl
import hashlib
import io
import logging
import os
import re
import shutil
import signal
import socket
import struct
import threading
import time
import uuid
import zipfile
from pathlib import Path

import numpy as np

from ins_sim.exceptions import InputError, Parameter, named
from ins_sim.files import atomic, checks, tables
from ins_sim.montecarlo.realization import realize, reference_errors

BATCH_RUNS = 10
"""Realizations per batch file."""
SCHEDULER = re.compile(r"tcp://(\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9._-]+):([0-9]{1,5})\Z")
CONNECT_TIMEOUT_S = 10.0
"""How long to wait for a given scheduler to answer."""
LOCAL_HOST = "127.0.0.1"
MAX_WORKERS = 512
"""Most worker processes of a local cluster (each takes about 150 MB)."""
MAX_HANDSHAKE_BYTES = 1 << 16
"""Largest first message a Dask scheduler sends (its handshake is about 100 bytes)."""


def _positive_int(value):
    return not isinstance(value, bool) and isinstance(value, int) and value >= 1


def check_cluster(workers, scheduler, dashboard_port=None):
    """InputError unless ``scheduler`` is None or tcp://HOST:PORT, and, without a scheduler,
    ``workers`` a positive int up to MAX_WORKERS and ``dashboard_port`` None or a port of 1
    to 65535."""
    if scheduler is not None:
        found = SCHEDULER.fullmatch(scheduler)
        if not found or not 0 < int(found[2]) < 65536:
            raise InputError(
                Parameter("scheduler"), f"expected tcp://HOST:PORT, found {checks.shown(scheduler)}"
            )
        return
    if not _positive_int(workers):
        raise InputError(
            Parameter("workers"),
            f"expected a positive number of workers, found {checks.shown(workers)}",
        )
    if workers > MAX_WORKERS:
        raise InputError(
            Parameter("workers"), f"expected at most {MAX_WORKERS} workers, found {workers}"
        )
    if dashboard_port is not None and not (
        _positive_int(dashboard_port) and dashboard_port < 65536
    ):
        raise InputError(
            Parameter("dashboard_port"),
            f"expected a port of 1 to 65535, found {checks.shown(dashboard_port)}",
        )


def _receive(sock, n, deadline):
    """``n`` bytes from ``sock`` before the time.monotonic() ``deadline``; TimeoutError after
    it, EOFError if the peer closes first."""
    data = bytearray()
    while len(data) < n:
        left = deadline - time.monotonic()
        if left <= 0:
            raise TimeoutError
        sock.settimeout(left)
        chunk = sock.recv(n - len(data))
        if not chunk:
            raise EOFError
        data += chunk
    return bytes(data)


def check_scheduler(address, timeout_s=None):
    """InputError (parameter scheduler) unless a Dask scheduler answers at ``address``
    (tcp://HOST:PORT) within ``timeout_s`` (default CONNECT_TIMEOUT_S) in all: its first
    message, the handshake, must arrive whole, framed as distributed.comm.tcp frames it (a
    little-endian length, then distributed.protocol's frames) and decode by distributed's own
    protocol to a mapping; then its reply to Dask's identity request must name a scheduler (a
    worker greets alike)."""
    from distributed.protocol import loads
    from distributed.protocol.utils import unpack_frames

    timeout_s = CONNECT_TIMEOUT_S if timeout_s is None else timeout_s
    found = SCHEDULER.fullmatch(address)
    host, port = found[1].strip("[]"), int(found[2])
    deadline = time.monotonic() + timeout_s
    where = Parameter("scheduler")
    try:
        with socket.create_connection((host, port), timeout=timeout_s) as sock:
            (size,) = struct.unpack("<Q", _receive(sock, 8, deadline))
            if not 16 <= size <= MAX_HANDSHAKE_BYTES:
                raise ValueError(f"a first message of {size} bytes")
            message = loads(unpack_frames(_receive(sock, size, deadline)))
            if not isinstance(message, dict):
                raise ValueError("a first message that is no handshake")
    except TimeoutError:
        raise InputError(
            where,
            f"no Dask scheduler answers at {address}: the peer said nothing within "
            f"{timeout_s:g} s (a Dask scheduler greets at once)",
        ) from None
    except EOFError:
        raise InputError(
            where, f"the peer at {address} closed the connection: it is not a Dask scheduler"
        ) from None
    except OSError as exc:
        raise InputError(
            where, f"no Dask scheduler answers at {address} ({exc.strerror or exc})"
        ) from None
    except Exception:  # anything distributed's protocol cannot read: not a Dask peer
        raise InputError(
            where,
            f"the peer at {address} is not a Dask scheduler (its first bytes are not Dask's "
            "handshake)",
        ) from None
    # in a thread of its own: the caller may be running an event loop (a notebook)
    with concurrent.futures.ThreadPoolExecutor(1) as pool:
        left_s = max(deadline - time.monotonic(), 1.0)
        kind = pool.submit(asyncio.run, _identity_type(address, left_s)).result()
    if kind != "Scheduler":
        raise InputError(
            where,
            f"the peer at {address} speaks Dask but is a {checks.shown(kind)[1:-1]}, not a "
            "scheduler (a worker's or a nanny's port?)",
        )


async def _identity_type(address, timeout_s):
    """The ``type`` a Dask server at ``address`` gives in reply to the identity request every
    one of them answers ("Scheduler", "Worker", "Nanny"), or None."""
    from distributed.core import rpc

    try:
        async with rpc(address, timeout=timeout_s) as peer:
            identity = await asyncio.wait_for(peer.identity(), timeout_s)
    except (OSError, TimeoutError):
        return None
    return identity.get("type") if isinstance(identity, dict) else None


@contextlib.contextmanager
def client_of(workers=None, scheduler=None, dashboard_port=None):
    """Yield a distributed.Client: of a LocalCluster of ``workers`` single-threaded worker
    processes bound to 127.0.0.1 (dashboard on 127.0.0.1:dashboard_port if given, else
    none), or of the running scheduler at ``scheduler`` ("tcp://HOST:PORT"). Everything
    started here is closed on leaving, Ctrl-C included."""
    from distributed import Client, LocalCluster

    check_cluster(workers, scheduler, dashboard_port)
    if scheduler is not None:
        check_scheduler(scheduler)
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
    """The batch folder of one campaign: ``.NAME.batches/KEY/`` beside the output folder NAME,
    KEY the fingerprint's SHA-256 (module docstring), locked while the campaign runs."""

    SETTINGS = "settings.json"
    LOCK = "lock"
    KEY_CHARS = 16

    def __init__(self, out_dir, fingerprint):
        out_dir = Path(out_dir)
        self.parent = out_dir.parent / f".{out_dir.name}.batches"
        key = hashlib.sha256(tables.json_bytes(fingerprint)).hexdigest()[: self.KEY_CHARS]
        self.folder = self.parent / key
        self.fingerprint = fingerprint
        self._lock = None

    def path(self, batch):
        return self.folder / f"batch-{batch:06d}.npz"

    @staticmethod
    def _locked(folder):
        """A descriptor holding the lock of ``folder`` (made if need be), or None if another
        process holds it."""
        fd = os.open(folder / Batches.LOCK, os.O_RDWR | os.O_CREAT, 0o666)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(fd)
            return None
        return fd

    def _others(self):
        """The batch folders of this output that are not this campaign's."""
        if not self.parent.is_dir():
            return []
        return [p for p in self.parent.iterdir() if p != self.folder]

    def start(self, resume):
        """Lock the campaign's folder and prepare it: with ``resume`` keep its batches
        (InputError if only batches of other settings are there), else begin empty, the
        unlocked batch folders of other settings of this output removed too. InputError if
        another process runs this campaign now."""
        mine = (self.folder / self.SETTINGS).is_file()
        if resume and not mine and self._others():
            raise InputError(
                self.parent,
                "holds batches of a Monte Carlo with other settings (log, truth, errors, "
                f"seed, navigation or grid); run without {named('resume')} to start over",
            )
        self.folder.mkdir(parents=True, exist_ok=True)
        self._lock = self._locked(self.folder)
        if self._lock is None:
            raise InputError(
                self.parent,
                "another Monte Carlo of the same settings is writing these batches now; wait "
                "for it to end",
            )
        if resume and mine and tables.read_json(self.folder / self.SETTINGS) == self.fingerprint:
            return
        for entry in self.folder.iterdir():
            if entry.name != self.LOCK:
                entry.unlink() if not entry.is_dir() else shutil.rmtree(entry)
        if not resume:
            for other in self._others():
                fd = self._locked(other) if other.is_dir() else None
                if fd is not None or not other.is_dir():
                    _remove(other)
                if fd is not None:
                    os.close(fd)
        tables.write_json(self.folder / self.SETTINGS, self.fingerprint)

    def load(self, n_runs, shape, drawn_columns):
        """{batch: (series, drawn)} of the complete batches on disk among n_runs realizations
        whose series have ``shape`` (grid, errors) and ``drawn_columns`` drawn values; a file
        that cannot be read whole (truncated, damaged, of other shapes) counts as absent."""
        found = {}
        for batch in range(batch_of(n_runs - 1) + 1):
            path = self.path(batch)
            if not path.is_file():
                continue
            expected = list(batch_runs(batch, n_runs))
            try:
                with np.load(path, allow_pickle=False) as data:
                    runs, series, drawn = data["runs"], data["series"], data["drawn"]
            except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile):
                continue
            if (
                runs.tolist() == expected
                and series.shape == (len(expected), *shape)
                and drawn.shape == (len(expected), drawn_columns)
                and np.isfinite(series).all()
            ):
                found[batch] = (series, drawn)
        return found

    def write(self, batch, runs, series, drawn):
        buffer = io.BytesIO()
        np.savez(buffer, runs=np.asarray(runs, dtype=np.int64), series=series, drawn=drawn)
        atomic.write_bytes(self.path(batch), buffer.getvalue())

    def remove(self):
        """Remove the campaign's folder (and the output's batch folder when it is empty)."""
        shutil.rmtree(self.folder, ignore_errors=True)
        with contextlib.suppress(OSError):
            self.parent.rmdir()

    def release(self):
        """Let go of the lock (the batches stay for a resume)."""
        if self._lock is not None:
            os.close(self._lock)
            self._lock = None


def _remove(path):
    if path.is_dir() and not path.is_symlink():
        shutil.rmtree(path, ignore_errors=True)
    else:
        with contextlib.suppress(FileNotFoundError):
            path.unlink()


def run_realizations(
    client, campaign, errors, seed, n_runs, batches, series, drawn, progress, meanwhile=None
):
    """Fill series (n_runs, G, E) and drawn (n_runs, D) with every realization: those of the
    batches already on disk, and the rest computed on the cluster, each batch written as it
    completes. ``progress(done, total)`` after each realization. ``meanwhile()``, if given,
    runs here once the tasks are submitted, while the workers compute. Returns (number taken
    from disk, the reference errors of the ideal log, what ``meanwhile`` returned or None)."""
    from distributed import as_completed

    on_disk = batches.load(n_runs, series.shape[1:], drawn.shape[1])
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
