"""Steady error and peak torque of the sampled configs with each loop effect alone, and all together.

Usage: ``python benchmarks/loop_effects.py [config ...] [--duration 4]``; prints one table per config
(steady error: max |q − q_d| over the last second, per joint as % of the amplitude; peak:
max |u| per joint over every sample). The typical values and their sources are in
``fjdsc.analysis.typical_effects``.
"""

from __future__ import annotations

import argparse
import json
import time
import warnings

import numpy as np

from fjdsc.analysis.typical_effects import typical_effects
from fjdsc.config import load_experiment
from fjdsc.errors import FjdscWarning
from fjdsc.experiment.build import build, run


def measure(config: str, effect: dict, duration: float) -> dict:
    """One run's steady error [% of amplitude, per joint], peak torque [N.m] and wall time [s]."""
    t0 = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FjdscWarning)
        setup = build(load_experiment(config, {**effect, "simulation": {"duration": duration}}))
    result, metrics = run(setup)
    amplitude = setup.reference.amplitude_per_joint()
    last = result.t >= result.t[-1] - 1.0
    steady = np.max(np.abs(result.q - result.q_d)[last], axis=0) / amplitude * 100
    loop = metrics.to_json().get("loop", {})
    return {"diverged": result.diverged, "message": result.message, "steady_error_pct": steady.tolist(),
            "peak_torque": result.peak_abs_torque.tolist(), "saturated_fraction": loop.get("saturated_fraction"),
            "estimate_error": loop.get("estimate_error"), "wall_s": time.perf_counter() - t0}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("configs", nargs="*",
                        default=["configs/sampled/paper_arm_1khz.yaml", "configs/sampled/ur5_1khz.yaml"])
    parser.add_argument("--duration", type=float, default=4.0)
    parser.add_argument("--json", help="write the numbers to this file")
    args = parser.parse_args()
    out = {}
    for config in args.configs:
        print(f"\n{config} ({args.duration:g} s)")
        print(f"{'effect':45s} {'steady error per joint [% ampl.]':>36s} {'peak |u| [N.m]':>30s}")
        for name, effect in typical_effects(config).items():
            m = measure(config, effect, args.duration)
            out.setdefault(config, {})[name] = {"sections": effect, **m}
            steady = "diverged: " + m["message"][-28:] if m["diverged"] else np.array2string(
                np.array(m["steady_error_pct"]), precision=3)
            print(f"{name:45s} {steady:>36s} {np.array2string(np.array(m['peak_torque']), precision=3):>30s}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(out, f, indent=1, default=float)


if __name__ == "__main__":
    main()
