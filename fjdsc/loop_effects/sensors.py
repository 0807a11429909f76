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

from fjdsc.errors import ConfigError, MeasurementError, quoted
from fjdsc.validation.arguments import per_joint
from fjdsc.validation.runtime import MAX_INDEX, MAX_JOINTS, Refused, checked, positive_number, real_array, whole_number

VELOCITY_MODES = ("measured", "backward_difference", "filtered")
#: Samples of noise drawn per generator.
BLOCK = 1024
#: Most rows one ``noise_rows`` call draws (the sampled engine asks for a chunk at a time).
MAX_ROWS = 1_000_000


class Sensors:
    """The sensors of an arm with n joints, read every h seconds.

    Args:
        n: number of joints.
        sample_period: h [s].
        noise: standard deviation per signal, ``{"q": σ, "dq": σ, "q_m": σ, "dq_m": σ}`` [rad, rad/s],
            each one number or n; left out, 0.
        link_counts: link encoder counts per revolution, >= 1 (one number or n), or None (no grid).
        motor_counts: motor encoder counts per revolution of q_m, >= 1 (one or n), or None.
        velocity: ``measured``, ``backward_difference`` or ``filtered``.
        velocity_filter_hz: f_c of ``filtered`` [Hz], finite and > 0; only with ``filtered``.
        seed: seed of the noise, an integer in [0, 2^62].

    Raises:
        ConfigError: n not a number of joints, a sample period that is not finite and > 0, noise that
            is not a mapping or a negative noise, counts < 1, an unknown velocity mode, a corner frequency
            without ``filtered`` or ``filtered`` without a finite positive one, or a seed that is not an
            integer in range; the key or argument is named (``sensors.noise.q``, ``sample_period``, ...).
    """

    #: Not numbers of the compiled loop (the noise is its input; the rest is a user loop's state): out of its key.
    graph_ignored = ("seed", "sigma", "_blocks", "_k", "_est")

    def __init__(self, n: int, sample_period: float, noise: dict | None = None, link_counts: Any = None,
                 motor_counts: Any = None, velocity: str = "measured", velocity_filter_hz: float | None = None,
                 seed: int = 0) -> None:
        self.n = n = checked(whole_number, n, 1, MAX_JOINTS, owner="Sensors", name="n",
                             expected=f"a number of joints in [1, {MAX_JOINTS:,}]")
        self.h = checked(positive_number, sample_period, owner="Sensors", name="sample_period",
                         expected="a finite number > 0 [s]")
        self.seed = checked(whole_number, seed, 0, MAX_INDEX, owner="Sensors", name="seed",
                            expected="an integer in [0, 2^62]")
        if noise is not None and not isinstance(noise, dict):
            raise ConfigError(f"expected a mapping of q, dq, q_m, dq_m to standard deviations, got {quoted(noise)}",
                              key="sensors.noise")
        noise = dict(noise or {})
        unknown = set(noise) - {"q", "dq", "q_m", "dq_m"}
        if unknown:
            raise ConfigError(f"unknown signal(s) {quoted(sorted(map(str, unknown)))}; expected q, dq, q_m, dq_m",
                              key="sensors.noise")
        sigma = []
        for name in ("q", "dq", "q_m", "dq_m"):
            arr = _per_joint(noise.get(name, 0.0), n, f"sensors.noise.{name}", "rad or rad/s")
            if np.any(arr < 0):
                raise ConfigError(f"a standard deviation must be >= 0, got {arr.tolist()}", key=f"sensors.noise.{name}")
            sigma.append(arr)
        self.sigma = np.concatenate(sigma)
        self.resolution = [None if c is None else 2.0 * np.pi / _counts(c, n, f"sensors.encoder.{key}")
                           for c, key in ((link_counts, "link_counts"), (motor_counts, "motor_counts"))]
        if not isinstance(velocity, str) or velocity not in VELOCITY_MODES:
            raise ConfigError(f"unknown velocity {quoted(velocity)}; expected one of {', '.join(VELOCITY_MODES)}",
                              key="sensors.velocity")
        self.velocity = velocity
        if velocity != "filtered" and velocity_filter_hz is not None:
            raise ConfigError(f"a corner frequency is for velocity: filtered, not {velocity}",
                              key="sensors.velocity_filter_hz")
        if velocity == "filtered":
            try:
                f_c = positive_number(velocity_filter_hz)
            except Refused as e:
                raise ConfigError(f"velocity: filtered needs a finite corner frequency > 0 [Hz], got {e.reason}",
                                  key="sensors.velocity_filter_hz") from None
            self.filter_gain = 1.0 - float(np.exp(-2.0 * np.pi * f_c * self.h))
        self._blocks: dict[int, np.ndarray] = {}
        self._k: int | None = None
        self._est: np.ndarray | None = None

    # -- the noise ------------------------------------------------------------------
    def noise(self, k: int) -> np.ndarray:
        """The noise of sample k, length 4 n (q, q̇, q_m, q̇_m) [rad, rad/s]."""
        return self.noise_rows(k, 1)[0]

    def noise_rows(self, first: int, count: int) -> np.ndarray:
        """The noise of samples first .. first + count − 1, shape (count, 4 n).

        Raises:
            MeasurementError: first not an integer in [0, 2^62], or count not one in [0, ``MAX_ROWS``].
        """
        first = checked(whole_number, first, 0, MAX_INDEX, owner="Sensors.noise_rows", name="first", sample=True,
                        expected="a sample index in [0, 2^62]")
        count = checked(whole_number, count, 0, MAX_ROWS, owner="Sensors.noise_rows", name="count", sample=True,
                        expected=f"a number of samples in [0, {MAX_ROWS:,}]")
        if count == 0:
            return np.zeros((0, 4 * self.n))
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
            MeasurementError: x is not 4 n finite real numbers, k is not an integer, or not the sample after the
                last one measured (the estimator needs them in order); the estimator is left as it was.
        """
        n4 = 4 * self.n
        x = checked(real_array, x, (n4,), owner="Sensors.measure", name="x", sample=True,
                    expected=f"the plant state (q, dq, q_m, dq_m), {n4} finite real numbers (shape ({n4},))")
        k = checked(whole_number, k, 0, MAX_INDEX, owner="Sensors.measure", name="k", sample=True,
                    expected="a sample index, an integer in [0, 2^62]")
        if k == 0 or self._k is None:
            if k != 0:
                raise MeasurementError(f"the first measurement must be at sample 0, got {k}", name="k")
            meas, self._est = self.start(x, self.noise(0))
        elif k != self._k + 1:
            raise MeasurementError(f"measure samples in order: expected sample {self._k + 1}, got {k}", name="k")
        else:
            meas, self._est = self.step(x, self.noise(k), self._est)
        self._k = k
        q, dq, q_m, dq_m = (np.array(m, dtype=float) for m in meas)
        return q, dq, q_m, dq_m


def _counts(value: Any, n: int, key: str) -> np.ndarray:
    """Encoder counts per revolution, one or n, each >= 1 (an encoder has at least one count a turn)."""
    counts = _per_joint(value, n, key, "counts/rev", positive=True)
    if np.any(counts < 1):
        raise ConfigError(f"expected at least 1 count per revolution, got {quoted(counts.tolist())}", key=key)
    return counts


def _per_joint(value: Any, n: int, key: str, unit: str, positive: bool = False) -> np.ndarray:
    """``checks.per_joint`` with the key named in its error."""
    try:
        return per_joint(value, n, key, unit, positive=positive)
    except ConfigError as e:
        raise ConfigError(str(e), key=key) from e
