"""The slowest sampled control rate at which a loop stays stable, and the margin left there.

A loop is *stable* at a rate f when its sampled run (torque held between samples,
``Controller.step`` at f, compiled engine) reaches the end of the experiment without
leaving its bounds AND its link errors stay within ``error_factor`` times those of the
continuous-time loop with the same gains: per joint, both the peak |e| over the run and
the peak |e| over the final second. The second condition catches a loop that stays
bounded but oscillates at the sampling limit.

The gains are built once (for a ``suggest`` config: sized for the config's own
``simulation.sample_rate``) and held while the rate varies, so the answer is the rate
those gains need.

The config's loop is the one searched: its plant (friction, ``mismatch``) and its loop
effects. The sampled runs have every effect (torque limit, sensors, delay of d samples
at each rate); the continuous loop they are compared with has the torque limit only
(sensors and delay are defined per sample).

The search is bounded: rates from ``MIN_SAMPLES`` samples in the run up to ``MAX_RATE``,
tolerances in ``TOLERANCES`` (``check_search``), so every run and the bisection are finite.

Margin at a rate: the torque-gain margin, the interval [k_low, k_high] of factors k on the
applied motor torque (u_applied = k·u) that keep the loop stable there. A real actuator's
torque constant, gear efficiency and amplifier gain are known to some 10-30 %, so the
margin says how much of that the loop tolerates; at the slowest stable rate it is small by
construction, so it is also given at the rate the gains were sized for, beside the rate
margin f_design / f_min.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, cast

import numpy as np

from fjdsc.analysis.bisect import Boundary, check_bracket, geometric_bisect
from fjdsc.errors import ConfigError, SimulationError, quoted
from fjdsc.loop_effects import LoopEffects
from fjdsc.simulation import simulate

if TYPE_CHECKING:
    from fjdsc.controllers.base import Controller

#: Default criterion: link errors within this factor of the continuous loop's.
ERROR_FACTOR = 2.0
#: Torque-gain factors searched for the margin: [1/GAIN_SPAN, GAIN_SPAN].
GAIN_SPAN = 10.0
#: Fastest rate searched [Hz] (a 5 s run there is 5e6 samples).
MAX_RATE = 1e6
#: Fewest samples a run at the slowest rate searched must hold.
MIN_SAMPLES = 10
#: Relative tolerances accepted for the final bracket [lowest, highest].
TOLERANCES = (1e-3, 0.5)


def check_search(low: float, high: float, tol: float, duration: float) -> None:
    """Refuse a search that cannot end in bounded work, naming the flag and the range allowed.

    Args:
        low, high: the bracket [Hz].
        tol: the bracket's relative width to reach.
        duration: the run's length [s] (the slowest rate must give ``MIN_SAMPLES`` samples).

    Raises:
        ConfigError: a bad --low, --high or --tol.
    """
    check_bracket(low, high, tol)
    lowest = MIN_SAMPLES / duration
    for flag, value in (("--low", low), ("--high", high)):
        if not lowest <= value <= MAX_RATE:
            raise ConfigError(f"expected a rate in [{lowest:g}, {MAX_RATE:g}] Hz (at least {MIN_SAMPLES} samples in "
                              f"the {duration:g} s run, at most {MAX_RATE:g} Hz), got {quoted(value)}",
                              key=flag, got=quoted(value))
    if not TOLERANCES[0] <= tol <= TOLERANCES[1]:
        raise ConfigError(f"expected a relative tolerance in [{TOLERANCES[0]:g}, {TOLERANCES[1]:g}], got {quoted(tol)}",
                          key="--tol", got=quoted(tol))


@dataclass(frozen=True)
class Trial:
    """One sampled run.

    Attributes:
        rate: control rate [Hz].
        torque_gain: the factor k on the applied torque.
        diverged: the run left its bounds.
        t_end: time reached [s] (where it diverged, or the duration).
        error_ratio: worst over joints of (peak |e|, final-second peak |e|) over the continuous run's (inf if diverged).
        peak_torque: peak |u| applied per joint [N.m] (up to the divergence).
        stable: not diverged and error_ratio <= the criterion's factor.
    """

    rate: float
    torque_gain: float
    diverged: bool
    t_end: float
    error_ratio: float
    peak_torque: np.ndarray
    stable: bool


class _ScaledTorque:
    """A controller whose torque is scaled by k (an actuator gain error); everything else is the controller's."""

    def __init__(self, controller, factor: float) -> None:
        self._inner, self._factor = controller, factor

    def __getattr__(self, name):
        return getattr(self._inner, name)

    def symbolic_signals(self, *args):
        sig = self._inner.symbolic_signals(*args)
        return sig._replace(u=sig.u * self._factor)


