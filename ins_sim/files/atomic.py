"""Writing files and folders so that a reader never sees one half-written, and a set of files
either whole or not at all.

Everything is first written under a temporary name in the target's own folder,
``.NAME.PID.RANDOM.ins_sim-tmp``, then renamed into place; renames within a folder are atomic.
SIGINT and SIGTERM are held back while a set of renames runs, so that Ctrl-C never leaves
half of a set. A writer that is killed leaves only such temporaries; ``is_temporary`` tells
readers to ignore them, and ``clean_leftovers`` removes those whose process is gone. An
OSError names the file that failed.
"""

import contextlib
import hashlib
import os
import re
import shutil
import signal
import tempfile
import threading
from pathlib import Path

from ins_sim.exceptions import InputError, named

TEMP_SUFFIX = ".ins_sim-tmp"
TEMP_NAME = re.compile(r"\..+\.(\d+)\.[^.]+" + re.escape(TEMP_SUFFIX) + r"\Z")
HELD_SIGNALS = (signal.SIGINT, signal.SIGTERM)
committed = []
"""Paths this process has put in place, in order (the command line tells, on Ctrl-C, whether
anything was written)."""


def _umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


def is_temporary(path):
    """True for a temporary name of this module (a write in progress or a killed one's)."""
    return bool(TEMP_NAME.fullmatch(Path(path).name))


def _alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def clean_leftovers(folder):
    """Remove the temporaries in ``folder`` left by processes that no longer run; returns
    their paths. Those of running processes (a write in progress) are left alone."""
    removed = []
    with contextlib.suppress(FileNotFoundError, NotADirectoryError):
        for entry in Path(folder).iterdir():
            found = TEMP_NAME.fullmatch(entry.name)
            if found and not _alive(int(found.group(1))):
                if entry.is_dir() and not entry.is_symlink():
                    shutil.rmtree(entry, ignore_errors=True)
                else:
                    with contextlib.suppress(FileNotFoundError):
                        entry.unlink()
                removed.append(entry)
    return removed


