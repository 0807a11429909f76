"""What a reader needs to run the report again: the command, versions, and digests of the inputs."""

from __future__ import annotations

import hashlib
import importlib.metadata
import json
import platform
import site
import subprocess
import sysconfig
from dataclasses import dataclass
from pathlib import Path

from fjdsc.runs.metrics import Metrics

#: The fjdsc package folder (``.../fjdsc``).
PACKAGE_DIR = Path(__file__).resolve().parents[1]

#: Distributions whose versions decide the numbers.
PACKAGES = ("fjdsc", "numpy", "scipy", "pin", "matplotlib", "pyyaml")


def sha256_file(path: str | Path) -> str:
    """SHA-256 of a file's bytes, hex."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def metrics_digest(metrics: Metrics) -> str:
    """SHA-256 of a run's metrics without its wall times (equal for two runs of the same inputs).

    Args:
        metrics: the metrics of ``experiment.run``.
    """
    return hashlib.sha256(json.dumps(deterministic_metrics(metrics.to_json()), sort_keys=True).encode()).hexdigest()


def deterministic_metrics(metrics: dict) -> dict:
    """The JSON of metrics (``Metrics.to_json``) without the entries that depend on the machine (wall and CPU times)."""
    return {k: v for k, v in metrics.items() if k not in MACHINE_DEPENDENT_METRICS}


#: Metrics that measure the machine rather than the run.
MACHINE_DEPENDENT_METRICS = Metrics.machine_dependent_keys()


def package_versions() -> dict[str, str]:
    """Version of Python and of each of ``PACKAGES`` ("not installed" when missing)."""
    out = {"python": platform.python_version()}
    for name in PACKAGES:
        try:
            out[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            out[name] = "not installed"
    return out


@dataclass(frozen=True)
class SourceState:
    """The git commit of fjdsc's checkout, when it is one.

    Attributes:
        commit: the HEAD commit, or "" outside a git checkout.
        modified: whether tracked files differ from it.
    """

    commit: str
    modified: bool

    def describe(self) -> str:
        """One line for the report."""
        if not self.commit:
            return "not a git checkout (installed package)"
        return self.commit + (" with uncommitted changes" if self.modified else "")


def checkout_root() -> Path | None:
    """The fjdsc checkout fjdsc is imported from, or None for an installed package."""
    root = PACKAGE_DIR.parent
    return root if (root / "pyproject.toml").is_file() else None


def shown_path(path: str | Path, report_dir: str | Path) -> str:
    """A path as the report prints it: relative, never an absolute path of this machine.

    Inside the fjdsc package: from the package's name (``fjdsc/bundled/urdf/two_link_fj.urdf``);
    in a site-packages folder: ``<site-packages>/cmeel.prefix/...``; in the report folder:
    relative to it (``baseline/config.yaml``); else under a named root (``<fjdsc checkout>/urdf/...``,
    ``~/...``); else ``<elsewhere>/`` and the file name (the report gives each input's SHA-256
    beside it).

    Args:
        path: the file or folder.
        report_dir: the folder the report is written to.
    """
    p = Path(path).absolute()
    report_dir = Path(report_dir).absolute()
    if p == report_dir:
        return "<report folder>"
    checkout = checkout_root()
    # the package and site-packages first: a report folder may hold a virtual environment
    roots: list[tuple[Path, str]] = [(PACKAGE_DIR, "fjdsc")]
    roots += [(Path(d), "<site-packages>") for d in _site_dirs()]
    roots.append((report_dir, ""))
    roots += [(checkout, "<fjdsc checkout>")] if checkout is not None else []
    roots.append((Path.home(), "~"))
    for root, label in roots:
        rel = _relative(p, root)
        if rel is not None:
            return f"{label}/{rel}" if label else rel
    return f"<elsewhere>/{p.name}"


def _relative(path: Path, root: Path) -> str | None:
    """path relative to root as a POSIX string (as given or with symlinks resolved), or None if outside."""
    for p, r in ((path.absolute(), root.absolute()), (path.resolve(), root.resolve())):
        if p.is_relative_to(r):
            return p.relative_to(r).as_posix()
    return None


def shown_command(command: str, report_dir: str | Path) -> str:
    """A command line with each absolute path in it shown by ``shown_path``."""
    return " ".join(shown_path(w, report_dir) if Path(w).is_absolute() else w for w in command.split(" "))


def _site_dirs() -> list[str]:
    """Every site-packages folder of this Python (system, user, virtual environment)."""
    dirs = {sysconfig.get_paths()[k] for k in ("purelib", "platlib")}
    dirs.update(getattr(site, "getsitepackages", list)())
    dirs.add(site.getusersitepackages())
    return sorted(dirs, key=len, reverse=True)


def source_state() -> SourceState:
    """Read (never change) the git state of the folder fjdsc is imported from."""
    root = checkout_root()
    if root is None:  # an installed package, not a checkout
        return SourceState("", False)
    try:
        commit = subprocess.run(
            ["git", "-C", str(root), "rev-parse", "HEAD"], capture_output=True, text=True, timeout=10, check=True
        ).stdout.strip()
        status = subprocess.run(
            ["git", "--no-optional-locks", "-C", str(root), "status", "--porcelain", "--untracked-files=no"],
            capture_output=True,
            text=True,
            timeout=10,
            check=True,
        ).stdout
    except (OSError, subprocess.SubprocessError):
        return SourceState("", False)
    return SourceState(commit, bool(status.strip()))
