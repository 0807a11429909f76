"""``fjdsc reproduce``: run every experiment of configs/paper/, write the run folders and the report.

Layout of the output folder::

    DIR/<experiment>/      one run folder per experiment (``fjdsc.runs.files.write_run``; no PNG plots: the report
                           draws every run, once)
    DIR/figures/*.png      the report's figures
    DIR/report.md          the report (refers to figures/)
    DIR/report.html        the same report, self-contained (figures embedded)
    DIR/claims.json        the claims' verdicts and measured numbers, for tools

The pieces of work run in worker processes (``parallel``; ``jobs=1``: one after the other here).
The folder follows ``fjdsc.files.folder``'s rules: it is checked and locked before any run, carries the
marker (as do its run folders and figures/), is written beside an earlier report and swapped in whole,
and is refused when it holds files fjdsc did not write.
"""

from __future__ import annotations

import concurrent.futures as cf
import json
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fjdsc._resources import configs_dir
from fjdsc.config import load_experiment
from fjdsc.errors import ReproduceError
from fjdsc.experiment.build import build, run
from fjdsc.files.folder import (
    check_run_name,
    prepare_output,
    write_file_atomic,
    write_marker,
)
from fjdsc.paper.builder import STYLE, ReportInputs, build_document, figure_section
from fjdsc.paper.bursts import BURST_DURATION_S, BurstEvidence, burst_runs, long_run
from fjdsc.paper.claims import ClaimResult, evaluate_claims
from fjdsc.paper.comparison import compare_baseline
from fjdsc.paper.convergence import convergence_check, tight_run
from fjdsc.paper.criteria import BASELINE
from fjdsc.paper.evidence import Evidence, Verdict
from fjdsc.paper.law_count import count_law_calls
from fjdsc.paper.parallel import InProcess, check_jobs, executor
from fjdsc.paper.runs import RunRecord
from fjdsc.report.document import Section
from fjdsc.report.provenance import package_versions, source_state
from fjdsc.report.render import render_html, render_markdown
from fjdsc.runs.files import write_run
from fjdsc.simulation import Progress

#: The paper's order of its experiments (Figures 2, 3, 3, 4, 5); other configs follow alphabetically.
PAPER_ORDER = ("baseline", "initial_50", "initial_80", "varying_gains", "disturbance")

ProgressFactory = Callable[[int, int, str], "Progress | None"]

#: Where ``fjdsc reproduce`` writes its report and run folders by default.
DEFAULT_OUT = Path("runs") / "reproduce"


@dataclass
class ReproduceOutcome:
    """What ``reproduce`` wrote.

    Attributes:
        out_dir: the output folder.
        report_md: path of report.md.
        report_html: path of report.html.
        records: the finished runs.
        claims: the claims' verdicts.
        wall_time_s: wall time of runs, checks and report [s].
    """

    out_dir: Path
    report_md: Path
    report_html: Path
    records: list[RunRecord]
    claims: list[ClaimResult]
    wall_time_s: float

    @property
    def any_diverged(self) -> bool:
        """Whether a run stopped early."""
        return any(r.result.diverged for r in self.records)


def paper_configs(folder: Path | None = None) -> list[Path]:
    """The YAML files of configs/paper/, in the paper's order.

    Raises:
        ReproduceError: the folder has no YAML file.
    """
    folder = folder or configs_dir() / "paper"
    files = sorted(folder.glob("*.yaml")) if folder.is_dir() else []
    if not files:
        raise ReproduceError(f"no experiment configs (*.yaml) in {folder}")
    rank = {name: i for i, name in enumerate(PAPER_ORDER)}
    return sorted(files, key=lambda p: (rank.get(p.stem, len(rank)), p.stem))


def check_options(out_dir: Path, duration: float | None) -> None:
    """Refuse a duration that is not a positive finite number [s] or an output path that is a file.

    Raises:
        ReproduceError: naming the value and what was expected.
    """
    if duration is not None and not (math.isfinite(duration) and duration > 0):
        raise ReproduceError(f"--duration must be a positive number of seconds, got {duration!r}")
    if out_dir.exists() and not out_dir.is_dir():
        raise ReproduceError(f"output path {out_dir} exists and is not a folder; give another --out")


