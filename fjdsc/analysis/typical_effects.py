"""Each loop effect at a typical value for a given arm, as the config sections that switch it on.

The values and their sources (see ``docs/loop_effects.md`` for the definitions; orders of magnitude, not
a particular drive's datasheet):

- Torque limit: the URDF's effort limits (UR5 150 / 28 N.m, Panda 87 / 12 N.m). The paper arm's URDF
  states 10000 N.m, a placeholder; it gets the drive ``docs/real_loop.md`` states for it instead,
  ``PAPER_ARM_DRIVE`` = 170 / 60 N.m (twice the peak torque its reference needs, rounded up to 5 N.m:
  ``fjdsc.analysis.torque.DRIVE_SIZING_FACTOR``).
- Noise: σ of one count of a 17-bit encoder on q (one hundredth of it on q_m, the motor encoder sitting
  behind a 100:1 gear) and 1e-3 rad/s on both velocities.
- Encoders: single-turn absolute encoders of 17 to 20 bits on the joint output; motor encoders of the
  same resolution behind a harmonic drive of ratio 100 (catalogue ratios 50-160), so the motor side,
  reflected to the joint, has 100x the counts. Velocities by backward difference, or by a 200 Hz
  first-order filter.
- Delay: 1 and 2 samples: a loop that computes at sample k and writes on the next bus cycle applies at
  k + 1; a drive that latches the set point on its own cycle adds another.
- Friction: harmonic drives show a Coulomb part of a few percent of the rated torque (Tuttle & Seering,
  IEEE Trans. Robotics and Automation 12(3), 1996; Kircanski & Goldenberg, IJRR 16(2), 1997): 3 % of the
  torque limit above as Coulomb friction [N.m] on the motor, and the same number as viscous friction
  [N.m.s/rad], smoothed over 0.01 rad/s.
- Payload: UR5 2 kg at ``tool0`` (half its rated 5 kg), Panda 1 kg at ``panda_hand_tcp`` (the hand's
  tool centre point, where a grasped object sits; a third of its rated 3 kg), the paper arm 0.5 kg at
  ``tip`` (a point mass at the end of link 2).
- Stiffness and motor inertia: K −20 % and J +20 % (a harmonic drive's stiffness rises with the load,
  piecewise in its catalogue, so ±20 % on K is a modest error; J includes the rotor and wave generator).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from fjdsc.errors import ConfigError
from fjdsc.experiment.build import Setup
from fjdsc.model.urdf_values import PLACEHOLDER_LIMIT  # noqa: F401 (re-exported for the real-loop code)

#: One count of a 17-bit encoder [rad].
ONE_COUNT_17 = 2 * np.pi / 2**17
#: Gear ratio behind which the motor encoder sits (harmonic drives: 50-160).
GEAR_RATIO = 100
#: The drive docs/real_loop.md states for the paper arm, per joint [N.m] (its URDF's 10000 is a placeholder).
PAPER_ARM_DRIVE = (170.0, 60.0)
#: Friction as a fraction of the torque limit (Coulomb [N.m]; the same number as viscous [N.m.s/rad]).
FRICTION_FRACTION = 0.03
#: Payload per arm: (frame, mass [kg]); the first frame the arm has is used.
PAYLOADS = (("tool0", 2.0), ("panda_hand_tcp", 1.0), ("tip", 0.5))
#: The name of the row with every effect on.
ALL = "all"
#: The name of the row with every effect on but the encoders (velocities measured, with the noise).
ALL_MEASURED = "all but the encoders (velocities measured)"


def torque_limit(setup: Setup) -> np.ndarray:
    """The torque limit the effects use, per joint [N.m]: the URDF's, or the paper arm's stated drive.

    Raises:
        ConfigError: the URDF states no limit, or a placeholder, and the arm is not the paper's two-link arm.
    """
    limits = setup.rigid.effort_limits()
    if np.all(np.isfinite(limits)) and np.all(limits < PLACEHOLDER_LIMIT):
        return limits
    if setup.rigid.n == len(PAPER_ARM_DRIVE):
        return np.array(PAPER_ARM_DRIVE)
    raise ConfigError(f"the URDF of {setup.experiment.name!r} states no realistic effort limit ({limits.tolist()} N.m) "
                      "and no drive is stated for it: a typical torque limit needs one", key="robot.urdf")


def payload(setup: Setup) -> dict:
    """The typical payload of the arm: ``{"frame", "mass"}`` for the first frame of ``PAYLOADS`` it has.

    Raises:
        ConfigError: the arm has none of the frames of ``PAYLOADS``.
    """
    names = {f.name for f in setup.rigid.model.frames}
    for frame, mass in PAYLOADS:
        if frame in names:
            return {"frame": frame, "mass": mass}
    raise ConfigError(f"{setup.experiment.name!r} has none of the payload frames {[p[0] for p in PAYLOADS]}",
                      key="mismatch.payload.frame")


def _encoder(bits: int) -> dict:
    return {"link_counts": 2**bits, "motor_counts": 2**bits * GEAR_RATIO}


def typical_effects(setup_or_config: Setup | str | Path) -> dict[str, dict]:
    """Each effect alone, all together, and all but the encoders, at typical values for the arm (sources above).

    Args:
        setup_or_config: a built experiment, or the path of its config.

    Returns:
        Effect name -> the config sections that switch it on (``{}`` for the ideal loop), in table order.
    """
    if not isinstance(setup_or_config, Setup):
        from fjdsc.config import load_experiment
        from fjdsc.experiment.build import build

        setup_or_config = build(load_experiment(setup_or_config))
    limit = [float(v) for v in torque_limit(setup_or_config)]
    friction_value = [round(FRICTION_FRACTION * v, 6) for v in limit]
    load = payload(setup_or_config)
    noise = {"q": ONE_COUNT_17, "q_m": ONE_COUNT_17 / GEAR_RATIO, "dq": 1e-3, "dq_m": 1e-3}
    friction = {"motor_viscous": friction_value, "motor_coulomb": friction_value, "coulomb_width": 0.01}
    stiffness = {"stiffness_scale": 0.8, "motor_inertia_scale": 1.2}
    limits = "/".join(f"{v:g}" for v in dict.fromkeys(limit))
    every = {"actuator": {"torque_limit": limit},
             "sensors": {"seed": 1, "noise": noise, "encoder": _encoder(17), "velocity": "backward_difference"},
             "delay": {"samples": 1}, "friction": friction, "mismatch": {"payload": load, **stiffness}}
    return {
        "ideal": {},
        f"torque limit {limits} N.m": {"actuator": {"torque_limit": limit}},
        "noise (1 count of 17 bit, 1e-3 rad/s)": {"sensors": {"seed": 1, "noise": noise}},
        "encoders 17 bit, backward difference": {
            "sensors": {"encoder": _encoder(17), "velocity": "backward_difference"}
        },
        "encoders 20 bit, backward difference": {
            "sensors": {"encoder": _encoder(20), "velocity": "backward_difference"}
        },
        "encoders 17 bit, filtered 200 Hz": {
            "sensors": {"encoder": _encoder(17), "velocity": "filtered", "velocity_filter_hz": 200.0}
        },
        "delay 1 sample": {"delay": {"samples": 1}},
        "delay 2 samples": {"delay": {"samples": 2}},
        f"friction {'/'.join(f'{v:g}' for v in dict.fromkeys(friction_value))} (N.m, N.m.s/rad)": {
            "friction": friction
        },
        f"payload {load['mass']:g} kg at {load['frame']}": {"mismatch": {"payload": load}},
        "K -20 %, J +20 %": {"mismatch": stiffness},
        ALL: every,
        ALL_MEASURED: {**every, "sensors": {"seed": 1, "noise": noise}},
    }


#: What the row "all" switches on, in words.
ALL_TEXT = (
    "the torque limit, the noise, 17-bit encoders with backward differences, a delay of 1 sample, the friction, "
    "the payload and K −20 %, J +20 %"
)
