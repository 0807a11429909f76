"""A real arm's loop: the effects between the control law and the plant, and the plant's own departures.

- ``actuator``: torque saturation (``saturate``, the ``torque_limit`` key);
- ``sensors``: noise, encoder quantisation, velocity estimation (``Sensors``);
- ``delay``: the torque of sample k applied at k + d (``DelayLine``);
- ``friction``: motor- and link-side friction of the plant (``Friction``);
- ``mismatch``: the true plant against the nominal one (``true_plant``);
- ``payload``: a payload picked up and released during the run (``PayloadPlant``);
- ``effects``: what a run applies between law and plant (``LoopEffects``).

Each works from a user's own loop as well as from ``simulate``; see
``examples/real_loop_effects.py``. Their figures are computed by ``fjdsc.runs.loop_metrics``.
"""

from fjdsc.loop_effects.actuator import saturate, saturated_fraction, torque_limits
from fjdsc.loop_effects.delay import DelayLine
from fjdsc.loop_effects.effects import LoopEffects
from fjdsc.loop_effects.friction import Friction
from fjdsc.loop_effects.mismatch import true_plant, with_payload
from fjdsc.loop_effects.payload import Payload, PayloadPlant, holding
from fjdsc.loop_effects.sensors import Sensors

__all__ = ["DelayLine", "Friction", "LoopEffects", "Payload", "PayloadPlant", "Sensors", "holding", "saturate",
           "saturated_fraction", "torque_limits", "true_plant", "with_payload"]
