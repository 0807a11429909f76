"""Write ``docs/real_loop.md``: the slowest stable rates, their margins, the peak torques and the loop effects.

    python -m fjdsc.real_loop.report --out docs/real_loop.md
    python -m fjdsc.real_loop.report --out docs/real_loop.md --effects-only   # the effects' table alone

Every number in the document comes from the runs this module makes on ``configs/real_loop/``
(a JSON of the data is written beside it); the tables sit between ``<!-- table:NAME -->`` and
``<!-- end -->`` markers so that a test can recompute a row and compare.
"""

from __future__ import annotations

import argparse
import json
import math
import warnings
from pathlib import Path

import numpy as np

from fjdsc.config import load_experiment
from fjdsc.experiment.build import build
from fjdsc._resources import configs_dir
from fjdsc.real_loop.effects_table import effects_data, effects_section
from fjdsc.analysis.min_rate import ERROR_FACTOR, RateFinding, RateStudy, hz, safe_rate, slowest_stable_rate
from fjdsc.analysis.torque import DRIVE_SIZING_FACTOR, TorqueRow, needed_torque, torque_row
from fjdsc.analysis.typical_effects import PLACEHOLDER_LIMIT

CONFIGS = configs_dir() / "real_loop"
PAPER = CONFIGS / "paper_gains.yaml"
SUGGESTED = tuple(CONFIGS / f"{arm}_{r}khz.yaml" for arm in ("paper_arm", "ur5", "panda") for r in (1, 4))
#: Start ramps T [s] tried on the paper's gains ("what it takes"); the torque table uses 0 and RAMP.
RAMPS = (0.0, 0.1, 0.25, 0.5, 1.0, 2.0)
RAMP = 0.5
#: Start ramps [s] with which the paper's gains' slowest stable rate is bisected.
RATE_RAMPS = (0.0, 0.5, 1.0)


def rate_finding(config: Path, ramp: float = 0.0) -> tuple[RateFinding, RateStudy]:
    """The slowest stable rate of a config's gains (held), bracketed by [f/30, 10 f] about its own rate f,
    or [200 Hz, 200 kHz] for a loop written at 20 kHz or more (the paper's gains, then with a finer grid
    about the boundary)."""
    study = RateStudy(build(load_experiment(config, {"reference": {"start_ramp": ramp}})))
    f = study.design_rate
    paper = f is None or f >= 20000
    low, high = (200.0, 200000.0) if paper else (f / 30.0, 10.0 * f)
    finding = slowest_stable_rate(study, low, high, grid=25 if paper else 9)
    if f is not None and f >= 20000:  # the paper's gains were not designed for a rate: no rate margin
        finding = _without_design(finding)
    return finding, study


def bounded_rate(config: Path, low: float, high: float, count: int = 10) -> dict:
    """The lowest of ``count`` rates in [low, high] (geometric) from which every one stays bounded (no error criterion)."""
    study = RateStudy(build(load_experiment(config)), math.inf)
    tried = tuple(study.trial(f) for f in np.geomspace(low, high, count))
    return {"passing": safe_rate(tried), "all_bounded": all(t.stable for t in tried), "low": low, "count": count,
            "diverged_at": [t.rate for t in tried if t.diverged]}


def _without_design(f: RateFinding) -> RateFinding:
    import dataclasses

    return dataclasses.replace(f, design_rate=None, at_design=None)


def _margin(m) -> list | None:
    return None if m is None else [m.low, m.high, m.low_bounded, m.high_bounded]


def _rate_data(f: RateFinding, config: Path, gains: str, ramp: float, limit: np.ndarray) -> dict:
    b = f.boundary
    return {"config": config.name, "name": f.name, "gains": gains, "ramp": ramp, "rate": b.passing,
            "failing": b.failing, "safe_rate": f.safe_rate, "slowest_stable": f.slowest_stable,
            "monotone": f.monotone, "tried": [[t.rate, t.stable, t.diverged, t.t_end, min(t.error_ratio, 1e9)]
                                              for t in f.tried],
            "failing_diverged": next(t.diverged for t in f.tried if t.rate == b.failing),
            "peak_at_safe": next(t.peak_torque for t in f.tried if t.rate == f.safe_rate).tolist(),
            "latest_divergence": f.latest_divergence, "error_ratio": f.error_ratio,
            "margin": _margin(f.at_safe), "design_rate": f.design_rate, "design_margin": _margin(f.at_design),
            "limit": limit.tolist(), "lines": f.lines()}


def _torque_data(row: TorqueRow, config: Path, drive: np.ndarray | None) -> dict:
    joint, ratio = row.worst
    out = {"config": config.name, "name": row.name, "rate": row.rate, "ramp": row.ramp, "joints": list(row.joints),
           "peak": row.peak.tolist(), "limit": row.limit.tolist(), "worst_joint": joint, "worst_ratio": ratio,
           "within": row.within, "steady_error": row.steady_error, "diverged": row.diverged}
    if drive is not None:
        out["drive_ratio"] = float(np.max(row.peak / drive))
        out["within_drive"] = bool(not row.diverged and np.all(row.peak <= drive))
    return out