def paper_run(path: Path, out_dir: Path, duration: float | None, write_dir: Path | None = None,
              progress: Callable[[str], Progress | None] | None = None) -> RunRecord:
    """Build, run and write one experiment (in this process or a worker process).

    Args:
        path: its YAML file.
        out_dir: the run goes to ``out_dir/<experiment name>``.
        duration: overrides the config's ``simulation.duration`` [s], or None.
        write_dir: where it is written first when ``out_dir`` is swapped in later (default out_dir).
        progress: makes the run's progress callback from its name, or None.

    The run folder gets no PNG plots: the report draws every run (its figures and signals sections).
    """
    exp = load_experiment(path, {"simulation": {"duration": duration}} if duration is not None else None)
    check_run_name(exp.name, source=str(path))
    setup = build(exp)
    cpu = time.process_time()
    result, metrics = run(setup, progress(exp.name) if progress else None)
    cpu = time.process_time() - cpu
    write_run((write_dir or out_dir) / exp.name, setup, result, metrics, plots=False)
    return RunRecord(exp.name, path, setup, result, metrics, out_dir / exp.name, cpu)


def run_experiments(
    configs: list[Path],
    out_dir: Path,
    duration: float | None,
    progress: ProgressFactory | None = None,
    on_run: Callable[[RunRecord], None] | None = None,
    write_dir: Path | None = None,
) -> list[RunRecord]:
    """Build, run and write each experiment (``paper_run``), one after the other in this process.

    Args:
        configs: YAML files.
        out_dir: runs go to ``out_dir/<experiment name>``.
        write_dir: where they are written first when ``out_dir`` is swapped in later (default out_dir).
        duration: overrides every config's ``simulation.duration`` [s], or None.
        progress: makes a progress callback per run from (index, count, name), or None.
        on_run: called with each finished run.

    Returns:
        The finished runs, in the order of ``configs``.
    """
    records = []
    for i, path in enumerate(configs):
        made = (lambda name, i=i: progress(i, len(configs), name)) if progress else None
        records.append(paper_run(path, out_dir, duration, write_dir, made))
        if on_run is not None:
            on_run(records[-1])
    return records


def _collected(futures: list[cf.Future], on_run: Callable[[RunRecord], None] | None) -> list[RunRecord]:
    """The runs of ``futures`` in their order, each shown (``on_run``) once it and the runs before it are done."""
    records = []
    for future in futures:
        records.append(future.result())
        if on_run is not None:
            on_run(records[-1])
    return records


def reproduce(
    out_dir: str | Path = DEFAULT_OUT,
    duration: float | None = None,
    command: str | None = None,
    progress: ProgressFactory | None = None,
    on_run: Callable[[RunRecord], None] | None = None,
    status: Callable[[str], None] | None = None,
    jobs: int | None = None,
) -> ReproduceOutcome:
    """Run every paper experiment and write run folders, figures and the report.

    Args:
        out_dir: output folder (created; run folders and report files in it are replaced).
        duration: overrides every config's duration [s] (shortened runs), or None.
        command: the command line recorded in the report (default: the equivalent ``fjdsc reproduce``).
        progress: makes a progress callback per run from (index, count, name), or None (``jobs`` = 1 only).
        on_run: called with each finished run, in the paper's order.
        status: called with a short message before each stage after the runs.
        jobs: processes for the runs and the figures (``parallel.executor``; default every core, 1: this process).
            The worker processes are spawned: a script that calls this needs ``if __name__ == "__main__":``.

    Raises:
        ReproduceError: a bad duration, job count or output path, or no configs.
        ConfigError, RobotModelError: from loading a config.
    """
    out_dir = Path(out_dir)
    check_options(out_dir, duration)
    check_jobs(jobs)
    configs = paper_configs()
    start = time.perf_counter()
    with prepare_output(out_dir, kind="reproduce") as folder:  # checked and locked before any run
        tmp = folder.new_dir()
        if command is None:
            command = f"fjdsc reproduce --out {out_dir}" + (f" --duration {duration:g}" if duration is not None else "")
        with executor(jobs) as (pool, where):
            if status is not None:
                status(f"running {len(configs)} experiments in {where}")
            claims, records = _reproduce_in(pool, configs, out_dir, tmp, duration, command, start, progress, on_run,
                                            status)
        folder.commit()
    return ReproduceOutcome(out_dir, out_dir / "report.md", out_dir / "report.html", records, claims,
                            time.perf_counter() - start)


