"""SIGKILL at several moments of writing, and a full disk: the folder then holds no half-written
set (every file is whole, and a result set either matches its manifest or is refused), and the
next command works and clears what the killed one left."""

import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from ins_sim import cli
from ins_sim.exceptions import InputError
from ins_sim.files import atomic, runs

DELAYS_S = (0.0, 0.05)
"""How long after the first temporary file appears the writer is killed."""


def start(args, cwd):
    return subprocess.Popen(
        [sys.executable, "-m", "ins_sim", *map(str, args)],
        cwd=cwd,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )


def kill_when_writing(process, folder, delay_s, timeout_s=120.0):
    """SIGKILL ``process`` ``delay_s`` after a temporary file first shows in ``folder``; True
    if it was killed while writing, False if it finished first."""
    deadline = time.monotonic() + timeout_s
    while process.poll() is None and time.monotonic() < deadline:
        if folder.is_dir() and any(atomic.is_temporary(p) for p in folder.iterdir()):
            time.sleep(delay_s)
            process.send_signal(signal.SIGKILL)
            process.wait()
            return process.returncode == -signal.SIGKILL
        time.sleep(0.0005)
    process.wait()
    return False


def whole_or_refused(run):
    """Every result set in ``run`` matches its manifest or is refused; none is half taken."""
    for nav in run.glob("nav*.csv"):
        try:
            runs.check_result(nav)
        except InputError as exc:
            assert "does not match its manifest" in str(exc) or "not listed" in str(exc)


@pytest.fixture(scope="module")
def hour_run(tmp_path_factory):
    run = tmp_path_factory.mktemp("kill") / "rest"
    assert cli.main(["stationary", "--out", str(run), "--duration-s", "900"]) == 0
    return run


@pytest.mark.slow
@pytest.mark.parametrize("delay_s", DELAYS_S)
def test_a_killed_navigate_leaves_no_half_set(hour_run, tmp_path, delay_s, capsys):
    run = tmp_path / "rest"
    shutil.copytree(hour_run, run)
    assert cli.main(["navigate", str(run), "--name", "old"]) == 0
    old = {p.name: p.read_bytes() for p in run.glob("*-old.*")}
    process = start(["navigate", run], tmp_path)
    killed = kill_when_writing(process, run, delay_s)
    for path in run.iterdir():
        assert (
            atomic.is_temporary(path)
            or path.name in old
            or runs.is_run_file(path.name)
            or path.name
            in ("nav.csv", "errors.csv", "summary.json", "report.html", "report.png", "result.json")
        )
    assert {p.name: p.read_bytes() for p in run.glob("*-old.*")} == old
    whole_or_refused(run)
    capsys.readouterr()
    assert cli.main(["navigate", str(run)]) == 0
    assert runs.check_result(run / "nav.csv") is not None
    assert not [p for p in run.iterdir() if atomic.is_temporary(p)]
    assert killed or delay_s > 0.0, "the writer finished before it could be killed"


PAUSED_WRITER = """
import sys, time
from pathlib import Path
from ins_sim.files import atomic

marker, moment, argv = Path(sys.argv[1]), sys.argv[2], sys.argv[3:]


def pause():
    marker.write_text("writing")  # the test sees this, then kills the process
    time.sleep(600)


def in_hidden_folder(path):
    return atomic.is_temporary(Path(path).parent)


real_write_temporary, real_write_files = atomic._write_temporary, atomic.write_files


def write_temporary(path, content):
    written = real_write_temporary(path, content)
    if moment == "after the first file" and in_hidden_folder(path):
        pause()
    return written


def write_files(files, *args, **kwargs):
    written = real_write_files(files, *args, **kwargs)
    if moment == "before the rename" and any(in_hidden_folder(p) for p in files):
        pause()
    return written


atomic._write_temporary, atomic.write_files = write_temporary, write_files
from ins_sim import cli

sys.exit(cli.main(argv))
"""
"""``python -m ins_sim`` with a pause, observable from outside, at a chosen moment of writing a
run: after the first file is written into the hidden temporary folder, or after all of them,
before the folder is renamed into place (files.atomic.directory)."""
MOMENTS = ("after the first file", "before the rename")