def compute(say=print) -> dict:
    """Every run of the document, as plain data (also written as JSON beside it)."""
    data: dict = {"criterion_factor": ERROR_FACTOR, "rates": [], "torques": [], "what_it_takes": []}
    for ramp in RATE_RAMPS:
        f, study = rate_finding(PAPER, ramp)
        say("\n".join(f.lines()))  # the paper's gains
        data["rates"].append(_rate_data(f, PAPER, "paper", ramp, study.setup.rigid.effort_limits()))
        if ramp == 0.0:
            data["paper_trials"] = [[t.rate, t.stable, t.t_end, min(t.error_ratio, 1e9)]
                                    for t in study.trials() if t.torque_gain == 1.0]
    for config in SUGGESTED:
        f, study = rate_finding(config)
        say("\n".join(f.lines()))
        data["rates"].append(_rate_data(f, config, "suggested", 0.0, study.setup.rigid.effort_limits()))
        data["rates"][-1]["bounded"] = bounded = bounded_rate(config, f.design_rate / 30.0, f.boundary.passing)
        say(f"{f.name}: bounded (no error criterion) at every rate tried from {hz(bounded['passing'])} on")
    need = needed_torque(SUGGESTED[0])
    drive = np.ceil(DRIVE_SIZING_FACTOR * need / 5.0) * 5.0
    data["paper_arm_needed"], data["paper_arm_drive"] = need.tolist(), drive.tolist()
    for config in SUGGESTED:
        for ramp in (0.0, RAMP):
            row = torque_row(config, ramp)
            data["torques"].append(_torque_data(row, config, drive if config.name.startswith("paper") else None))
            say(f"{row.name} ramp {ramp:g} s: peak/limit {row.worst[1]:.3g} on {row.worst[0]}")
    for ramp in RAMPS:
        row = torque_row(PAPER, ramp)
        data["what_it_takes"].append(_torque_data(row, PAPER, drive))
        say(f"{row.name} ramp {ramp:g} s: peak {row.peak.max():.4g} N.m")
    data["effects"] = effects_data(SUGGESTED, say)
    return data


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


def render(data: dict, figures: dict[str, str]) -> str:
    """The document's Markdown from the data."""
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
    return f"""# A real arm's loop: rate, margin and torque

Generated by `python -m fjdsc.real_loop.report --out docs/real_loop.md` from the configs in
`configs/real_loop/` (data: `docs/real_loop.json`). Rerun any row with `fjdsc min-rate CONFIG` or
`fjdsc run CONFIG`. Do not edit the tables by hand; `tests/docs/test_real_loop_doc.py` recomputes a row.
The loop effects' table alone (about a minute and a half) is rerun and merged into the saved JSON by
`python -m fjdsc.real_loop.report --out docs/real_loop.md --effects-only`; the rest (the rate bisections) takes
much longer, and `--render-only` redraws the document from the JSON.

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
({'monotone' if paper['monotone'] else f"not monotone: the slowest stable rate tried is {paper['slowest_stable']:.0f} Hz, with unstable rates above it"}); torque-gain
margin at {paper['safe_rate']:.0f} Hz: {_margin_text(paper['margin'])}.

{rates}
![stability against rate, paper's gains]({figures['rates']})

The verdicts hold over each config's duration (5 s for the paper's arm, 4 s for UR5 and Panda); the paper's
continuous loop itself breaks into torque bursts later in a longer run (the report of `fjdsc reproduce` times them), so a
longer horizon is another question. The compiled engine's verdict at the paper's two printed rates is checked against
`Controller.step` in Python (the scipy engine) by `tests/docs/test_real_loop_doc.py`.

"Latest divergence" is the latest time at which any unstable run of that search left its bounds.
{_divergence_text(data)}

## Peak motor torque against the limits, suggested gains

Peak |u| over the whole run, the first sample included, at the config's rate, without and with a start ramp of
{RAMP:g} s (`reference.start_ramp`: q_d blended from the initial posture into the sinusoid by a quintic smoothstep,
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

<!-- effects: each loop effect alone and all together (fjdsc.real_loop.report.effects_data, effects_section) -->
{effects_section(data, _table)}<!-- end effects -->
"""


