"""Steady error and peak torque of the sampled configs with each loop effect alone, and all together.

Usage: ``python benchmarks/loop_effects.py [config ...] [--duration 4]``; prints one table per config
(steady error: max |q − q_d| over the last second, per joint as % of the amplitude; peak:
max |u| per joint over every sample). The typical values and their sources are in ``TYPICAL``.
"""

from __future__ import annotations

import argparse
import json
import time
import warnings

import numpy as np

from fjdsc.config import load_experiment
from fjdsc.errors import FjdscWarning
from fjdsc.experiment import build, run

ONE_COUNT_17 = 2 * np.pi / 2**17  # one count of a 17-bit encoder [rad]


def typical(config: str) -> dict[str, dict]:
    """Each effect at a typical value for the arm of ``config`` (the paper arm has no real drive: scaled values)."""
    ur5 = "ur5" in config
    limit = "urdf" if ur5 else 80.0  # UR5's URDF: 150 / 28 N.m; the paper arm's URDF says 1e4 (no limit)
    coulomb = [4.5, 4.5, 4.5, 0.84, 0.84, 0.84] if ur5 else 0.3  # about 3 % of the rated torque
    viscous = [4.5, 4.5, 4.5, 0.84, 0.84, 0.84] if ur5 else 0.3  # f_c at 1 rad/s [N.m.s/rad]
    payload = {"frame": "tool0", "mass": 2.0} if ur5 else {"frame": "tip", "mass": 0.5}
    encoder = {"link_counts": 2**17, "motor_counts": 2**17 * 100}  # 17-bit, motor side behind 100:1
    return {
        "ideal": {},
        "torque limit": {"actuator": {"torque_limit": limit}},
        **({} if ur5 else {"torque limit 40 N.m": {"actuator": {"torque_limit": 40.0}}}),
        "noise (1 count, 1e-3 rad/s)": {"sensors": {"seed": 1, "noise": {"q": ONE_COUNT_17, "q_m": ONE_COUNT_17 / 100,
                                                                         "dq": 1e-3, "dq_m": 1e-3}}},
        "encoders 17 bit, velocity filtered 200 Hz": {"sensors": {"encoder": encoder, "velocity": "filtered",
                                                                 "velocity_filter_hz": 200.0}},
        "encoders 17 bit, backward difference": {"sensors": {"encoder": encoder, "velocity": "backward_difference"}},
        "encoders 20 bit, backward difference": {"sensors": {"encoder": {"link_counts": 2**20, "motor_counts": 2**20 * 100},
                                                             "velocity": "backward_difference"}},
        "delay 1 sample": {"delay": {"samples": 1}},
        "delay 2 samples": {"delay": {"samples": 2}},
        "friction": {"friction": {"motor_viscous": viscous, "motor_coulomb": coulomb, "coulomb_width": 0.01}},
        "payload": {"mismatch": {"payload": payload}},
        "K -20 %, J +20 %": {"mismatch": {"stiffness_scale": 0.8, "motor_inertia_scale": 1.2}},
        "all (encoders 17 bit, backward difference, delay 1)": {
            "actuator": {"torque_limit": limit},
            "sensors": {"seed": 1, "encoder": encoder, "velocity": "backward_difference"},
            "delay": {"samples": 1},
            "friction": {"motor_viscous": viscous, "motor_coulomb": coulomb, "coulomb_width": 0.01},
            "mismatch": {"payload": payload, "stiffness_scale": 0.8, "motor_inertia_scale": 1.2}},
    }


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
    parser.add_argument("configs", nargs="*", default=["configs/sampled/paper_arm_1khz.yaml", "configs/sampled/ur5_1khz.yaml"])
    parser.add_argument("--duration", type=float, default=4.0)
    parser.add_argument("--json", help="write the numbers to this file")
    args = parser.parse_args()
    out = {}
    for config in args.configs:
        print(f"\n{config} ({args.duration:g} s)")
        print(f"{'effect':45s} {'steady error per joint [% ampl.]':>36s} {'peak |u| [N.m]':>30s}")
        for name, effect in typical(config).items():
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
