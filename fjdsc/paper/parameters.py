"""The paper's θ1..θ4 beside fjdsc's true values and the estimates each run ended with.

θ1 are the base inertial parameters β (eq. 4), θ2 = diag K⁻¹, θ3 = diag K,
θ4 = diag J (section 3.1). The paper's values are kept as printed strings so
that "agrees" means "agrees to the digits the paper prints".
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from fjdsc.paper.runs import RunRecord
from fjdsc.report.document import Paragraph, Table

#: θ1..θ4 as printed in section 4.
PAPER_THETA: dict[int, tuple[str, ...]] = {
    1: ("2.84", "0", "0.766", "0.9331", "0", "0.2197"),
    2: ("0.01", "0.01"),
    3: ("100", "100"),
    4: ("0.0197", "0.0197"),
}
#: The initial estimates the paper prints for its 50 % and 80 % runs.
PAPER_INITIAL: dict[float, dict[int, tuple[str, ...]]] = {
    0.5: {1: ("1.42", "0", "0.38", "0.47", "0", "0.11"), 2: ("0.005",) * 2, 3: ("50",) * 2, 4: ("0.01",) * 2},
    0.8: {1: ("2.27", "0", "0.61", "0.75", "0", "0.18"), 2: ("0.008",) * 2, 3: ("80",) * 2, 4: ("0.016",) * 2},
}


def base_parameter_unit(expression: str) -> str:
    """The unit of a base parameter from its expression (``mx1 + 0.3*m2`` → ``kg·m``)."""
    head = expression.split()[0].split("*")[-1]
    if head.startswith("I"):
        return "kg·m²"
    if head.startswith(("mx", "my", "mz")):
        return "kg·m"
    return "kg"


def agrees_with_print(value: float, printed: str) -> bool:
    """True when ``value`` rounds to ``printed`` (an exact 0 must be 0 to 1e-12)."""
    paper = float(printed)
    if paper == 0.0:
        return abs(value) < 1e-12
    decimals = len(printed.split(".")[1]) if "." in printed else 0
    return abs(value - paper) <= 0.5 * 10.0 ** (-decimals) + 1e-12


def _rows(record: RunRecord) -> list[tuple[str, str, str, int, int]]:
    """(symbol, meaning, unit, block, index) per entry of the stacked θ."""
    base, n = record.setup.base, record.setup.rigid.n
    rows = [(f"θ1,{k + 1}", e, base_parameter_unit(e), 1, k) for k, e in enumerate(base.expressions())]
    for block, meaning, unit in ((2, "K{j}⁻¹", "rad/(N·m)"), (3, "K{j}", "N·m/rad"), (4, "J{j}", "kg·m²")):
        rows += [(f"θ{block},{j + 1}", meaning.format(j=j + 1), unit, block, j) for j in range(n)]
    return rows


def _breakdown(record: RunRecord, expression: str) -> str:
    """The standard parameters in an expression with their URDF values."""
    names = record.setup.rigid.standard_parameter_names()
    values = record.setup.rigid.standard_parameters()
    used = [tok for tok in expression.replace("*", " ").split() if tok in names]
    return ", ".join(f"{tok} = {values[names.index(tok)]:.6g}" for tok in used)


def parameter_table(records: Sequence[RunRecord]) -> tuple[Table, list[Paragraph]]:
    """θ1..θ4: the paper's value, fjdsc's true value, and each run's final θ̂.

    Args:
        records: the finished runs (the first gives the arm; all must share it).

    Returns:
        The table and notes on its disagreements.
    """
    ref = records[0]
    nominal = ref.setup.nominal.stacked()
    headers = ("θ", "meaning", "unit", "paper", "fjdsc true", "agrees?") + tuple(f"θ̂(T) {r.name}" for r in records)
    rows, classes, notes = [], [], []
    for i, (symbol, meaning, unit, block, k) in enumerate(_rows(ref)):
        printed = PAPER_THETA.get(block, ())
        paper = printed[k] if k < len(printed) and len(printed) == _block_size(ref, block) else None
        if paper is None:
            agree, cls = "— (no paper value)", ""
        elif agrees_with_print(nominal[i], paper):
            agree, cls = "yes", "ok"
        else:
            rel = (nominal[i] - float(paper)) / float(paper)
            agree, cls = f"no ({100 * rel:+.2g} %)", "bad"
            if block == 1:
                notes.append(
                    Paragraph(
                        f"The paper prints {symbol} = {paper}, but its own link data give {meaning} = {nominal[i]:.6g} "
                        f"{unit} ({_breakdown(ref, meaning)}). fjdsc's β comes from the URDF, which holds the paper's "
                        f"link data, so fjdsc uses {nominal[i]:.6g}."
                    )
                )
        finals = tuple(f"{r.result.theta_hat[-1][i]:.4g}" for r in records)
        rows.append((symbol, meaning, unit, paper or "—", f"{nominal[i]:.6g}", agree) + finals)
        classes.append(("", "", "", "", "", cls) + ("",) * len(records))
    caption = (
        "Parameters: the paper's θ1..θ4 (section 4), fjdsc's true values (β from the URDF, K, J from the config) "
        "and the estimate θ̂ at the end of each run (T = end time)."
    )
    return Table(headers, tuple(rows), caption, tuple(classes)), notes


def _block_size(record: RunRecord, block: int) -> int:
    sl = record.result.estimate_slices[f"theta_hat{block}"]
    return sl.stop - sl.start


def initial_table(records: Sequence[RunRecord]) -> tuple[Table, Paragraph] | None:
    """θ̂(0) of the paper's 50 % and 80 % runs beside fjdsc's, for runs that start at such fractions.

    Returns:
        The table and a note, or None when no run starts at 50 % or 80 % of nominal.
    """
    chosen = [
        (r, PAPER_INITIAL[f])
        for r in records
        if (f := r.theta_hat0.fraction) is not None and f in PAPER_INITIAL
    ]
    if not chosen:
        return None
    ref = chosen[0][0]
    headers = ("θ",) + tuple(h for r, _ in chosen for h in (f"paper θ̂(0) {r.name}", f"fjdsc θ̂(0) {r.name}"))
    rows = []
    for i, (symbol, _, _, block, k) in enumerate(_rows(ref)):
        cells = [symbol]
        for r, paper in chosen:
            printed = paper.get(block, ())
            cells.append(printed[k] if k < len(printed) and len(printed) == _block_size(ref, block) else "—")
            cells.append(f"{r.dsc.theta_hat0.stacked()[i]:.4g}")
        rows.append(tuple(cells))
    note = Paragraph(
        "The paper's 50 % and 80 % initial vectors are fractions of its printed θ1 (1.42 = 0.5 × 2.84, "
        "2.27 = 0.8 × 2.84, rounded); fjdsc's initial_50 and initial_80 use the same fractions of its own β "
        f"(0.5 × {ref.setup.nominal.theta1[0]:.4g} = {0.5 * ref.setup.nominal.theta1[0]:.4g}, "
        f"0.8 × {ref.setup.nominal.theta1[0]:.4g} = {0.8 * ref.setup.nominal.theta1[0]:.4g}) and of the true "
        "K⁻¹, K, J, unrounded."
    )
    caption = "Initial estimates θ̂(0): as printed in the paper and as fjdsc starts them."
    return Table(headers, tuple(rows), caption), note


def estimate_progress(records: Sequence[RunRecord]) -> Table:
    """How far each run's estimates moved, whether they still drift, and which turned negative.

    Per block, ‖θ − θ̂‖ / ‖θ‖ at t = 0 and at the end; the fastest drift over the last second,
    |θ̂(T) − θ̂(T − 1 s)| / |θ| per second (entries with θ ≠ 0); and the entries whose true value is
    positive that some time had θ̂ < 0.
    """
    headers = (
        ("run",)
        + tuple(f"θ{b}: start → end" for b in (1, 2, 3, 4))
        + ("fastest drift over the last 1 s", "positive θ estimated < 0")
    )
    rows = []
    for r in records:
        nominal = r.setup.nominal.stacked()
        names = [sym for sym, *_ in _rows(r)]
        cells = [r.name]
        for sl in _block_slices(r):
            scale = np.linalg.norm(nominal[sl]) or 1.0
            start = np.linalg.norm(nominal[sl] - r.result.theta_hat[0][sl]) / scale
            end = np.linalg.norm(nominal[sl] - r.result.theta_hat[-1][sl]) / scale
            cells.append(f"{100 * start:.3g} % → {100 * end:.3g} %")
        t, th = r.result.t, r.result.theta_hat
        if t[-1] - t[0] >= 1.0:
            k = int(np.searchsorted(t, t[-1] - 1.0))
            with np.errstate(divide="ignore", invalid="ignore"):
                rate = np.where(nominal != 0, np.abs(th[-1] - th[k]) / np.abs(nominal) / (t[-1] - t[k]), 0.0)
            i = int(np.argmax(rate))
            cells.append(f"{names[i]}: {100 * rate[i]:.3g} % of |θ| per s")
        else:
            cells.append("— (run shorter than 1 s)")
        negative = [names[i] for i in range(len(nominal)) if nominal[i] > 0 and np.min(th[:, i]) < 0]
        cells.append(", ".join(negative) if negative else "none")
        rows.append(tuple(cells))
    caption = (
        "Estimates: relative error ‖θ_i − θ̂_i‖ / ‖θ_i‖ of each block at the start and the end of each run, "
        "the fastest drift of a single estimate over the last second, and the entries whose true value is "
        "positive that were estimated below 0 at some time."
    )
    return Table(headers, tuple(rows), caption)


def _block_slices(record: RunRecord) -> list[slice]:
    """Where θ̂1..θ̂4 lie in the stacked estimates, from the DSC's named blocks."""
    slices = record.result.estimate_slices
    return [slices[f"theta_hat{b}"] for b in range(1, 5)]
