"""A study folder's lock: one study at a time writes a folder, and a refused study removes nothing.

The lock is the file ``.<name>.lock`` beside the folder. It appears atomically, already
filled with its holder (pid, host, start time) and already holding an exclusive
``fcntl.flock``: it is written under a temporary name and hard-linked into place, which
fails when the lock exists (as ``O_CREAT | O_EXCL`` does, without a moment at which the
file exists empty). The flock is what says the holder is alive: the system drops it when
the holder's process ends, however it ends.

A study that finds the lock held is refused, naming the holder, and leaves the lock as it
was. A lock whose flock is free (its holder was killed) is stale: on the holder's own host
it is taken over (a warning names the pid that is gone), and a lock of another host is
refused with what to remove. The holder removes the lock when it ends, on every exit path,
and only while the path is still its own file.
"""

from __future__ import annotations

import errno
import fcntl
import json
import os
import socket
import stat
import tempfile
import time
import warnings
from pathlib import Path

from fjdsc.errors import FjdscWarning, RunFolderError
from fjdsc.files.paths import shown

#: Most bytes read from a lock file (a holder's JSON is under 200).
MAX_LOCK_BYTES = 4096


def lock_path(folder: Path) -> Path:
    """The lock of a study folder: ``.<name>.lock`` beside it."""
    return folder.parent / f".{folder.name}.lock"


def _alive(pid: object) -> bool:
    """Whether a process of this pid exists on this host (False for anything but a positive pid)."""
    if not isinstance(pid, int) or isinstance(pid, bool) or pid <= 0:
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _holder_text(holder: dict) -> str:
    started = holder.get("started")
    when = time.strftime("%Y-%m-%d %H:%M:%S", time.localtime(started)) if isinstance(started, (int, float)) else "?"
    return f"pid {holder.get('pid', '?')} on {holder.get('host', '?')}, started {when}"


class StudyLock:
    """The lock of one study folder, held from ``acquire`` to ``release`` (or as a context manager).

    Attributes:
        folder: the study folder; path: its lock file.
        taken_over: the holder of a stale lock this one replaced, or None.
    """

    def __init__(self, folder: Path) -> None:
        self.folder = Path(folder)
        self.path = lock_path(self.folder)
        self.taken_over: dict | None = None
        self._fd: int | None = None

    # -- taking it ----------------------------------------------------------------------------------
    def acquire(self) -> StudyLock:
        """Take the lock, or take over a stale one of this host.

        Raises:
            RunFolderError: another study holds it (naming its pid, host and start), a stale lock of another
                host, or a lock path that is not a regular file fjdsc wrote (a symbolic link, a FIFO).
        """
        for _ in range(20):  # retried when the lock changed hands between two looks at it
            if self._create():
                return self
            if self._take_stale():
                return self
        raise RunFolderError(f"cannot take the lock {shown(self.path)} of output folder {shown(self.folder)}: it "
                             "keeps changing hands", path=str(self.folder))

    def _info(self) -> bytes:
        return (json.dumps({"pid": os.getpid(), "host": socket.gethostname(), "started": time.time()}) + "\n").encode()

    def _create(self) -> bool:
        """Make the lock, filled and flocked, if there is none; False when one exists."""
        fd, tmp = tempfile.mkstemp(prefix=f"{self.path.name}.", suffix=".new", dir=self.path.parent)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            os.write(fd, self._info())
            os.fchmod(fd, 0o644)
            try:
                os.link(tmp, self.path, follow_symlinks=False)  # atomic and exclusive: EEXIST when a lock is there
            except FileExistsError:
                os.close(fd)
                fd = -1
                return False
            except OSError as e:
                if e.errno not in (errno.EPERM, errno.ENOTSUP, errno.EOPNOTSUPP):
                    raise
                os.close(fd)  # a file system without hard links: O_EXCL, flocked at once
                fd = os.open(self.path, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW, 0o644)
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
                os.write(fd, self._info())
            self._fd, fd = fd, -1
            return True
        except FileExistsError:
            return False
        finally:
            if fd >= 0:
                os.close(fd)
            Path(tmp).unlink(missing_ok=True)

    def _open_existing(self) -> int | None:
        """The existing lock, opened without following a link or blocking; None when it is gone."""
        try:
            fd = os.open(self.path, os.O_RDWR | os.O_NOFOLLOW | os.O_NONBLOCK)
        except FileNotFoundError:
            return None
        except OSError as e:
            if e.errno == errno.ELOOP:
                raise RunFolderError(f"the lock {shown(self.path)} of output folder {shown(self.folder)} is a symbolic "
                                     "link, not a lock fjdsc wrote; remove it or choose another --out",
                                     path=str(self.folder)) from None
            raise
        if not stat.S_ISREG(os.fstat(fd).st_mode):
            os.close(fd)
            raise RunFolderError(f"the lock {shown(self.path)} of output folder {shown(self.folder)} is not a regular "
                                 "file (a FIFO, a device or a folder); remove it or choose another --out",
                                 path=str(self.folder))
        return fd

    def _take_stale(self) -> bool:
        """Refuse a held lock; take over one whose holder is gone. False when the lock vanished meanwhile."""
        fd = self._open_existing()
        if fd is None:
            return False
        try:
            holder = _parse(os.pread(fd, MAX_LOCK_BYTES, 0))
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                raise RunFolderError(f"output folder {shown(self.folder)} is being written by another fjdsc study "
                                     f"({_holder_text(holder)}); wait for it or choose another --out",
                                     path=str(self.folder)) from None
            if not self._still_at_path(fd):
                return False  # released and removed by its holder while we looked: try again
            if holder.get("host", socket.gethostname()) != socket.gethostname():  # its flock may not reach here
                raise RunFolderError(f"output folder {shown(self.folder)} has a lock of a study that may still run on "
                                     f"another host ({_holder_text(holder)}); if it is gone, remove {shown(self.path)}",
                                     path=str(self.folder))
            os.ftruncate(fd, 0)
            os.pwrite(fd, self._info(), 0)
            self._fd, fd = fd, -1
            self.taken_over = holder
            gone = "no longer running" if not _alive(holder.get("pid")) else "its pid now another process's"
            warnings.warn(f"output folder {shown(self.folder)}: took over the lock of a study that ended without "
                          f"removing it ({_holder_text(holder)}, {gone})", FjdscWarning, stacklevel=3)
            return True
        finally:
            if fd >= 0:
                os.close(fd)

    def _still_at_path(self, fd: int) -> bool:
        try:
            here = os.stat(self.path, follow_symlinks=False)
        except FileNotFoundError:
            return False
        mine = os.fstat(fd)
        return (here.st_ino, here.st_dev) == (mine.st_ino, mine.st_dev)

    # -- giving it back -----------------------------------------------------------------------------
    def release(self) -> None:
        """Remove the lock, if this study still holds it (never another study's)."""
        if self._fd is None:
            return
        try:
            if self._still_at_path(self._fd):
                os.unlink(self.path)  # while still flocked: a study waiting on this file then retries anew
        except OSError:
            pass
        finally:
            os.close(self._fd)
            self._fd = None

    @property
    def held(self) -> bool:
        """Whether this object holds the lock."""
        return self._fd is not None

    def __enter__(self) -> StudyLock:
        return self.acquire()

    def __exit__(self, *exc) -> None:
        self.release()


def _parse(data: bytes) -> dict:
    """A lock's holder (empty for a lock that is empty, cut short or not fjdsc's JSON)."""
    try:
        holder = json.loads(data.decode("utf-8"))
    except (UnicodeDecodeError, ValueError):
        return {}
    return holder if isinstance(holder, dict) else {}
