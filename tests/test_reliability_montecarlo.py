"""Issue 21, kind 4: the Monte Carlo's cluster and batches. A --scheduler that is not Dask (an
HTTP service, a peer that greets with other bytes, one that accepts and stays silent) is
refused in one line within the deadline, beside a real Dask scheduler that passes; campaigns
of the same output keep their batches apart, a running one locks its own, a damaged batch is
absent; workers and ports are bounded."""

import http.server
import socket
import threading
import time

import numpy as np
import pytest

from ins_sim.exceptions import InputError
from ins_sim.montecarlo import engine

DEADLINE_S = 1.0
"""The handshake's deadline in these tests (the command's is engine.CONNECT_TIMEOUT_S)."""


@pytest.fixture
def peer():
    """peer(greeting) -> tcp://127.0.0.1:PORT of a TCP server on 127.0.0.1 that accepts one
    connection and sends ``greeting`` (None: nothing, ever), holding the connection open."""
    sockets = []

    def start(greeting):
        server = socket.create_server(("127.0.0.1", 0))
        sockets.append(server)

        def accept():
            try:
                conn, _ = server.accept()
            except OSError:
                return
            sockets.append(conn)
            if greeting is not None:
                conn.sendall(greeting)

        threading.Thread(target=accept, daemon=True).start()
        return f"tcp://127.0.0.1:{server.getsockname()[1]}"

    yield start
    for s in sockets:
        s.close()


@pytest.fixture
def http_service():
    """A real HTTP server on 127.0.0.1 (as a Dask dashboard's port serves): it waits for a
    request and never speaks first."""
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), http.server.BaseHTTPRequestHandler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    yield f"tcp://127.0.0.1:{server.server_address[1]}"
    server.shutdown()
    server.server_close()


def refused_within(address, words, deadline_s=DEADLINE_S):
    began = time.monotonic()
    with pytest.raises(InputError) as caught:
        engine.check_scheduler(address, timeout_s=deadline_s)
    took_s = time.monotonic() - began
    text = str(caught.value)
    assert "\n" not in text and words in text and address in text, text
    return took_s


def test_a_silent_peer_is_refused_at_the_deadline(peer):
    took_s = refused_within(peer(None), "the peer said nothing within 1 s")
    assert DEADLINE_S <= took_s < DEADLINE_S + 2.0


def test_an_http_service_is_refused_at_the_deadline(http_service):
    took_s = refused_within(http_service, "said nothing within")
    assert took_s < DEADLINE_S + 2.0


@pytest.mark.parametrize(
    "greeting",
    [b"SSH-2.0-OpenSSH_9.6\r\n", b"HTTP/1.1 400 Bad Request\r\n\r\n", (40).to_bytes(8, "little")],
)
def test_a_peer_greeting_with_other_bytes_is_not_dask(peer, greeting):
    """An SSH banner, an HTTP answer (whose first 8 bytes, read as a length, are 3.07 EiB), a
    plausible length followed by nothing that decodes."""
    address = peer(greeting + b"\x00" * 64)
    assert refused_within(address, "is not a Dask scheduler") < DEADLINE_S


def test_a_closed_port_is_named(peer):
    with socket.create_server(("127.0.0.1", 0)) as s:
        port = s.getsockname()[1]
    refused_within(f"tcp://127.0.0.1:{port}", "no Dask scheduler answers at")


def in_process_cluster(n_workers):
    """A real Dask scheduler (and ``n_workers`` workers) in this process, on 127.0.0.1 TCP."""
    from distributed import LocalCluster

    return LocalCluster(
        n_workers=n_workers,
        processes=False,
        protocol="tcp",
        host="127.0.0.1",
        dashboard_address=None,
        scheduler_kwargs={"dashboard_address": "127.0.0.1:0"},
    )


def test_a_real_dask_scheduler_passes_the_handshake():
    with in_process_cluster(0) as cluster:
        address = cluster.scheduler_address
        assert address.startswith("tcp://127.0.0.1:")
        engine.check_scheduler(address, timeout_s=5.0)