@contextlib.contextmanager
def signals_held():
    """Hold SIGINT and SIGTERM back inside the block (main thread only); they are delivered,
    and raise, when it ends."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.pthread_sigmask(signal.SIG_BLOCK, HELD_SIGNALS)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, previous)


def _named(exc, path):
    """``exc`` as an OSError that names ``path`` (a write's errors often name no file)."""
    if isinstance(exc, OSError) and not exc.filename:
        return OSError(exc.errno, exc.strerror or str(exc), str(path))
    return exc


def _temporary_file(path):
    fd, tmp = tempfile.mkstemp(
        prefix=f".{path.name}.{os.getpid()}.", suffix=TEMP_SUFFIX, dir=path.parent
    )
    return fd, Path(tmp)


def _write_temporary(path, content):
    """Write ``content`` (bytes, or an iterable of bytes chunks) to a new temporary beside
    ``path``; returns (its path, number of bytes, SHA-256 hex digest)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = _temporary_file(path)
    digest = hashlib.sha256()
    size = 0
    try:
        os.fchmod(fd, 0o666 & ~_umask())
        with os.fdopen(fd, "wb") as f:
            for chunk in [content] if isinstance(content, (bytes, bytearray)) else content:
                f.write(chunk)
                digest.update(chunk)
                size += len(chunk)
    except BaseException as exc:
        with contextlib.suppress(FileNotFoundError):
            tmp.unlink()
        raise _named(exc, path) from None
    return tmp, size, digest.hexdigest()


def write_files(files, remove=(), manifest=None):
    """Write the {path: content} ``files`` (bytes, or iterables of bytes chunks, formatted
    while they are written) as one step: each to a temporary, and only when all are written,
    all renamed into place with signals held. On any failure nothing is replaced and the
    temporaries are removed; the temporaries a killed writer left beside them are removed
    first (clean_leftovers), and an error names the file, never its temporary. The files get
    0666 less the umask.

    ``manifest``, a (path, make) pair, adds a file listing the others: make({path: (bytes,
    sha256 hex)}) gives its bytes. It is put in place first, and the ``remove`` paths (files
    of an earlier set that this one lacks) are removed with it: a kill between two renames
    (SIGKILL cannot be held back) leaves a manifest that does not match the files, and
    readers refuse such a set. Returns the paths written, the manifest last.
    """
    written = {}
    for folder in {Path(p).parent for p in files}:
        clean_leftovers(folder)
    try:
        for path, content in files.items():
            tmp, size, digest = _write_temporary(Path(path), content)
            written[Path(path)] = (tmp, size, digest)
        order = list(written)
        if manifest is not None:
            path, make = Path(manifest[0]), manifest[1]
            listed = {p: (size, digest) for p, (_, size, digest) in written.items()}
            written[path] = _write_temporary(path, make(listed))
            order = [path, *order]
        with signals_held():
            for old in remove:
                with contextlib.suppress(FileNotFoundError):
                    Path(old).unlink()
            for path in order:
                try:
                    os.replace(written[path][0], path)
                except OSError as exc:
                    raise OSError(exc.errno, exc.strerror or str(exc), str(path)) from None
                committed.append(path)
    except BaseException:
        for tmp, _, _ in written.values():
            with contextlib.suppress(FileNotFoundError):
                tmp.unlink()
        raise
    return order[1:] + order[:1] if manifest is not None else order


def write_bytes(path, data):
    """Write one file atomically (write_files of one)."""
    write_files({path: data})


def write_text(path, text):
    """``write_bytes`` for UTF-8 text."""
    write_bytes(path, text.encode("utf-8"))


@contextlib.contextmanager
def directory(path, replaceable=lambda existing: True):
    """Yield a temporary folder beside ``path``; on success it replaces ``path`` whole.

    ``replaceable(path)`` says whether an existing ``path`` may be replaced (checked before
    anything is written; InputError naming ``path`` otherwise). The temporaries a killed run
    left beside it are removed first (clean_leftovers). On an exception the temporary folder is
    removed and ``path`` is left as it was, and an error names the file under ``path``, not
    under the temporary (naming_target). The folder gets 0777 less the umask.
    """
    path = Path(path)
    if path.exists() and not (path.is_dir() and replaceable(path)):
        raise InputError(
            path,
            "exists and is not a folder this command may replace; remove it or give "
            f"{named('out')}",
        )
    clean_leftovers(path.parent)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(
        tempfile.mkdtemp(prefix=f".{path.name}.{os.getpid()}.", suffix=TEMP_SUFFIX, dir=path.parent)
    )
    os.chmod(tmp, 0o777 & ~_umask())
    try:
        try:
            yield tmp
        except (OSError, InputError) as exc:
            raise naming_target(exc, tmp, path) from None
        with signals_held():
            if path.exists():
                old = Path(
                    tempfile.mkdtemp(
                        prefix=f".{path.name}.{os.getpid()}.", suffix=TEMP_SUFFIX, dir=path.parent
                    )
                )
                os.replace(path, old / path.name)
                try:
                    os.replace(tmp, path)
                except BaseException:
                    os.replace(old / path.name, path)
                    raise
                finally:
                    shutil.rmtree(old, ignore_errors=True)
            else:
                os.replace(tmp, path)
            committed.append(path)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise


def naming_target(exc, staging, target):
    """``exc`` (an OSError or an InputError) naming, instead of a path under the temporary
    folder ``staging``, the same path under ``target``: a message names the target, never a
    hidden temporary."""
    if isinstance(exc, InputError):
        where = exc.where if exc.parameter is None else None
        if where and str(staging) in where:
            return InputError(where.replace(str(staging), str(target)), exc.problem)
        return exc
    name = getattr(exc, "filename", None)
    if name and str(name).startswith(str(staging)):
        shown = target / Path(name).relative_to(staging)
        return OSError(exc.errno, exc.strerror or str(exc), str(shown))
    return exc
