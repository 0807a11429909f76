"""What a reader needs to run the report again: the command, versions, and digests of the inputs."""

from __future__ import annotations

import hashlib
import importlib.metadata
import json
import platform
import subprocess
from dataclasses import dataclass
from pathlib import Path

#: Distributions whose versions decide the numbers.
PACKAGES = ("fjdsc", "numpy", "scipy", "pin", "matplotlib", "pyyaml")


def sha256_file(path: str | Path) -> str:
    """SHA-256 of a file's bytes, hex."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def metrics_digest(metrics: dict) -> str:
    """SHA-256 of a run's metrics without its wall times (equal for two runs of the same inputs).

    Args:
        metrics: the metrics dict of ``experiment.run``.
    """
    return hashlib.sha256(json.dumps(deterministic_metrics(metrics), sort_keys=True).encode()).hexdigest()


def deterministic_metrics(metrics: dict) -> dict:
    """The metrics without the entries that depend on the machine (wall and CPU times)."""
    return {k: v for k, v in metrics.items() if k not in MACHINE_DEPENDENT_METRICS}


#: Metrics that measure the machine rather than the run.
MACHINE_DEPENDENT_METRICS = ("wall_time_s", "cpu_time_s")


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


def source_state() -> SourceState:
    """Read (never change) the git state of the folder fjdsc is imported from."""
    root = Path(__file__).resolve().parents[2]
    if not (root / "pyproject.toml").is_file():  # an installed package, not a checkout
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
