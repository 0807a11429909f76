"""The report's sections, built from the finished runs, the claims' verdicts and the provenance."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fjdsc.paper import criteria as c
from fjdsc.paper import figures
from fjdsc.paper.claims import ClaimResult
from fjdsc.paper.sections.comparison import Comparison, comparison_section
from fjdsc.paper.criteria import ConvergenceCheck, Verdict, per_link
from fjdsc.report.document import BulletList, Document, Paragraph, Section, Table
from fjdsc.paper.parameters import initial_table, parameter_table
from fjdsc.report.provenance import SourceState, metrics_digest, sha256_file, shown_command, shown_path
from fjdsc.paper.records import RunRecord, peak_time, rms
from fjdsc.report.render import css_class
from fjdsc.paper.sections.bursts import bursts_section, corrections_paragraph
from fjdsc.paper.sections.signals import signals_section

#: Section keys, in order (tests check that each is present).
SECTION_KEYS = ("summary", "runs", "figures", "signals", "controllers", "claims", "bursts", "parameters",
                "reproducibility")
#: Figure keys the paper's figures get.
PAPER_FIGURES = ("fig2", "fig3", "fig4", "fig5")
#: The paper's title, as its text gives it.
PAPER_TITLE = "Adaptive dynamic surface control of a flexible-joint robot with parametric uncertainties"
#: (given names, family name) of the five people the paper's "Contributors" section names, in its order.
#: The paper's text gives no journal, year, volume, pages or DOI; CITATION.cff holds the same data.
PAPER_AUTHORS = (("Chenggang", "Li"), ("Wen", "Cui"), ("Dengdeng", "Yan"), ("Yan", "Wang"), ("Chunming", "Wang"))


def paper_citation() -> str:
    """The paper as a reference line: "Li, C., Cui, W., ... and Wang, C. “Title”"."""
    names = [f"{family}, {given[0]}." for given, family in PAPER_AUTHORS]
    return f"{', '.join(names[:-1])} and {names[-1]} “{PAPER_TITLE}”"


@dataclass
class ReportInputs:
    """Everything the report is made from.

    Attributes:
        records: the finished runs, in the paper's order.
        claims: the claims' verdicts.
        comparison: every controller on the baseline experiment, or None.
        command: the command line that made the report.
        versions: package versions.
        source: the git state of fjdsc.
        convergence: the tolerance check, or None.
        duration_override: the ``--duration`` given [s], or None.
        wall_time_s: wall time of the runs and checks [s].
        bursts: the long runs of the burst analysis (``bursts.BurstEvidence``), or None.
    """

    records: Sequence[RunRecord]
    claims: Sequence[ClaimResult]
    comparison: Comparison | None
    command: str
    versions: dict[str, str]
    source: SourceState
    convergence: ConvergenceCheck | None
    duration_override: float | None
    wall_time_s: float
    bursts: object | None = None


#: The sections that draw figures, made from the runs alone (``figure_section``).
FIGURE_SECTIONS = ("figures", "signals", "bursts")


def build_document(inp: ReportInputs, drawn: dict[str, Section] | None = None) -> Document:
    """The whole report as a ``Document``; ``drawn`` gives sections of ``FIGURE_SECTIONS`` already made (by key)."""
    drawn = drawn or {}

    def figure(key: str) -> Section:
        return drawn[key] if key in drawn else figure_section(key, inp.records, inp.bursts)

    doc = Document(f"fjdsc reproduction of “{PAPER_TITLE}”, section 4")
    doc.sections = [
        _summary(inp),
        _runs(inp),
        figure("figures"),
        figure("signals"),
        comparison_section(inp.comparison, _report_dir(inp)),
        _claims(inp),
        figure("bursts"),
        _parameters(inp),
        _reproducibility(inp),
    ]
    return doc


def figure_section(key: str, records: Sequence[RunRecord], bursts=None) -> Section:
    """One section of ``FIGURE_SECTIONS`` (the paper's figures, the signals, the bursts), from the runs alone: it
    can be drawn in a worker process while the other runs go on."""
    if key == "figures":
        return _paper_figures(records)
    if key == "signals":
        return signals_section(records)
    if key == "bursts":
        return bursts_section(bursts)
    raise ValueError(f"no figure section {key!r}; expected one of {', '.join(FIGURE_SECTIONS)}")


def _report_dir(inp: ReportInputs) -> Path:
    """The folder the report is written to: the one holding the run folders (else the working folder)."""
    return next((r.run_dir.parent for r in inp.records if r.run_dir is not None), Path.cwd())


def _by_name(inp: ReportInputs) -> dict[str, RunRecord]:
    return {r.name: r for r in inp.records}


def _summary(inp: ReportInputs) -> Section:
    s = Section("summary", "Summary")
    s.add(
        Paragraph(
            f"Paper: {paper_citation()} (authors as its Contributors section names them; the text fjdsc holds "
            "gives no journal, year or DOI). The same reference is in fjdsc's `CITATION.cff`."
        )
    )
    counts = {v: sum(1 for cl in inp.claims if cl.verdict is v) for v in Verdict}
    s.add(
        Paragraph(
            f"fjdsc ran the {len(inp.records)} experiments of `configs/paper/` "
            f"({', '.join(r.name for r in inp.records)}) "
            f"with the paper's two-link flexible-joint arm and gains, in continuous time with a stiff integrator, in "
            f"{inp.wall_time_s:.1f} s of wall time. Of {len(inp.claims)} claims of section 4 and the conclusions, "
            f"**{counts[Verdict.HOLDS]} hold**, **{counts[Verdict.BETTER]} measure better than the paper's** "
            f"(a smaller error than it reports), **{counts[Verdict.DOES_NOT_HOLD]} do not hold** and "
            f"**{counts[Verdict.CANNOT_BE_CHECKED]} cannot be checked** by the criteria written out in the claims "
            "table. "
            "Every number below is measured; nothing was tuned to agree with the paper."
        )
    )
    if inp.duration_override is not None:
        s.add(
            Paragraph(
                f"**Shortened runs**: `--duration {inp.duration_override:g}` was given, so every run stops at "
                f"{inp.duration_override:g} s. Claims that need longer runs are 'cannot be checked', and the "
                "numbers describe the shortened runs only."
            )
        )
    items = []
    for r in inp.records:
        m = r.metrics
        t_peak = peak_time(r.result, r.result.error)
        status = "DIVERGED: " + r.result.message if r.result.diverged else f"{r.duration:g} s simulated"
        items.append(
            f"`{r.name}` ({r.label}; {status}): max |e| {per_link(m.max_abs_error, unit='rad')} "
            f"(at t = {', '.join(f'{x:.3f}' for x in t_peak)} s); last-second max |e| "
            f"{per_link(m.steady_max_abs_error, unit='rad')}; peak |u| {per_link(m.max_abs_torque, unit='N·m')}."
        )
    s.add(BulletList(tuple(items)))
    return s


def _runs(inp: ReportInputs) -> Section:
    s = Section("runs", "Runs")
    rows = []
    for r in inp.records:
        m = r.metrics
        rows.append(
            (
                r.name,
                r.label,
                f"{r.duration:g}",
                "yes" if r.result.diverged else "no",
                _pair(m.max_abs_error),
                _pair_pct(m.max_abs_error_ratio),
                _pair(c.beginning_max(r) * r.amplitude),
                _pair(m.steady_max_abs_error),
                _pair(rms(r.result.error)),
            )
        )
    s.add(
        Table(
            (
                "run",
                "changes from baseline",
                "T [s]",
                "diverged",
                "max |e| [rad]",
                "max |e| / A",
                "max |e|, 0–1 s [rad]",
                "max |e|, last 1 s [rad]",
                "RMS e [rad]",
            ),
            tuple(rows),
            "Tracking, per link (link 1 / link 2). A = reference amplitude (1 rad).",
        )
    )
    rows = []
    for r in inp.records:
        m, st = r.metrics, r.metrics.solver
        rows.append(
            (
                r.name,
                _pair(m.max_abs_torque, "{:.3g}"),
                _pair(peak_time(r.result, r.result.u), "{:.3f}"),
                _pair(m.steady_max_abs_torque, "{:.3g}"),
                _pair(np.max(np.abs(r.result.spring_torque), axis=0), "{:.3g}"),
                _pair(m.max_abs_deflection, "{:.3g}"),
                f"{m.wall_time_s:.2f}",
                "—" if r.cpu_time_s is None else f"{r.cpu_time_s:.2f}",
                f"{m.wall_time_s / max(r.duration, 1e-12):.2f}",
                f"{st.method}: {st.steps} steps, {st.nfev} RHS evaluations, {st.nlu} LU",
            )
        )
    s.add(
        Table(
            (
                "run",
                "peak |u| [N·m]",
                "t of grid peak |u| [s]",
                "max |u|, last 1 s [N·m]",
                "max |K(q_m − q)| [N·m]",
                "max |q_m − q| [rad]",
                "integrator wall [s]",
                "CPU, run + V(t) [s]",
                "wall / simulated",
                "integrator",
            ),
            tuple(rows),
            "Effort and cost, per joint (1 / 2). Peak |u| is over the output grid and every "
            "integrator step; wall time depends on the machine and its load.",
        )
    )
    s.add(
        Paragraph(
            "Each run's folder (`metrics.json`, `timeseries.csv`, `config.yaml`, plots) is beside this report: "
            + ", ".join(f"`{r.run_dir.name}/`" for r in inp.records if r.run_dir is not None)
            + "."
        )
    )
    return s


def _pair(values, fmt: str = "{:.4g}") -> str:
    return " / ".join(fmt.format(v) for v in np.asarray(values))


def _pair_pct(values) -> str:
    return " / ".join(f"{100 * v:.3g} %" for v in np.asarray(values))


def _paper_figures(records: Sequence[RunRecord]) -> Section:
    s = Section("figures", "The paper's figures, remade")
    runs = {r.name: r for r in records}
    missing = []
    if c.BASELINE in runs:
        s.add(figures.figure2(runs[c.BASELINE]))
    else:
        missing.append("Figure 2 (needs baseline)")
    initial = [runs[n] for n in c.INITIAL_RUNS if n in runs]
    if len(initial) == len(c.INITIAL_RUNS):
        labels = [
            (r, "$e_j$, θ̂(0) = " + f"{100 * (r.setup.experiment.theta_hat0.fraction or 0):g} % of nominal")
            for r in initial
        ]
        s.add(
            figures.error_comparison(
                "fig3",
                "Figure 3: errors for different initial estimates θ̂(0)",
                "Tracking error per link for θ̂(0) at 0, 50 and 80 % of the true values.",
                labels,
            )
        )
    else:
        missing.append("Figure 3 (needs " + ", ".join(c.INITIAL_RUNS) + ")")
    for key, other, title, base_label, other_label, caption in (
        (
            "fig4",
            c.VARYING_GAINS,
            "Figure 4: errors with original and sin(t)-modulated Γ, η",
            "$e_j$: original Γ, η",
            "$e_{jj}$: Γ, η × sin(t)",
            "e1, e2 with the original adaptation gains; e11, e22 with Γ_i = 5e-5 sin(t), η_i = 5e-4 sin(t).",
        ),
        (
            "fig5",
            c.DISTURBANCE,
            "Figure 5: errors without and with joint disturbances",
            "$e_j$: no disturbance",
            "$e_{jj}$: with disturbance",
            "e1, e2 without; e11, e22 with the link-side disturbances 50 sin(2πt) and 35 sin(4πt) N·m.",
        ),
    ):
        if c.BASELINE in runs and other in runs:
            s.add(
                figures.error_comparison(
                    key, title, caption, [(runs[c.BASELINE], base_label), (runs[other], other_label)]
                )
            )
        else:
            missing.append(f"{title.split(':')[0]} (needs baseline and {other})")
    if missing:
        s.add(Paragraph("Not drawn, for lack of runs: " + "; ".join(missing) + "."))
    return s


def _claims(inp: ReportInputs) -> Section:
    s = Section("claims", "Claims of the paper against the measurements")
    s.add(
        Paragraph(
            "Each criterion was written before the numbers were looked at and is applied by code "
            "(`fjdsc/paper/criteria.py`, `checks.py`, `claims.py`). Thresholds: 'small', 'slight' and 'weak' = "
            f"{c.SMALL * 100:g} % of the amplitude A (the paper's own 5 % with ±{c.ABOUT_TOLERANCE * 100:g} % "
            f"tolerance on 'about'); beginning phase = 0 ≤ t ≤ {c.BEGINNING_PHASE_S:g} s (the first period of the "
            f"reference); steady = the last {c.STEADY_WINDOW_S:g} s; 'equal almost' = within "
            f"±{c.EQUAL_TIME_TOLERANCE * 100:g} % of the mean. Verdicts: holds / better than the paper's (fjdsc measures "
            "a smaller error than the paper reports: no failure to reproduce it) / does not hold / cannot be checked."
        )
    )
    rows, classes = [], []
    for i, cl in enumerate(inp.claims, start=1):
        rows.append(
            (
                str(i),
                f"{cl.claim.where}: “{cl.claim.quote}” (`{cl.claim.key}`)",
                cl.claim.criterion,
                cl.outcome.measured,
                cl.verdict.value,
                cl.remarks,
            )
        )
        classes.append(("", "", "", "", f"verdict {css_class(cl.verdict.value)}", ""))
    s.add(
        Table(
            ("#", "paper's claim", "criterion", "measured (fjdsc)", "verdict", "notes / likely cause"),
            tuple(rows),
            "Claims of section 4 and the conclusions.",
            tuple(classes),
        )
    )
    return s


def _parameters(inp: ReportInputs) -> Section:
    s = Section("parameters", "Parameters: the paper's θ1..θ4, fjdsc's true values and the final estimates")
    table, notes = parameter_table(inp.records)
    s.add(table, *notes, corrections_paragraph())
    init = initial_table(inp.records)
    if init is not None:
        s.add(*init)
    return s


def _reproducibility(inp: ReportInputs) -> Section:
    s = Section("reproducibility", "Reproducibility")
    here = _report_dir(inp)
    s.add(Paragraph(f"Command: `{shown_command(inp.command, here)}`"))
    s.add(Table(("package", "version"), tuple(inp.versions.items()), "Versions."))
    s.add(Paragraph(f"fjdsc source: {inp.source.describe()}."))
    rows = [
        (r.name, f"`{shown_path(r.config_path, here)}`", sha256_file(r.config_path), metrics_digest(r.metrics))
        for r in inp.records
    ]
    urdfs = sorted({r.setup.rigid.spec.urdf_path() for r in inp.records})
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
            "from wall times (checked by `tests/paper/test_reproduce.py`): a second `fjdsc reproduce` must give the same "
            "metrics "
            "digests. On another machine or BLAS, differences in the last digits are possible."
        )
    )
    cv = inp.convergence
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


__all__ = ["PAPER_AUTHORS", "PAPER_FIGURES", "PAPER_TITLE", "SECTION_KEYS", "ReportInputs", "build_document",
           "figure_section", "paper_citation"]
