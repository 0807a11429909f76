"""What each reference type costs in the compiled loop, beside the paper's sinusoid.

    python benchmarks/bench_reference.py          # measure and save benchmarks/results/bench_reference.json

For each reference type on the paper's arm (the bundled config of that type, or the paper baseline with the
reference replaced), and the Cartesian circle on Panda beside Panda's sinusoid, printed with the machine's load:

- the reference alone: one evaluation of (q_d, q̇_d, q̈_d) on CasADi's virtual machine, as the compiled loop
  evaluates it (µs; mapped over 20,000 times, best of 5);
- the closed loop's right-hand side with that reference (µs per evaluation, mapped over 2,000 states);
- the whole run (``fjdsc.run`` without diagnostics, 5 s simulated, CVODES): wall time, steps, and the
  loop's structure count (a second run of the same type with other numbers builds no new loop).

The pieces (waypoints, move, file, Cartesian) evaluate by one lookup call; their cost is the copy of the
table, so it grows with the number of pieces S far more slowly than a branch per piece would.
"""

from __future__ import annotations

import os
import sys
import time
import warnings
from pathlib import Path

import casadi as ca
import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from saved_data import save  # noqa: E402

from fjdsc.config import load_experiment  # noqa: E402
from fjdsc.errors import FjdscWarning  # noqa: E402
from fjdsc.experiment.build import build, run  # noqa: E402
from fjdsc.simulation.compiled.graph import loop_functions, on_grid, symbolic_ops  # noqa: E402

CONFIGS = ROOT / "configs"
#: label -> (config, overrides): each reference type on the paper's arm; the Cartesian path on Panda beside its sinusoid
CASES: dict[str, tuple[str, dict]] = {
    "sinusoid (paper)": ("paper/baseline", {}),
    "waypoints, 5 via points": ("paper/baseline", {"reference": {
        "type": "waypoints", "times": [0.0, 1.0, 2.0, 3.5, 5.0],
        "positions": [[0.0, 0.0], [0.8, -0.5], [-0.4, 0.6], [0.5, 0.2], [0.0, 0.0]]}}),
    "move, 3 targets (ruckig)": ("paper/baseline", {"reference": {
        "type": "move", "positions": [[0.0, 0.0], [0.8, -0.5], [-0.4, 0.6], [0.0, 0.0]],
        "max_velocity": 2.0, "max_acceleration": 6.0, "max_jerk": 40.0}}),
    "file, 100 Hz recording": ("trajectories/paper_arm_file.yaml", {}),
    "excitation, 5 harmonics": ("trajectories/paper_arm_excitation.yaml", {}),
    "Panda: sinusoid": ("panda_fj.yaml", {}),
    "Panda: cartesian circle (pink IK)": ("trajectories/panda_circle.yaml", {}),
}


def load() -> str:
    one, five, fifteen = os.getloadavg()
    return f"[load {one:.2f} {five:.2f} {fifteen:.2f} on {os.cpu_count()} cores]"


def best_of(fn, repeats: int = 5) -> float:
    """The shortest of ``repeats`` wall times of ``fn()`` [s]."""
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def reference_cost(reference, count: int = 20_000) -> float:
    """µs per evaluation of (q_d, q̇_d, q̈_d) on CasADi's virtual machine (the form the compiled loop holds)."""
    t = ca.SX.sym("t")
    f = ca.Function("reference", [t], [ca.vertcat(*reference.sample(t, symbolic_ops()))]).map(count)
    grid = np.linspace(0.0, 5.0, count)[None, :]
    return best_of(lambda: f(grid)) / count * 1e6


def rhs_cost(setup, count: int = 2_000) -> float:
    """µs per evaluation of the closed loop's right-hand side on ``count`` states along the reference, in the calls
    of ``graph.on_grid`` (p once per call: a map repeating a table-sized p per state measures the copies)."""
    functions = loop_functions(setup.plant, setup.controller, setup.reference, setup.disturbance, setup.effects)
    t = np.linspace(0.0, 5.0, count)
    plant_state = setup.plant.split(setup.x0)
    xc = setup.controller.initial_state(0.0, _measurement(plant_state),
                                        setup.reference.sample(0.0))
    y = np.repeat(np.concatenate([setup.x0, xc])[None, :], count, axis=0)
    cache: dict = {}
    return best_of(lambda: on_grid(functions.rhs, t, y, functions.values, cache)) / count * 1e6


def _measurement(parts):
    from fjdsc.controllers.base import Measurement

    return Measurement(*parts)


def case(label: str, config: str, overrides: dict) -> dict:
    path = config if config.startswith("paper/") else CONFIGS / config
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FjdscWarning)
        setup = build(load_experiment(path, {"simulation": {"duration": 5.0}, **overrides}))
        run(setup, diagnostics=False)  # warm: the loop built and cached
        t0 = time.perf_counter()
        result, metrics = run(setup, diagnostics=False)
        wall = time.perf_counter() - t0
    reference = setup.reference
    row = {
        "type": label,
        "pieces": int(getattr(reference, "pieces", 0)),
        "reference_us": reference_cost(reference),
        "rhs_us": rhs_cost(setup),
        "run_s": wall,
        "steps": int(result.stats.steps),
        "max_error_ratio": float(np.max(np.asarray(metrics.max_abs_error) / np.asarray(metrics.reference_amplitude))),
        "rms_error_ratio": float(np.max(np.asarray(metrics.rms_error) / np.asarray(metrics.reference_amplitude))),
    }
    print(f"  {label:28s} S={row['pieces']:4d}  reference {row['reference_us']:7.3f} us  rhs {row['rhs_us']:7.2f} us"
          f"  run {wall:6.3f} s ({row['steps']} steps)  error / amplitude: max {row['max_error_ratio']:.2e}, "
          f"rms {row['rms_error_ratio']:.2e}")
    return row


def main() -> None:
    print(f"reference types in the compiled loop, paper arm, 5 s simulated {load()}")
    rows = [case(label, *spec) for label, spec in CASES.items()]
    save({"load": os.getloadavg()[0], "cores": os.cpu_count(), "rows": rows}, "bench_reference.json")


if __name__ == "__main__":
    main()