def hz(rate: float) -> str:
    """A rate for a reader: ``29.4 kHz``, ``850 Hz`` (3 significant digits)."""
    return f"{rate / 1000:.3g} kHz" if rate >= 1000 else f"{rate:.3g} Hz"


def _error_peaks(result, window: float) -> tuple[np.ndarray, np.ndarray]:
    e = np.abs(result.error)
    final = result.t >= result.t[-1] - window
    return e.max(axis=0), e[final].max(axis=0)


class RateStudy:
    """One experiment's loop at chosen rates and torque gains, its gains held as built.

    Args:
        setup: a built experiment (``fjdsc.experiment.build.build``); any mode, it is run sampled here.
        error_factor: the stability criterion's factor on the continuous loop's errors (inf: bounded is enough).

    Raises:
        SimulationError: the continuous loop itself diverges (no reference to compare with).
    """

    def __init__(self, setup, error_factor: float = ERROR_FACTOR) -> None:
        if not error_factor >= 1.0:  # inf: bounded is enough
            raise ConfigError("expected a factor >= 1", key="--error-factor", got=f"{error_factor!r}")
        self.setup, self.error_factor = setup, float(error_factor)
        self.options = dataclasses.replace(setup.experiment.options, engine="cvodes")
        self.window = min(1.0, 0.25 * self.options.duration)
        s = setup
        self.effects = s.effects if s.effects is not None and s.effects.active else None
        limit_only = None if self.effects is None or self.effects.torque_limit is None else \
            LoopEffects(torque_limit=self.effects.torque_limit)  # sensors and delay are per sample
        self.continuous = simulate(s.plant, s.controller, s.reference, s.x0,
                                   dataclasses.replace(self.options, mode="continuous"), s.disturbance,
                                   effects=limit_only)
        if self.continuous.diverged:
            raise SimulationError(f"{s.experiment.name}: the continuous loop diverges ({self.continuous.message}); "
                                  "no rate makes the sampled one stable by this criterion")
        self._peaks = [np.maximum(p, 1e-12) for p in _error_peaks(self.continuous, self.window)]
        self._trials: dict[tuple[float, float], Trial] = {}

    @property
    def name(self) -> str:
        return self.setup.experiment.name

    @property
    def effects_text(self) -> str:
        """The loop effects of the sampled runs in words ('' when none)."""
        e = self.effects
        if e is None:
            return ""
        parts = [f"torque limit {np.array2string(np.asarray(e.torque_limit), precision=3)} N.m"] \
            if e.torque_limit is not None else []
        parts += ["sensors"] * (e.sensors is not None) + [f"delay {e.delay} sample(s)"] * (e.delay > 0)
        return ", ".join(parts)

    @property
    def design_rate(self) -> float | None:
        """The config's own sample rate [Hz] when it is a sampled config, else None."""
        return self.options.sample_rate if self.options.mode == "sampled" else None

    def trial(self, rate: float, torque_gain: float = 1.0) -> Trial:
        """The sampled run at ``rate`` [Hz] with the torque scaled by ``torque_gain`` (kept: asked twice, run once)."""
        key = (float(rate), float(torque_gain))
        if key in self._trials:
            return self._trials[key]
        s = self.setup
        # a _ScaledTorque stands in for the controller (its other attributes are the controller's)
        controller = s.controller
        if torque_gain != 1.0:
            controller = cast("Controller", _ScaledTorque(s.controller, torque_gain))
        r = simulate(s.plant, controller, s.reference, s.x0,
                     dataclasses.replace(self.options, mode="sampled", sample_rate=float(rate)), s.disturbance,
                     effects=self.effects)
        if r.diverged:
            ratio = math.inf
        else:
            ratio = float(max(np.max(p / c) for p, c in zip(_error_peaks(r, self.window), self._peaks)))
        out = Trial(float(rate), float(torque_gain), bool(r.diverged), float(r.t[-1]), ratio,
                    np.asarray(r.peak_abs_torque, dtype=float), not r.diverged and ratio <= self.error_factor)
        self._trials[key] = out
        return out

    def trials(self) -> list[Trial]:
        """Every run made so far, in order."""
        return list(self._trials.values())


