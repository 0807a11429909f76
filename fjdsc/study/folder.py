"""A study's output folder: one study and one plan per folder, and nothing written through a link.

The folder holds a marker, ``.fjdsc-study``: the study's name, its file and its plan's record
(``plan.Plan.record``: a hash of the base config and of each section, the counts, a digest).
A folder is continued only under the plan that wrote it (``--resume`` with another plan is
refused, naming what differs), and holds nothing but what a study writes (``STUDY_FILES``).

fjdsc never writes through a symbolic link in a study folder: each path it writes (the
marker, the rows, the tables, ``study.md``, ``figures/`` and its images, ``runs/`` and the run
folders in it) is refused when it is a link or not a regular file (a FIFO, a device), and
files are opened with ``O_NOFOLLOW | O_NONBLOCK`` (``read_regular``) or replaced by rename.
"""

from __future__ import annotations

import errno
import json
import os
import stat
from pathlib import Path
from typing import Any

from fjdsc.errors import RunFolderError
from fjdsc.files.folder import write_file_atomic
from fjdsc.files.paths import check_folder, shown
from fjdsc.study.plan import differences
from fjdsc.study.spec import StudySpec

#: The marker of a study folder.
MARKER = ".fjdsc-study"
#: Files a study folder may hold besides its marker, and the folders among them.
STUDY_FILES = ("rows.jsonl", "table.parquet", "table.csv", "study.md", "figures", "runs")
STUDY_DIRS = ("figures", "runs")
#: Largest marker read [bytes].
MAX_MARKER_BYTES = 1 << 20


def read_regular(path: Path, limit: int | None = None) -> bytes | None:
    """A regular file's bytes, opened without following a link and without blocking; None when it is absent.

    Raises:
        RunFolderError: the path is a symbolic link, a FIFO, a device or a folder, or longer than ``limit``.
    """
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK)
    except FileNotFoundError:
        return None
    except OSError as e:
        if e.errno == errno.ELOOP:
            raise RunFolderError(f"{shown(path)} is a symbolic link; fjdsc never reads or writes through one in a "
                                 "study folder: remove it or choose another --out", path=str(path)) from None
        raise
    try:
        info = os.fstat(fd)
        if not stat.S_ISREG(info.st_mode):
            raise RunFolderError(f"{shown(path)} is not a regular file (a FIFO, a device or a folder); remove it or "
                                 "choose another --out", path=str(path))
        if limit is not None and info.st_size > limit:
            raise RunFolderError(f"{shown(path)} holds {info.st_size} bytes, more than a study writes there "
                                 f"({limit}); choose another --out", path=str(path))
        chunks = []
        while chunk := os.read(fd, 1 << 20):
            chunks.append(chunk)
        return b"".join(chunks)
    finally:
        os.close(fd)


def _refuse_link_or_special(path: Path, want_dir: bool) -> None:
    """Refuse a path fjdsc will write when it is a link, or not what fjdsc writes there."""
    if path.is_symlink():
        raise RunFolderError(f"{shown(path)} is a symbolic link; fjdsc never writes through one in a study folder: "
                             "remove it or choose another --out", path=str(path))
    if not path.exists():
        return
    mode = path.lstat().st_mode
    if want_dir and not stat.S_ISDIR(mode):
        raise RunFolderError(f"{shown(path)} is not a folder; remove it or choose another --out", path=str(path))
    if not want_dir and not stat.S_ISREG(mode):
        raise RunFolderError(f"{shown(path)} is not a regular file (a FIFO, a device or a folder); remove it or "
                             "choose another --out", path=str(path))


def is_temporary(name: str) -> bool:
    """Whether a name is one of the temporary files a study writes and renames (``.table.csv.XXXX.tmp``)."""
    return name.endswith(".tmp") and any(name.startswith(f".{n}.") for n in (MARKER, *STUDY_FILES))


