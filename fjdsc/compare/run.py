"""Controllers side by side: the same arm, reference, disturbance and initial state for each.

``compare(exp, kinds, out_dir)`` runs the experiment once per controller type
(``kinds``, else the config's ``compare.controllers``, else every type). Each
run's ``controller`` section is the experiment's own for its own type, the
config's ``compare.<type>`` section when it gives one, else ``{type: <type>}``
(the type's documented default gains). It writes

    DIR/<kind>/        one run folder per controller (``fjdsc.runs.files.write_run``)
    DIR/compare.md     the table below, one row per controller
    DIR/compare.json   the same figures per joint, with each run's status
    DIR/figures/       per joint: tracking error and motor torque of every controller, one axis each

The tables give max / steady (last second) / RMS |e| [rad], peak |u| and RMS u
[N.m], peak spring deflection |q_m − q| [rad] (each the largest over the
joints), and the cost of each law (``fjdsc.compare.cost``: graph operations, CPU time
per law evaluation and per ``Controller.step``, CPU time of the run), measured
in this process. A config error in any controller's section stops the
comparison before anything runs, naming its key; a controller that fails to
build for another reason, fails to run or diverges is a row marked so, and the
others are still compared.
"""

from __future__ import annotations

import concurrent.futures as cf
import copy
import json
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from fjdsc.compare.cost import law_cost
from fjdsc.config import Experiment
from fjdsc.config.loading import parse_experiment
from fjdsc.controllers.plugin import controller_type, controller_types, default_type
from fjdsc.errors import ConfigError, FjdscError, RunFolderError
from fjdsc.experiment.build import Setup, build, run
from fjdsc.files.folder import prepare_output, write_file_atomic, write_marker
from fjdsc.files.paths import shown
from fjdsc.runs.files import write_run
from fjdsc.runs.metrics import Metrics
from fjdsc.simulation.result import Result


@dataclass
class CompareRow:
    """One controller's figures (lists per joint), or why it has none.

    Attributes:
        controller: the controller type.
        status: ``ok``, ``diverged`` (figures over the part that ran) or ``failed`` (no figures).
        message: the divergence or failure, when there is one.
        max_abs_error, steady_max_abs_error, rms_error: |e| per joint [rad].
        max_abs_torque, rms_torque: |u| per joint [N.m].
        max_abs_deflection: |q_m − q| per joint [rad].
        state_size: length of the controller's internal state x_c.
        graph_ops: operations of the law's symbolic graph (``fjdsc.compare.cost``).
        graph_eval_us: CPU time of one law evaluation in CasADi's virtual machine [µs].
        law_cpu_us: CPU time of one ``Controller.law`` call (numpy, Pinocchio) [µs].
        step_cpu_us: CPU time of one ``Controller.step`` [µs].
        run_cpu_s: CPU time of the closed-loop run's integration [s], timed on a second run of the same setup (the
            first builds the compiled loop, a cost paid once per kind of loop, not per run); of its only run when it
            diverged (``run_cpu``).
        run_dir: the run folder (relative to the comparison's folder).
    """

    controller: str
    status: str
    message: str = ""
    max_abs_error: list = field(default_factory=list)
    steady_max_abs_error: list = field(default_factory=list)
    rms_error: list = field(default_factory=list)
    max_abs_torque: list = field(default_factory=list)
    rms_torque: list = field(default_factory=list)
    max_abs_deflection: list = field(default_factory=list)
    state_size: int | None = None
    graph_ops: int | None = None
    graph_eval_us: float | None = None
    law_cpu_us: float | None = None
    step_cpu_us: float | None = None
    run_cpu_s: float | None = None
    run_dir: str | None = None


def compared_kinds(exp: Experiment, kinds: list[str] | None = None) -> list[str]:
    """The controller types to compare: ``kinds``, else the config's ``compare.controllers``, else every type."""
    listed = exp.config.compare.controllers if exp.config.compare is not None else None
    return list(kinds or listed or controller_types())


