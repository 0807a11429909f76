"""``study.md`` and its figures, from a study's rows.

Headline figures of a run, each the worst joint's: ``max |e|`` (max_abs_error),
``steady max |e|`` (over the last second), ``RMS e``, ``peak |u|`` (max_abs_torque),
its cost (``cost_s``: the whole run in its worker; ``wall_time_s``: integration) and the
integrator's steps (``solver.steps``, a cost that does not depend on the machine's load).

- For a grid: the median of each figure per value of each grid key, one column per
  combination of the other grid keys (one line per controller, say), and a figure per
  headline figure against each numeric grid key (``figures/<figure>_vs_<key>.png``).
- With repeated draws: the distribution of each figure (min, median, 95th percentile,
  max), histograms (``figures/hist_<figure>.png``), the fraction of runs that diverged
  and the fraction whose peak torque exceeded the study's ``torque_limit`` (or the URDF's
  effort limits when the study gives none).
- The ``fjdsc run`` command that reruns the first run, the worst one and each failure kind.
"""

from __future__ import annotations

import math
from collections import Counter, defaultdict
from pathlib import Path
from typing import Any

import numpy as np

from fjdsc._extras import require
from fjdsc.study.spec import StudySpec
from fjdsc.study.table import flatten

#: Headline figures: (label in study.md, per-joint metric column stem, or a scalar column).
HEADLINES = (("max |e| [rad]", "max_abs_error"), ("steady max |e| [rad]", "steady_max_abs_error"),
             ("RMS e [rad]", "rms_error"), ("peak |u| [N.m]", "max_abs_torque"),
             ("run cost [s]", "cost_s"), ("integration wall [s]", "wall_time_s"), ("solver steps", "solver.steps"))


def headline(row: dict[str, Any], stem: str) -> float:
    """A row's figure: the scalar column ``stem``, or the largest of ``stem[0]``, ``stem[1]``, ... (NaN when absent)."""
    if isinstance(row.get(stem), (int, float)) and not isinstance(row.get(stem), bool):
        return float(row[stem])
    values = [row[k] for k in row if k.startswith(stem + "[") and isinstance(row[k], (int, float))]
    return float(max(values)) if values else math.nan


def varied_columns(spec: StudySpec, rows: list[dict], key: str) -> list[str]:
    """The table columns of a varied key: the key itself, or ``key[0]``, ``key[1]``, ... for a list."""
    names = {k for row in rows for k in row}
    return [key] if key in names else sorted((k for k in names if k.startswith(key + "[")), key=len)


def exceeded_torque(row: dict[str, Any], limit: float | None) -> bool | None:
    """Whether the run's peak torque exceeded ``limit`` (else the URDF's effort limits); None when neither is known."""
    if limit is not None:
        peak = headline(row, "max_abs_torque")
        return None if math.isnan(peak) else bool(peak > limit)
    ratios = [v for k, v in row.items() if k.startswith("max_abs_torque_to_limit[") and isinstance(v, (int, float))]
    return bool(max(ratios) > 1.0) if ratios else None


def _fmt(value: Any) -> str:
    if isinstance(value, float):
        return "—" if math.isnan(value) else f"{value:.4g}"
    return str(value)


def _table(headers: list[str], lines: list[list[Any]]) -> list[str]:
    out = ["| " + " | ".join(headers) + " |", "|" + "---|" * len(headers)]
    return out + ["| " + " | ".join(_fmt(v).replace("|", "\\|") for v in line) + " |" for line in lines]


def _median(values: list[float]) -> float:
    finite = [v for v in values if not math.isnan(v)]
    return float(np.median(finite)) if finite else math.nan


def _cell(row: dict, key: str) -> Any:
    """A row's value of the grid key ``key``: its column, or for a list or mapping (a table of via points, a
    whole section) the (column, value) pairs it was flattened into (``key[0][1]``, ``key.type``)."""
    if key in row:
        return row[key]
    return tuple((k, v) for k, v in row.items() if k.startswith((key + "[", key + ".")))


def _label(cell: Any) -> str:
    """A cell of ``_cell`` as a column label: a flattened value by its entries."""
    return str([v for _, v in cell]) if isinstance(cell, tuple) else str(cell)


