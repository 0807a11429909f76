"""Tracking on the bundled arms, continuous and sampled, for the README and docs/gain_selection.md.

    python benchmarks/arm_tables.py --run    # run every case below (fjdsc run), save the figures, rewrite the blocks
    python benchmarks/arm_tables.py          # rewrite the blocks from the saved figures
    python benchmarks/arm_tables.py --check  # exit 1 when a block is not what the saved figures give

Each case is a bundled config and the ``--set`` overrides that make it; the saved figures
(``benchmarks/results/arms.json``) are per joint: the last-second max error over the amplitude, the
peak motor torque and its ratio to the URDF's effort limit, with the divergence message when a run
diverged. ``tests/docs/test_readme.py`` runs the check and reruns one case, so the tables cannot drift.
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

from readme_block import README, block_script

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "benchmarks" / "results" / "arms.json"
GAINS_MD = ROOT / "docs" / "gain_selection.md"
ARMS = ("ur3", "ur5", "ur10", "panda", "xarm7", "kinova", "z1", "so100")
FROM_ZERO = ("controller.theta_hat0.fraction=0",)
SAMPLED_5K = ("simulation.mode=sampled", "simulation.sample_rate=5000", "controller.gains.suggest.ratio=2")


def cases() -> dict[str, dict[str, dict]]:
    """Every run: group -> label -> {config, sets}."""
    tuned = ("ur5_fj", "panda_fj")
    return {
        "tuned": {f"{c}{suffix}": {"config": f"configs/{c}.yaml", "sets": list(sets)}
                  for c in tuned for suffix, sets in (("", ()), (" from 0", FROM_ZERO))},
        "sampled": {c: {"config": f"configs/sampled/{c}.yaml", "sets": []}
                    for c in ("paper_arm_1khz", "ur5_5khz", "ur5_1khz", "panda_5khz", "panda_1khz")},
        "arms": {a: {"config": f"configs/arms/{a}_fj.yaml", "sets": []} for a in ARMS},
        "arms_from_zero": {a: {"config": f"configs/arms/{a}_fj.yaml", "sets": list(FROM_ZERO)} for a in ARMS},
        "arms_sampled_5k": {a: {"config": f"configs/arms/{a}_fj.yaml", "sets": list(SAMPLED_5K)} for a in ARMS},
    }


def run_case(config: str, sets: list[str]) -> dict:
    """One run's figures, as ``fjdsc run CONFIG --set ...`` gives them."""
    from fjdsc.config import command_overrides, load_experiment
    from fjdsc.experiment.build import build, run

    experiment = load_experiment(ROOT / config, command_overrides(sets))
    _, m = run(build(experiment))
    return {"joints": m.joint_names, "steady_error_ratio": m.steady_max_abs_error_ratio,
            "max_abs_torque": m.max_abs_torque, "torque_to_limit": m.max_abs_torque_to_limit,
            "diverged": m.diverged, "message": m.message if m.diverged else "", "sim_time_s": m.sim_time_s,
            "mode": experiment.raw["simulation"].get("mode", "continuous"),
            "stiffness": experiment.raw["joints"]["stiffness"], "motor_inertia": experiment.raw["joints"]["motor_inertia"]}


def run_all() -> dict:
    data: dict = {"machine": {"date": time.strftime("%Y-%m-%d"), "cores": os.cpu_count(),
                              "load_before": round(os.getloadavg()[0], 2)}}
    for group, runs in cases().items():
        data[group] = {}
        for label, case in runs.items():
            print(f"{group}: {label} ...", flush=True)
            data[group][label] = {**case, **run_case(case["config"], case["sets"])}
    data["machine"]["load_after"] = round(os.getloadavg()[0], 2)
    return data


def _pct(x: float | None) -> str:
    return "—" if x is None else f"{100 * x:.2g} %"


def _worst(values: list[float | None]) -> tuple[int, float | None]:
    known = [(v, i) for i, v in enumerate(values) if v is not None]
    if not known:
        return -1, None
    v, i = max(known)
    return i, v


def _outcome(r: dict) -> str:
    return f"diverged at t = {r['sim_time_s']:.3g} s" if r["diverged"] else "bounded"


def _command(r: dict) -> str:
    return " ".join(["fjdsc run", r["config"], *(f"--set {s}" for s in r["sets"])])


