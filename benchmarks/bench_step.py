"""Cost of one ``Controller.step``: fjdsc's AdaptiveDSC (the law's compiled C form) against the plain twin.

For the paper's two-link arm, UR5 and Panda (their configs: gains, K, J,
reference), both controllers are stepped through the same 1 kHz sequence of
measurements (the reference path plus a small deterministic wobble, the
reference passed in), and each call is timed on its own. Printed per arm:
median and 99th-percentile microseconds per step, the ratio plain / fast, and
the largest difference in u between the two (relative to max |u|), which must
stay at round-off. Then the wall time per simulated second of the paper's
continuous-time run and of the two arm configs (default engine).
``bench_loop.py`` has the full side-by-side comparison.

Run from the checkout:  python benchmarks/bench_step.py [--steps 3000] [--no-runs]
"""

from __future__ import annotations

import argparse
import gc
import sys
import time
from pathlib import Path

import numpy as np

from fjdsc.config import load_experiment
from fjdsc.experiment.build import build, run

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from tests.oracles.paper_dsc import PlainDSC  # noqa: E402  (the plain twin of the tests)

CONFIGS = Path(__file__).resolve().parent.parent / "configs"
ARMS = {"paper (2 DoF)": CONFIGS / "paper" / "baseline.yaml",
        "ur5 (6 DoF)": CONFIGS / "ur5_fj.yaml",
        "panda (7 DoF)": CONFIGS / "panda_fj.yaml"}


def inputs(setup, steps: int, rate: float = 1000.0):
    """(t, q, dq, q_m, dq_m, (q_d, dq_d, ddq_d)) per sample: the reference path with a wobble."""
    n = setup.rigid.n
    K = setup.plant.stiffness
    out = []
    for k in range(steps):
        t = k / rate
        q_d, dq_d, ddq_d = setup.reference.sample(t)
        wobble = 1e-3 * np.sin(7.0 * t + np.arange(n))
        q, dq = q_d + wobble, dq_d + 7e-3 * np.cos(7.0 * t + np.arange(n))
        q_m = q + setup.rigid.gravity(q) / K
        out.append((t, q, dq, q_m, dq.copy(), (q_d, dq_d, ddq_d)))
    return out


def time_steps(controller, samples) -> tuple[np.ndarray, np.ndarray]:
    """Microseconds per ``step`` call, and the torques."""
    controller.reset()
    times, torques = np.empty(len(samples)), []
    gc.disable()
    try:
        for i, (t, q, dq, q_m, dq_m, ref) in enumerate(samples):
            start = time.perf_counter_ns()
            u = controller.step(t, q, dq, q_m, dq_m, reference=ref)
            times[i] = time.perf_counter_ns() - start
            torques.append(u)
    finally:
        gc.enable()
    return times / 1e3, np.array(torques)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=3000, help="samples per controller (default 3000)")
    parser.add_argument("--no-runs", action="store_true", help="skip the closed-loop wall-time runs")
    args = parser.parse_args()

    print(f"{'arm':15s} {'fast median':>12s} {'fast p99':>9s} {'plain median':>13s} {'plain p99':>10s} "
          f"{'ratio':>6s}  max|du|/max|u|")
    for name, path in ARMS.items():
        setup = build(load_experiment(path))
        c = setup.controller
        plain = PlainDSC(c.rigid, c.base, c.gains, c.theta_hat0, c.reference)
        samples = inputs(setup, args.steps)
        warm = samples[: min(200, len(samples))]
        time_steps(c, warm), time_steps(plain, warm)
        fast_t, fast_u = time_steps(c, samples)
        plain_t, plain_u = time_steps(plain, samples)
        skip = min(100, len(samples) // 10)  # the first call also starts the filters
        f, p = fast_t[skip:], plain_t[skip:]
        diff = np.max(np.abs(fast_u - plain_u)) / np.max(np.abs(plain_u))
        print(f"{name:15s} {np.median(f):10.1f}us {np.percentile(f, 99):7.1f}us {np.median(p):11.1f}us "
              f"{np.percentile(p, 99):8.1f}us {np.median(p) / np.median(f):6.1f}  {diff:.1e}")

    if args.no_runs:
        return
    print("\nclosed loop, continuous mode (default engine), wall time per simulated second:")
    for name, path, duration in (("paper baseline", CONFIGS / "paper" / "baseline.yaml", 5.0),
                                 ("ur5_fj", ARMS["ur5 (6 DoF)"], 4.0), ("panda_fj", ARMS["panda (7 DoF)"], 4.0)):
        setup = build(load_experiment(path, {"simulation": {"duration": duration}}))
        _, metrics = run(setup)
        print(f"  {name:15s} {metrics.wall_time_s / metrics.sim_time_s:.2f} s per s "
              f"({metrics.wall_time_s:.2f} s for {metrics.sim_time_s:g} s, {metrics.solver.nfev} law+plant "
              f"evaluations, {metrics.solver.njev} Jacobians)")


if __name__ == "__main__":
    main()
