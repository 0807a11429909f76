"""Controllers side by side: the same arm, reference, disturbance and initial state for each.

``compare(exp, kinds, out_dir)`` replaces the experiment's ``controller`` section
by ``{type: <kind>}`` for each other controller type (each one's gains from its
documented default rule; the experiment's own section is kept for its own
type), runs each, and writes

    DIR/<kind>/        one run folder per controller (``run_files.write_run``)
    DIR/compare.md     the table below, one row per controller
    DIR/compare.json   the same figures per joint, with each run's status
    DIR/figures/       per joint: tracking error and motor torque of every controller, one axis each

The table gives max / steady (last second) / RMS |e| [rad], peak |u| and RMS u
[N.m], peak spring deflection |q_m − q| [rad] (each the largest over the
joints), and the CPU time of one ``Controller.step`` [µs], measured in this
process on the run's own samples. A controller that fails to build or run, or
diverges, is a row marked so; the others are still compared.
"""

from __future__ import annotations

import copy
import json
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from .config import Experiment
from .config.loading import parse_experiment
from .controllers import CONTROLLER_TYPES, DEFAULT_TYPE, controller_class
from .errors import FjdscError, RunFolderError
from .experiment import Setup, build, run
from .metrics import Metrics
from .result import Result
from .run_files import write_run
from .run_folder import prepare_output, write_file_atomic, write_marker
from .run_paths import shown

#: Samples timed per controller for the CPU cost of ``Controller.step``.
STEP_SAMPLES = 300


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
        step_cpu_us: CPU time of one ``Controller.step`` [µs].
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
    step_cpu_us: float | None = None
    run_dir: str | None = None


def experiment_for(exp: Experiment, kind: str) -> Experiment:
    """The experiment with controller ``kind``: its own section for its own type, else ``{type: kind}``."""
    controller_class(kind)  # an unknown type is refused here, listing the known ones
    raw = copy.deepcopy(exp.raw)
    if raw.get("controller", {}).get("type", DEFAULT_TYPE) != kind:
        raw["controller"] = {"type": kind}
    raw["name"] = f"{exp.name}_{kind}"
    return parse_experiment(raw, exp.source, exp.origins)


def step_cost(setup: Setup, result: Result, samples: int = STEP_SAMPLES) -> float | None:
    """CPU time of one ``Controller.step`` [s] on the run's first output samples (the first call, which may
    compile the law, is not timed); None when the run has too few samples or step refuses them."""
    ctrl = setup.controller
    count = min(samples, len(result.t) - 1)
    if count < 10:
        return None
    ctrl.reset()
    try:
        rows = [(float(result.t[i]), result.q[i], result.dq[i], result.q_m[i], result.dq_m[i],
                 setup.reference.sample(float(result.t[i]))) for i in range(count + 1)]
        ctrl.step(*rows[0][:5], reference=rows[0][5])
        start = time.process_time()
        for t, q, dq, q_m, dq_m, ref in rows[1:]:
            ctrl.step(t, q, dq, q_m, dq_m, reference=ref)
        return (time.process_time() - start) / count
    except FjdscError:
        return None
    finally:
        ctrl.reset()


def _row(kind: str, setup: Setup, result: Result, metrics: Metrics, run_dir: str) -> CompareRow:
    status = "diverged" if result.diverged else "ok"
    cost = step_cost(setup, result)
    return CompareRow(
        controller=kind, status=status, message=result.message if result.diverged else "",
        max_abs_error=metrics.max_abs_error, steady_max_abs_error=metrics.steady_max_abs_error,
        rms_error=metrics.rms_error, max_abs_torque=metrics.max_abs_torque,
        rms_torque=np.sqrt(np.mean(result.u**2, axis=0)).tolist(), max_abs_deflection=metrics.max_abs_deflection,
        step_cpu_us=None if cost is None else 1e6 * cost, run_dir=run_dir,
    )


@dataclass
class CompareOutcome:
    """What ``compare`` wrote: the folder, its rows, and the finished runs by controller."""

    out_dir: Path
    rows: list[CompareRow]
    results: dict[str, Result]


