"""The metrics of a run's loop effects, in one function the run's metrics are extended with.

- ``saturated_fraction``: per joint, the fraction of recorded samples at the torque limit
  (with ``actuator``);
- ``torque_limit``: the limit used per joint [N.m];
- ``estimate_error``: for a controller that estimates θ1..θ4 (the adaptive DSC), the final
  relative error ‖θ̂_i(T) − θ_i‖ / ‖θ_i‖ per group against the TRUE plant (β of the true
  inertial parameters, K⁻¹, K, J), and ``estimate_error_nominal`` against the nominal one
  the controller was sized from (with ``mismatch`` the two differ);
- ``true_theta``: the true θ1..θ4 stacked (with ``mismatch``).

Nothing is added when every effect is off, so ideal runs keep their metrics.
"""

from __future__ import annotations

import numpy as np

from fjdsc.loop_effects.actuator import saturated_fraction

#: Metric names of the estimate groups, in the order of the DSC's estimate blocks.
GROUPS = ("theta1", "theta2", "theta3", "theta4")


def true_theta(setup) -> list[np.ndarray]:
    """The true (β, K⁻¹, K, J) of the simulated plant of a ``Setup`` (``fjdsc.experiment.build``)."""
    plant = setup.plant
    beta = setup.base.from_standard(plant.rigid.standard_parameters())
    return [beta, *plant.nominal_theta()]


def _relative_errors(final: np.ndarray, truth: list[np.ndarray]) -> dict[str, float]:
    out, start = {}, 0
    for name, value in zip(GROUPS, truth):
        est = final[start : start + len(value)]
        start += len(value)
        out[name] = float(np.linalg.norm(est - value) / max(np.linalg.norm(value), 1e-300))
    return out


def loop_metrics(setup, result) -> dict:
    """The loop effects' metrics of a run of ``setup`` (``fjdsc.experiment.build.Setup``); {} with every effect off."""
    effects, nominal_plant = setup.effects, setup.nominal_plant
    mismatch = setup.experiment.config.mismatch is not None
    friction = getattr(setup.plant, "friction", None) is not None
    if not ((effects is not None and effects.active) or mismatch or friction):
        return {}
    out: dict = {}
    if effects is not None and effects.torque_limit is not None:
        out["torque_limit"] = effects.torque_limit.tolist()
        out["saturated_fraction"] = saturated_fraction(result.u, effects.torque_limit).tolist()
    truth = true_theta(setup)
    if mismatch:
        out["true_theta"] = np.concatenate(truth).tolist()
    size = sum(len(v) for v in truth)
    theta_hat = np.asarray(result.theta_hat)
    if theta_hat.ndim == 2 and theta_hat.shape[1] == size and len(theta_hat):
        final = theta_hat[-1]
        out["estimate_error"] = _relative_errors(final, truth)
        if nominal_plant is not None and mismatch:
            nominal = [setup.base.nominal, *nominal_plant.nominal_theta()]
            out["estimate_error_nominal"] = _relative_errors(final, nominal)
    return out