def experiment_for(exp: Experiment, kind: str) -> Experiment:
    """The experiment with controller ``kind``.

    Its section is the experiment's own ``controller`` for its own type, else ``compare.<kind>``
    when the config gives one, else ``{type: kind}`` (the type's documented default gains).
    Errors in a ``compare.<kind>`` section name that key and the layer that wrote it.
    """
    controller_type(kind)  # an unknown type is refused here, listing the known ones
    raw = copy.deepcopy(exp.raw)
    origins = dict(exp.origins)
    if raw.get("controller", {}).get("type", default_type()) != kind:
        given = (raw.get("compare") or {}).get(kind)
        raw["controller"] = {**(given or {}), "type": kind}
        prefix = f"compare.{kind}"
        origins = {k: v for k, v in origins.items() if not k.startswith("controller")}
        origins.update({"controller" + k[len(prefix):]: v for k, v in exp.origins.items()
                        if k == prefix or k.startswith(prefix + ".")})
    raw.pop("compare", None)  # each run is one controller's experiment
    raw["name"] = f"{exp.name}_{kind}"
    try:
        return parse_experiment(raw, exp.source, origins)
    except ConfigError as e:
        raise in_compare_section(e, exp, kind) from None


def in_compare_section(error: ConfigError, exp: Experiment, kind: str) -> ConfigError:
    """``error`` about ``controller.*`` re-keyed as ``compare.<kind>.*`` when that section came from ``compare``."""
    own = exp.raw.get("controller", {}).get("type", default_type()) == kind
    key = error.key or ""
    if own or not (key == "controller" or key.startswith("controller.")):
        return error
    return ConfigError(error.message, source=error.source, key=f"compare.{kind}" + key[len("controller"):],
                       expected=error.expected, got=error.got)


def _row(kind: str, setup: Setup, result: Result, metrics: Metrics, run_dir: str) -> CompareRow:
    cost = law_cost(setup, result)
    return CompareRow(
        controller=kind,
        status="diverged" if result.diverged else "ok",
        message=result.message if result.diverged else "",
        max_abs_error=metrics.max_abs_error,
        steady_max_abs_error=metrics.steady_max_abs_error,
        rms_error=metrics.rms_error,
        max_abs_torque=metrics.max_abs_torque,
        rms_torque=np.sqrt(np.mean(result.u**2, axis=0)).tolist(),
        max_abs_deflection=metrics.max_abs_deflection,
        state_size=cost.state_size,
        graph_ops=cost.graph_ops,
        graph_eval_us=cost.graph_eval_us,
        law_cpu_us=cost.law_cpu_us,
        step_cpu_us=cost.step_cpu_us,
        run_cpu_s=run_cpu(setup, result),
        run_dir=run_dir,
    )


def run_cpu(setup: Setup, result: Result) -> float:
    """CPU time of the run's integration [s]: of a second run of ``setup`` (the compiled loop built by then), or of
    ``result`` itself when it diverged (a run that stops early is not run again: its cost is its divergence's)."""
    if result.diverged:
        return result.stats.cpu_time_s
    return warm_run_cpu(setup)


def warm_run_cpu(setup: Setup) -> float:
    """CPU time of the integration of a second run of ``setup`` [s]: the compiled loop is built by then."""
    again, _ = run(setup, diagnostics=False)
    return again.stats.cpu_time_s


def compare_kind(kind: str, setup: Setup | Exception, folder: Path) -> tuple[CompareRow, Result | None]:
    """One controller's run, written to ``folder``, and its row; a failure to build or run is its row (no result).

    Runs in this process or in a worker process (``compare(..., executor=...)``): the row's costs are measured
    where it runs.

    Raises:
        RunFolderError: the folder cannot be written.
    """
    try:
        if isinstance(setup, Exception):
            raise setup
        result, metrics = run(setup)
        write_run(folder, setup, result, metrics, plots=False)
        return _row(kind, setup, result, metrics, kind), result
    except RunFolderError:
        raise
    except Exception as e:  # noqa: BLE001 - one controller's failure is its row, the others go on
        return CompareRow(controller=kind, status="failed", message=f"{type(e).__name__}: {e}"[:300]), None


