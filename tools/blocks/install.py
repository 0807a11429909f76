"""What an installation takes on disk, for README.md and docs/install.md, from
``benchmarks/results/install_size.json`` (measured in a fresh virtual environment by
``python benchmarks/install_size.py``)."""

from __future__ import annotations

#: Distributions listed in docs/install.md's table; the rest are summed as "everything else".
SHOWN = 10


def _mb(n: int) -> str:
    return f"{n / 1e6:,.0f} MB"


def _gb(n: int) -> str:
    return f"{n / 1e9:.1f} GB"


def render_readme(data: dict) -> str:
    """The README's sentence on the installation's size."""
    return (f"An installation takes {_gb(data['install_bytes'])} ({_gb(data['install_with_test_bytes'])} with the "
            f"test extra; measured by `python benchmarks/install_size.py` in a fresh virtual environment, "
            f"{data['platform']}, Python {data['python']}, {data['date']}); the largest parts of the latter are "
            + ", ".join(list(data["distributions"])[:4]) + " ([docs/install.md](docs/install.md) lists them).")


def render_docs(data: dict) -> str:
    """docs/install.md's table: the largest distributions of an install with the test extra."""
    dists = list(data["distributions"].items())
    shown, rest = dists[:SHOWN], dists[SHOWN:]
    lines = [f"Measured by `python benchmarks/install_size.py` ({data['date']}, {data['platform']}, Python "
             f"{data['python']}): the files of a fresh virtual environment after `pip install .` take "
             f"{_mb(data['install_bytes'])}, and {_mb(data['install_with_test_bytes'])} after "
             f"`pip install '.[test]'`. Each distribution's own files, largest first:", "",
             "| distribution | size |", "|---|---|"]
    lines += [f"| {name} | {_mb(size)} |" for name, size in shown]
    lines.append(f"| {len(rest)} others | {_mb(sum(size for _, size in rest))} |")
    return "\n".join(lines)