def kill_at(moment, args, cwd, timeout_s=120.0):
    """Run ``python -m ins_sim ARGS`` in ``cwd``, pausing it at ``moment`` of writing its run;
    SIGKILL it there. Fails unless it was killed at that moment."""
    marker = cwd / "writing.marker"
    process = subprocess.Popen(
        [sys.executable, "-c", PAUSED_WRITER, str(marker), moment, *map(str, args)],
        cwd=cwd,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
    )
    deadline = time.monotonic() + timeout_s
    while not marker.exists():
        if process.poll() is not None or time.monotonic() > deadline:
            process.kill()
            _, err = process.communicate()
            pytest.fail(f"the writer never reached {moment!r} (exit {process.returncode}): {err}")
        time.sleep(0.01)
    process.send_signal(signal.SIGKILL)
    process.communicate()
    assert process.returncode == -signal.SIGKILL


@pytest.mark.xdist_group("takeoff")
@pytest.mark.parametrize("moment", MOMENTS)
def test_a_killed_fly_leaves_no_run_and_no_newest_leftover(tmp_path, moment, capsys):
    """fly killed while it writes its run (deterministically: at a pause the test waits for)
    leaves no runs/takeoff but its hidden temporary folder, the newest folder with an imu.txt
    in runs/; navigate without a path takes the run written before it, and clears it."""
    os.chdir(tmp_path)
    try:
        assert cli.main(["stationary", "--out", "runs/rest", "--duration-s", "200"]) == 0
        kill_at(moment, ["fly", "takeoff", "--duration-s", "60"], tmp_path)
        runs_dir = tmp_path / "runs"
        assert sorted(p.name for p in runs_dir.iterdir() if not atomic.is_temporary(p)) == ["rest"]
        (leftover,) = [p for p in runs_dir.iterdir() if atomic.is_temporary(p)]
        if moment == "before the rename":
            assert sorted(p.name for p in leftover.iterdir()) == sorted(
                ["imu.txt", "imu-tactical.txt", "truth.csv", "run.json"]
            )
            newest = (leftover / "imu.txt").stat().st_mtime_ns
            assert newest > (runs_dir / "rest" / "imu.txt").stat().st_mtime_ns
        capsys.readouterr()
        assert cli.main(["navigate"]) == 0
        assert "runs/rest/imu.txt" in capsys.readouterr().out
    finally:
        os.chdir(Path(__file__).parent)
    assert sorted(p.name for p in runs_dir.iterdir()) == ["rest"]


def _tmpfs_prefix(folder, size):
    """A command prefix that mounts a tmpfs of ``size`` on ``folder`` in a private mount
    namespace (root only), or None."""
    if os.geteuid() != 0 or shutil.which("unshare") is None:
        return None
    mount = f'mount -t tmpfs -o size={size} tmpfs "{folder}" && exec "$@"'
    probe = subprocess.run(["unshare", "-m", "sh", "-c", mount, "sh", "true"], capture_output=True)
    return ["unshare", "-m", "sh", "-c", mount, "sh"] if probe.returncode == 0 else None


def test_a_full_disk_leaves_the_earlier_set_and_names_the_file(hour_run, tmp_path):
    small = tmp_path / "small"
    small.mkdir()
    prefix = _tmpfs_prefix(small, "90m")
    if prefix is None:
        pytest.skip("no small file system to fill here (needs root and mount namespaces)")
    script = (
        "import sys, shutil\n"
        "from ins_sim import cli\n"
        f"shutil.copytree({str(hour_run)!r}, {str(small / 'rest')!r})\n"
        f"run = {str(small / 'rest')!r}\n"
        "assert cli.main(['navigate', run, '--no-report']) == 0\n"
        "names = ('nav.csv', 'errors.csv', 'result.json')\n"
        "before = {p: open(run + '/' + p, 'rb').read() for p in names}\n"
        "free = shutil.disk_usage(run).free\n"
        "open(run + '/../filler', 'wb').write(b'x' * (free - 8 * 2**20))\n"
        "status = cli.main(['navigate', run, '--gravity', 'somigliana', '--no-report'])\n"
        "after = {p: open(run + '/' + p, 'rb').read() for p in names}\n"
        "import os\n"
        "leftovers = [p for p in os.listdir(run) if p.endswith('.ins_sim-tmp')]\n"
        "print(status, before == after, leftovers)\n"
    )
    done = subprocess.run(
        [*prefix, sys.executable, "-c", script], capture_output=True, text=True, timeout=300
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip().splitlines()[-1] == "2 True []", done.stdout[-2000:]
    err = done.stderr.strip().splitlines()
    assert len(err) == 1 and "No space left on device" in err[0] and str(small / "rest") in err[0]
