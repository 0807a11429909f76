"""The measurements behind each claim: evidence in, a verdict and its numbers out.

Each function reads the finished runs in an ``Evidence`` and applies one
criterion of ``criteria``; missing runs or runs too short raise
``NotCheckable``, which becomes "cannot be checked".
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from fjdsc.paper import criteria as c
from fjdsc.paper.evidence import (
    Evidence,
    NotCheckable,
    Outcome,
    Verdict,
    need,
    need_duration,
)
from fjdsc.paper.runs import (
    RunRecord,
    beginning_max,
    error_difference,
    rms,
    settle_time,
    signals_finite,
    steady_max,
    window_max_abs,
)
from fjdsc.paper.text import per_link_pct

Evaluate = Callable[[Evidence], Outcome]


def _verdict(ok: bool) -> Verdict:
    return Verdict.HOLDS if ok else Verdict.DOES_NOT_HOLD


def _all_runs(ev: Evidence) -> list[RunRecord]:
    if not ev.runs:
        raise NotCheckable("no runs")
    return list(ev.runs.values())


def _growth(last: np.ndarray, prev: np.ndarray) -> float:
    """Largest ratio last/prev over columns (1 where both are 0, inf where only prev is 0)."""
    safe = np.where(prev > 0, prev, 1.0)
    ratio = np.where(prev > 0, last / safe, np.where(last > 0, np.inf, 1.0))
    return float(np.max(ratio))


def about5_small(ev: Evidence) -> Outcome:
    """Baseline steady max |e_j|/A_j ≤ 7.5 % on every link (Figure 2, "very small ... about 5 %")."""
    (b,) = need(ev, c.BASELINE)
    need_duration([b], c.STEADY_MIN_DURATION_S, "a last-second window after the beginning phase")
    s = steady_max(b)
    return Outcome(_verdict(bool(np.all(s <= c.SMALL))), f"steady max |e|/A: {per_link_pct(s)}")


def about5_level(ev: Evidence) -> Outcome:
    """Baseline steady max |e_j|/A_j against the 2.5–7.5 % band of "about 5 %" read as a level, on every link.

    In the band on every link: holds. Above it on a link: does not hold. Otherwise (below the band on a link, in
    or below it on the others) fjdsc's errors are smaller than the paper's: better than the paper's.
    """
    (b,) = need(ev, c.BASELINE)
    need_duration([b], c.STEADY_MIN_DURATION_S, "a last-second window after the beginning phase")
    s = steady_max(b)
    whole = window_max_abs(b.result, b.result.error, 0.0, b.duration) / b.amplitude
    above, below = s > c.SMALL, s < c.LEVEL_LOW
    verdict = Verdict.DOES_NOT_HOLD if above.any() else (Verdict.BETTER if below.any() else Verdict.HOLDS)
    links = lambda mask: ", ".join(str(j + 1) for j in np.flatnonzero(mask))  # noqa: E731
    reading = {
        Verdict.DOES_NOT_HOLD: f"above the paper's level on link {links(above)}",
        Verdict.BETTER: f"smaller than the paper's (below its {c.LEVEL_LOW:.1%}–{c.SMALL:.1%} band) on link "
        f"{links(below)}" + (f", within it on link {links(~below)}" if (~below).any() else ""),
        Verdict.HOLDS: "within the paper's level on every link",
    }[verdict]
    return Outcome(
        verdict,
        f"{reading}: steady max |e|/A: {per_link_pct(s)}; RMS e/A over the run: "
        f"{per_link_pct(rms(b.result.error) / b.amplitude)}; max over the whole run: {per_link_pct(whole)}",
    )


def bounded(ev: Evidence) -> Outcome:
    """Every run finite, not diverged, and no signal growing over its last second ("global boundedness")."""
    runs = _all_runs(ev)
    need_duration(runs, c.STEADY_MIN_DURATION_S, "comparing the last two seconds")
    lines, ok = [], True
    for r in runs:
        res, t_end = r.result, r.result.t[-1]
        signals = {
            "|e|": res.error,
            "|u|": res.u,
            "|K(q_m − q)|": res.spring_torque,
            "‖θ̂‖": np.linalg.norm(res.theta_hat, axis=1)[:, None],
        }
        worst_name, worst = "", 0.0
        for name, x in signals.items():
            last = window_max_abs(res, x, t_end - 1.0, t_end)
            prev = window_max_abs(res, x, t_end - 2.0, t_end - 1.0)
            ratio = _growth(last, prev)
            if ratio > worst:
                worst_name, worst = name, ratio
        good = (not res.diverged) and signals_finite(res) and worst <= c.GROWTH_LIMIT
        ok = ok and good
        state = "diverged" if res.diverged else ("non-finite signal" if not signals_finite(res) else "finite")
        lines.append(f"{r.name}: {state}, largest last/previous-second ratio {worst:.3g} ({worst_name})")
    return Outcome(_verdict(ok), "; ".join(lines))


def beginning(ev: Evidence) -> Outcome:
    """max |e_j|/A_j over the beginning phase < 15 % in every run, on every link."""
    runs = _all_runs(ev)
    need_duration(runs, c.BEGINNING_PHASE_S, "the whole beginning phase")
    parts, ok = [], True
    for r in runs:
        m = beginning_max(r)
        ok = ok and bool(np.all(m < c.BEGINNING_BOUND))
        parts.append(f"{r.name}: {per_link_pct(m)} (at t = {', '.join(f'{x:.3f}' for x in _peak_t(r))} s)")
    return Outcome(_verdict(ok), "max |e|/A over 0–1 s: " + "; ".join(parts))


def _peak_t(r: RunRecord) -> np.ndarray:
    mask = r.result.t <= c.BEGINNING_PHASE_S + 1e-12
    return r.result.t[mask][np.argmax(np.abs(r.result.error[mask]), axis=0)]


def initial_arbitrary(ev: Evidence) -> Outcome:
    """The runs from θ̂(0) = 0, 50, 80 % of nominal all reach their end time."""
    runs = need(ev, *c.INITIAL_RUNS)
    diverged = [r.name for r in runs if r.result.diverged]
    text = ", ".join(f"{r.name}: {'diverged' if r.result.diverged else f'ran to {r.duration:g} s'}" for r in runs)
    return Outcome(_verdict(not diverged), text)


def _strictly_decreasing(rows: list[np.ndarray]) -> bool:
    a = np.array(rows)
    return bool(np.all(np.diff(a, axis=0) < 0))


def fig3_decrease(ev: Evidence) -> Outcome:
    """RMS e_j over the run strictly decreases from θ̂(0) = 0 to 50 to 80 % (Figure 3)."""
    runs = need(ev, *c.INITIAL_RUNS)
    need_duration(runs, c.BEGINNING_PHASE_S, "a run covering at least one reference period")
    values = [rms(r.result.error) for r in runs]
    text = "; ".join(f"{r.name}: {', '.join(f'{v:.3g}' for v in x)} rad" for r, x in zip(runs, values))
    return Outcome(_verdict(_strictly_decreasing(values)), "RMS e per link: " + text)


def _within(x: np.ndarray, tolerance: float) -> bool:
    return bool(np.all(np.abs(x - x.mean()) <= tolerance * x.mean()))


def fig3_times(ev: Evidence) -> Outcome:
    """Always "cannot be checked": the times are shown, but fjdsc's integrator is not the paper's (unknown) solver.

    A variable-step stiff integrator spends its work where the start-up transient is, and θ̂(0) sets that
    transient; a fixed-step solver makes every run's work equal by construction. The paper names neither, so no
    count of fjdsc's can confirm or refute "equal almost". The counts and times are still measured and shown.
    """
    runs = need(ev, *c.INITIAL_RUNS)
    nfev = np.array([r.metrics.solver.nfev for r in runs], dtype=float)
    cpu = np.array([r.computing_time_s for r in runs])
    walls = np.array([r.metrics.wall_time_s for r in runs])
    method = runs[0].metrics.solver.method
    text = "; ".join(
        f"{r.name}: {int(f)} RHS evaluations ({100 * (f / nfev.mean() - 1):+.0f} % of the mean), "
        f"integrator wall {w:.3g} s, CPU {t:.3g} s"
        for r, f, w, t in zip(runs, nfev, walls, cpu)
    )
    flags = (
        f"within ±{c.EQUAL_TIME_TOLERANCE:.0%} of the mean: RHS evaluations "
        f"{'yes' if _within(nfev, c.EQUAL_TIME_TOLERANCE) else 'no'}, "
        f"wall {'yes' if _within(walls, c.EQUAL_TIME_TOLERANCE) else 'no'}, "
        f"CPU {'yes' if _within(cpu, c.EQUAL_TIME_TOLERANCE) else 'no'}"
    )
    why = (f"measured with fjdsc's own variable-step integrator ({method}), whose work follows the start-up "
           "transient that θ̂(0) changes; the paper does not state its Simulink solver, and a fixed-step one would "
           "make the times equal by construction, so these counts cannot decide the claim")
    return Outcome(Verdict.CANNOT_BE_CHECKED, f"{text}. {flags}. Not decided: {why}.")


def short_period(ev: Evidence) -> Outcome:
    """Beginning-phase max |e_j| strictly decreases from θ̂(0) = 0 to 50 to 80 % (conclusions)."""
    runs = need(ev, *c.INITIAL_RUNS)
    need_duration(runs, c.BEGINNING_PHASE_S, "the whole beginning phase")
    values = [beginning_max(r) for r in runs]
    text = "; ".join(f"{r.name}: {per_link_pct(v)}" for r, v in zip(runs, values))
    return Outcome(_verdict(_strictly_decreasing(values)), "max |e|/A over 0–1 s: " + text)


def fig4_small(ev: Evidence) -> Outcome:
    """With sin(t)-modulated Γ, η: no divergence and steady max |e_j|/A_j ≤ 7.5 % (Figure 4)."""
    v, b = need(ev, c.VARYING_GAINS, c.BASELINE)
    need_duration([v], c.STEADY_MIN_DURATION_S, "a last-second window after the beginning phase")
    s, sb = steady_max(v), steady_max(b)
    ok = (not v.result.diverged) and bool(np.all(s <= c.SMALL))
    return Outcome(
        _verdict(ok),
        f"steady max |e|/A with sin(t) gains: {per_link_pct(s)} "
        f"(original gains: {per_link_pct(sb)}); over 0–1 s: {per_link_pct(beginning_max(v))}",
    )


def fig5_slight(ev: Evidence) -> Outcome:
    """max |e_j(disturbed) − e_j(undisturbed)|/A_j ≤ 7.5 % on every link (Figure 5, "slightly")."""
    d, b = need(ev, c.DISTURBANCE, c.BASELINE)
    need_duration([d, b], c.BEGINNING_PHASE_S, "a full period of the disturbances")
    diff = np.max(np.abs(error_difference(d.result, b.result)), axis=0) / d.amplitude
    return Outcome(_verdict(bool(np.all(diff <= c.SMALL))), f"max |e11 − e1|/A, |e22 − e2|/A: {per_link_pct(diff)}")


def fig5_weak(ev: Evidence) -> Outcome:
    """Disturbed run: |e_j| ≤ 7.5 % A_j for all t ≥ 0.1 s ("weak quickly in 0.1 sec")."""
    (d,) = need(ev, c.DISTURBANCE)
    need_duration([d], c.BEGINNING_PHASE_S, "'stays weak' over at least one reference period")
    ts = settle_time(d.result, c.SMALL * d.amplitude)
    after = window_max_abs(d.result, d.result.error, c.WEAK_WITHIN_S + 1e-9, d.duration) / d.amplitude
    ok = bool(np.all(ts <= c.WEAK_WITHIN_S))
    return Outcome(
        _verdict(ok),
        f"last time |e| > 7.5 % A: {', '.join(f'link {j + 1}: {x:.3f} s' for j, x in enumerate(ts))}; "
        f"max |e|/A for t > 0.1 s: {per_link_pct(after)}",
    )


def gains_eq46(ev: Evidence) -> Outcome:
    """The baseline gains meet the constant conditions of eq. (46) with K_M = max K."""
    (b,) = need(ev, c.BASELINE)
    g = b.dsc.gains.at(0.0)
    K_M = float(np.max(b.setup.plant.stiffness))
    checks = [
        ("Λ2", g["Lambda2"], K_M / 2),
        ("Λ3", g["Lambda3"], K_M + 2),
        ("Λ4", g["Lambda4"], 0.25),
        ("1/τ1", 1 / g["tau1"], K_M + 1),
        ("1/τ2", 1 / g["tau2"], 1.25),
    ]
    ok = all(bool(np.all(value > bound)) for _, value, bound in checks)
    text = ", ".join(
        f"{name} = {np.min(value):g} {'>' if np.all(value > bound) else '≤'} {bound:g}" for name, value, bound in checks
    )
    return Outcome(_verdict(ok), f"K_M = {K_M:g} N·m/rad: {text}")


def insignificant(ev: Evidence) -> Outcome:
    """Every run: not diverged and steady max |e_j|/A_j ≤ 7.5 % (conclusions, "very insignificant")."""
    runs = _all_runs(ev)
    need_duration(runs, c.STEADY_MIN_DURATION_S, "a last-second window after the beginning phase")
    ok = all(bool(np.all(steady_max(r) <= c.SMALL)) and not r.result.diverged for r in runs)
    return Outcome(
        _verdict(ok), "steady max |e|/A: " + "; ".join(f"{r.name}: {per_link_pct(steady_max(r))}" for r in runs)
    )


def simpler(ev: Evidence) -> Outcome:
    """One law evaluation makes one regressor call and no other call into the rigid model."""
    if ev.law_count is None:
        raise NotCheckable("the law's model calls were not counted")
    n = ev.law_count
    if n.regressor == 0:
        raise NotCheckable("the law made no regressor call through controller.rigid, so the counter saw none")
    return Outcome(
        _verdict(n.regressor == 1 and n.model == 0),
        f"per law evaluation: {n.regressor} regressor call(s), {n.model} calls of D, C, G or dynamics",
    )


def cannot_with(text: Callable[[Evidence], str]) -> Evaluate:
    """An evaluation that is always "cannot be checked", showing ``text(evidence)`` as measured."""
    return lambda ev: Outcome(Verdict.CANNOT_BE_CHECKED, text(ev))


def _bursts(ev: Evidence):
    """The burst analysis's long runs, or NotCheckable when they are missing or shorter than 20 s."""
    from fjdsc.paper.bursts import BURST_DURATION_S

    b = ev.bursts
    if b is None:
        raise NotCheckable("the long runs of the burst analysis were not made")
    if b.duration < BURST_DURATION_S - 1e-9:
        raise NotCheckable(f"burst runs of {b.duration:g} s: the criterion needs T = {BURST_DURATION_S:g} s")
    return b