@dataclass(frozen=True)
class GainMargin:
    """The torque-gain factors [low, high] keeping the loop stable at one rate (each to the search's tolerance).

    ``low_bounded``/``high_bounded`` False: stable as far as the search went (1/GAIN_SPAN or GAIN_SPAN).
    """

    rate: float
    low: float
    high: float
    low_bounded: bool
    high_bounded: bool

    def text(self) -> str:
        lo = f"{self.low:.3g}" if self.low_bounded else f"<= {self.low:.3g}"
        hi = f"{self.high:.3g}" if self.high_bounded else f">= {self.high:.3g}"
        return f"torque gain k in [{lo}, {hi}]"


def torque_gain_margin(study: RateStudy, rate: float, tol: float = 0.05) -> GainMargin:
    """The factors k on the applied torque that keep the loop stable at ``rate`` (k = 1 must be stable)."""
    if not study.trial(rate).stable:
        raise SimulationError(f"{study.name}: unstable at {rate:g} Hz; no torque-gain margin there")
    ends = []
    for far in (1.0 / GAIN_SPAN, GAIN_SPAN):
        if study.trial(rate, far).stable:
            ends.append((far, False))
        else:
            b = geometric_bisect(lambda k: study.trial(rate, k).stable, far, 1.0, tol)
            ends.append((b.passing, True))
    return GainMargin(rate, ends[0][0], ends[1][0], ends[0][1], ends[1][1])


@dataclass(frozen=True)
class RateFinding:
    """The slowest stable rate of one loop, with what was checked around it.

    Attributes:
        name: the experiment.
        boundary: the bisection's bracket (``passing``: the slowest stable rate it found [Hz]).
        tol: the relative tolerance reached.
        error_factor: the criterion's factor.
        tried: every run at torque gain 1, by rate (the bisection's, a grid about the boundary, and checks above it).
        latest_divergence: the latest time [s] at which an unstable run diverged (None: none diverged).
        at_safe: the torque-gain margin at ``safe_rate``.
        design_rate: the config's own rate [Hz] (None for a continuous config).
        at_design: the torque-gain margin there (None when no design rate, or unstable there).
        effects: the loop effects the sampled runs had, in words ('' when none).
    """

    name: str
    boundary: Boundary
    tol: float
    error_factor: float
    tried: tuple[Trial, ...]
    latest_divergence: float | None
    at_safe: GainMargin
    design_rate: float | None
    at_design: GainMargin | None
    effects: str = ""

    @property
    def rate(self) -> float:
        """The bisection's stable end [Hz] (the answer is ``safe_rate``)."""
        return self.boundary.passing

    @property
    def safe_rate(self) -> float:
        """The lowest rate tried from which every rate tried is stable [Hz]."""
        return safe_rate(self.tried)

    @property
    def monotone(self) -> bool:
        """No stable rate lies below an unstable one among the rates tried."""
        return self.slowest_stable == self.safe_rate

    @property
    def slowest_stable(self) -> float:
        """The slowest rate tried that was stable [Hz] (below ``safe_rate`` when stability is not monotone)."""
        return min(t.rate for t in self.tried if t.stable)

    @property
    def error_ratio(self) -> float:
        """Errors over the continuous loop's at ``safe_rate``."""
        return next(t.error_ratio for t in self.tried if t.rate == self.safe_rate)

    def lines(self) -> list[str]:
        """One line per finding, for the command line: the answer (``safe_rate``) first and once."""
        b, n = self.boundary, self.name
        fail = next(t for t in self.tried if t.rate == b.failing)
        why = f"diverged at t = {fail.t_end:.3g} s" if fail.diverged else f"errors {fail.error_ratio:.3g}x"
        top = self.tried[-1].rate
        count = sum(t.rate >= self.safe_rate for t in self.tried)
        out = [f"{n}: slowest stable rate {hz(self.safe_rate)}: stable at every rate tried from there on "
               f"({count} rates up to {hz(top)}; stable = no divergence and |e| within {self.error_factor:g}x the "
               "continuous loop's)",
               f"{n}: bisection bracket to {100 * self.tol:.3g}%: unstable at {hz(b.failing)} ({why}), "
               f"stable at {hz(b.passing)}"]
        if self.monotone:
            out.append(f"{n}: monotone: no rate tried below {hz(self.safe_rate)} is stable")
        else:
            mixed = [t for t in self.tried if self.slowest_stable <= t.rate < self.safe_rate]
            out.append(f"{n}: NOT monotone below it: "
                       + ", ".join(f"{hz(t.rate)} {'stable' if t.stable else 'unstable'}" for t in mixed))
        if self.latest_divergence is not None:
            out.append(f"{n}: unstable runs diverged by t = {self.latest_divergence:.3g} s at the latest")
        out.append(f"{n}: margin at {hz(self.safe_rate)}: {self.at_safe.text()}; errors {self.error_ratio:.3g}x "
                   "the continuous loop's")
        if self.design_rate is not None:
            at = self.at_design.text() if self.at_design is not None else "unstable there"
            out.append(
                f"{n}: at its own {hz(self.design_rate)}: rate margin {self.design_rate / self.safe_rate:.3g}x; {at}"
            )
        if self.effects:
            out.append(f"{n}: with the config's loop effects: {self.effects} (the continuous loop compared with: "
                       "the torque limit only)")
        return out


