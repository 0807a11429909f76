"""The motor-torque bursts of the paper's loop over 20 s: when they start, the mode that carries them, and
whether a projection of the estimates keeps the runs bounded.

``burst_evidence`` runs the baseline and disturbance configs of configs/paper/ for ``BURST_DURATION_S``
(longer than the paper's 5 s), linearises each along its run every ``LINEARISE_EVERY_S``
(``fjdsc.analysis.linearised``), and runs every config of configs/paper/bounded/ (the paper runs with
``controller.projection``) for the same time. The claims (``checks``) and the report section
(``content``) read it.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fjdsc._resources import configs_dir
from fjdsc.analysis.linearised import ModeTrack, burst_onsets, linearise, window_peaks
from fjdsc.config import load_experiment
from fjdsc.errors import FjdscWarning
from fjdsc.experiment.build import build, run

#: Length of the burst runs [s].
BURST_DURATION_S = 20.0
#: Spacing of the linearisation samples [s].
LINEARISE_EVERY_S = 0.01
#: Window of the peak |u| that shows a burst [s], and the factor over the median window peak (after the
#: start-up second) that makes a window a burst.
WINDOW_S, BURST_FACTOR, SETTLE_S = 0.1, 3.0, 1.0
#: A burst is "preceded" by a growing mode when growth > 0 within this time before its window [s].
LEAD_S = 0.3
#: An estimate "rests on" a projection bound when it lies within this fraction of the bound's size of it, or past it
#: (the integrated state may pass the bound by the integrator's tolerance; the law uses the clipped value).
ON_BOUND_RTOL = 1e-4
#: The projected estimates, the symbol they are read as and their true value from the plant (K⁻¹, K, J).
PROJECTED = (("theta_hat2", "K̂⁻¹", "K⁻¹", lambda plant: 1.0 / plant.stiffness),
             ("theta_hat3", "K̂", "K", lambda plant: plant.stiffness),
             ("theta_hat4", "Ĵ", "J", lambda plant: plant.motor_inertia))
#: The paper's runs linearised (configs/paper/ names); their projected twins (configs/paper/bounded/) too.
LINEARISED = ("baseline", "disturbance")


@dataclass(frozen=True)
class Resting:
    """An estimate that sits on a projection bound from ``since`` to the end of its run.

    Attributes:
        estimate: the estimate and joint as the report writes it ("Ĵ2").
        bound: "lower" or "upper".
        fraction: the bound as a fraction of the true value ("1.5" for 1.5 K⁻¹); ``true`` its symbol ("K⁻¹").
        since: the time from which it stays on the bound [s].
    """

    estimate: str
    bound: str
    fraction: float
    true: str
    since: float

    def describe(self) -> str:
        """ "Ĵ2 on its upper bound 2 J from t = 15.0 s"."""
        return f"{self.estimate} on its {self.bound} bound {self.fraction:.3g} {self.true} from t = {self.since:.1f} s"


def resting_on_bounds(setup, t: np.ndarray, x: np.ndarray) -> tuple[Resting, ...]:
    """The projected estimates that sit on a bound at the end of the run, with the time from which they stay there.

    Args:
        setup: the run's objects (its controller's ``projection``, state blocks, and the plant's K and J).
        t: output times [s]; x: the controller's state on them, shape (N, s).
    """
    from fjdsc.controllers.base import block_slices

    proj = getattr(setup.controller, "projection", None)
    if proj is None or len(t) == 0:
        return ()
    blocks = block_slices(setup.controller.state_blocks())
    first = blocks["theta_hat1"].start  # the projection's intervals start at θ̂1
    out = []
    for name, symbol, true, nominal in PROJECTED:
        sl = blocks[name]
        values, truth = x[:, sl], nominal(setup.plant)
        for j in range(values.shape[1]):
            for side, bound, beyond in (("lower", proj.lower[sl.start - first + j], np.less_equal),
                                        ("upper", proj.upper[sl.start - first + j], np.greater_equal)):
                if not np.isfinite(bound):
                    continue
                tol = ON_BOUND_RTOL * abs(bound)
                on = beyond(values[:, j], bound + (tol if side == "lower" else -tol))
                if not on[-1]:
                    continue
                off = np.flatnonzero(~on)
                since = t[off[-1] + 1] if off.size else t[0]
                out.append(Resting(f"{symbol}{j + 1}", side, float(bound / truth[j]), true, float(since)))
    return tuple(out)


@dataclass
class BurstRun:
    """One long run, as the burst analysis reads it.

    Attributes:
        name: the experiment name (``bounded/<name>`` for the projected runs).
        t: output times [s].
        window_start, window_peak: start [s] and peak |u| over joints [N.m] of each ``WINDOW_S`` window.
        onsets: start times of the burst windows [s] (``burst_onsets``).
        diverged: whether the run stopped early; ``end`` the time it reached [s]; ``message`` why.
        J_ratio, Kinv_ratio: Ĵ/J (θ̂4) and K̂⁻¹/K⁻¹ (θ̂2) per joint on the output grid, shape (N, n).
        track: the linearised loop along the run (None when not linearised).
        resting: the projected estimates sitting on a bound at the end, and from when (``resting_on_bounds``).
    """

    name: str
    t: np.ndarray
    window_start: np.ndarray
    window_peak: np.ndarray
    onsets: list[float]
    diverged: bool
    end: float
    message: str
    J_ratio: np.ndarray
    Kinv_ratio: np.ndarray
    track: ModeTrack | None = None
    resting: tuple[Resting, ...] = ()

    def peak_after(self, t0: float = SETTLE_S) -> float:
        """Largest window peak |u| from ``t0`` on [N.m]."""
        late = self.window_peak[self.window_start >= t0]
        return float(late.max()) if late.size else float("nan")

    def growth_after(self, t0: float = SETTLE_S) -> tuple[float, float]:
        """(largest growth [1/s], fraction of samples with growth > 0) from ``t0`` on; NaNs without a track."""
        if self.track is None:
            return float("nan"), float("nan")
        g = self.track.growth[self.track.t >= t0]
        g = g[np.isfinite(g)]
        return (float(g.max()), float(np.mean(g > 0))) if g.size else (float("nan"), float("nan"))

    def growth_between(self, t0: float, t1: float) -> float:
        """Largest growth [1/s] over t0 ≤ t < t1 (NaN without a track or samples there)."""
        if self.track is None:
            return float("nan")
        g = self.track.growth[(self.track.t >= t0) & (self.track.t < t1)]
        g = g[np.isfinite(g)]
        return float(g.max()) if g.size else float("nan")

    def lead(self, onset: float) -> tuple[float, int] | None:
        """(largest growth [1/s], its sample index) within ``LEAD_S`` before a burst window, or None."""
        if self.track is None:
            return None
        sel = np.flatnonzero((self.track.t >= onset - LEAD_S) & (self.track.t < onset + WINDOW_S))
        g = np.nan_to_num(self.track.growth[sel], nan=-np.inf)
        if sel.size == 0 or not np.isfinite(g).any():
            return None
        k = int(np.argmax(g))
        return float(g[k]), int(sel[k])


@dataclass
class BurstEvidence:
    """The long runs: the paper's loop (by name) and the projected ones (``bounded/<name>``)."""

    duration: float
    runs: dict[str, BurstRun]

    @property
    def bounded(self) -> list[BurstRun]:
        """The projected runs."""
        return [r for k, r in self.runs.items() if k.startswith("bounded/")]

    def calm_growth(self) -> float:
        """Largest growth [1/s] after the first second of the linearised runs without a burst (NaN if none)."""
        values = [r.growth_after()[0] for r in self.runs.values() if r.track is not None and not r.onsets]
        values = [v for v in values if np.isfinite(v)]
        return max(values) if values else float("nan")

    def calm_tail(self, tail: float) -> tuple[float, float, float]:
        """(t_tail, largest growth from the first second to t_tail, largest from t_tail on) [s, 1/s, 1/s] of the
        linearised runs without a burst, t_tail = the start of the last ``tail`` fraction of the runs."""
        calm = [r for r in self.runs.values() if r.track is not None and not r.onsets]
        t_tail = SETTLE_S + (1.0 - tail) * (self.duration - SETTLE_S)
        early = [r.growth_between(SETTLE_S, t_tail) for r in calm]
        late = [r.growth_between(t_tail, np.inf) for r in calm]
        top = lambda v: max((x for x in v if np.isfinite(x)), default=float("nan"))  # noqa: E731
        return t_tail, top(early), top(late)


