"""Names and paths fjdsc may write a folder at: checked before anything is built, simulated or written.

An experiment's name becomes a folder name, so it must be a plain one (it must not lead out of
``--out``); an output folder must not lie under a file, be a file or a symbolic link, lie in a folder
that is not writable, or be a folder fjdsc must never replace as a whole (``/``, the home folder, the
working folder or one above it).
"""

from __future__ import annotations

import os
import stat
from pathlib import Path
from typing import cast

from fjdsc.errors import ConfigError, RunFolderError, quoted

#: Longest experiment name (it becomes a folder name).
MAX_NAME_LENGTH = 100


def shown(path: object) -> str:
    """A path for a one-line message: as it is, or quoted when it holds a line break or another control."""
    text = str(path)
    return text if text.isprintable() else repr(text)


def check_run_name(name: object, *, source: str | None = None) -> str:
    """Refuse an experiment name that is not a plain folder name (it must not lead out of --out).

    Args:
        name: the experiment's ``name``.
        source: the config file it came from, for the message.

    Returns:
        name, unchanged.

    Raises:
        ConfigError: (key ``name``) not a string, empty, ``.``/``..``, starting with ``.``, holding ``/``,
            ``\\`` or a control character, or longer than ``MAX_NAME_LENGTH``.
    """
    expected = f"a plain folder name (letters, digits, '-', '_'; at most {MAX_NAME_LENGTH} characters)"
    problem = None
    if not isinstance(name, str):
        problem = f"expected {expected}, got {type(name).__name__} {quoted(name)}"
    elif not name.strip():
        problem = "the name is empty"
    elif "/" in name or "\\" in name:
        problem = "the name holds a path separator"
    elif name.startswith("."):
        problem = "the name starts with '.'"
    elif len(name) > MAX_NAME_LENGTH:
        problem = f"the name has {len(name)} characters"
    elif not name.isprintable():
        problem = "the name holds a control character (a line break, a tab, NUL, ...)"
    if problem is not None:
        raise ConfigError(f"{problem}; expected {expected}" if isinstance(name, str) else problem,
                          source=source, key="name", expected=expected, got=quoted(name))
    return cast(str, name)  # a name that is no string has a problem above


def run_folder_name(name: str, source: Path | None) -> str:
    """The folder a run of a config file goes to under ``runs/`` (or ``--out``): the file's own name.

    A user who runs ``real_loop/paper_arm_1khz`` finds ``runs/paper_arm_1khz``, whatever the file's
    ``name:`` says (that name labels the experiment inside its files). A config given as a dict, or a
    file whose stem is no plain folder name (``.hidden.yaml``), goes by its ``name``.

    Args:
        name: the experiment's name (already a plain folder name).
        source: the config file, or None.
    """
    if source is None:
        return name
    try:
        return check_run_name(Path(source).stem)
    except ConfigError:
        return name


def _forbidden(target: Path) -> str | None:
    """Why a folder must never be replaced (it is /, the home folder, or the working folder or above)."""
    real = target.resolve()
    cwd = Path.cwd().resolve()
    if real == Path(real.anchor):
        return "is the root folder"
    if real == Path.home().resolve():
        return "is the home folder"
    if real == cwd or real in cwd.parents:
        return "is the working folder or holds it"
    return None


def _kind(path: Path) -> str:
    """What a path that is not a folder is, in words (from ``lstat``: nothing is opened)."""
    mode = path.lstat().st_mode
    for test, words in ((stat.S_ISFIFO, "a FIFO"), (stat.S_ISSOCK, "a socket"), (stat.S_ISCHR, "a device"),
                        (stat.S_ISBLK, "a device")):
        if test(mode):
            return words
    return "a file"


def check_path(target: Path, label: str = "output folder") -> None:
    """Refuse a path fjdsc cannot write a folder at, before anything is written.

    Raises:
        RunFolderError: a component of the path is a file, the target is a file or a symbolic link, or the
            nearest existing folder is not writable.
    """
    absolute = Path(os.path.abspath(target))
    for part in reversed(absolute.parents):
        if part.exists() and not part.is_dir():
            raise RunFolderError(f"{label} {shown(target)}: {shown(part)} is a file, not a folder; "
                                 f"choose another --out", path=str(target))
    if target.is_symlink():
        raise RunFolderError(f"{label} {shown(target)} is a symbolic link; give the folder it points to",
                             path=str(target))
    if target.exists() and not target.is_dir():  # looked at, never opened: a FIFO would block
        raise RunFolderError(f"{label} {shown(target)} is {_kind(target)}, not a folder; choose another --out",
                             path=str(target))
    existing = next(p for p in (absolute, *absolute.parents) if p.exists())
    if not os.access(existing, os.W_OK | os.X_OK):
        raise RunFolderError(f"{label} {shown(target)}: {shown(existing)} is not writable; choose another --out",
                             path=str(target))


def check_folder(target: Path) -> None:
    """Refuse a folder fjdsc must never write as a whole (``/``, home, the working folder or above it)
    or cannot write at all (see ``check_path``); writes nothing.

    Raises:
        RunFolderError: naming the folder and why.
    """
    check_path(target)
    why = _forbidden(target)
    if why is not None:
        raise RunFolderError(f"output folder {shown(target)} {why}; give a folder of its own, e.g. --out runs/NAME",
                             path=str(target))