def slowest_stable_rate(study: RateStudy, low: float, high: float, tol: float = 0.05, checks: int = 4,
                        grid: int = 9) -> RateFinding:
    """Bisect the rate geometrically between an unstable ``low`` and a stable ``high`` [Hz] to ``tol``.

    Then a grid of ``grid`` rates about the boundary (from failing/(1+tol) to passing·(1+tol)) and
    ``checks`` rates between it and ``high`` are run: is "stable" monotone in the rate? The torque-gain
    margin is measured at the lowest rate from which every rate tried is stable, and at the config's rate.

    Raises:
        ConfigError: a bad bracket, or one whose ends are not unstable (low) and stable (high), naming the option.
    """
    check_search(low, high, tol, study.options.duration)
    if not study.trial(high).stable:
        raise ConfigError(f"{study.name} is not stable at {high:g} Hz either; raise it", key="--high")
    if study.trial(low).stable:
        raise ConfigError(f"{study.name} is already stable at {low:g} Hz; lower it", key="--low")
    boundary = geometric_bisect(lambda f: study.trial(f).stable, low, high, tol)
    for f in np.geomspace(boundary.failing / (1 + tol), min(high, boundary.passing * (1 + tol)), grid):
        study.trial(f)
    for f in np.geomspace(boundary.passing, high, checks + 2)[1:-1]:
        study.trial(f)
    design = study.design_rate
    at_design = None
    if design is not None and study.trial(design).stable:
        at_design = torque_gain_margin(study, design, tol)
    tried = tuple(sorted((t for t in study.trials() if t.torque_gain == 1.0), key=lambda t: t.rate))
    diverged = [t.t_end for t in tried if t.diverged]
    return RateFinding(study.name, boundary, tol, study.error_factor, tried, max(diverged) if diverged else None,
                       torque_gain_margin(study, safe_rate(tried), tol), design, at_design, study.effects_text)


def safe_rate(tried: tuple[Trial, ...]) -> float:
    """The lowest rate of ``tried`` (sorted by rate) from which every one is stable [Hz]; the top one if none is."""
    safe = tried[-1].rate
    for t in reversed(tried):
        if not t.stable:
            break
        safe = t.rate
    return safe
