"""The report's section on how to make it again: command, versions, digests and the tolerance check."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from fjdsc.paper.convergence import ConvergenceCheck
from fjdsc.paper.runs import RunRecord
from fjdsc.paper.text import per_link
from fjdsc.report.document import Paragraph, Section, Table
from fjdsc.report.provenance import (
    SourceState,
    metrics_digest,
    sha256_file,
    shown_command,
    shown_path,
)


def reproducibility_section(records: Sequence[RunRecord], command: str, versions: dict[str, str],
                            source: SourceState, convergence: ConvergenceCheck | None, here: Path) -> Section:
    """The section ``reproducibility``: command, versions, source, digests of inputs and results, tolerance check.

    Args:
        records: the finished runs.
        command: the command line that made the report.
        versions: package versions.
        source: the git state of fjdsc.
        convergence: the tolerance check, or None.
        here: the report's folder (paths are shown relative to it).
    """
    s = Section("reproducibility", "Reproducibility")
    s.add(Paragraph(f"Command: `{shown_command(command, here)}`"))
    s.add(Table(("package", "version"), tuple(versions.items()), "Versions."))
    s.add(Paragraph(f"fjdsc source: {source.describe()}."))
    rows = [
        (r.name, f"`{shown_path(r.config_path, here)}`", sha256_file(r.config_path), metrics_digest(r.metrics))
        for r in records
    ]
    urdfs = sorted({r.setup.rigid.spec.urdf_path() for r in records})
    s.add(
        Table(
            ("run", "config", "SHA-256 of the config file", "SHA-256 of metrics.json without wall times"),
            tuple(rows),
            "Inputs and results. Paths are relative to this report's folder, or to the folder holding the fjdsc "
            "package (`fjdsc/...`), or name their root (`<fjdsc checkout>`, `<site-packages>`, `~`).",
        )
    )
    s.add(Paragraph("Robot: " + "; ".join(f"`{shown_path(u, here)}` (SHA-256 {sha256_file(u)})" for u in urdfs) + "."))
    s.add(
        Paragraph(
            "Two runs of the same configs with the same versions on the same machine give identical metrics apart "
            "from wall times (checked by `tests/paper/test_reproduce.py`): a second `fjdsc reproduce` must give "
            "the same metrics digests. On another machine or BLAS, differences in the last digits are possible."
        )
    )
    cv = convergence
    if cv is not None:
        s.add(
            Paragraph(
                f"Tolerance check: the first {cv.duration:g} s of the baseline run again with rtol and atol "
                f"{cv.factor:g}× smaller: max |e| {per_link(cv.max_abs_error, '{:.6g}', 'rad')} → "
                f"{per_link(cv.max_abs_error_tight, '{:.6g}', 'rad')} (largest relative change "
                f"{cv.relative_change:.2g}); grid peak |u| {per_link(cv.peak_abs_torque, '{:.4g}', 'N·m')} → "
                f"{per_link(cv.peak_abs_torque_tight, '{:.4g}', 'N·m')}."
            )
        )
    return s
