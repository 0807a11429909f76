"""What a real arm measures: noisy, quantised positions, and velocities measured or estimated from them.

At sample k, with plant state x = (q, q̇, q_m, q̇_m) and noise n_k (seeded, drawn in numpy):

- positions: ``p = Q_Δ(q + n_q)`` and ``Q_Δm(q_m + n_qm)``, with the encoder grid
  ``Q_Δ(v) = Δ floor(v / Δ + 1/2)``, Δ = 2π / counts per revolution (no grid without
  an encoder);
- velocities: ``measured`` (q̇ + n_dq, q̇_m + n_dqm), or estimated from the measured
  positions: ``backward_difference`` v_k = (p_k − p_(k−1)) / h, or ``filtered``, the
  backward difference through a first-order low-pass of corner f_c [Hz]:
  v_k = v_(k−1) + a (d_k − v_(k−1)), a = 1 − exp(−2π f_c h); the noise of dq, dq_m is
  added to the estimate. An estimator starts at the true velocity at k = 0 (as if it
  had run at rest before).

Motor encoders count on the motor shaft; q_m is reflected to the joint, so a motor
encoder of N counts behind a gear of ratio r is ``motor_counts: N r``.

The noise of sample k comes from numpy's generator seeded with (seed, k // BLOCK):
any sample's noise can be drawn again, so every engine and every rerun sees the
same sequence. ``step`` is written once for numpy arrays and CasADi expressions.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..checks import per_joint
from ..errors import ConfigError, MeasurementError

VELOCITY_MODES = ("measured", "backward_difference", "filtered")
#: Samples of noise drawn per generator.
BLOCK = 1024


class Sensors:
    """The sensors of an arm with n joints, read every h seconds.

    Args:
        n: number of joints.
        sample_period: h [s].
        noise: standard deviation per signal, ``{"q": σ, "dq": σ, "q_m": σ, "dq_m": σ}`` [rad, rad/s],
            each one number or n; left out, 0.
        link_counts: link encoder counts per revolution (one number or n), or None (no grid).
        motor_counts: motor encoder counts per revolution of q_m (one or n), or None.
        velocity: ``measured``, ``backward_difference`` or ``filtered``.
        velocity_filter_hz: f_c of ``filtered`` [Hz].
        seed: seed of the noise.

    Raises:
        ConfigError: a negative noise, counts <= 0, an unknown velocity mode, or ``filtered``
            without a positive corner frequency; the key is named (``sensors.noise.q``, ...).
    """

    #: Not numbers of the compiled loop (the noise is its input; the rest is a user loop's state): out of its key.
    graph_ignored = ("seed", "sigma", "_blocks", "_k", "_est")

    def __init__(self, n: int, sample_period: float, noise: dict | None = None, link_counts: Any = None,
                 motor_counts: Any = None, velocity: str = "measured", velocity_filter_hz: float | None = None,
                 seed: int = 0) -> None:
        self.n, self.h, self.seed = int(n), float(sample_period), int(seed)
        noise = dict(noise or {})
        unknown = set(noise) - {"q", "dq", "q_m", "dq_m"}
        if unknown:
            raise ConfigError(f"unknown signal(s) {sorted(unknown)}; expected q, dq, q_m, dq_m", key="sensors.noise")
        sigma = []
        for name in ("q", "dq", "q_m", "dq_m"):
            arr = _per_joint(noise.get(name, 0.0), n, f"sensors.noise.{name}", "rad or rad/s")
            if np.any(arr < 0):
                raise ConfigError(f"a standard deviation must be >= 0, got {arr.tolist()}", key=f"sensors.noise.{name}")
            sigma.append(arr)
        self.sigma = np.concatenate(sigma)
        self.resolution = [None if c is None else 2.0 * np.pi / _per_joint(c, n, f"sensors.encoder.{key}", "counts/rev",
                                                                              positive=True)
                           for c, key in ((link_counts, "link_counts"), (motor_counts, "motor_counts"))]
        if velocity not in VELOCITY_MODES:
            raise ConfigError(f"unknown velocity {velocity!r}; expected one of {', '.join(VELOCITY_MODES)}",
                              key="sensors.velocity")
        self.velocity = velocity
        if velocity == "filtered":
            if velocity_filter_hz is None or not velocity_filter_hz > 0:
                raise ConfigError(f"velocity: filtered needs a corner frequency > 0 [Hz], got {velocity_filter_hz!r}",
                                  key="sensors.velocity_filter_hz")
            self.filter_gain = 1.0 - float(np.exp(-2.0 * np.pi * velocity_filter_hz * self.h))
        self._blocks: dict[int, np.ndarray] = {}
        self._k: int | None = None
        self._est: np.ndarray | None = None

    # -- the noise ------------------------------------------------------------------
    def noise(self, k: int) -> np.ndarray:
        """The noise of sample k, length 4 n (q, q̇, q_m, q̇_m) [rad, rad/s]."""
        return self.noise_rows(k, 1)[0]

    def noise_rows(self, first: int, count: int) -> np.ndarray:
        """The noise of samples first .. first + count − 1, shape (count, 4 n)."""
        if not np.any(self.sigma):
            return np.zeros((count, 4 * self.n))
        rows = []
        for b in range(first // BLOCK, (first + count - 1) // BLOCK + 1):
            if b not in self._blocks:
                if len(self._blocks) > 64:
                    self._blocks.clear()
                draw = np.random.default_rng((self.seed, b)).standard_normal((BLOCK, 4 * self.n))
                self._blocks[b] = draw * self.sigma
            rows.append(self._blocks[b])
        start = first - (first // BLOCK) * BLOCK
        return np.vstack(rows)[start : start + count]

    # -- the measurement, written once for numpy and CasADi ---------------------------
    @property
    def estimator_size(self) -> int:
        """Length of the estimator state carried from sample to sample (0 for measured velocities)."""
        return 0 if self.velocity == "measured" else 4 * self.n

    def positions(self, x: Any, noise: Any, lib: Any = np) -> tuple[Any, Any]:
        """The measured (q, q_m): noisy, on the encoder grids."""
        n = self.n
        out = []
        for i, res in ((0, self.resolution[0]), (2, self.resolution[1])):
            v = x[i * n : (i + 1) * n] + noise[i * n : (i + 1) * n]
            if res is not None:
                d = res if lib is np else lib.DM(res)
                v = d * lib.floor(v / d + 0.5)
            out.append(v)
        return out[0], out[1]

    def start(self, x: Any, noise: Any, lib: Any = np) -> tuple[list, Any]:
        """(measurement [q, q̇, q_m, q̇_m], estimator state) at the first sample: velocities start true."""
        n = self.n
        q, q_m = self.positions(x, noise, lib)
        v = [x[n : 2 * n], x[3 * n : 4 * n]]
        meas = [q, v[0] + noise[n : 2 * n], q_m, v[1] + noise[3 * n : 4 * n]]
        return meas, self._estimator(q, q_m, v[0], v[1], lib)

    def step(self, x: Any, noise: Any, est: Any, lib: Any = np) -> tuple[list, Any]:
        """(measurement, estimator state) at a later sample, from the estimator state of the one before."""
        n = self.n
        q, q_m = self.positions(x, noise, lib)
        if self.velocity == "measured":
            v = [x[n : 2 * n], x[3 * n : 4 * n]]
        else:
            diff = [(q - est[:n]) / self.h, (q_m - est[n : 2 * n]) / self.h]  # backward difference
            if self.velocity == "filtered":
                a = self.filter_gain
                diff = [est[(2 + i) * n : (3 + i) * n] + a * (diff[i] - est[(2 + i) * n : (3 + i) * n]) for i in (0, 1)]
            v = diff
        meas = [q, v[0] + noise[n : 2 * n], q_m, v[1] + noise[3 * n : 4 * n]]
        return meas, self._estimator(q, q_m, v[0], v[1], lib)

    def _estimator(self, q, q_m, v, v_m, lib):
        if self.velocity == "measured":
            return np.zeros(0) if lib is np else lib.DM.zeros(0, 1)
        return np.concatenate([q, q_m, v, v_m]) if lib is np else lib.vertcat(q, q_m, v, v_m)

    # -- a user's loop ----------------------------------------------------------------
    def reset(self) -> None:
        """Forget the estimator; the next ``measure`` starts it afresh."""
        self._k, self._est = None, None

    def measure(self, x: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(q, q̇, q_m, q̇_m) as measured at sample k from the plant state x; call with k = 0, 1, 2, ...

        Raises:
            MeasurementError: k is not the sample after the last one measured (the estimator needs them in order).
        """
        x = np.asarray(x, dtype=float)
        if k == 0 or self._k is None:
            if k != 0:
                raise MeasurementError(f"the first measurement must be at sample 0, got {k}", name="k")
            meas, self._est = self.start(x, self.noise(0))
        elif k != self._k + 1:
            raise MeasurementError(f"measure samples in order: expected sample {self._k + 1}, got {k}", name="k")
        else:
            meas, self._est = self.step(x, self.noise(k), self._est)
        self._k = k
        return tuple(np.array(m, dtype=float) for m in meas)


def _per_joint(value: Any, n: int, key: str, unit: str, positive: bool = False) -> np.ndarray:
    """``checks.per_joint`` with the key named in its error."""
    try:
        return per_joint(value, n, key, unit, positive=positive)
    except ConfigError as e:
        raise ConfigError(str(e), key=key) from e
