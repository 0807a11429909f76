"""docs/real_loop.md, the whole page, from ``benchmarks/results/real_loop.json`` (measured by
``python benchmarks/real_loop.py``): the slowest stable rates, their margins, the peak torques and the
loop effects. The tables sit between ``<!-- table:NAME -->`` and ``<!-- end -->`` markers so that a test
can recompute a row and compare."""

from __future__ import annotations

import numpy as np

from blocks.real_loop_effects import effects_section
from fjdsc.analysis.torque import DRIVE_SIZING_FACTOR
from fjdsc.analysis.typical_effects import PLACEHOLDER_LIMIT

#: The page's figures, drawn by ``python benchmarks/real_loop.py``, relative to the page.
FIGURES = {"rates": "figures/real_loop_rates.png", "torque": "figures/real_loop_torque.png"}


def _num(v: float, digits: int = 3) -> str:
    return f"{v:.{digits}g}"


def _margin_text(m: list | None) -> str:
    if m is None:
        return "-"
    lo = _num(m[0]) if m[2] else f"≤ {_num(m[0])}"
    hi = _num(m[1]) if m[3] else f"≥ {_num(m[1])}"
    return f"[{lo}, {hi}]"


def _bounded_text(b: dict | None) -> str:
    if b is None:
        return "-"
    return f"≤ {b['passing']:.0f}" if b["all_bounded"] else f"{b['passing']:.0f}"


def _within(r: dict) -> str:
    return "yes" if r["within"] else ("no: the run diverged" if r["diverged"] else "no")


def _limit_cell(limits: list[float]) -> str:
    """The URDF limits of a row [N.m], a placeholder (``PLACEHOLDER_LIMIT`` or more, the paper arm's 10000) said so."""
    return ", ".join(f"{v:g}" + (" (placeholder)" if v >= PLACEHOLDER_LIMIT else "") for v in sorted(set(limits)))


