"""Write configs/trajectories/data/paper_arm_recorded.csv, a recorded-looking trajectory of the paper's arm.

A smooth random motion (seed 2026): per joint a sum of six sinusoids of random frequency (0.15-0.9 Hz),
phase and amplitude, scaled to a peak of 0.9 rad, started from rest at q = 0 by the quintic smoothstep over
the first 0.8 s (the paper's initial posture, so the arm starts on the path). Sampled at 100 Hz over 6 s and
written as a recording would be: ``t`` and one column per joint, named by the arm's joint names, positions
only [rad], rounded to 1 µrad. ``configs/trajectories/paper_arm_file.yaml`` tracks it
(``reference.type: file``). Run: ``python examples/make_recorded_trajectory.py``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "configs" / "trajectories" / "data" / "paper_arm_recorded.csv"
RATE, DURATION, SEED = 100.0, 6.0, 2026  # [Hz], [s]
PEAK, RAMP, TONES = 0.9, 0.8, 6  # [rad], [s], sinusoids per joint


def recorded_motion(joints: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """(t, q): the times (m,) [s] and the positions (m, joints) [rad] of the smooth random motion."""
    from fjdsc.reference import smoothstep5

    t = np.arange(round(DURATION * RATE) + 1) / RATE
    frequency = rng.uniform(0.15, 0.9, (TONES, joints))
    phase = rng.uniform(0.0, 2.0 * np.pi, (TONES, joints))
    amplitude = rng.uniform(0.3, 1.0, (TONES, joints)) / np.arange(1, TONES + 1)[:, None]
    motion = (amplitude * np.sin(2.0 * np.pi * frequency * t[:, None, None] + phase)).sum(axis=1)
    motion -= motion[0]  # from q = 0
    motion *= PEAK / np.abs(motion).max(axis=0)
    start, _, _ = smoothstep5(np.clip(t / RAMP, 0.0, 1.0))
    return t, np.round(motion * start[:, None], 6) + 0.0  # + 0.0: no -0.000000 in the file


def main() -> None:
    from fjdsc.config import load_experiment
    from fjdsc.model.rigid import load_robot

    joints = load_robot(load_experiment(ROOT / "configs" / "paper" / "baseline.yaml").robot).joint_names
    t, q = recorded_motion(len(joints), np.random.default_rng(SEED))
    OUT.parent.mkdir(parents=True, exist_ok=True)
    header = ",".join(("t", *joints))
    rows = "\n".join(",".join([f"{ti:.2f}", *(f"{v:.6f}" for v in qi)]) for ti, qi in zip(t, q))
    OUT.write_text(f"{header}\n{rows}\n")
    print(f"{OUT.relative_to(ROOT)}: {len(t)} rows at {RATE:g} Hz over {t[-1]:g} s, joints {', '.join(joints)}, "
          f"range {np.round(q.min(axis=0), 3).tolist()} .. {np.round(q.max(axis=0), 3).tolist()} rad")


if __name__ == "__main__":
    main()
