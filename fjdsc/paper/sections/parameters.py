"""The report's section on the parameters: the paper's θ1..θ4, fjdsc's true values, the final and initial
estimates, and the reading of the paper's equations fjdsc follows."""

from __future__ import annotations

from collections.abc import Sequence

from fjdsc.paper.parameters import initial_table, parameter_table
from fjdsc.paper.runs import RunRecord
from fjdsc.report.document import Paragraph, Section


def parameters_section(records: Sequence[RunRecord]) -> Section:
    """The section ``parameters``: the θ table with its notes, the corrections, the initial estimates.

    Args:
        records: the finished runs.
    """
    s = Section("parameters", "Parameters: the paper's θ1..θ4, fjdsc's true values and the final estimates")
    table, notes = parameter_table(records)
    s.add(table, *notes, corrections_paragraph())
    init = initial_table(records)
    if init is not None:
        s.add(*init)
    return s


def corrections_paragraph() -> Paragraph:
    """The reading of the paper's equations against each other that fjdsc follows."""
    return Paragraph(
        "Reading the equations against each other: the definition under eq. (17), (·̃) = (·) − (·̂), is a sign "
        "slip. Eq. (17) itself (from eq. 15, K(K̂⁻¹ − K⁻¹)u_r = K diag(u_r)θ̃2), eq. (29) ((K̂ − K)(x1 − q) = "
        "diag(x1 − q)θ̃3), eqs. (39) and (42), and the inequality (44) (2θ̃ᵀθ̂ ≥ θ̃ᵀθ̃ − θᵀθ, true for every θ̂ "
        "only when θ̃ = θ̂ − θ) all use θ̃ = θ̂ − θ. With it θ̃̇ = θ̂̇, and the laws of eq. (38) as printed cancel "
        "the cross terms of V̇: eq. (38) is right and fjdsc implements it unchanged. The paper prints explicit "
        "initial vectors for its 50 % and 80 % runs (fractions of its printed θ1, whose first entry 2.84 its "
        "own link data give as 2.754, rounded to two digits): `initial_50_literal` and `initial_80_literal` run "
        "them as printed, beside `initial_50` and `initial_80` (the same fractions of fjdsc's computed β and of "
        "the true K⁻¹, K, J)."
    )
