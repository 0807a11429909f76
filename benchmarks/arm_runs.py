"""Tracking on the bundled arms, continuous and sampled, for the README and docs/gain_selection.md.

    python benchmarks/arm_runs.py   # run every case below (as fjdsc run does) and save the figures

Each case is a bundled config and the ``--set`` overrides that make it; the saved figures
(``benchmarks/results/arms.json``, rendered by ``python tools/docs.py --write``) are per joint: the
last-second max error over the amplitude, the peak motor torque and its ratio to the URDF's effort limit,
with the divergence message when a run diverged. ``tests/docs/test_readme.py`` reruns one case, so the
tables cannot drift.
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

from saved_data import save

ROOT = Path(__file__).resolve().parent.parent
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
            "stiffness": experiment.raw["joints"]["stiffness"],
            "motor_inertia": experiment.raw["joints"]["motor_inertia"]}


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


def main() -> int:
    save(run_all(), "arms.json", ensure_ascii=False)
    return 0


if __name__ == "__main__":
    sys.exit(main())
