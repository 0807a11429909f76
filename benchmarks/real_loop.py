"""The runs of ``docs/real_loop.md``: the slowest stable rates, their margins, the peak torques, the loop effects.

    python benchmarks/real_loop.py                  # every run (the rate bisections take long), and the figures
    python benchmarks/real_loop.py --effects-only   # rerun the loop effects' table alone, merged into the data
    python benchmarks/real_loop.py --figures-only   # redraw the figures from the saved data

Every number of the page comes from the runs this script makes on ``configs/real_loop/``, saved as
``benchmarks/results/real_loop.json``; ``python tools/docs.py --write`` renders the page from it. The
figures (matplotlib) are drawn here, under ``docs/figures/``, since one of them needs runs of its own.
"""

from __future__ import annotations

import argparse
import json
import math
import warnings
from pathlib import Path

import numpy as np
from saved_data import RESULTS, save

from fjdsc._resources import configs_dir
from fjdsc.analysis.min_rate import ERROR_FACTOR, RateFinding, RateStudy, hz, safe_rate, slowest_stable_rate
from fjdsc.analysis.torque import DRIVE_SIZING_FACTOR, TorqueRow, needed_torque, torque_row
from fjdsc.analysis.typical_effects import typical_effects
from fjdsc.config import load_experiment
from fjdsc.experiment.build import build, run

CONFIGS = configs_dir() / "real_loop"
PAPER = CONFIGS / "paper_gains.yaml"
SUGGESTED = tuple(CONFIGS / f"{arm}_{r}khz.yaml" for arm in ("paper_arm", "ur5", "panda") for r in (1, 4))
#: Start ramps T [s] tried on the paper's gains ("what it takes"); the torque table uses 0 and RAMP.
RAMPS = (0.0, 0.1, 0.25, 0.5, 1.0, 2.0)
RAMP = 0.5
#: Start ramps [s] with which the paper's gains' slowest stable rate is bisected.
RATE_RAMPS = (0.0, 0.5, 1.0)
#: The saved data (under benchmarks/results/) and the page's figures.
DATA = "real_loop.json"
FIGURES = Path(__file__).resolve().parent.parent / "docs" / "figures"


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
    """The lowest of ``count`` rates in [low, high] (geometric) from which every one stays bounded (no error
    criterion)."""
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


def effect_row(config: Path, effect: str, sections: dict) -> dict:
    """One run of ``config`` with ``sections`` merged in.

    Returns:
        ``config`` (file name), ``effect``, ``sections``, ``rate`` [Hz], ``steady_error`` (worst joint's
        final-second max |e| over its amplitude), ``peak`` (peak |u| per joint [N.m], up to the end of the
        run), ``diverged`` and ``t_end`` (the time the run reached [s]).
    """
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the gain procedure's notes: the configs state their gains' sources
        setup = build(load_experiment(config, sections))
        m = run(setup)[1]
    ratios = [v for v in m.steady_max_abs_error_ratio if v is not None]
    return {"config": Path(config).name, "effect": effect, "sections": sections,
            "rate": setup.experiment.options.sample_rate, "steady_error": float(max(ratios)) if ratios else None,
            "peak": [float(v) for v in m.max_abs_torque], "diverged": bool(m.diverged), "t_end": float(m.sim_time_s)}


def effects_data(configs, say=print) -> list[dict]:
    """Every config's rows: each effect of ``typical_effects`` alone, then all together (``effect_row``)."""
    rows = []
    for config in configs:
        for name, sections in typical_effects(config).items():
            rows.append(effect_row(config, name, sections))
            r = rows[-1]
            say(f"{r['config']} {name}: " + (f"diverged at {r['t_end']:.3g} s" if r["diverged"] else
                                             f"steady error {r['steady_error']:.3g}, peak {max(r['peak']):.4g} N.m"))
    return rows


def compute(say=print) -> dict:
    """Every run of the page, as plain data (saved as ``benchmarks/results/real_loop.json``)."""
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


def draw_figures(data: dict, folder: Path = FIGURES) -> None:
    """The page's figures (matplotlib, Agg) under ``folder``: stability against rate, and the first 0.2 s of the
    motor torque with start ramps (three runs of the paper's gains)."""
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


def main(argv: list[str] | None = None) -> int:
    """Run everything (or the effects alone), save the data and draw the figures."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    only = p.add_mutually_exclusive_group()
    only.add_argument("--effects-only", action="store_true",
                      help="rerun only the loop effects' table and merge it into the saved data")
    only.add_argument("--figures-only", action="store_true", help="redraw the figures from the saved data")
    args = p.parse_args(argv)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the gain procedure's notes: the page states the gains' sources
        if args.effects_only or args.figures_only:
            data = json.loads((RESULTS / DATA).read_text())
            if args.effects_only:
                data["effects"] = effects_data(SUGGESTED)
        else:
            data = compute()
        draw_figures(data)
    if not args.figures_only:
        save(data, DATA)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