def _reproduce_in(pool: cf.Executor, configs: list[Path], out_dir: Path, tmp: Path, duration: float | None,
                  command: str, start: float, progress: ProgressFactory | None,
                  on_run: Callable[[RunRecord], None] | None,
                  status: Callable[[str], None] | None) -> tuple[list[ClaimResult], list[RunRecord]]:
    """Every piece of work submitted to ``pool`` as soon as what it needs is there; the report written from them.

    Order of submission: the paper runs, the long runs of the burst analysis, the tolerance check, the figure
    sections of the paper runs, the bursts' figure section, the compared controllers: the short pieces last, so
    that no process waits long for the others at the end. ``InProcess`` runs each at once, in this order.
    """
    burst_s = min(duration, BURST_DURATION_S) if duration is not None else BURST_DURATION_S
    if isinstance(pool, InProcess):  # one after the other, with a progress bar per paper run
        records = run_experiments(configs, out_dir, duration, progress, on_run, tmp)
        if status is not None:
            status("the torque bursts: long runs, linearised; the tolerance check; the figures")
        long = [pool.submit(long_run, *args) for args in burst_runs(burst_s)]
    else:  # the long runs queued behind the paper runs, so that no process waits for the last paper run
        runs = [pool.submit(paper_run, path, out_dir, duration, tmp) for path in configs]
        long = [pool.submit(long_run, *args) for args in burst_runs(burst_s)]
        records = _collected(runs, on_run)
    main = next((r for r in records if r.name == BASELINE), records[0])
    tight = pool.submit(tight_run, main) if not main.result.diverged else None
    drawn = {key: pool.submit(figure_section, key, records) for key in ("figures", "signals")}
    bursts = BurstEvidence(burst_s, {r.name: r for r in (f.result() for f in long)})
    drawn["bursts"] = pool.submit(figure_section, "bursts", (), bursts)  # drawn from the long runs alone
    if status is not None:
        status(f"comparing every controller on {main.name}")
    comparison = compare_baseline(main, tmp / "compare", duration, shown_dir=out_dir / "compare", executor=pool)
    if status is not None:
        status("checking claims and writing the report")
    convergence = convergence_check(main, tight=tight.result()) if tight is not None else None
    evidence = Evidence({r.name: r for r in records}, count_law_calls(main.setup, main.result), convergence,
                        comparison, bursts)
    claims = evaluate_claims(evidence)
    inputs = ReportInputs(records, claims, comparison, command, package_versions(), source_state(),
                          evidence.convergence, duration, time.perf_counter() - start, bursts)
    write_report(tmp, inputs, {key: f.result() for key, f in drawn.items()})
    return claims, records


def write_report(out_dir: Path, inputs: ReportInputs, drawn: dict[str, Section] | None = None) -> None:
    """Write figures/, report.md, report.html and claims.json of the report on ``inputs``.

    Args:
        out_dir: the folder to write into.
        inputs: the runs, claims and checks.
        drawn: figure sections already drawn (``builder.figure_section``), by key.
    """
    doc = build_document(inputs, drawn)
    figure_dir = out_dir / "figures"
    figure_dir.mkdir(exist_ok=True)
    for fig in doc.figures():
        write_file_atomic(figure_dir / f"{fig.key}.png", fig.png)
    write_marker(figure_dir, (p.name for p in figure_dir.iterdir()), kind="figures")
    write_file_atomic(out_dir / "report.md", render_markdown(doc))
    write_file_atomic(out_dir / "report.html", render_html(doc, STYLE))
    write_file_atomic(out_dir / "claims.json",
                      json.dumps(claims_as_json(inputs.claims), indent=2, ensure_ascii=False) + "\n")


def claims_as_json(claims: Sequence[ClaimResult]) -> list[dict]:
    """The verdicts as plain data: key, where, criterion, measured, verdict."""
    return [
        {
            "key": c.claim.key,
            "where": c.claim.where,
            "quote": c.claim.quote,
            "criterion": c.claim.criterion,
            "measured": c.outcome.measured,
            "verdict": c.verdict.value,
        }
        for c in claims
    ]


def verdict_counts(claims: list[ClaimResult]) -> dict[str, int]:
    """How many claims got each verdict."""
    return {v.value: int(np.sum([c.verdict is v for c in claims])) for v in Verdict}
