"""The one rule of output folders: a command replaces only what it wrote there itself.

A command that writes a folder (``class``, ``handout``, ``grade``, ``allan``, ``montecarlo``)
stages its files in a temporary folder beside it (files.atomic's naming) and then puts each in
place; the folder's manifest, MANIFEST, lists what the command wrote (relative paths, bytes,
SHA-256). When the command runs again:

* a file the manifest lists is the command's own: replaced, or removed if this run does not
  write it;
* anything else in the folder (a teacher's ``submissions/``, a student's file in a hand-out
  folder, notes) is kept; where the command would write over it, it refuses unless ``force``,
  naming what would be lost;
* a file that is an input of the same run is never written over (``inputs``);
* a file ``guarded`` marks (a grade) is not replaced by different bytes, nor removed, unless
  ``force``: an earlier grade is never lost silently;
* the temporaries of a killed run of any command are removed first (atomic.clean_leftovers),
  and every message names the target, never a temporary.

A folder written by an earlier version, without a manifest, whose ``earlier(folder)`` says it
is this command's output, counts the files this run writes as the command's own.

The files are put in place with SIGINT and SIGTERM held: first a manifest listing both the
files of before and of now, then the renames and removals, then the manifest of now; a SIGKILL
between leaves files that the next run still counts as its own.
"""

import contextlib
import hashlib
import os
import shutil
import tempfile
from pathlib import Path

from ins_sim.exceptions import InputError, named
from ins_sim.files import atomic
from ins_sim.files.bounded import MAX_SETTINGS_BYTES
from ins_sim.files.intake import load_json

MANIFEST = ".ins_sim-written.json"
"""The manifest's name in an output folder (hidden: a hand-out folder shows the student only
the hand-out)."""
SHOWN_LOSSES = 5
"""Paths named in a refusal before "and N more"."""