def _long_run_line(r) -> str:
    state = f"diverged at {r.end:.4g} s" if r.diverged else f"reached {r.end:.4g} s"
    onsets = ", ".join(f"{t:.1f}" for t in r.onsets) or "none"
    return f"{r.name}: {state}; burst windows from t = {onsets} s; peak |u| after 1 s {r.peak_after():.3g} N·m"


def bounded_long(ev: Evidence) -> Outcome:
    """The paper's baseline and disturbance loops run for 20 s: no divergence and no torque burst."""
    from fjdsc.paper.bursts import LINEARISED

    b = _bursts(ev)
    runs = [b.runs[n] for n in LINEARISED if n in b.runs]
    ok = all(not r.diverged and not r.onsets for r in runs)
    return Outcome(_verdict(ok), "; ".join(_long_run_line(r) for r in runs))


def bursts_cause(ev: Evidence) -> Outcome:
    """Each burst is preceded by a lightly damped mode growing clearly faster than it ever does in the burst-free runs.

    Holds when every burst's pre-burst growth exceeds the burst-free runs' largest growth by ``BURST_MARGIN`` and
    that largest growth has stopped rising (``CEILING_TAIL``, ``CEILING_RISE``); does not hold when a burst comes
    without an in-band mode or with a growth at or below it; otherwise (a thinner margin, or a ceiling still rising,
    which a longer run or another integrator may move past the bursts' growth) cannot be checked, margin stated.
    """
    from fjdsc.paper.bursts import LINEARISED

    b = _bursts(ev)
    calm = b.calm_growth()
    if not np.isfinite(calm):
        raise NotCheckable("no linearised run without a burst to compare with")
    t_tail, early, late = b.calm_tail(c.CEILING_TAIL)
    rising = bool(np.isfinite(late) and (not np.isfinite(early) or late > (1.0 + c.CEILING_RISE) * early))
    parts = [f"largest growth after 1 s of the linearised runs without a burst: {calm:.3g} 1/s "
             f"({early:.3g} 1/s before t = {t_tail:.3g} s, {late:.3g} 1/s after: "
             f"{'still rising' if rising else 'not rising'} at the end)"]
    below, margins, seen = False, [], 0
    for name in LINEARISED:
        r = b.runs.get(name)
        for onset in (r.onsets if r is not None else []):
            seen += 1
            lead = r.lead(onset)
            if lead is None:
                below = True
                parts.append(f"{name} burst at {onset:.1f} s: no in-band mode")
                continue
            g, k = lead
            below = below or g <= calm
            margins.append(g / calm - 1.0)
            i = int(np.argmin(np.abs(r.t - r.track.t[k])))
            carriers = ", ".join(f"{s} {100 * p:.0f} %" for s, p in r.track.carriers(k, 0.08))
            parts.append(f"{name} burst at {onset:.1f} s: growth {g:.3g} 1/s ({g / calm - 1:+.0%} over the burst-free "
                         f"runs) at {r.track.frequency[k]:.0f} Hz (t = {r.track.t[k]:.2f} s), carried by {carriers}; "
                         f"Ĵ/J = {', '.join(f'{v:.2f}' for v in r.J_ratio[i])}, K̂⁻¹/K⁻¹ = "
                         f"{', '.join(f'{v:.2f}' for v in r.Kinv_ratio[i])}")
    if not seen:
        raise NotCheckable("no torque burst in the 20 s runs: nothing to explain")
    if below:
        return Outcome(Verdict.DOES_NOT_HOLD, "; ".join(parts))
    thin = min(margins) < c.BURST_MARGIN
    if thin or rising:
        why = [f"the smallest margin, {min(margins):+.0%}, is below the {c.BURST_MARGIN:.0%} asked"] if thin else []
        why += ["the burst-free runs' growth is still rising at the end"] if rising else []
        parts.append("Not decided: " + " and ".join(why) + "; a longer run or another integrator may move it")
        return Outcome(Verdict.CANNOT_BE_CHECKED, "; ".join(parts))
    return Outcome(Verdict.HOLDS, "; ".join(parts))


def bounded_projection(ev: Evidence) -> Outcome:
    """Every run of configs/paper/bounded/ reaches 20 s without diverging and without a torque burst.

    The measured column also says which estimates end resting on their projection bounds, and from when: the
    runs are bounded with those estimates held by the projection, not converged inside the intervals.
    """
    b = _bursts(ev)
    runs = b.bounded
    if not runs:
        raise NotCheckable("no config in configs/paper/bounded/")
    ok = all(not r.diverged and not r.onsets for r in runs)
    lines = []
    for r in runs:
        rest = "; ".join(x.describe() for x in r.resting)
        lines.append(_long_run_line(r) + (f"; resting on the projection: {rest}" if rest else
                                          "; no estimate on a projection bound at the end"))
    return Outcome(_verdict(ok), ". ".join(lines))
