"""Output folders that cannot lose a user's data: a marker, a lock, checks before any work, an atomic swap.

fjdsc writes a marker file, ``.fjdsc-run``, in every folder it writes: a small
JSON object with the fjdsc version, the format number and the names of the
files it wrote there. It replaces only a folder that carries its marker and
holds no file missing from the marker's list; any other non-empty folder is
refused with a :class:`RunFolderError` naming what is in the way.

A run is written into a temporary sibling ``.<name>.new-XXXX``, then the old
folder is renamed aside to ``.<name>.old-XXXX``, the new one renamed into
place (signals held back between the two renames) and the old one removed.
An interrupt at any point leaves the old run or the new one complete in place.

While a folder is being prepared, written and swapped, fjdsc holds an
exclusive ``fcntl.flock`` on ``.<name>.lock`` beside it: a second run into the
same folder is refused at once. Temporary siblings that a killed process left
are removed (or, when the folder itself is gone, its aside copy restored)
the next time the lock is taken.

The checks of names and paths that come first are in ``fjdsc.files.paths`` (re-exported here).

Test hooks: the environment variables ``FJDSC_TEST_PAUSE_BEFORE_SWAP`` and
``FJDSC_TEST_PAUSE_IN_SWAP`` (seconds) make the swap sleep just before it
starts, and between its two renames, so that a test can interrupt it there.
"""

from __future__ import annotations

import fcntl
import json
import os
import shutil
import signal
import tempfile
import threading
import time
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from pathlib import Path

from fjdsc.errors import RunFolderError, quoted
from fjdsc.files.paths import MAX_NAME_LENGTH, check_folder, check_path, check_run_name, shown

__all__ = ["MARKER", "MAX_NAME_LENGTH", "OutputFolder", "check_folder", "check_path", "check_run_name",
           "prepare_output", "read_marker", "record_files", "write_file_atomic", "write_marker"]

#: The marker file's name and the format number it records.
MARKER = ".fjdsc-run"
MARKER_FORMAT = 1
_SWAP_SIGNALS = (signal.SIGINT, signal.SIGTERM)


def read_marker(folder: Path) -> dict | None:
    """The marker of a folder fjdsc wrote, or None when it has none (or an unreadable one)."""
    try:
        data = json.loads((folder / MARKER).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(data, dict) or not isinstance(data.get("files"), list):
        return None
    return data


def write_marker(folder: Path, files: Iterable[str], kind: str = "run") -> None:
    """Write (atomically) the marker that says fjdsc wrote ``files`` in ``folder``."""
    from importlib import import_module

    data = {"fjdsc": getattr(import_module("fjdsc"), "__version__", "unknown"), "format": MARKER_FORMAT,
            "kind": kind, "files": sorted(set(files) - {MARKER})}
    write_file_atomic(folder / MARKER, json.dumps(data, indent=2) + "\n")


def record_files(folder: Path, names: Iterable[str]) -> None:
    """Add files fjdsc wrote later (``animation.html``) to a folder's marker; nothing when it has none."""
    marker = read_marker(folder)
    if marker is not None:
        write_marker(folder, [*marker["files"], *names], marker.get("kind", "run"))


def write_file_atomic(path: Path, data: str | bytes) -> Path:
    """Write a file by writing a temporary sibling and renaming it over ``path`` (never half a file).

    Raises:
        OSError: the folder is not writable.
    """
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data.encode("utf-8") if isinstance(data, str) else data)
        os.chmod(tmp, 0o644)  # mkstemp makes it private; fjdsc's outputs are meant to be shared
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def foreign_entries(folder: Path, prefix: str = "") -> list[str]:
    """Names under ``folder`` that fjdsc did not write (all of them when it has no marker).

    A listed sub-folder (a run folder inside a report folder) counts as fjdsc's only with its own marker,
    and then only as far as its own marker goes.
    """
    marker = read_marker(folder)
    mine = set(marker["files"]) if marker is not None else set()
    foreign = []
    for p in sorted(folder.iterdir()):
        if p.name == MARKER and marker is not None:
            continue
        if p.name not in mine:
            foreign.append(prefix + p.name)
        elif p.is_dir() and not p.is_symlink():
            foreign += foreign_entries(p, f"{prefix}{p.name}/")
    return foreign


def _describe(names: list[str], limit: int = 5) -> str:
    listed = ", ".join(quoted(n, 40) for n in names[:limit]) + (", ..." if len(names) > limit else "")
    return f"{len(names)} file{'s' if len(names) != 1 else ''} fjdsc did not write: {listed}"


