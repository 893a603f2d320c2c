"""The built wheel flies: installed (not editable) into a fresh virtual environment, it carries
the aircraft and scenarios as package data, so that ``ins-sim fly takeoff`` and
``ins-sim fly scenarios/takeoff.yaml`` work from an empty folder, and numba's cache goes to the
user's cache folder when the installed package's folder is read-only."""

import os
import shutil
import subprocess
import sys
import sysconfig
import tempfile
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
SKIPPED = shutil.ignore_patterns(
    ".git", ".venv", "runs", "build", "*.egg-info", "__pycache__", ".pytest_cache"
)


@pytest.fixture(scope="module")
def installed():
    """(venv folder, its ins-sim script, wheel path) of the project's wheel installed with
    --no-deps into a fresh venv whose other packages come from the test environment."""
    tmp = Path(tempfile.mkdtemp(prefix="ins_sim_wheel_"))
    os.chmod(tmp, 0o755)
    try:
        source = tmp / "source"
        shutil.copytree(ROOT, source, ignore=SKIPPED)
        subprocess.run(
            [
                sys.executable,
                "-m",
                "pip",
                "wheel",
                "--quiet",
                "--no-deps",
                "-w",
                str(tmp / "dist"),
                str(source),
            ],
            check=True,
            capture_output=True,
        )
        wheel = next((tmp / "dist").glob("ins_sim-*.whl"))
        venv = tmp / "venv"
        subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True)
        python = venv / "bin" / "python"
        purelib = subprocess.run(
            [python, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
            check=True,
            capture_output=True,
            text=True,
        ).stdout.strip()
        (Path(purelib) / "test_environment.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
        subprocess.run(
            [
                sys.executable,
                "-m",
                "pip",
                "--python",
                str(python),
                "install",
                "--quiet",
                "--no-deps",
                str(wheel),
            ],
            check=True,
            capture_output=True,
        )
        yield venv, venv / "bin" / "ins-sim", wheel, Path(purelib) / "ins_sim"
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def test_the_wheel_holds_every_subpackage_and_the_data(installed):
    _, _, wheel, _ = installed
    names = set(zipfile.ZipFile(wheel).namelist())
    sources = {str(p.relative_to(ROOT)) for p in (ROOT / "ins_sim").rglob("*.py")}
    data = {
        f"ins_sim/{p.parent.name}/{p.name}"
        for kind in ("aircraft", "scenarios")
        for p in (ROOT / kind).glob("*.yaml")
    }
    assert sources <= names and data <= names
    assert len(data) >= 7
    assert "ins_sim/practicum/criteria.yaml" in names
    assert {"ins_sim/docs/algorithms.md", "ins_sim/docs/conventions.md"} <= names  # a hand-out's
    assert "ins_sim/nav/egm96-1deg.npy" in names  # the geoid of exported heights
    templates = {
        f"ins_sim/report/templates/{p.name}"
        for p in (ROOT / "ins_sim" / "report" / "templates").glob("*.html")
    }
    assert len(templates) == 2 and templates <= names  # the pages' layout and parts


def _read_only(package):
    """A prefix that runs a command with the installed package's folder read-only. As root (who
    may write any folder) the folder is bind-mounted read-only in a private mount namespace;
    otherwise its folders lose their write bits. None where neither can be done."""
    if os.geteuid() != 0:
        for path in [package, *package.rglob("*")]:
            if path.is_dir():
                path.chmod(0o555)
        return []
    if shutil.which("unshare") is None:
        return None
    mount = (
        f'mount --bind "{package}" "{package}" && mount -o remount,ro,bind "{package}" && exec "$@"'
    )
    probe = subprocess.run(["unshare", "-m", "sh", "-c", mount, "sh", "true"], capture_output=True)
    return ["unshare", "-m", "sh", "-c", mount, "sh"] if probe.returncode == 0 else None


@pytest.mark.slow
def test_fly_from_an_empty_folder_with_a_read_only_package(installed):
    venv, script, _, package = installed
    prefix = _read_only(package)
    if prefix is None:
        pytest.skip(
            "cannot make the installed package read-only here (root without mount namespaces)"
        )
    work = Path(tempfile.mkdtemp(prefix="ins_sim_empty_"))
    home = work / "home"
    home.mkdir()
    try:
        env = {"PATH": f"{venv / 'bin'}:/usr/bin:/bin", "HOME": str(home), "LANG": "C.UTF-8"}

        def ins_sim(*args):
            done = subprocess.run(
                [*prefix, str(script), *args], cwd=work, env=env, capture_output=True, text=True
            )
            assert done.returncode == 0, done.stderr
            return done.stdout

        listed = ins_sim("fly", "--list")
        assert [line.split()[0] for line in listed.splitlines()] == sorted(
            p.stem for p in (ROOT / "scenarios").glob("*.yaml")
        )
        ins_sim("fly", "takeoff", "--duration-s", "20", "--out", "by-name")
        ins_sim("fly", "scenarios/takeoff.yaml", "--duration-s", "20", "--out", "by-path")
        log = (work / "by-name" / "imu.txt").read_bytes()
        assert log == (work / "by-path" / "imu.txt").read_bytes()
        assert len(log.splitlines()) == 1 + (180 + 20) * 100
        assert list((home / ".cache" / "ins_sim" / "numba").rglob("*.nbi")), (
            "no numba cache in the user's folder"
        )
        assert not list(package.rglob("*.nbi"))
        assert ins_sim("--version").split() == ["ins-sim", __import__("ins_sim").__version__]
        assert ins_sim("--help").startswith("usage: ins-sim ")  # the installed program's name
        assert "  ins-sim navigate runs/takeoff" in ins_sim("navigate", "--help")
    finally:
        for path in [package, *package.rglob("*")]:
            if path.is_dir():
                path.chmod(0o755)
        shutil.rmtree(work, ignore_errors=True)
