"""The paper's comparative claims, judged on ``fjdsc compare`` of its baseline experiment.

The paper compares its DSC with the NN adaptive backstepping of its ref. [14] without showing it.
fjdsc runs every controller it has on the baseline experiment (same arm, reference, initial state;
``fjdsc.compare.run``) and judges the comparisons on those rows. The NN method is fjdsc's
``rbf_nn_backstepping`` at its documented defaults: written from the method of [14] and of Yoo,
Park and Choi (IEEE TNN 2008), not [14]'s own design (in Chinese, not reproduced), so a verdict
speaks for that design.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fjdsc.compare.run import CompareRow
from fjdsc.paper.criteria import STEADY_MIN_DURATION_S, Evidence, NotCheckable, Outcome, Verdict, pct

#: The paper's method and the NN method it is compared with.
DSC = "adaptive_dsc"
NN = "rbf_nn_backstepping"
#: The controllers given the true model (D, C, G, K, J): shown for scale, not competitors under uncertainty.
MODEL_BASED = ("dsc_known", "computed_torque_rigid", "pd_gravity", "singular_perturbation")
#: "More than 20 % of input amplitude" [fraction of A_j].
NN_ERROR_LEVEL = 0.20
#: "At least twice": the NN's time over the DSC's.
NN_TIME_FACTOR = 2.0


@dataclass(frozen=True)
class Comparison:
    """``fjdsc compare`` of one paper experiment.

    Attributes:
        experiment: the experiment compared (``baseline``).
        rows: one per controller, in the order run.
        amplitude: reference amplitude per joint [rad].
        duration: simulated time of each run [s].
        out_dir: the comparison's folder.
    """

    experiment: str
    rows: tuple[CompareRow, ...]
    amplitude: np.ndarray
    duration: float
    out_dir: Path | None = None

    def row(self, kind: str) -> CompareRow:
        """The row of controller ``kind``, NotCheckable when it did not run to a result."""
        for r in self.rows:
            if r.controller == kind:
                if r.status == "failed":
                    raise NotCheckable(f"{kind} failed on {self.experiment}: {r.message}")
                return r
        raise NotCheckable(f"no {kind} run in the comparison of {self.experiment}")

    def max_ratio(self, kind: str) -> float:
        """max_j max |e_j| / A_j of controller ``kind`` over its run."""
        return float(np.max(np.asarray(self.row(kind).max_abs_error) / self.amplitude))


def _comparison(ev: Evidence) -> Comparison:
    """The comparison, NotCheckable when none ran or its runs are too short to show a steady error."""
    if ev.comparison is None:
        raise NotCheckable("no comparison of controllers was run")
    if ev.comparison.duration < STEADY_MIN_DURATION_S - 1e-9:
        raise NotCheckable(f"the comparison's runs last {ev.comparison.duration:g} s; a comparison needs the "
                           f"beginning phase and a last second after it, T ≥ {STEADY_MIN_DURATION_S:g} s")
    return ev.comparison


def _verdict(ok: bool) -> Verdict:
    return Verdict.HOLDS if ok else Verdict.DOES_NOT_HOLD


def _diverged(row: CompareRow) -> str:
    return " (diverged: figures over the part that ran)" if row.status == "diverged" else ""


def nn_error(ev: Evidence) -> Outcome:
    """The NN method's max |e_j| / A_j exceeds 20 % on some link (the paper on its ref. [14])."""
    cmp = _comparison(ev)
    nn = cmp.row(NN)
    ratio = cmp.max_ratio(NN)
    return Outcome(_verdict(ratio > NN_ERROR_LEVEL or nn.status == "diverged"),
                   f"{NN}: max |e|/A {pct(ratio)}{_diverged(nn)}; {DSC}: {pct(cmp.max_ratio(DSC))} "
                   f"({cmp.experiment})")


def _cost_ratio(cmp: Comparison, field: str) -> float:
    nn, dsc = getattr(cmp.row(NN), field), getattr(cmp.row(DSC), field)
    if nn is None or dsc is None or not dsc > 0:
        raise NotCheckable(f"{field} was not measured for both {NN} and {DSC}")
    return float(nn / dsc)


def nn_time(ev: Evidence) -> Outcome:
    """The NN method's run takes at least twice the DSC's CPU time, same engine, each timed where it ran."""
    cmp = _comparison(ev)
    run = _cost_ratio(cmp, "run_cpu_s")
    law = _cost_ratio(cmp, "graph_eval_us")
    return Outcome(_verdict(run >= NN_TIME_FACTOR),
                   f"CPU time of the 5 s run, {NN} / {DSC}: {run:.3g}× ({cmp.row(NN).run_cpu_s:.3g} s / "
                   f"{cmp.row(DSC).run_cpu_s:.3g} s); per law evaluation (graph, CasADi VM): {law:.3g}×")


