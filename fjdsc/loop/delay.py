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

from ..errors import ConfigError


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
        samples: d, the delay in samples (>= 1).
        n: number of joints.

    Raises:
        ConfigError: d not an integer >= 1.
    """

    def __init__(self, samples: int, n: int) -> None:
        if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)) or samples < 1:
            raise ConfigError(f"delay samples must be an integer >= 1, got {samples!r}", key="delay.samples")
        self.samples, self.n = int(samples), int(n)
        self._buffer: np.ndarray | None = None

    def reset(self) -> None:
        """Empty the line; the next ``push`` fills it with its command."""
        self._buffer = None

    def start(self, command: np.ndarray) -> np.ndarray:
        """The buffer of a line started on ``command`` (the first command, repeated d times)."""
        return np.tile(np.asarray(command, dtype=float), self.samples)

    def push(self, command: np.ndarray) -> np.ndarray:
        """The torque to apply now [N.m], given the newest command [N.m] (length n)."""
        command = np.asarray(command, dtype=float)
        if self._buffer is None:
            self._buffer = self.start(command)
        applied, self._buffer = shift(self._buffer, command, self.n, self.samples, np.concatenate)
        return applied.copy()