def _row(label: str, r: dict) -> str:
    """A table row: label, outcome, worst steady error / amplitude, worst peak |u| / limit (joint)."""
    if r["diverged"]:
        return f"| {label} | {_outcome(r)} | — | — |"
    _, e = _worst(r["steady_error_ratio"])
    j, u = _worst(r["torque_to_limit"])
    limit = "—" if u is None else f"{u:.3g} ({r['joints'][j]})"
    return f"| {label} | {_outcome(r)} | {_pct(e)} | {limit} |"


_HEAD = ["| run | outcome | steady max error / amplitude (worst joint) | peak \\|u\\| / URDF effort limit (worst joint) |",
         "| --- | --- | --- | --- |"]


def _machine(data: dict) -> str:
    m = data["machine"]
    return (f"Run by `python benchmarks/arm_tables.py --run` ({m['date']}, {m['cores']} cores, load "
            f"{m['load_before']:.2f} before, {m['load_after']:.2f} after); each row reruns with the `fjdsc run` "
            "command of its config (the `--set` overrides are named in the row).")


def render_readme(data: dict) -> str:
    rows = [_row(f"`{k}`", r) for k, r in data["tuned"].items() if "from 0" not in k]
    rows += [_row(f"`arms/{a}_fj`", r) for a, r in data["arms"].items()]
    rows += [_row(f"`sampled/{k}`", r) for k, r in data["sampled"].items() if k != "paper_arm_1khz"]
    return "\n".join([_machine(data), "", *_HEAD, *rows])


def _section(data: dict, group: str, intro: str, label=lambda k: f"`{k}`") -> str:
    return "\n".join([intro, "", *_HEAD, *(_row(label(k), r) for k, r in data[group].items())])


def _compact(values: list[float]) -> str:
    """3000 x3, 1000 x3 for a per-joint list of runs of equal values."""
    out, i = [], 0
    while i < len(values):
        j = i
        while j < len(values) and values[j] == values[i]:
            j += 1
        out.append(f"{values[i]:g}" + (f" ×{j - i}" if j - i > 1 else ""))
        i = j
    return ", ".join(out)


def gains_blocks(data: dict) -> dict[str, str]:
    """docs/gain_selection.md's blocks, by marker name."""
    per_joint = ["| run | steady error / amplitude, per joint | peak \\|u\\| / effort limit (max) |", "| --- | --- | --- |"]
    for k, r in data["sampled"].items():
        errors = "diverged" if r["diverged"] else ", ".join(_pct(e) for e in r["steady_error_ratio"])
        _, u = _worst(r["torque_to_limit"])
        per_joint.append(f"| `{k}` | {errors} | {'—' if u is None or r['diverged'] else f'{u:.2g}'} |")
    kj = ["| arm | K [N.m/rad] | J [kg.m²] |", "| --- | --- | --- |"]
    kj += [f"| {a} | {_compact(r['stiffness'])} | {_compact(r['motor_inertia'])} |" for a, r in data["arms"].items()]
    return {
        "tuned": _section(data, "tuned", _machine(data) + " Continuous mode; `from 0` adds "
                          f"`--set {FROM_ZERO[0]}`, the paper's start:"),
        "sampled": "\n".join([_machine(data), "", *per_joint]),
        "arms-kj": "\n".join(kj),
        "arms": _section(data, "arms", _machine(data) + " Estimates from 50 %, continuous mode:"),
        "arms-from-zero": _section(data, "arms_from_zero", f"From θ̂(0) = 0 (`--set {FROM_ZERO[0]}`):"),
        "arms-sampled": _section(data, "arms_sampled_5k", "Sampled (`--set " + " --set ".join(SAMPLED_5K) + "`):"),
    }


def _markers(name: str) -> tuple[str, str]:
    return f"<!-- arm-tables:{name} (benchmarks/arm_tables.py) -->", f"<!-- arm-tables:{name} end -->"


def blocks(data: dict) -> list[tuple[str, str, str, Path]]:
    """The README's block and docs/gain_selection.md's, rendered from the saved figures."""
    return [(*_markers("readme"), render_readme(data), README),
            *((*_markers(name), text, GAINS_MD) for name, text in gains_blocks(data).items())]


def main() -> int:
    return block_script(__doc__, "run every case and save the figures first", RESULTS, run_all, blocks)


if __name__ == "__main__":
    sys.exit(main())