def test_the_command_refuses_a_silent_scheduler_in_one_line(
    peer, make_run, tmp_path, run_cli, monkeypatch
):
    monkeypatch.setattr(engine, "CONNECT_TIMEOUT_S", DEADLINE_S)
    run = make_run(tmp_path / "rest", duration_s=190.0)
    address = peer(None)
    began = time.monotonic()
    status, _, err = run_cli("montecarlo", run, "--runs", "3", "--scheduler", address)
    assert status == 2 and time.monotonic() - began < 30
    assert err.count("\n") == 1 and f"--scheduler: no Dask scheduler answers at {address}" in err
    assert sorted(p.name for p in run.iterdir()) == ["imu.txt", "run.json", "truth.csv"]


@pytest.mark.parametrize(
    "flags, words",
    [
        (["--workers", "100000"], "--workers: expected at most 512 workers"),
        (["--dashboard-port", "70000"], "--dashboard-port: expected a port of 1 to 65535"),
        (["--dashboard-port", "0"], "--dashboard-port: expected a port of 1 to 65535"),
    ],
)
def test_workers_and_ports_are_bounded(make_run, tmp_path, run_cli, flags, words):
    run = make_run(tmp_path / "rest", duration_s=190.0)
    status, _, err = run_cli("montecarlo", run, "--runs", "3", *flags)
    assert status == 2 and words in err and err.count("\n") == 1


FINGERPRINT = {"imu_sha256": "a", "seed": 1}
SHAPE = (4, 3)


def batch(runs, value):
    return list(runs), np.full((len(runs), *SHAPE), value), np.full((len(runs), 2), value)


def test_two_campaigns_of_one_output_keep_their_batches_apart(tmp_path):
    out = tmp_path / "montecarlo-x"
    first = engine.Batches(out, FINGERPRINT)
    second = engine.Batches(out, {**FINGERPRINT, "seed": 2})
    assert first.folder != second.folder and first.folder.parent == second.folder.parent
    first.start(resume=False)
    first.write(0, *batch(range(10), 1.0))
    first.release()
    # the other campaign's resume sees only other settings: refused, nothing mixed
    with pytest.raises(InputError, match="other settings"):
        second.start(resume=True)
    # the first resumes its own batch
    again = engine.Batches(out, FINGERPRINT)
    again.start(resume=True)
    loaded = again.load(12, SHAPE, 2)
    assert list(loaded) == [0] and (loaded[0][0] == 1.0).all()
    again.release()


def test_a_running_campaign_locks_its_batches(tmp_path):
    out = tmp_path / "montecarlo-x"
    running = engine.Batches(out, FINGERPRINT)
    running.start(resume=False)
    with pytest.raises(InputError, match="another Monte Carlo of the same settings"):
        engine.Batches(out, FINGERPRINT).start(resume=True)
    running.release()
    engine.Batches(out, FINGERPRINT).start(resume=True)


def test_a_damaged_batch_counts_as_absent(tmp_path):
    batches = engine.Batches(tmp_path / "montecarlo-x", FINGERPRINT)
    batches.start(resume=False)
    batches.write(0, *batch(range(10), 1.0))
    batches.write(1, *batch(range(10, 20), 2.0))
    data = batches.path(1).read_bytes()
    batches.path(1).write_bytes(data[: len(data) // 2])
    loaded = batches.load(20, SHAPE, 2)
    assert list(loaded) == [0]
    batches.path(0).write_bytes(b"PK\x03\x04" + b"\x00" * 40)
    assert batches.load(20, SHAPE, 2) == {}
    batches.release()


def test_a_real_dask_worker_given_as_the_scheduler_is_named(make_run, tmp_path, run_cli):
    """A worker greets as every Dask server does, so the handshake lets it by; its refusal of
    the client's first request is one line saying it is no scheduler."""
    run = make_run(tmp_path / "rest", duration_s=190.0)
    with in_process_cluster(1) as cluster:
        (worker,) = cluster.scheduler_info["workers"]
        assert worker.startswith("tcp://127.0.0.1:")
        status, _, err = run_cli("montecarlo", run, "--runs", "3", "--scheduler", worker)
    assert status == 2
    assert err.count("\n") == 1
    assert f"--scheduler: the peer at {worker} speaks Dask but is a Worker, not a scheduler" in err
    assert sorted(p.name for p in run.iterdir()) == ["imu.txt", "run.json", "truth.csv"]