def _grid_cell(key: str, value: Any) -> Any:
    """A grid value as ``_cell`` finds it in a row."""
    return tuple(flatten({key: value}).items()) if isinstance(value, (list, tuple, dict)) else value


def grid_section(spec: StudySpec, rows: list[dict], figures: Path) -> list[str]:
    """Median figures per value of each grid key (columns: the other grid keys' combinations), and figures."""
    keys = list(spec.file.grid)
    out: list[str] = []
    for key in keys:
        others = [k for k in keys if k != key]
        series: dict[tuple, dict[Any, list[dict]]] = defaultdict(lambda: defaultdict(list))
        for row in rows:
            series[tuple(_cell(row, k) for k in others)][_cell(row, key)].append(row)
        out += [
            "",
            f"### Against `{key}`" + (f" (one column per {', '.join(f'`{k}`' for k in others)})" if others else ""),
            "",
            "Median over the runs of each grid point (runs that diverged or failed left out).",
            "",
        ]
        labels = [", ".join(_label(cell) for cell in s) or "all" for s in series]
        for label, stem in HEADLINES:
            lines = []
            for value in spec.file.grid[key]:
                cell = _grid_cell(key, value)
                lines.append([value] + [_median([headline(r, stem) for r in by[cell] if r["status"] == "ok"])
                                        for by in series.values()])
            out += [f"{label}:", ""] + _table([f"`{key}`", *labels], lines) + [""]
            if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in spec.file.grid[key]):
                path = _line_figure(figures, key, label, stem, spec.file.grid[key], series, labels)
                out += [f"![{label} against {key}](figures/{path.name})", ""]
    return out


def draws_section(spec: StudySpec, rows: list[dict], figures: Path) -> list[str]:
    """Distributions of the headline figures over the runs, and the share that diverged or exceeded a torque limit."""
    out = ["", "### Distributions", ""]
    n = len(rows)
    diverged = sum(r["status"] == "diverged" for r in rows)
    failed = sum(r["status"] == "error" for r in rows)
    exceeded = [exceeded_torque(r, spec.file.torque_limit) for r in rows if r["status"] != "error"]
    known = [e for e in exceeded if e is not None]
    limit = f"{spec.file.torque_limit:g} N.m" if spec.file.torque_limit else "the URDF's effort limits"
    out.append(f"- diverged: {diverged} of {n} runs ({100 * diverged / max(n, 1):.1f} %); failed: {failed}")
    if known:
        out.append(f"- peak torque over {limit}: {sum(known)} of {len(known)} runs "
                   f"({100 * sum(known) / len(known):.1f} %)")
    else:
        out.append(f"- peak torque against a limit: no limit known ({limit} not stated; set torque_limit)")
    lines = []
    for label, stem in HEADLINES:
        values = np.array([headline(r, stem) for r in rows if r["status"] == "ok"])
        values = values[np.isfinite(values)]
        if len(values):
            lines.append([label, len(values), values.min(), np.median(values), np.percentile(values, 95), values.max()])
    out += ["", "Over the runs that finished (`ok`):", ""]
    out += _table(["figure", "runs", "min", "median", "95th percentile", "max"], lines) + [""]
    if lines:
        path = _histograms(figures, rows)
        out += [f"![distributions](figures/{path.name})", ""]
    scalar = [key for key, draw in spec.file.draws.items() if draw.size is None]
    if scalar and any(r["status"] in ("ok", "diverged") for r in rows):
        path = _scatter(figures, rows, scalar)
        out += [
            "Each run's max |e| against each drawn value (diverged runs as red crosses):",
            "",
            f"![max |e| against the draws](figures/{path.name})",
            "",
        ]
    return out


