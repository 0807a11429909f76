"""The report's section on the other controllers: the two tables of ``fjdsc compare`` on the baseline experiment
and where its files are."""

from __future__ import annotations

from pathlib import Path

from fjdsc.compare.run import COST_HEADERS, HEADERS, cost_rows, table_rows
from fjdsc.paper.comparison import NN, Comparison, model_based
from fjdsc.report.document import Paragraph, Section, Table


def comparison_section(cmp: Comparison | None, here: Path) -> Section:
    """The section ``controllers``.

    Args:
        cmp: the comparison, or None when none was run.
        here: the report's folder (the comparison's folder is shown relative to it).
    """
    s = Section("controllers", "Other controllers on the same experiment")
    if cmp is None:
        return s.add(Paragraph("No comparison was run."))
    folder = (
        cmp.out_dir.relative_to(here) if cmp.out_dir is not None and cmp.out_dir.is_relative_to(here) else cmp.out_dir
    )
    s.add(Paragraph(
        f"`fjdsc compare` of the {cmp.experiment} experiment: the same arm, reference and initial state for every "
        f"controller, each with its documented default gains (the DSC with the paper's). The NN method is "
        f"{NN}; {', '.join(model_based())} are given the true model and show what knowing it buys. Run folders, "
        f"figures and compare.json in `{folder}`."))
    s.add(Table(HEADERS, tuple(table_rows(list(cmp.rows))), "Tracking and effort (worst link)."))
    s.add(
        Table(
            COST_HEADERS,
            tuple(cost_rows(list(cmp.rows))),
            "Cost, measured in the process that ran the controller: law graph operations, one law evaluation in "
            "CasADi's virtual machine, one Controller.law (numpy), one Controller.step, and the CPU time of a run's "
            "integration (a second run, the loop compiled; of a run that diverged, its only run).",
        )
    )
    notes = [f"{r.controller}: {r.status}: {r.message}" for r in cmp.rows if r.message]
    if notes:
        s.add(Paragraph("; ".join(notes)))
    return s