def compare(exp: Experiment, kinds: list[str] | None = None, out_dir: str | Path | None = None,
            plots: bool = True, say=None) -> CompareOutcome:
    """Run the experiment with each controller of ``kinds`` (default: every type) and write the comparison.

    Raises:
        ConfigError: an unknown controller type (before anything runs).
        RunFolderError: the output folder cannot be written.
    """
    kinds = list(kinds or CONTROLLER_TYPES)
    experiments = {kind: experiment_for(exp, kind) for kind in kinds}
    out_dir = Path(out_dir) if out_dir is not None else Path("runs") / f"compare_{exp.name}"
    rows, results, setups = [], {}, {}
    with prepare_output(out_dir, kind="compare") as folder:
        tmp = folder.new_dir()
        for kind, kexp in experiments.items():
            if say:
                say(f"{kind}: simulating {kexp.options.duration:g} s ...")
            try:
                setup = build(kexp)
                result, metrics = run(setup)
                write_run(tmp / kind, setup, result, metrics, plots=False)
                rows.append(_row(kind, setup, result, metrics, kind))
                results[kind], setups[kind] = result, setup
            except RunFolderError:
                raise
            except Exception as e:  # noqa: BLE001 - one controller's failure is its row, the others go on
                rows.append(CompareRow(controller=kind, status="failed", message=f"{type(e).__name__}: {e}"[:300]))
        write_file_atomic(tmp / "compare.json", json.dumps(_as_json(exp, rows), indent=2, allow_nan=False) + "\n")
        write_file_atomic(tmp / "compare.md", markdown(exp, rows))
        if plots and results:
            from .compare_figures import write_figures

            write_figures(tmp / "figures", results, exp.name)
            write_marker(tmp / "figures", (p.name for p in (tmp / "figures").iterdir()), kind="figures")
        folder.commit()
    return CompareOutcome(out_dir, rows, results)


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


HEADERS = ("controller", "status", "max \\|e\\| [rad]", "steady max \\|e\\| [rad]", "RMS e [rad]", "peak \\|u\\| [N.m]",
           "RMS u [N.m]", "peak \\|q_m − q\\| [rad]", "CPU / step [µs]")


def table_rows(rows: list[CompareRow]) -> list[tuple[str, ...]]:
    """The cells of the comparison table: each figure the largest over the joints."""
    out = []
    for r in rows:
        if r.status == "failed":
            out.append((r.controller, "FAILED") + ("—",) * 7)
            continue
        cost = "—" if r.step_cpu_us is None else f"{r.step_cpu_us:.3g}"
        out.append((r.controller, "DIVERGED" if r.status == "diverged" else "ok", _worst(r.max_abs_error),
                    _worst(r.steady_max_abs_error), _worst(r.rms_error), _worst(r.max_abs_torque),
                    _worst(r.rms_torque), _worst(r.max_abs_deflection), cost))
    return out


def markdown(exp: Experiment, rows: list[CompareRow]) -> str:
    """compare.md: what was run, the table, and each divergence or failure in words."""
    opts = exp.options
    lines = [f"# Controllers compared on {exp.name}", "",
             f"Same arm, reference, disturbance and initial state; {opts.duration:g} s, {opts.mode} "
             f"({opts.engine}). Each figure is the largest over the joints (per joint in compare.json); "
             "steady = the last second; CPU / step = one `Controller.step` in this process.", "",
             "| " + " | ".join(HEADERS) + " |", "|" + "---|" * len(HEADERS)]
    lines += ["| " + " | ".join(cells) + " |" for cells in table_rows(rows)]
    notes = [f"- {r.controller}: {r.status}: {r.message}" for r in rows if r.message]
    return "\n".join(lines + ([""] + notes if notes else [])) + "\n"


def describe(outcome: CompareOutcome) -> str:
    """One line per controller for the terminal."""
    return "\n".join(" ".join(f"{c:>12}" for c in cells) for cells in table_rows(outcome.rows)) + \
        f"\n-> {shown(outcome.out_dir)}"