def write_summary(spec: StudySpec, rows: list[dict], folder: Path, wall_s: float, executor: str, ran: int) -> Path:
    """Write ``study.md`` (and ``figures/``) for the rows; returns its path."""
    folder = Path(folder)
    figures = folder / "figures"
    figures.mkdir(exist_ok=True)
    status = Counter(r["status"] for r in rows)
    rate = f"{ran / wall_s:.3g} runs/s" if wall_s > 0 and ran else "—"
    out = [f"# Study {spec.name}", ""]
    if spec.file.description:
        out += [" ".join(spec.file.description.split()), ""]
    out += [f"- study file: `{spec.source}`", f"- base config: `{spec.base_argument}`",
            f"- runs: {len(rows)} ({', '.join(f'{k} {v}' for k, v in sorted(status.items()))})",
            f"- this call: {ran} runs on {executor} in {wall_s:.3g} s ({rate})",
            f"- study seed {spec.file.seed}; run i's seed is `fjdsc.study.draws.run_seed({spec.file.seed}, i)`",
            "- table: `table.parquet`, `table.csv` (one row per run; `command` reruns a row alone)"]
    if spec.file.set:
        out.append("- fixed: " + ", ".join(f"`{k}` = {v}" for k, v in spec.file.set.items()))
    for key, values in spec.file.grid.items():
        out.append(f"- grid `{key}`: {', '.join(map(str, values))}")
    for key, draw in spec.file.draws.items():
        out.append(f"- drawn `{key}`: {draw.describe()}")
    if spec.file.grid:
        out += ["", "## Grid"] + grid_section(spec, rows, figures)
    if spec.file.repeat > 1 or spec.file.draws:
        out += ["", "## Over the runs"] + draws_section(spec, rows, figures)
    out += ["", "## Rerunning a row", ""] + _reruns(rows)
    path = folder / "study.md"
    path.write_text("\n".join(out) + "\n", encoding="utf-8")
    return path


def _reruns(rows: list[dict]) -> list[str]:
    """The commands of the first run, the worst finished one, and one run per failure message."""
    out = []
    if rows:
        out += ["The first run:", "", "```bash", rows[0]["command"], "```", ""]
    ok = [r for r in rows if r["status"] == "ok" and not math.isnan(headline(r, "max_abs_error"))]
    if ok:
        worst = max(ok, key=lambda r: headline(r, "max_abs_error"))
        out += [f"The largest max |e| (run {worst['index']}, {headline(worst, 'max_abs_error'):.4g} rad):", "",
                "```bash", worst["command"], "```", ""]
    failures: dict[str, dict] = {}
    for r in rows:
        if r["status"] != "ok":
            failures.setdefault(f"{r['status']}: {r['message']}", r)
    if failures:
        counts = Counter(f"{r['status']}: {r['message']}" for r in rows if r["status"] != "ok")
        out += ["Runs that did not finish (one command per kind):", ""]
        for text, r in list(failures.items())[:10]:
            out += [f"- {counts[text]} x {text}", "", "  ```bash", f"  {r['command']}", "  ```", ""]
    return out


def _line_figure(figures: Path, key: str, label: str, stem: str, values: list, series: dict, labels: list) -> Path:
    """One figure: the median of a headline figure against a numeric grid key, one line per series."""
    matplotlib = require("plots", "matplotlib", "fjdsc study's summary figures")

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 3.6))
    for name, by in zip(labels, series.values()):
        ys = [_median([headline(r, stem) for r in by[v] if r["status"] == "ok"]) for v in values]
        ax.plot(values, ys, marker="o", label=name)
    ax.set_xlabel(key)
    ax.set_ylabel(label)
    if all(v > 0 for v in values) and max(values) / min(values) > 20:
        ax.set_xscale("log")
    if len(labels) > 1:
        ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    path = figures / f"{stem.replace('.', '_')}_vs_{key.replace('.', '_')}.png"
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


#: A histogram or scatter axis turns logarithmic when its positive values span more than this ratio (over a decade).
LOG_SPAN = 20.0
#: Panels per row of the distributions figure, and the most tick labels an axis gets (so that they do not overlap).
HIST_COLUMNS, MAX_TICKS = 3, 4


def spans_decades(values: np.ndarray) -> bool:
    """Whether positive values span more than ``LOG_SPAN`` (then their axis is logarithmic)."""
    return bool(len(values) and values.min() > 0 and values.max() / values.min() > LOG_SPAN)