@dataclass
class CompareOutcome:
    """What ``compare`` wrote: the folder, its rows, and the finished runs by controller."""

    out_dir: Path
    rows: list[CompareRow]
    results: dict[str, Result]


def compare(exp: Experiment, kinds: list[str] | None = None, out_dir: str | Path | None = None,
            plots: bool = True, say=None, executor: cf.Executor | None = None) -> CompareOutcome:
    """Run the experiment with each controller of ``kinds`` (default: every type) and write the comparison.

    Args:
        executor: runs each controller's ``compare_kind`` (e.g. ``fjdsc.study.runner.open_executor``'s worker
            processes, one controller per process at a time); None runs them one after the other here.

    Raises:
        ConfigError: an unknown controller type (before anything runs).
        RunFolderError: the output folder cannot be written.
    """
    kinds = compared_kinds(exp, kinds)
    experiments = {kind: experiment_for(exp, kind) for kind in kinds}
    out_dir = Path(out_dir) if out_dir is not None else Path("runs") / f"compare_{exp.name}"
    with prepare_output(out_dir, kind="compare") as folder:
        tmp = folder.new_dir()
        setups = {kind: _built(kexp, exp, kind) for kind, kexp in experiments.items()}  # config errors before any run
        if executor is None:
            done = []
            for kind, setup in setups.items():
                if say:
                    say(f"{kind}: simulating {exp.options.duration:g} s ...")
                done.append(compare_kind(kind, setup, tmp / kind))
        else:
            futures = [executor.submit(compare_kind, kind, setup, tmp / kind) for kind, setup in setups.items()]
            done = [f.result() for f in futures]
        rows = [row for row, _ in done]
        results = {row.controller: result for row, result in done if result is not None}
        write_comparison(tmp, exp, rows, results, plots)
        folder.commit()
    return CompareOutcome(out_dir, rows, results)


def write_comparison(folder: Path, exp: Experiment, rows: list[CompareRow], results: dict[str, Result],
                     plots: bool = True) -> None:
    """compare.json, compare.md and (with ``plots``) figures/ of finished rows into ``folder``."""
    write_file_atomic(folder / "compare.json", json.dumps(_as_json(exp, rows), indent=2, allow_nan=False) + "\n")
    write_file_atomic(folder / "compare.md", markdown(exp, rows))
    if plots and results:
        from fjdsc.compare.figures import write_figures

        write_figures(folder / "figures", results, exp.name)
        write_marker(folder / "figures", (p.name for p in (folder / "figures").iterdir()), kind="figures")


def _built(kexp: Experiment, exp: Experiment, kind: str) -> Setup | Exception:
    """The controller's setup; a config error is raised (naming its key), any other failure kept for its row."""
    try:
        return build(kexp)
    except ConfigError as e:
        raise in_compare_section(e, exp, kind) from None
    except FjdscError as e:
        return e


def _finite(value):
    if isinstance(value, list):
        return [_finite(v) for v in value]
    return None if isinstance(value, float) and not np.isfinite(value) else value


def _as_json(exp: Experiment, rows: list[CompareRow]) -> dict:
    return {"experiment": exp.name, "source": str(exp.source) if exp.source else None,
            "duration_s": exp.options.duration, "mode": exp.options.mode, "engine": exp.options.engine,
            "controllers": [{k: _finite(v) for k, v in asdict(r).items()} for r in rows]}


def _worst(values: list) -> str:
    finite = [v for v in values if v is not None and np.isfinite(v)]
    return f"{max(finite):.3g}" if finite else "—"


HEADERS = ("controller", "status", "max |e| [rad]", "steady max |e| [rad]", "RMS e [rad]", "peak |u| [N.m]",
           "RMS u [N.m]", "peak |q_m − q| [rad]")