def check_contents(folder: Path) -> None:
    """Refuse a study folder holding a link, a special file or a file a study does not write (writes nothing).

    Raises:
        RunFolderError: naming the path and what is wrong with it.
    """
    check_folder(folder)
    if not folder.is_dir():
        return
    entries = sorted(folder.iterdir())
    foreign = [p.name for p in entries if p.name not in (MARKER, *STUDY_FILES) and not is_temporary(p.name)]
    if foreign:
        raise RunFolderError(f"output folder {shown(folder)} holds files a study did not write: "
                             f"{', '.join(shown(n) for n in foreign[:5])}; choose another --out", path=str(folder))
    for p in entries:
        _refuse_link_or_special(p, p.name in STUDY_DIRS)
    for name in STUDY_DIRS:
        if (folder / name).is_dir():
            for p in sorted((folder / name).iterdir()):  # an image, or a run folder (which fjdsc replaces whole)
                if name == "runs" and p.name.startswith(".") and p.is_dir() and not p.is_symlink():
                    continue  # a run folder's temporary sibling (``fjdsc.files.folder``), cleaned when it is rewritten
                _refuse_link_or_special(p, want_dir=name == "runs" and not p.name.endswith(".lock"))


def read_study_marker(folder: Path) -> dict[str, Any] | None:
    """The marker's contents, or None when the folder has none."""
    data = read_regular(folder / MARKER, MAX_MARKER_BYTES)
    if data is None:
        return None
    try:
        marker = json.loads(data.decode("utf-8") or "{}")
    except (UnicodeDecodeError, ValueError):
        marker = None
    if not isinstance(marker, dict):
        raise RunFolderError(f"{shown(folder / MARKER)} is not a study marker fjdsc wrote; choose another --out",
                             path=str(folder))
    return marker


def prepare_folder(folder: Path, spec: StudySpec, plan: dict[str, Any], resume: bool, write: bool = True) -> None:
    """Check the output folder and mark it as this study's, under this plan (call it holding the folder's lock).

    Args:
        folder: the output folder.
        spec: the study.
        plan: its plan's record (``Plan.record``).
        resume: continue the study the folder holds.
        write: mark the folder (else only check it, writing nothing: before the lock is taken).

    Raises:
        RunFolderError: the folder holds another study, this study without ``resume``, this study under
            another plan (naming what differs), files a study does not write, or a link.
    """
    check_contents(folder)
    for p in folder.glob(".*.tmp") if write and folder.is_dir() else ():
        if is_temporary(p.name) and not p.is_symlink() and p.is_file():
            p.unlink()  # what an interrupted rewrite left
    if folder.is_dir() and any(p for p in folder.iterdir() if not is_temporary(p.name)):
        marker = read_study_marker(folder)
        if marker is None:
            raise RunFolderError(f"output folder {shown(folder)} holds files that are not a study's; "
                                 "choose another --out", path=str(folder))
        held = marker.get("study")
        if held != spec.name:
            raise RunFolderError(f"output folder {shown(folder)} holds the study '{held}', not '{spec.name}'; "
                                 "choose another --out", path=str(folder))
        has_rows = (folder / "rows.jsonl").is_file()
        if not resume and has_rows:
            raise RunFolderError(f"output folder {shown(folder)} holds this study already; add --resume to finish "
                                 "it, or choose another --out", path=str(folder))
        changed = differences(marker.get("plan"), plan)
        if has_rows and changed:
            raise RunFolderError(f"output folder {shown(folder)} holds study '{held}' under another plan: "
                                 f"{', '.join(changed)} differ; --resume continues only the plan that wrote it: "
                                 "choose another --out", path=str(folder))
    if not write:
        return
    folder.mkdir(parents=True, exist_ok=True)
    for name in STUDY_DIRS:
        _refuse_link_or_special(folder / name, want_dir=True)
    write_file_atomic(folder / MARKER, json.dumps({"study": spec.name, "source": str(spec.source), "plan": plan})
                      + "\n")