def _table(name: str, header: list[str], rows: list[list[str]]) -> str:
    lines = [f"<!-- table:{name} -->", "| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines + ["<!-- end -->", ""])


def render(data: dict) -> str:
    """The document's Markdown from the data."""
    figures = FIGURES
    ramp = _torque_ramp(data)
    rates = _table("rates", ["config", "gains", "start ramp [s]", "bisection: stable [Hz]", "bisection: unstable [Hz]",
                             "stable at every rate tried from [Hz]", "monotone", "at the unstable end",
                             "latest divergence [s]",
                             "errors / continuous", "torque-gain margin there",
                             "peak abs u / URDF limit there (paper arm: its 10000 N.m placeholder)",
                             "merely bounded from [Hz]",
                             "own rate [Hz]", "rate margin",
                             "torque-gain margin at own rate"], [
        [r["config"], r["gains"], f"{r['ramp']:g}", f"{r['rate']:.0f}", f"{r['failing']:.0f}", f"{r['safe_rate']:.0f}",
         "yes" if r["monotone"] else f"NO (stable from {r['slowest_stable']:.0f})",
         "diverges" if r["failing_diverged"] else "errors > criterion",
         "-" if r["latest_divergence"] is None else f"{r['latest_divergence']:.3g}",
         _num(r["error_ratio"]), _margin_text(r["margin"]), _num(max(np.array(r["peak_at_safe"]) / r["limit"])),
         _bounded_text(r.get("bounded")),
         "-" if r["design_rate"] is None else f"{r['design_rate']:.0f}",
         "-" if r["design_rate"] is None else _num(r["design_rate"] / r["safe_rate"]), _margin_text(r["design_margin"])]
        for r in data["rates"]])
    torques = _table("torques", ["config", "start ramp [s]", "peak abs u per joint [N.m]", "URDF limit [N.m]",
                                 "worst peak / URDF limit", "within URDF limits", "vs stated drive (paper arm)",
                                 "steady error / amplitude"], [
        [r["config"], f"{r['ramp']:g}", ", ".join(f"{v:.4g}" for v in r["peak"]),
         _limit_cell(r["limit"]), f"{r['worst_ratio']:.3g} ({r['worst_joint']})",
         _within(r),
         "-" if "drive_ratio" not in r else f"{r['drive_ratio']:.3g} ({'within' if r['within_drive'] else 'past'})",
         f"{r['steady_error']:.3g}"] for r in data["torques"]])
    takes = _table("what_it_takes", ["start ramp [s]", "peak abs u per joint [N.m]", "within URDF 10000 (placeholder)",
                                     "peak / stated drive", "steady error / amplitude"], [
        [f"{r['ramp']:g}", ", ".join(f"{v:.4g}" for v in r["peak"]), _within(r),
         f"{r['drive_ratio']:.3g} ({'within' if r['within_drive'] else 'past'})", f"{r['steady_error']:.3g}"]
        for r in data["what_it_takes"]])
    need, drive = data["paper_arm_needed"], data["paper_arm_drive"]
    paper = next(r for r in data["rates"] if r["gains"] == "paper" and r["ramp"] == 0.0)
    monotone = ("monotone" if paper["monotone"] else "not monotone: the slowest stable rate tried is "
                f"{paper['slowest_stable']:.0f} Hz, with unstable rates above it")
    return f"""# A real arm's loop: rate, margin and torque

Measured by `python benchmarks/real_loop.py` from the configs in `configs/real_loop/` (data:
`benchmarks/results/real_loop.json`, figures under `docs/figures/`) and rendered by `python tools/docs.py --write`.
Rerun any row with `fjdsc min-rate CONFIG` or `fjdsc run CONFIG`. Do not edit the tables by hand;
`tests/docs/test_real_loop_doc.py` recomputes a row. The loop effects' table alone (about a minute and a half) is
rerun and merged into the saved data by `python benchmarks/real_loop.py --effects-only`; the rest (the rate
bisections) takes much longer.

## The answers in short

{_answers(data)}
## The slowest stable control rate

A loop is **stable at a rate** when its sampled run (`simulation.mode: sampled`, the torque held between
samples, compiled engine, over the config's whole duration) ends without leaving its bounds **and** its link
errors stay within {data['criterion_factor']:g}x those of the continuous-time loop with the same gains (per joint: the
peak |e| over the run and the peak |e| over its final second). The gains are built once and held while the rate
varies. The rate is bisected geometrically to 5 % between an unstable and a stable rate; then a grid about the
boundary (9 rates from 5 % below the unstable end to 5 % above the stable one; 25 for the paper's gains) and four
rates between the boundary and the stable end are run, to check whether stability is monotone in the rate. "Stable
at every rate tried from" is the lowest rate tried above which no tried rate was unstable: the answer to quote.
"Merely bounded from" drops the error condition: of ten rates from a thirtieth of the config's own rate up to the
boundary (geometric, a factor of about 1.46 apart), the lowest from which every one stays bounded (≤: all ten did).
Where it lies well below the stable rate, the errors set the boundary; where it equals it, a divergence does (to
the grid's resolution).

**Margin at that rate**: the torque-gain margin, the interval of factors k on the applied motor torque
(u_applied = k u) for which the loop stays stable by the same criterion, bisected to 5 % within [0.1, 10]. A real
drive's torque constant, gear efficiency and amplifier gain are known to some 10-30 %, so the interval says how much
of that error the loop tolerates. At the slowest stable rate it is small by construction; it is also
given at the rate the suggested gains were sized for, with the rate margin (own rate / slowest stable rate).

The paper's gains (no start ramp): the bisection brackets the boundary by **{paper['failing']:.0f} Hz (unstable)
and {paper['rate']:.0f} Hz (stable)**; every rate tried from **{paper['safe_rate']:.0f} Hz** on is stable
({monotone}); torque-gain
margin at {paper['safe_rate']:.0f} Hz: {_margin_text(paper['margin'])}.

{rates}
![stability against rate, paper's gains]({figures['rates']})

The verdicts hold over each config's duration (5 s for the paper's arm, 4 s for UR5 and Panda); the paper's
continuous loop itself breaks into torque bursts later in a longer run (the report of `fjdsc reproduce` times \
them), so a
longer horizon is another question. The compiled engine's verdict at the paper's two printed rates is checked against
`Controller.step` in Python (the scipy engine) by `tests/docs/test_real_loop_doc.py`.

"Latest divergence" is the latest time at which any unstable run of that search left its bounds.
{_divergence_text(data)}

## Peak motor torque against the limits, suggested gains

Peak |u| over the whole run, the first sample included, at the config's rate, without and with a start ramp of
{ramp:g} s (`reference.start_ramp`: q_d blended from the initial posture into the sinusoid by a quintic smoothstep,
so q_d(0) is at rest and q_d, q̇_d, q̈_d are continuous). The UR5's URDF limits are 150/150/150/28/28/28 N.m and the
Panda's 87 (joints 1-4) and 12 (5-7) N.m. The paper arm's URDF states 10000 N.m per joint, a **placeholder**; the
column "vs drive" asks the question against a stated realistic drive instead: {DRIVE_SIZING_FACTOR:g}x the peak
torque the paper's reference needs (rigid inverse dynamics along q_d plus J q̈_d: {need[0]:.3g} and
{need[1]:.3g} N.m), rounded up to 5 N.m: **{drive[0]:g} and {drive[1]:g} N.m** (an assumption: the usual sizing of
a drive's peak rating at about twice the duty's peak, not a datasheet).

{torques}
The steady error is the worst joint's final-second |e| over its amplitude. Where it is large, the rate capped the
procedure's bandwidth below its error budget, and the procedure said so in its notes (`fjdsc gains CONFIG` prints them).

## What it takes to stay within the limits from the first sample: the paper's gains

The paper's gains at 50 kHz (`configs/real_loop/paper_gains.yaml`) with q̇_d(0) = 2π rad/s while q̇(0) = 0, and
with start ramps of increasing length:

{takes}
{_ramp_rates_text(data)}

![first 0.2 s of the motor torque, paper's gains]({figures['torque']})

## Loop effects at 1 kHz and 4 kHz

<!-- effects: each loop effect alone and all together (benchmarks/real_loop.py, tools/blocks/real_loop_effects.py) -->
{effects_section(data, _table)}<!-- end effects -->
"""


def _torque_ramp(data: dict) -> float:
    """The start ramp [s] of the torque table's second run of each config (the first has none)."""
    return max(r["ramp"] for r in data["torques"])


def _answers(data: dict) -> str:
    """A bullet per question, every number from the data."""
    out = []
    for r in data["rates"]:
        own = "" if r["design_rate"] is None else (
            f" (its own rate: {r['design_rate']:.0f} Hz, {r['design_rate'] / r['safe_rate']:.3g}x that)")
        out.append(f"- {r['config']}, {r['gains']} gains, start ramp {r['ramp']:g} s: stable at every rate tried from "
                   f"**{r['safe_rate']:.0f} Hz** on{own}; torque-gain margin there {_margin_text(r['margin'])}"
                   + ("" if r["monotone"] else f"; not monotone below it (stable at {r['slowest_stable']:.0f} Hz too)"))
    for r in data["torques"]:
        drive = "" if "drive_ratio" not in r else (
            f"; against the stated drive {r['drive_ratio']:.3g}, {'within' if r['within_drive'] else 'PAST'} it")
        out.append(f"- {r['config']}, start ramp {r['ramp']:g} s: peak |u| / URDF limit {r['worst_ratio']:.3g} "
                   f"({r['worst_joint']}){drive}: {'within' if r['within'] else 'past'} "
                   "the URDF limits from the first sample")
    ok = [r for r in data["what_it_takes"] if r["within_drive"]]
    first = (f"a start ramp of {ok[0]['ramp']:g} s (the shortest tried)" if ok else
             f"none of the start ramps tried (up to {data['what_it_takes'][-1]['ramp']:g} s)")
    urdf = [r for r in data["what_it_takes"] if r["within"]]
    out.append("- The paper's gains at 50 kHz: within the URDF's 10000 N.m placeholder with "
               + (f"a start ramp of {urdf[0]['ramp']:g} s (the shortest tried)" if urdf else "no start ramp tried")
               + f"; within the stated drive with {first}.")
    return "\n".join(out) + "\n"


def _ramp_rates_text(data: dict) -> str:
    """The paper's gains: slowest stable rate and peak torque there, per start ramp, from the rate searches."""
    rows = [r for r in data["rates"] if r["gains"] == "paper"]
    drive = np.array(data["paper_arm_drive"])
    return "The paper's gains with start ramps (the rate searches above): " + "; ".join(
        f"start ramp {r['ramp']:g} s: stable at every rate tried from {r['safe_rate']:.0f} Hz, peak |u| there "
        f"{max(r['peak_at_safe']):.4g} N.m ({max(np.array(r['peak_at_safe']) / drive):.3g}x the stated drive)"
        for r in rows) + "."


def _divergence_text(data: dict) -> str:
    """Whether every divergence came in the start-up transient (the first 0.2 s), from the data."""
    late = [r for r in data["rates"] if (r["latest_divergence"] or 0.0) > 0.2]
    early = [r for r in data["rates"] if r not in late and r["latest_divergence"] is not None]
    said = (f"In {len(early)} of the {len(data['rates'])} searches every divergence came in the first 0.2 s "
            "(the start-up transient)")
    if not late:
        return said + "."
    return said + "; not in " + ", ".join(f"{r['config']} (start ramp {r['ramp']:g} s: as late as "
                                         f"{r['latest_divergence']:.3g} s)" for r in late) + \
        ": there a loop near its slowest rate can run for seconds before it diverges, " \
        "and a longer run could move the boundary up."