COST_HEADERS = ("controller", "x_c size", "law graph ops", "law eval [µs]", "law numpy [µs]", "step [µs]",
                "run CPU [s]")


def _number(value, fmt: str = ".3g") -> str:
    return "—" if value is None else format(value, fmt)


def table_rows(rows: list[CompareRow]) -> list[tuple[str, ...]]:
    """The cells of the tracking and effort table: each figure the largest over the joints."""
    out = []
    for r in rows:
        if r.status == "failed":
            out.append((r.controller, "FAILED") + ("—",) * (len(HEADERS) - 2))
            continue
        out.append((r.controller, "DIVERGED" if r.status == "diverged" else "ok", _worst(r.max_abs_error),
                    _worst(r.steady_max_abs_error), _worst(r.rms_error), _worst(r.max_abs_torque),
                    _worst(r.rms_torque), _worst(r.max_abs_deflection)))
    return out


def cost_rows(rows: list[CompareRow]) -> list[tuple[str, ...]]:
    """The cells of the cost table (``fjdsc.compare.cost``): per law evaluation, per step and per run."""
    return [(r.controller, _number(r.state_size, "d"), _number(r.graph_ops, "d"), _number(r.graph_eval_us),
             _number(r.law_cpu_us), _number(r.step_cpu_us), _number(r.run_cpu_s)) for r in rows]


def markdown_table(headers: tuple[str, ...], cells: list[tuple[str, ...]]) -> list[str]:
    """The lines of a Markdown table (``|`` in a cell escaped)."""
    def line(row) -> str:
        return "| " + " | ".join(str(c).replace("|", "\\|") for c in row) + " |"
    return [line(headers), "|" + "---|" * len(headers)] + [line(c) for c in cells]


def markdown(exp: Experiment, rows: list[CompareRow]) -> str:
    """compare.md: what was run, the two tables, and each divergence or failure in words."""
    opts = exp.options
    lines = [f"# Controllers compared on {exp.name}", "",
             f"Same arm, reference, disturbance and initial state; {opts.duration:g} s, {opts.mode} "
             f"({opts.engine}). Each figure is the largest over the joints (per joint in compare.json); "
             "steady = the last second.", ""]
    lines += markdown_table(HEADERS, table_rows(rows))
    lines += [
        "",
        "Cost, measured in this process: the law's graph operations and one evaluation in CasADi's "
        "virtual machine (the same evaluator for every law), one `Controller.law` call (numpy and Pinocchio), "
        "one `Controller.step` call (the adaptive DSC's runs compiled C), and the CPU time of a run's integration "
        "(timed on a second run, the loop compiled).",
        "",
    ]
    lines += markdown_table(COST_HEADERS, cost_rows(rows))
    notes = [f"- {r.controller}: {r.status}: {r.message}" for r in rows if r.message]
    return "\n".join(lines + ([""] + notes if notes else [])) + "\n"


def text_table(headers: tuple[str, ...], cells: list[tuple[str, ...]]) -> list[str]:
    """The lines of a plain-text table: the header, a rule of dashes, one line per row.

    Each column is as wide as its widest cell (header included) and columns are two spaces apart, so every
    line has its column boundaries at the same places; the first column is left-aligned, the figures right.
    """
    widths = [max(len(str(c)) for c in column) for column in zip(headers, *cells)]

    def line(row) -> str:
        return "  ".join(str(c).ljust(w) if i == 0 else str(c).rjust(w) for i, (c, w) in enumerate(zip(row, widths)))
    return [line(headers), "  ".join("-" * w for w in widths)] + [line(r) for r in cells]


def describe(outcome: CompareOutcome) -> str:
    """The tracking and effort table for the terminal, with each law's step cost, then the folder."""
    cost = {r.controller: r for r in outcome.rows}
    cells = [row + (_number(cost[row[0]].step_cpu_us),) for row in table_rows(outcome.rows)]
    return "\n".join(text_table(HEADERS + ("step [µs]",), cells)) + f"\n-> {shown(outcome.out_dir)}"
