"""The measurements behind the paper's comparative claims, judged on the rows of ``comparison.Comparison``.

Each function reads the comparison in an ``Evidence``; a comparison that is missing, too short or lacks a
controller's row raises ``NotCheckable``.
"""

from __future__ import annotations

import numpy as np

from fjdsc.compare.run import CompareRow
from fjdsc.paper.comparison import DSC, NN, Comparison, model_based
from fjdsc.paper.criteria import NN_ERROR_LEVEL, NN_TIME_FACTOR, STEADY_MIN_DURATION_S
from fjdsc.paper.evidence import Evidence, NotCheckable, Outcome, Verdict
from fjdsc.paper.text import pct


def _comparison(ev: Evidence) -> Comparison:
    """The comparison, NotCheckable when none ran or its runs are too short to show a steady error."""
    if ev.comparison is None:
        raise NotCheckable("no comparison of controllers was run")
    if ev.comparison.duration < STEADY_MIN_DURATION_S - 1e-9:
        raise NotCheckable(f"the comparison's runs last {ev.comparison.duration:g} s; a comparison needs the "
                           f"beginning phase and a last second after it, T ≥ {STEADY_MIN_DURATION_S:g} s")
    return ev.comparison


def row(cmp: Comparison, kind: str) -> CompareRow:
    """The row of controller ``kind``, NotCheckable when it did not run to a result."""
    r = cmp.find(kind)
    if r is None:
        raise NotCheckable(f"no {kind} run in the comparison of {cmp.experiment}")
    if r.status == "failed":
        raise NotCheckable(f"{kind} failed on {cmp.experiment}: {r.message}")
    return r


def max_ratio(cmp: Comparison, kind: str) -> float:
    """max_j max |e_j| / A_j of controller ``kind`` over its run."""
    return float(np.max(np.asarray(row(cmp, kind).max_abs_error) / cmp.amplitude))


def _verdict(ok: bool) -> Verdict:
    return Verdict.HOLDS if ok else Verdict.DOES_NOT_HOLD


def _diverged(r: CompareRow) -> str:
    return " (diverged: figures over the part that ran)" if r.status == "diverged" else ""


def nn_error(ev: Evidence) -> Outcome:
    """The NN method's max |e_j| / A_j exceeds 20 % on some link (the paper on its ref. [14])."""
    cmp = _comparison(ev)
    nn = row(cmp, NN)
    ratio = max_ratio(cmp, NN)
    return Outcome(_verdict(ratio > NN_ERROR_LEVEL or nn.status == "diverged"),
                   f"{NN}: max |e|/A {pct(ratio)}{_diverged(nn)}; {DSC}: {pct(max_ratio(cmp, DSC))} "
                   f"({cmp.experiment})")


def _cost_ratio(cmp: Comparison, field: str) -> float:
    nn, dsc = getattr(row(cmp, NN), field), getattr(row(cmp, DSC), field)
    if nn is None or dsc is None or not dsc > 0:
        raise NotCheckable(f"{field} was not measured for both {NN} and {DSC}")
    return float(nn / dsc)


def nn_time(ev: Evidence) -> Outcome:
    """The NN method's run takes at least twice the DSC's CPU time, same engine, each timed where it ran."""
    cmp = _comparison(ev)
    run = _cost_ratio(cmp, "run_cpu_s")
    law = _cost_ratio(cmp, "graph_eval_us")
    return Outcome(_verdict(run >= NN_TIME_FACTOR),
                   f"CPU time of the 5 s run, {NN} / {DSC}: {run:.3g}× ({row(cmp, NN).run_cpu_s:.3g} s / "
                   f"{row(cmp, DSC).run_cpu_s:.3g} s); per law evaluation (graph, CasADi VM): {law:.3g}×")


def simpler_faster(ev: Evidence) -> Outcome:
    """The DSC's law has fewer operations, evaluates faster and its run costs less CPU than the NN method's."""
    cmp = _comparison(ev)
    dsc, nn = row(cmp, DSC), row(cmp, NN)
    if dsc.graph_ops is None or nn.graph_ops is None:
        raise NotCheckable("the laws' graphs were not measured")
    ops, law, run = nn.graph_ops / dsc.graph_ops, _cost_ratio(cmp, "graph_eval_us"), _cost_ratio(cmp, "run_cpu_s")
    return Outcome(_verdict(ops > 1 and law > 1 and run > 1),
                   f"{NN} / {DSC}: law graph operations {nn.graph_ops} / {dsc.graph_ops} = {ops:.3g}×, "
                   f"internal state {nn.state_size} / {dsc.state_size}, law evaluation {law:.3g}×, run CPU {run:.3g}×")


def less_error(ev: Evidence) -> Outcome:
    """The DSC's max, steady and RMS errors are below the NN method's on every link."""
    cmp = _comparison(ev)
    dsc, nn = row(cmp, DSC), row(cmp, NN)
    figures = ("max_abs_error", "steady_max_abs_error", "rms_error")
    ok = nn.status == "diverged" or all(np.all(np.asarray(getattr(dsc, f)) < np.asarray(getattr(nn, f)))
                                        for f in figures)
    ok = ok and dsc.status == "ok"
    shown = "; ".join(f"{f.replace('_abs_error', ' |e|').replace('_error', ' e')}: {max(getattr(dsc, f)):.3g} vs "
                      f"{max(getattr(nn, f)):.3g} rad" for f in figures)
    scale = ", ".join(f"{r.controller} {max(r.steady_max_abs_error):.3g}" for r in cmp.rows
                      if r.controller in model_based() and r.status == "ok")
    return Outcome(_verdict(ok), f"{DSC} vs {NN}{_diverged(nn)} (worst link) {shown}. For scale, steady max |e| of "
                                 f"the controllers given the true model: {scale or 'none finished'}")


def faster(ev: Evidence) -> Outcome:
    """The DSC's law evaluates faster and its run costs less CPU time than the NN method's."""
    cmp = _comparison(ev)
    law, run = _cost_ratio(cmp, "graph_eval_us"), _cost_ratio(cmp, "run_cpu_s")
    return Outcome(_verdict(law > 1 and run > 1),
                   f"{NN} / {DSC}: law evaluation {law:.3g}× ({row(cmp, NN).graph_eval_us:.3g} / "
                   f"{row(cmp, DSC).graph_eval_us:.3g} µs), run CPU {run:.3g}×")
