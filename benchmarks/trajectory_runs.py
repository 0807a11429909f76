"""Tracking of every bundled trajectory (configs/trajectories/) beside the sinusoid on the same arm.

    python benchmarks/trajectory_runs.py   # run each config as `fjdsc run CONFIG` does and save the figures

Saved in ``benchmarks/results/trajectories.json`` (rendered into README.md by ``python tools/docs.py --write``):
per run the reference type, the worst joint's max and RMS tracking error over the trajectory's own
amplitude (half its range), the peak motor torque over the URDF's effort limit, the wall time of the run
and the machine's load. ``tests/docs/test_readme.py`` reruns one saved row, so the table cannot drift.
"""

from __future__ import annotations

import os
import sys
import time
import warnings
from pathlib import Path

from saved_data import save

ROOT = Path(__file__).resolve().parent.parent
#: label -> config, the sinusoid runs each trajectory is set beside (same arm, same gain procedure)
SINUSOIDS = {"paper/baseline": "configs/paper/baseline.yaml", "ur5_fj": "configs/ur5_fj.yaml",
             "panda_fj": "configs/panda_fj.yaml"}


def run_case(config: str) -> dict:
    """One run's figures, as ``fjdsc run CONFIG`` gives them."""
    import numpy as np

    from fjdsc.config import load_experiment
    from fjdsc.errors import FjdscWarning
    from fjdsc.experiment.build import build, run

    experiment = load_experiment(ROOT / config)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FjdscWarning)
        setup = build(experiment)
        t0 = time.perf_counter()
        _, m = run(setup)
        wall = time.perf_counter() - t0
    amplitude = np.asarray(m.reference_amplitude)
    moving = amplitude > 1e-6  # a joint the trajectory does not move has no relative error
    ratio = lambda e: float(np.max(np.asarray(e)[moving] / amplitude[moving]))  # noqa: E731
    limits = [r for r in m.max_abs_torque_to_limit if r is not None]
    return {"config": config, "type": experiment.raw["reference"].get("type", "sinusoid"),
            "robot": experiment.raw["robot"].get("name") or experiment.raw["robot"].get("urdf"),
            "duration_s": m.sim_time_s, "diverged": m.diverged, "message": m.message if m.diverged else "",
            "max_error_ratio": ratio(m.max_abs_error), "rms_error_ratio": ratio(m.rms_error),
            "max_abs_error": float(np.max(m.max_abs_error)),
            "steady_max_abs_error": float(np.max(m.steady_max_abs_error)),
            "amplitude": m.reference_amplitude, "joints": m.joint_names,
            "torque_to_limit": max(limits) if limits else None, "wall_time_s": wall,
            "rtol": setup.experiment.options.rtol}


def cases() -> dict[str, str]:
    """label -> config: every trajectory config, then the sinusoids they are set beside."""
    found = {f"trajectories/{p.stem}": str(p.relative_to(ROOT)) for p in sorted((ROOT / "configs" / "trajectories")
                                                                                 .glob("*.yaml"))}
    return {**found, **SINUSOIDS}


def main() -> int:
    data: dict = {"machine": {"date": time.strftime("%Y-%m-%d"), "cores": os.cpu_count(),
                              "load_before": round(os.getloadavg()[0], 2)}, "runs": {}}
    for label, config in cases().items():
        print(f"{label} ...", flush=True)
        data["runs"][label] = run_case(config)
    data["machine"]["load_after"] = round(os.getloadavg()[0], 2)
    save(data, "trajectories.json", ensure_ascii=False)
    return 0


if __name__ == "__main__":
    sys.exit(main())