def simpler_faster(ev: Evidence) -> Outcome:
    """The DSC's law has fewer operations, evaluates faster and its run costs less CPU than the NN method's."""
    cmp = _comparison(ev)
    dsc, nn = cmp.row(DSC), cmp.row(NN)
    if None in (dsc.graph_ops, nn.graph_ops):
        raise NotCheckable("the laws' graphs were not measured")
    ops, law, run = nn.graph_ops / dsc.graph_ops, _cost_ratio(cmp, "graph_eval_us"), _cost_ratio(cmp, "run_cpu_s")
    return Outcome(_verdict(ops > 1 and law > 1 and run > 1),
                   f"{NN} / {DSC}: law graph operations {nn.graph_ops} / {dsc.graph_ops} = {ops:.3g}×, "
                   f"internal state {nn.state_size} / {dsc.state_size}, law evaluation {law:.3g}×, run CPU {run:.3g}×")


def less_error(ev: Evidence) -> Outcome:
    """The DSC's max, steady and RMS errors are below the NN method's on every link."""
    cmp = _comparison(ev)
    dsc, nn = cmp.row(DSC), cmp.row(NN)
    figures = ("max_abs_error", "steady_max_abs_error", "rms_error")
    ok = nn.status == "diverged" or all(np.all(np.asarray(getattr(dsc, f)) < np.asarray(getattr(nn, f)))
                                        for f in figures)
    ok = ok and dsc.status == "ok"
    shown = "; ".join(f"{f.replace('_abs_error', ' |e|').replace('_error', ' e')}: {max(getattr(dsc, f)):.3g} vs "
                      f"{max(getattr(nn, f)):.3g} rad" for f in figures)
    scale = ", ".join(f"{r.controller} {max(r.steady_max_abs_error):.3g}" for r in cmp.rows
                      if r.controller in MODEL_BASED and r.status == "ok")
    return Outcome(_verdict(ok), f"{DSC} vs {NN}{_diverged(nn)} (worst link) {shown}. For scale, steady max |e| of "
                                 f"the controllers given the true model: {scale or 'none finished'}")


def faster(ev: Evidence) -> Outcome:
    """The DSC's law evaluates faster and its run costs less CPU time than the NN method's."""
    cmp = _comparison(ev)
    law, run = _cost_ratio(cmp, "graph_eval_us"), _cost_ratio(cmp, "run_cpu_s")
    return Outcome(_verdict(law > 1 and run > 1),
                   f"{NN} / {DSC}: law evaluation {law:.3g}× ({cmp.row(NN).graph_eval_us:.3g} / "
                   f"{cmp.row(DSC).graph_eval_us:.3g} µs), run CPU {run:.3g}×")


def compare_baseline(record, out_dir: Path, duration: float | None = None, shown_dir: Path | None = None,
                     executor=None) -> Comparison:
    """Every controller on the experiment of ``record`` (the baseline), written to ``out_dir`` by ``fjdsc compare``.

    Args:
        record: the paper run whose config is compared (``RunRecord``).
        out_dir: the comparison's folder (created).
        duration: the shortened duration [s], or None for the config's.
        shown_dir: where the folder will be once the report's folder is swapped in (default ``out_dir``).
        executor: runs each controller (``compare``'s ``executor``), or None for one after the other here.
    """
    from fjdsc.compare.run import compare
    from fjdsc.config import load_experiment

    overrides = {"simulation": {"duration": duration}} if duration is not None else None
    exp = load_experiment(record.config_path, overrides)
    outcome = compare(exp, None, out_dir, executor=executor)
    return Comparison(record.name, tuple(outcome.rows), record.amplitude, exp.options.duration, shown_dir or out_dir)


def comparison_section(cmp: Comparison | None, here: Path):
    """The report's section on the other controllers: the two tables of ``fjdsc compare`` and where its files are."""
    from fjdsc.compare.run import COST_HEADERS, HEADERS, cost_rows, table_rows
    from fjdsc.report.document import Paragraph, Section, Table

    s = Section("controllers", "Other controllers on the same experiment")
    if cmp is None:
        return s.add(Paragraph("No comparison was run."))
    folder = cmp.out_dir.relative_to(here) if cmp.out_dir is not None and cmp.out_dir.is_relative_to(here) else cmp.out_dir
    s.add(Paragraph(
        f"`fjdsc compare` of the {cmp.experiment} experiment: the same arm, reference and initial state for every "
        f"controller, each with its documented default gains (the DSC with the paper's). The NN method is "
        f"{NN}; {', '.join(MODEL_BASED)} are given the true model and show what knowing it buys. Run folders, "
        f"figures and compare.json in `{folder}`."))
    s.add(Table(HEADERS, tuple(table_rows(list(cmp.rows))), "Tracking and effort (worst link)."))
    s.add(Table(COST_HEADERS, tuple(cost_rows(list(cmp.rows))),
                "Cost, measured in the process that ran the controller: law graph operations, one law evaluation in "
                "CasADi's virtual machine, one Controller.law (numpy), one Controller.step, and the CPU time of a run's "
                "integration (a second run, the loop compiled; of a run that diverged, its only run)."))
    notes = [f"{r.controller}: {r.status}: {r.message}" for r in cmp.rows if r.message]
    if notes:
        s.add(Paragraph("; ".join(notes)))
    return s