def _answers(data: dict) -> str:
    """A bullet per question, every number from the data."""
    out = []
    for r in data["rates"]:
        own = "" if r["design_rate"] is None else f" (its own rate: {r['design_rate']:.0f} Hz, {r['design_rate'] / r['safe_rate']:.3g}x that)"
        out.append(f"- {r['config']}, {r['gains']} gains, start ramp {r['ramp']:g} s: stable at every rate tried from "
                   f"**{r['safe_rate']:.0f} Hz** on{own}; torque-gain margin there {_margin_text(r['margin'])}"
                   + ("" if r["monotone"] else f"; not monotone below it (stable at {r['slowest_stable']:.0f} Hz too)"))
    for r in data["torques"]:
        drive = "" if "drive_ratio" not in r else (
            f"; against the stated drive {r['drive_ratio']:.3g}, {'within' if r['within_drive'] else 'PAST'} it")
        out.append(f"- {r['config']}, start ramp {r['ramp']:g} s: peak |u| / URDF limit {r['worst_ratio']:.3g} "
                   f"({r['worst_joint']}){drive}: {'within' if r['within'] else 'past'} the URDF limits from the first sample")
    ok = [r for r in data["what_it_takes"] if r["within_drive"]]
    first = (f"a start ramp of {ok[0]['ramp']:g} s (the shortest tried)" if ok else
             f"none of the start ramps tried (up to {RAMPS[-1]:g} s)")
    urdf = [r for r in data["what_it_takes"] if r["within"]]
    out.append(f"- The paper's gains at 50 kHz: within the URDF's 10000 N.m placeholder with "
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
    said = f"In {len(early)} of the {len(data['rates'])} searches every divergence came in the first 0.2 s (the start-up transient)"
    if not late:
        return said + "."
    return said + "; not in " + ", ".join(f"{r['config']} (start ramp {r['ramp']:g} s: as late as "
                                         f"{r['latest_divergence']:.3g} s)" for r in late) + \
        ": there a loop near its slowest rate can run for seconds before it diverges, and a longer run could move the boundary up."


def _figures(data: dict, folder: Path) -> dict[str, str]:
    """The document's figures (matplotlib, Agg), written under ``folder``; their paths relative to the document."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    folder.mkdir(parents=True, exist_ok=True)
    trials = np.array(data["paper_trials"], dtype=float)
    paper = next(r for r in data["rates"] if r["gains"] == "paper" and r["ramp"] == 0.0)
    stable = trials[:, 1] > 0
    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(6.4, 4.4))
    top.semilogx(trials[stable, 0], trials[stable, 3], "o", label="stable")
    top.set_ylabel("errors / continuous")
    bottom.semilogx(trials[~stable, 0], trials[~stable, 2], "x", color="C3", label="unstable")
    bottom.set_ylabel("diverged at t [s]")
    bottom.set_xlabel("control rate [Hz]")
    for ax in (top, bottom):
        ax.axvline(paper["safe_rate"], color="0.5", lw=0.8, ls="--")
        ax.legend(loc="upper left")
    top.set_title(f"paper's gains, torque held: stable at every rate tried from {paper['safe_rate']:.0f} Hz")
    fig.tight_layout()
    fig.savefig(folder / "real_loop_rates.png", dpi=110)
    plt.close(fig)

    from fjdsc.experiment.build import run

    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    for ramp in (0.0, RAMP, 1.0):
        result, _ = run(build(load_experiment(PAPER, {"reference": {"start_ramp": ramp},
                                                      "simulation": {"duration": 0.2, "output_rate": 50000.0}})))
        ax.semilogy(result.t, np.abs(result.u[:, 0]), label=f"start ramp {ramp:g} s")
    ax.axhline(data["paper_arm_drive"][0], color="0.3", lw=0.8, ls="--", label="stated drive, joint 1")
    ax.axhline(1e4, color="0.6", lw=0.8, ls=":", label="URDF placeholder 10000 N.m")
    ax.set_ylim(1e-2, 1e6)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("|u| joint 1 [N.m]")
    ax.set_title("paper's gains at 50 kHz: the first 0.2 s")
    ax.legend(fontsize=8, ncol=2)
    fig.tight_layout()
    fig.savefig(folder / "real_loop_torque.png", dpi=110)
    plt.close(fig)
    return {"rates": "figures/real_loop_rates.png", "torque": "figures/real_loop_torque.png"}


def main(argv: list[str] | None = None) -> int:
    """Run everything and write the document, its JSON and figures."""
    p = argparse.ArgumentParser(prog="python -m fjdsc.real_loop.report", description=__doc__.splitlines()[0])
    p.add_argument("--out", default="docs/real_loop.md", help="the document to write (default docs/real_loop.md)")
    p.add_argument("--render-only", action="store_true",
                   help="render the document and figures from the JSON beside --out, without the rate and torque runs")
    p.add_argument("--effects-only", action="store_true",
                   help="rerun only the loop effects' table and merge it into the JSON beside --out, then render")
    args = p.parse_args(argv)
    out = Path(args.out)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the gain procedure's notes: the document states the gains' sources
        if args.render_only or args.effects_only:
            data = json.loads(out.with_suffix(".json").read_text())
            if args.effects_only:
                data["effects"] = effects_data(SUGGESTED)
        else:
            data = compute()
        figures = _figures(data, out.parent / "figures")
    out.with_suffix(".json").write_text(json.dumps(data, indent=1) + "\n")
    out.write_text(render(data, figures))
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