def bounded_configs() -> list[Path]:
    """The configs of configs/paper/bounded/ (the paper's runs with a projection), sorted."""
    folder = configs_dir() / "paper" / "bounded"
    return sorted(folder.glob("*.yaml")) if folder.is_dir() else []


def long_run(path: Path, duration: float, name: str, linearised: bool) -> BurstRun:
    """Run one config for ``duration`` s and read its bursts (and its linearised loop when asked)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FjdscWarning)  # the configs' own notes were shown with their main runs
        setup = build(load_experiment(path, {"simulation": {"duration": duration}}))
    result, _ = run(setup, diagnostics=False)  # V(t) is not read here
    starts, peaks = window_peaks(result.t, result.u, WINDOW_S)
    x = result.controller_state
    blocks = setup.controller
    J_ratio = blocks.block(x, "theta_hat4") / setup.plant.motor_inertia
    Kinv_ratio = blocks.block(x, "theta_hat2") * setup.plant.stiffness
    track = None
    if linearised:
        stride = max(1, int(round(LINEARISE_EVERY_S / (result.t[1] - result.t[0])))) if len(result.t) > 1 else 1
        y = np.hstack([result.q, result.dq, result.q_m, result.dq_m, x])[::stride]
        track = linearise(setup.plant, setup.controller, setup.reference, setup.disturbance, result.t[::stride], y)
    return BurstRun(name, result.t, starts, peaks, burst_onsets(result.t, result.u, WINDOW_S, BURST_FACTOR, SETTLE_S),
                    bool(result.diverged), float(result.t[-1]), result.message, J_ratio, Kinv_ratio, track,
                    resting_on_bounds(setup, result.t, x))


def burst_runs(duration: float = BURST_DURATION_S) -> list[tuple[Path, float, str, bool]]:
    """The long runs to make, as ``long_run``'s arguments: the paper's loop (linearised) and configs/paper/bounded/."""
    paper = configs_dir() / "paper"
    plan = [(paper / f"{name}.yaml", duration, name, True) for name in LINEARISED]
    return plan + [(path, duration, f"bounded/{path.stem}", path.stem in LINEARISED) for path in bounded_configs()]


def burst_evidence(duration: float = BURST_DURATION_S) -> BurstEvidence:
    """The long runs of the paper's loop (linearised) and of configs/paper/bounded/, one after the other."""
    return BurstEvidence(duration, {args[2]: long_run(*args) for args in burst_runs(duration)})
