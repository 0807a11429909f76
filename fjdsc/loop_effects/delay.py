"""A loop delay of d samples: the torque computed at sample k is applied at sample k + d.

Before the first command has gone through the line, the line holds the first
command (as if the loop had been running at rest before t = 0): the applied
torque at sample k is u_cmd[max(k − d, 0)].

The shift is written once (``shift``) for numpy arrays and CasADi expressions;
``DelayLine`` keeps the buffer for a user's loop.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from fjdsc.validation.runtime import MAX_JOINTS, checked, real_array, whole_number

#: Longest delay line [samples]: 1 s at 1 kHz, 10 ms at 100 kHz, far beyond a real loop's few samples. The line
#: holds d commands, and the compiled sampled loop carries them in its state, so its graph grows with d: 10^4
#: samples took gigabytes to build on the paper arm, 10^9 would need 15 GB for the line alone.
MAX_DELAY_SAMPLES = 1_000


def shift(buffer: Any, command: Any, n: int, d: int, cat) -> tuple[Any, Any]:
    """(applied torque, new buffer) for a new command; ``buffer`` holds the last d commands, oldest first.

    Args:
        buffer: the d pending commands stacked, length d n.
        command: the newest command, length n [N.m].
        n: number of joints.
        d: the delay in samples (>= 1).
        cat: concatenation of column vectors (``np.concatenate`` of a list, or ``casadi.vertcat(*parts)``).
    """
    return buffer[:n], cat([buffer[n : d * n], command])


class DelayLine:
    """The delay line of a user's loop: ``push`` each computed torque, apply what it returns.

    Args:
        samples: d, the delay in samples, an integer in [1, ``MAX_DELAY_SAMPLES``].
        n: number of joints, an integer in [1, ``MAX_JOINTS``].

    Raises:
        ConfigError: d or n not an integer in its range (naming ``samples`` or ``n``).
    """

    def __init__(self, samples: int, n: int) -> None:
        self.samples = checked(whole_number, samples, 1, MAX_DELAY_SAMPLES, owner="DelayLine", name="samples",
                               expected=f"an integer in [1, {MAX_DELAY_SAMPLES:,}] (samples)")
        self.n = checked(whole_number, n, 1, MAX_JOINTS, owner="DelayLine", name="n",
                         expected=f"a number of joints in [1, {MAX_JOINTS:,}]")
        self._buffer: np.ndarray | None = None

    def reset(self) -> None:
        """Empty the line; the next ``push`` fills it with its command."""
        self._buffer = None

    def start(self, command: np.ndarray) -> np.ndarray:
        """The buffer of a line started on ``command`` (the first command, repeated d times)."""
        return np.tile(np.asarray(command, dtype=float), self.samples)

    def push(self, command: np.ndarray) -> np.ndarray:
        """The torque to apply now [N.m], given the newest command [N.m] (length n).

        Raises:
            MeasurementError: a command that is not n finite real numbers (naming ``command``); the line
                is left as it was.
        """
        command = checked(real_array, command, (self.n,), owner="DelayLine.push", name="command", sample=True,
                          expected=f"{self.n} finite real numbers [N.m] (shape ({self.n},))")
        if self._buffer is None:
            self._buffer = self.start(command)
        applied, self._buffer = shift(self._buffer, command, self.n, self.samples, np.concatenate)
        return applied.copy()