def _digest(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        while chunk := f.read(1 << 24):
            h.update(chunk)
    return h.hexdigest()


def _manifest(folder, command):
    """{relative path: entry} of the manifest of ``command`` in ``folder`` ({} if none, or of
    another command, or unreadable: then nothing there is this command's)."""
    path = folder / MANIFEST
    try:
        if path.is_symlink() or not path.is_file() or path.stat().st_size > MAX_SETTINGS_BYTES:
            return {}
        document = load_json(path.read_text(encoding="utf-8"), path)
    except (InputError, OSError, UnicodeDecodeError):
        return {}
    files = document.get("files") if isinstance(document, dict) else None
    if document.get("command") != command or not isinstance(files, dict):
        return {}
    return {name: entry for name, entry in files.items() if isinstance(name, str)}


def _staged(staging):
    """Relative paths (POSIX text) of the files under ``staging``, sorted."""
    return sorted(p.relative_to(staging).as_posix() for p in staging.rglob("*") if p.is_file())


def _occupied(target, name):
    """The path in ``target`` that blocks writing file ``name`` there: the file itself, or a
    file (not a folder) where one of its folders would go; None if the way is free."""
    path = target / name
    if path.exists() or path.is_symlink():
        return path
    for parent in path.parents:
        if parent == target:
            return None
        if parent.is_symlink() or (parent.exists() and not parent.is_dir()):
            return parent


def _same_file(a, b):
    with contextlib.suppress(OSError):
        return os.path.samefile(a, b)
    return False


def check_not_inputs(paths, inputs, elsewhere=None):
    """InputError if one of ``paths`` (to be written) is one of the files ``inputs`` (read by
    the same run), or if two of ``paths`` are the same file; ``elsewhere`` says how to write
    elsewhere (default: the output folder's parameter, out)."""
    elsewhere = elsewhere or f"write elsewhere with {named('out')}"
    seen = {}
    for path in map(Path, paths):
        for source in inputs:
            if Path(source).absolute() == path.absolute() or _same_file(source, path):
                raise InputError(
                    path, f"is an input of this command, never written over; {elsewhere}"
                )
        key = os.path.normpath(path.absolute())
        if key in seen:
            raise InputError(path, f"is the output {seen[key]} too: one file cannot be both")
        seen[key] = path


def refuse_losses(target, blocked, own):
    """InputError naming what of ``target`` writing would replace that is not the command's
    own: ``blocked`` holds (name to write, _occupied of it), ``own`` the manifest's names."""
    lost = sorted(
        {
            p.relative_to(target).as_posix()
            for n, p in blocked
            if p is not None and (n not in own or p != target / n)
        }
    )
    if lost:
        shown = ", ".join(lost[:SHOWN_LOSSES])
        more = f" and {len(lost) - SHOWN_LOSSES} more" if len(lost) > SHOWN_LOSSES else ""
        raise InputError(
            target,
            f"holds files this command did not write and would replace: {shown}{more}; move "
            f"them away, write elsewhere with {named('out')}, or replace them with "
            f"{named('force')}",
        )


def _manifest_bytes(command, entries):
    from ins_sim.files.tables import json_bytes

    return json_bytes({"command": command, "files": dict(sorted(entries.items()))})


def refuse_replacing(target, staging, own, guarded):
    """InputError if a file of the command's own whose name ``guarded(name)`` accepts (an
    earlier grade) would be replaced by other bytes, or removed, without ``force``."""
    changed = []
    for name in sorted(own):
        if not guarded(name) or not (target / name).is_file():
            continue
        new = staging / name
        if not new.is_file() or _digest(new) != _digest(target / name):
            changed.append(name)
    if changed:
        shown = ", ".join(changed[:SHOWN_LOSSES])
        more = f" and {len(changed) - SHOWN_LOSSES} more" if len(changed) > SHOWN_LOSSES else ""
        raise InputError(
            target,
            f"holds an earlier grade that this one differs from: {shown}{more}; nothing was "
            f"replaced: write elsewhere with {named('out')}, or replace it with {named('force')}",
        )


def _commit(target, staging, command, own, force, guarded=None):
    """Put the staged files in place (module docstring); returns the paths kept that this
    command did not write."""
    staged = _staged(staging)
    blocked = [(n, _occupied(target, n)) for n in staged]
    if not force:
        refuse_losses(target, blocked, own)
        if guarded is not None:
            refuse_replacing(target, staging, own, guarded)
    entries = {
        n: {"bytes": (staging / n).stat().st_size, "sha256": _digest(staging / n)} for n in staged
    }
    stale = [n for n in own if n not in entries]
    union = {**{n: own[n] for n in stale}, **entries}
    target.mkdir(parents=True, exist_ok=True)
    first = staging / f"{MANIFEST}.union"
    first.write_bytes(_manifest_bytes(command, union))
    final = staging / f"{MANIFEST}.final"
    final.write_bytes(_manifest_bytes(command, entries))
    with atomic.signals_held():
        os.replace(first, target / MANIFEST)
        for name in stale:
            with contextlib.suppress(OSError):
                (target / name).unlink()
            _remove_empty_parents(target, target / name)
        for name, blocker in blocked:
            if blocker is not None and (blocker != target / name or _is_folder(blocker)):
                _remove(blocker)
            (target / name).parent.mkdir(parents=True, exist_ok=True)
            os.replace(staging / name, target / name)
        os.replace(final, target / MANIFEST)
        atomic.committed.append(target)
    return _foreign(target, set(entries))


def _is_folder(path):
    return path.is_dir() and not path.is_symlink()


def _foreign(target, names):
    """What ``target`` holds besides the files ``names`` (relative POSIX paths) and the
    manifest: whole folders as "NAME/", files inside the command's folders one by one."""
    out = []

    def walk(folder, prefix):
        for entry in sorted(folder.iterdir()):
            name = prefix + entry.name
            if name == MANIFEST or name in names:
                continue
            if _is_folder(entry) and any(n.startswith(name + "/") for n in names):
                walk(entry, name + "/")
            else:
                out.append(name + "/" if _is_folder(entry) else name)

    walk(target, "")
    return out


def _remove(path):
    """Remove a file, a link or a folder's tree (gone already: nothing to do)."""
    if _is_folder(path):
        shutil.rmtree(path, ignore_errors=True)
    else:
        with contextlib.suppress(FileNotFoundError):
            path.unlink()


def _remove_empty_parents(target, path):
    for parent in path.parents:
        if parent == target:
            return
        try:
            parent.rmdir()
        except OSError:
            return


class Written:
    """What folder() did: ``kept`` lists the entries of the folder it did not write (left as
    they were), set when the block ends."""

    kept = ()


def check_target(target, command, planned=(), inputs=(), force=False, earlier=None):
    """The checks folder() makes before any work, for a command to make them before its own:
    InputError if ``target`` is not a folder, if a ``planned`` file is an input, or would
    replace a file the command did not write (without ``force``). Returns (the manifest's
    entries, whether ``target`` is an output of before manifests)."""
    target = Path(target)
    if target.is_symlink() or (target.exists() and not target.is_dir()):
        raise InputError(target, f"exists and is not a folder; write elsewhere with {named('out')}")
    own = _manifest(target, command) if target.is_dir() else {}
    legacy = not own and target.is_dir() and earlier is not None and earlier(target)
    planned = list(planned)
    check_not_inputs([target / n for n in planned], inputs)
    if planned and not force and not legacy:
        refuse_losses(target, [(n, _occupied(target, n)) for n in planned], own)
    return own, legacy


@contextlib.contextmanager
def folder(target, command, *, force=False, inputs=(), earlier=None, planned=(), guarded=None):
    """Yield (a staging folder, Written): files written under the staging folder are put into
    ``target`` by the module's rule when the block ends; on an exception nothing is changed.

    Parameters
    ----------
    target : str or Path
        The output folder.
    command : str
        The command's name, recorded in the manifest (a folder is one command's output).
    force : bool
        Replace files the command did not write where it writes its own.
    inputs : iterable of paths
        Files the run reads: none of them may be written over.
    earlier : callable or None
        earlier(target) -> True for an output of this command from before manifests.
    planned : iterable of str
        Relative paths the command will write, if known before its work: what it would lose
        and inputs it would write over are refused before the work rather than after it.
    guarded : callable or None
        guarded(name) -> True for a file of the command's own that is never replaced by other
        bytes, nor removed, without ``force`` (a grade: refuse_replacing).
    """
    target = Path(target)
    own, legacy = check_target(target, command, planned, inputs, force, earlier)
    atomic.clean_leftovers(target.parent)
    atomic.clean_leftovers(target)
    target.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(
        tempfile.mkdtemp(
            prefix=f".{target.name}.{os.getpid()}.", suffix=atomic.TEMP_SUFFIX, dir=target.parent
        )
    )
    written = Written()
    try:
        try:
            yield staging, written
        except (OSError, InputError) as exc:
            raise atomic.naming_target(exc, staging, target) from None
        staged = _staged(staging)
        check_not_inputs([target / n for n in staged], inputs)
        if legacy:
            own = {n: {} for n in staged}
        written.kept = _commit(target, staging, command, own, force, guarded)
    finally:
        shutil.rmtree(staging, ignore_errors=True)