@contextmanager
def _signals_held() -> Iterator[None]:
    """Hold SIGINT and SIGTERM back during a block, then deliver them (to their own handlers) after it.

    Python runs signal handlers in the main thread between bytecodes, whichever thread the signal came
    to, so a handler that only takes note of the signal keeps the block whole (masking the signal in one
    thread would not). Outside the main thread nothing is held: no signal raises there.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    caught: list[int] = []
    previous = {s: signal.signal(s, lambda signum, frame: caught.append(signum)) for s in _SWAP_SIGNALS}
    try:
        yield
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)
        if caught:
            signal.raise_signal(caught[0])


def _pause(variable: str) -> None:
    """Sleep for ``$variable`` seconds (a test hook to interrupt the swap at a known point)."""
    try:
        time.sleep(float(os.environ.get(variable) or 0))
    except ValueError:
        pass


class OutputFolder:
    """A folder fjdsc is about to write: checked, locked, and replaced atomically when written.

    Made by :func:`prepare_output`; use it as a context manager so that the lock and any temporary
    folder are removed whatever happens.

    Attributes:
        target: the folder.
        existed: whether an earlier fjdsc folder was there when it was prepared (it will be replaced).
        kind: what the marker calls the folder (``run``, ``reproduce``).
    """

    def __init__(self, target: Path, kind: str = "run"):
        self.target = Path(target)
        self.kind = kind
        self.existed = False
        self._lock_fd: int | None = None
        self._lock_path = self.target.parent / f".{self.target.name}.lock"
        self._created: list[Path] = []
        self._tmp: Path | None = None

    # -- preparing ----------------------------------------------------------------------------------
    def prepare(self) -> OutputFolder:
        """Check the path, create its parent, take the lock, clean stale siblings and check the folder.

        Raises:
            RunFolderError: as ``check_folder`` and ``check_replaceable``, or another run holds the lock.
        """
        try:
            check_folder(self.target)
            if self.target.is_dir():
                self.check_replaceable()  # before anything is written, even the lock file
            self._make_parent()
            self._lock()
            self._clean_stale()
            if self.target.is_dir():
                self.check_replaceable()  # again under the lock
                self.existed = read_marker(self.target) is not None
        except BaseException as e:
            self.release()
            if isinstance(e, (OSError, ValueError)):  # a name too long, a NUL byte, a folder not readable
                raise RunFolderError(f"output folder {shown(self.target)}: {getattr(e, 'strerror', None) or e}",
                                     path=str(self.target)) from e
            raise
        return self

    def check_replaceable(self) -> None:
        """Refuse a folder holding files fjdsc did not write.

        Raises:
            RunFolderError: naming the folder and (some of) those files.
        """
        try:
            foreign = foreign_entries(self.target)
        except OSError as e:
            raise RunFolderError(f"output folder {shown(self.target)} cannot be read: {e.strerror or e}",
                                 path=str(self.target)) from e
        marker = read_marker(self.target)
        if marker is not None and marker.get("kind", "run") != self.kind:
            raise RunFolderError(f"output folder {shown(self.target)} holds an fjdsc {marker.get('kind')} folder, "
                                 f"not a {self.kind} folder; choose another --out", path=str(self.target))
        if foreign:
            raise RunFolderError(
                f"output folder {shown(self.target)} holds {_describe(foreign)}"
                f"{'' if marker is not None else ' (it has no ' + MARKER + ' marker)'}; "
                f"move {'it' if len(foreign) == 1 else 'them'} or choose another --out", path=str(self.target))

    def _make_parent(self) -> None:
        missing = [p for p in (self.target.parent, *self.target.parent.parents) if not p.exists()]
        try:
            for p in reversed(missing):
                p.mkdir()
                self._created.append(p)
        except OSError as e:
            raise RunFolderError(f"cannot create {shown(p)} for output folder {shown(self.target)}: "
                                 f"{e.strerror or e}", path=str(self.target)) from e

    def _lock(self) -> None:
        for _ in range(10):  # retry when the lock file was removed by its holder in between
            try:
                fd = os.open(self._lock_path, os.O_RDWR | os.O_CREAT, 0o644)
            except OSError as e:
                raise RunFolderError(f"cannot write in {shown(self.target.parent)} for output folder "
                                     f"{shown(self.target)}: {e.strerror or e}", path=str(self.target)) from e
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                os.close(fd)
                raise RunFolderError(f"output folder {shown(self.target)} is being written by another fjdsc run "
                                     f"(lock {shown(self._lock_path)}); wait for it or choose another --out",
                                     path=str(self.target)) from None
            try:
                same = os.fstat(fd).st_ino == os.stat(self._lock_path).st_ino
            except FileNotFoundError:
                same = False
            if same:
                self._lock_fd = fd
                return
            os.close(fd)
        raise RunFolderError(f"cannot take the lock {shown(self._lock_path)}", path=str(self.target))

    def _siblings(self) -> list[Path]:
        name = self.target.name
        return sorted(p for p in self.target.parent.iterdir()
                      if p.name.startswith((f".{name}.new-", f".{name}.old-")) and p.is_dir() and not p.is_symlink())

    def _clean_stale(self) -> None:
        """Under the lock: remove what a killed fjdsc left beside the folder, restoring a run set aside."""
        for p in self._siblings():
            marked = read_marker(p) is not None
            if not marked and any(p.iterdir()):
                continue  # not fjdsc's: leave it
            if marked and p.name.startswith(f".{self.target.name}.old-") and not self.target.exists():
                os.rename(p, self.target)  # killed between the two renames: the old run goes back
                continue
            shutil.rmtree(p, ignore_errors=True)

    # -- writing ------------------------------------------------------------------------------------
    def new_dir(self) -> Path:
        """A fresh temporary sibling to write the new folder into (it carries a marker from the start)."""
        if self._lock_fd is None:
            raise RunFolderError(f"output folder {shown(self.target)} was not prepared", path=str(self.target))
        self.discard()
        self._tmp = Path(tempfile.mkdtemp(prefix=f".{self.target.name}.new-", dir=self.target.parent))
        os.chmod(self._tmp, 0o755)  # mkdtemp makes it private; a run folder is meant to be shared
        write_marker(self._tmp, [], self.kind)
        return self._tmp

    def commit(self) -> Path:
        """Swap the written temporary folder into place: old aside, new in, old removed.

        Returns:
            the target folder.
        """
        tmp = self._tmp
        if tmp is None:
            raise RunFolderError(f"nothing written for {shown(self.target)}", path=str(self.target))
        write_marker(tmp, (p.name for p in tmp.iterdir()), self.kind)
        _pause("FJDSC_TEST_PAUSE_BEFORE_SWAP")
        with _signals_held():  # the renames and the removal of the old run happen together
            old = None
            if self.target.exists():
                old = Path(tempfile.mkdtemp(prefix=f".{self.target.name}.old-", dir=self.target.parent))
                os.rename(self.target, old)  # replaces the empty folder mkdtemp made
            try:
                _pause("FJDSC_TEST_PAUSE_IN_SWAP")
                os.rename(tmp, self.target)
            except BaseException:
                if old is not None and not self.target.exists():
                    os.rename(old, self.target)
                raise
            self._tmp = None
            if old is not None:
                shutil.rmtree(old, ignore_errors=True)
        return self.target

    def discard(self) -> None:
        """Remove the temporary folder, if any (the earlier run stays as it was)."""
        if self._tmp is not None:
            shutil.rmtree(self._tmp, ignore_errors=True)
            self._tmp = None

    def release(self) -> None:
        """Remove the temporary folder and the lock, and any parent folder made for nothing."""
        self.discard()
        if self._lock_fd is not None:
            try:
                os.unlink(self._lock_path)  # while still held: a waiting run then retries on a new file
            except OSError:
                pass
            os.close(self._lock_fd)
            self._lock_fd = None
        for p in reversed(self._created):
            if p.exists() and not any(p.iterdir()):
                p.rmdir()
        self._created = [p for p in self._created if p.exists()]

    def __enter__(self) -> OutputFolder:
        return self

    def __exit__(self, *exc) -> None:
        self.release()


def prepare_output(target: str | Path, kind: str = "run") -> OutputFolder:
    """Check an output folder and lock it, before any simulation (see the module's docstring).

    Args:
        target: the folder to write (replaced when fjdsc wrote it before).
        kind: what the marker calls it.

    Returns:
        The prepared, locked folder; release it (``with``) when done.

    Raises:
        RunFolderError: the path cannot hold the folder, or the folder holds files fjdsc did not write, or
            another run is writing it.
    """
    return OutputFolder(Path(target), kind).prepare()