def _ticks(axis, log: bool) -> None:
    """At most MAX_TICKS major tick labels on an axis, so that they do not overlap."""
    from matplotlib.ticker import LogLocator, MaxNLocator, NullFormatter

    axis.set_major_locator(LogLocator(numticks=MAX_TICKS + 1) if log else MaxNLocator(MAX_TICKS))
    if log:
        axis.set_minor_formatter(NullFormatter())  # minor ticks unlabelled: 2x, 3x, ... labels would collide


def distributions_figure(rows: list[dict]):
    """Histograms of the headline figures over the finished runs: one panel per figure that has values (none empty),
    a log axis (log-spaced bins) for a figure spanning decades, at most MAX_TICKS ticks per axis."""
    matplotlib = require("plots", "matplotlib", "fjdsc study's summary figures")

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import MaxNLocator

    data = []
    for label, stem in HEADLINES:
        values = np.array([headline(r, stem) for r in rows if r["status"] == "ok"])
        values = values[np.isfinite(values)]
        if len(values):
            data.append((label, values))
    n_rows = max(1, math.ceil(len(data) / HIST_COLUMNS))
    fig, axes = plt.subplots(n_rows, HIST_COLUMNS, figsize=(4.4 * HIST_COLUMNS, 3.0 * n_rows), squeeze=False,
                             layout="constrained")
    for ax in axes.ravel()[len(data):]:
        fig.delaxes(ax)  # no empty panel
    for ax, (label, values) in zip(axes.ravel(), data):
        bins, log = min(40, max(5, len(values) // 10)), spans_decades(values)
        ax.hist(values, bins=np.geomspace(values.min(), values.max(), bins + 1) if log else bins)
        if log:
            ax.set_xscale("log")
        _ticks(ax.xaxis, log)
        ax.yaxis.set_major_locator(MaxNLocator(MAX_TICKS, integer=True))
        ax.set_title(label, fontsize=10)
        ax.set_ylabel("runs")
    return fig


def _histograms(figures: Path, rows: list[dict]) -> Path:
    """``figures/distributions.png`` (``distributions_figure``)."""
    import matplotlib.pyplot as plt

    fig = distributions_figure(rows)
    path = figures / "distributions.png"
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def scatter_figure(rows: list[dict], keys: list[str]):
    """max |e| of each run against each drawn scalar key, one panel per key: finished runs as dots, diverged runs
    as red crosses (at the max |e| of the part that ran), both named with their counts in the legend."""
    matplotlib = require("plots", "matplotlib", "fjdsc study's summary figures")

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    groups = (("ok", {"s": 6, "alpha": 0.5, "color": "#0072B2", "marker": "o"}, "finished"),
              ("diverged", {"s": 22, "alpha": 0.9, "color": "#D55E00", "marker": "x"}, "diverged"))
    fig, axes = plt.subplots(1, len(keys), figsize=(4.0 * len(keys), 3.4), squeeze=False, layout="constrained")
    errors = np.array([headline(r, "max_abs_error") for r in rows if r["status"] in ("ok", "diverged")])
    for ax, key in zip(axes[0], keys):
        for status, style, name in groups:
            chosen = [r for r in rows if r["status"] == status and not math.isnan(headline(r, "max_abs_error"))
                      and isinstance(r.get(key), (int, float))]
            if chosen:
                ax.scatter([r.get(key) for r in chosen], [headline(r, "max_abs_error") for r in chosen],
                           label=f"{name} ({len(chosen)})", **style)
        log = bool(ax.collections) and spans_decades(errors[np.isfinite(errors)])
        if log:
            ax.set_yscale("log")
        _ticks(ax.yaxis, log)
        _ticks(ax.xaxis, False)
        ax.set_xlabel(key, fontsize=8)
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("max |e| [rad]")
    handles, labels = axes[0][0].get_legend_handles_labels()
    if handles:
        axes[0][0].legend(handles, labels, fontsize=8)
    return fig


def _scatter(figures: Path, rows: list[dict], keys: list[str]) -> Path:
    """``figures/max_abs_error_vs_draws.png`` (``scatter_figure``)."""
    import matplotlib.pyplot as plt

    fig = scatter_figure(rows, keys)
    path = figures / "max_abs_error_vs_draws.png"
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
