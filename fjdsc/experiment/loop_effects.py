"""From an experiment's loop-effect sections to the true plant and the ``LoopEffects`` of its run.

Every error is a ``ConfigError`` naming the file and the dotted key
(``sensors.noise.q``, ``mismatch.payload.frame``, ...).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from fjdsc.errors import ConfigError
from fjdsc.experiment.sizing import vector_for_joints
from fjdsc.loop_effects import Friction, LoopEffects, Payload, Sensors, holding, torque_limits, true_plant
from fjdsc.plant import FlexibleJointPlant

#: The sections that act per sample, refused in continuous mode.
PER_SAMPLE = ("sensors", "delay")


def _keyed(exp, key: str, build):
    """``build()``, a ConfigError from it named with ``key`` (or the key it names) and its source."""
    try:
        return build()
    except ConfigError as e:
        named = e.key if e.key and e.key.startswith(key) else key
        message = str(e).split(": ", 1)[1] if e.key and str(e).startswith(e.key + ": ") else str(e)
        raise ConfigError(message, source=exp.source_of(named), key=named) from e


def loop_parts(exp, nominal: FlexibleJointPlant) -> tuple[FlexibleJointPlant, LoopEffects]:
    """The true plant (mismatch, payload, friction) and the effects between law and plant of experiment ``exp``.

    Args:
        exp: the checked ``Experiment``.
        nominal: the plant of the config's arm, K and J (the controller is sized from it).

    Raises:
        ConfigError: sensors or delay in continuous mode, ``torque_limit: urdf`` on an arm without
            effort limits, an unknown payload frame (``mismatch.payload``, ``payload``), a payload released before
            it is picked up, or a value of the wrong size.
    """
    cfg, n = exp.config, nominal.n

    def joints(section: str, name: str) -> np.ndarray:
        key = f"{section}.{name}"
        return vector_for_joints(getattr(getattr(cfg, section), name), n, exp.source_of(key), key)

    for key in PER_SAMPLE:
        if getattr(cfg, key) is not None and exp.options.mode != "sampled":
            raise ConfigError(
                "acts per control sample: use simulation.mode: sampled", source=exp.source_of(key), key=key
            )
    plant = nominal
    if (m := cfg.mismatch) is not None:
        payload = None if m.payload is None else m.payload.model_dump()
        scales = [joints("mismatch", k) for k in ("link_mass_scale", "stiffness_scale", "motor_inertia_scale")]
        plant = _keyed(exp, "mismatch", lambda: true_plant(nominal, payload, *scales))
    if (p := cfg.payload) is not None:
        carried = _keyed(exp, "payload", lambda: Payload.at_frame(
            plant.rigid, p.frame, p.mass, p.offset, p.inertia, p.pick_up, p.release, p.transition))
        plant = holding(plant, carried)
    if cfg.friction is not None:
        values = [joints("friction", k) for k in ("motor_viscous", "motor_coulomb", "coulomb_width", "link_viscous")]
        friction = _keyed(exp, "friction", lambda: Friction.per_joint(n, *values))
        plant = dataclasses.replace(plant, friction=friction)
    effects = LoopEffects()
    if (a := cfg.actuator) is not None:
        if a.torque_limit != "urdf":
            joints("actuator", "torque_limit")
        effects.torque_limit = _keyed(exp, "actuator.torque_limit",
                                      lambda: torque_limits(a.torque_limit, n, nominal.rigid.effort_limits()))
    if (s := cfg.sensors) is not None:
        noise = s.noise.model_dump() if s.noise is not None else None
        enc = s.encoder
        effects.sensors = _keyed(
            exp,
            "sensors",
            lambda: Sensors(
                n,
                1.0 / exp.options.sample_rate,
                noise,
                enc.link_counts if enc else None,
                enc.motor_counts if enc else None,
                s.velocity,
                s.velocity_filter_hz,
                s.seed,
            ),
        )
    if (d := cfg.delay) is not None:
        effects.delay = d.samples
    return plant, effects
