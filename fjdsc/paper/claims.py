"""The claims of the paper's section 4 and conclusions, each with a criterion and a computed verdict.

A claim is data: where the paper makes it, its words, the criterion written
out, and a function (in ``checks`` or ``comparison_checks``) from the evidence to
a verdict and the numbers behind it. Thresholds live in ``criteria``.
Nothing here is adjusted to the numbers: a claim that fails is reported with
its likely cause (``if_not``), shown only when it does not hold.
"""

from __future__ import annotations

from dataclasses import dataclass

from fjdsc.paper import checks, comparison_checks
from fjdsc.paper.checks import Evaluate
from fjdsc.paper.comparison import DSC, NN
from fjdsc.paper.criteria import (
    BURST_MARGIN,
    CEILING_RISE,
    CEILING_TAIL,
    NN_ERROR_LEVEL,
    NN_TIME_FACTOR,
)
from fjdsc.paper.evidence import Evidence, NotCheckable, Outcome, Verdict

_SMALL = "7.5 % of A_j (the paper's own 5 % with ±50 % tolerance on 'about')"
_STEADY = "steady max |e_j| = max over the last 1 s, t ≥ T − 1 s (needs T ≥ 2 s)"
_BEGIN = "beginning phase = the first period of q_d = sin(2πt), 0 ≤ t ≤ 1 s (needs T ≥ 1 s)"
_NN_NOTE = (
    "The NN method is fjdsc's rbf_nn_backstepping, written from the method of [14] (Li, Cui et al. 2016, in "
    "Chinese) and Yoo, Park and Choi (IEEE TNN 2008), with the documented default centres, widths and learning "
    "rates; it is not [14]'s own design, so the verdict speaks for that design. Figures: the comparison table "
    "in the section on other controllers."
)
_START_CAUSE = (
    "the peak comes in the first 0.1 s, from the start itself: q̇_d(0) = 2π rad/s while q̇(0) = 0, and with "
    "θ̂(0) = 0 the first virtual control ᾱ1 = q + diag(u_r) θ̂2 (eq. 18) equals q, so the motor only follows the "
    "link and nothing drives it until θ̂2 = K̂⁻¹ has grown through its adaptation law (eq. 38). The size of the "
    "start-up error is therefore governed by how fast θ̂2 adapts (compare the runs that start nearer nominal in "
    "the measured column), and with Γ_i = 5e-5 sin(t), which starts at 0, θ̂2 grows far more slowly. The peak "
    "is numerically converged (tolerance check in the reproducibility section), so it is not an integration "
    "artefact. The paper does not state its Simulink solver, how it started the run, or any torque limit."
)


@dataclass(frozen=True)
class Claim:
    """One claim of the paper.

    Attributes:
        key: a short identifier.
        where: where the paper makes it.
        quote: the paper's words.
        criterion: how fjdsc judges it, written out.
        evaluate: evidence → verdict and measured numbers.
        if_not: the likely cause, shown when the verdict is "does not hold".
        note: context shown whatever the verdict.
    """

    key: str
    where: str
    quote: str
    criterion: str
    evaluate: Evaluate
    if_not: str = ""
    note: str = ""


@dataclass(frozen=True)
class ClaimResult:
    """A claim with its outcome."""

    claim: Claim
    outcome: Outcome

    @property
    def verdict(self) -> Verdict:
        """The verdict."""
        return self.outcome.verdict

    @property
    def remarks(self) -> str:
        """The note, and the likely cause when the claim does not hold."""
        parts = [self.claim.note] if self.claim.note else []
        if self.verdict is Verdict.DOES_NOT_HOLD and self.claim.if_not:
            parts.append("Likely cause: " + self.claim.if_not)
        return " ".join(parts)


CLAIMS: tuple[Claim, ...] = (
    Claim(
        "fig2_small",
        "§4, Figure 2",
        "the proposed control method results in the very small link tracking errors "
        "(e1 and e2 are both about 5% of the ideal trajectories)",
        f"Run baseline: {_STEADY} ≤ {_SMALL}, on both links.",
        checks.about5_small,
        if_not="errors above the paper's level; see the beginning-phase row for the start.",
    ),
    Claim(
        "fig2_level",
        "§4, Figure 2",
        "e1 and e2 are both about 5% of the ideal trajectories (read as a level)",
        f"Run baseline: {_STEADY} between 2.5 % and 7.5 % of A_j (5 % ± 50 %), on both links: holds; above 7.5 % on "
        "a link: does not hold; below 2.5 % on a link (and not above 7.5 % on the other): better than the paper's, "
        "fjdsc's errors being smaller than the paper's, which is no failure to reproduce it.",
        checks.about5_level,
        note="The paper does not say over which window its 5 % is read; the measured column gives fjdsc's steady "
        "maximum, RMS and whole-run maximum (the last dominated by the start) to compare with whichever it meant.",
        if_not="fjdsc's steady errors are larger than the paper's 5 % level.",
    ),
    Claim(
        "bounded",
        "§4, Figure 2",
        "ensures the global boundedness of all closed-loop signals with uncertainties",
        "Every paper run reaches its end time without leaving the divergence bound, every recorded signal "
        "(q, q̇, q_m, q̇_m, u, K(q_m − q), θ̂, V1, V2) is finite, and none of |e|, |u|, |K(q_m − q)|, ‖θ̂‖ grows at "
        "the end: its max over the last 1 s ≤ 1.5 × its max over the second before (needs T ≥ 2 s).",
        checks.bounded,
        note="A simulation shows boundedness on [0, T] from these initial conditions only: 'global' (and the "
        "theorem's own 'uniformly semi-globally') cannot be shown by simulation. Past the paper's 5 s the motor "
        "torque breaks into bursts of fast oscillation while the link error stays small: the next three rows run "
        "the loop for 20 s, name the mode that carries the bursts and try a projection of the estimates "
        "(section 'Torque bursts'). Where a burst falls depends on the integrator and its tolerance (the loop "
        "amplifies small differences strongly while the mode grows), so this verdict can change with the engine "
        "or rtol.",
        if_not="a run diverged or a signal still grows at the end of the run; see the measured column and the "
        "note on the disturbance run's torque bursts.",
    ),
    Claim(
        "bounded_20s",
        "§4, Figure 2 (over 20 s)",
        "ensures the global boundedness of all closed-loop signals with uncertainties",
        "The paper's baseline and disturbance runs continued to 20 s: neither diverges, and no 0.1 s window after "
        "the first second has a peak |u| above 3 × the median window peak (a torque burst).",
        checks.bounded_long,
        note="The paper shows 5 s; the loop is the same, only run longer.",
        if_not="the adaptation drifts (no projection, small leakage) until the lightly damped spring-motor mode "
        "grows: see the next row and the section 'Torque bursts'.",
    ),
    Claim(
        "bursts_cause",
        "§4, Figure 2 (cause of the bursts)",
        "ensures the global boundedness of all closed-loop signals with uncertainties",
        "Each burst of the 20 s runs is preceded (within 0.3 s before its window, or in it) by a frozen-time growth "
        "rate max Re λ of the closed loop linearised along the run (least damped eigenvalue between 30 and "
        "300 Hz) larger than any growth after the first second of the linearised runs without a burst (the "
        "projected baseline and disturbance runs, and a burst-free paper run if any) by at least "
        f"{BURST_MARGIN:.0%}, and that largest burst-free growth is no longer rising (its maximum over the last "
        f"{CEILING_TAIL:.0%} of the run at most {CEILING_RISE:.0%} above the maximum before). A growth at or below "
        "it, or a burst without an in-band mode: does not hold. A smaller margin or a still rising burst-free growth "
        "(a longer run or another integrator may move either): cannot be checked, with the margin stated. The "
        "states that carry the mode (participation factors) and Ĵ/J, K̂⁻¹/K⁻¹ there are listed.",
        checks.bursts_cause,
        note="Frozen-time eigenvalues of a time-varying loop are an indicator, not a proof: the growth is positive "
        "for part of every reference period even in runs without bursts (bursts section), so the criterion "
        "compares its size, not its sign. The burst is the simulated fact, the growing mode its reading.",
        if_not="a burst came without a growing in-band mode before it: the frozen-time reading does not explain it.",
    ),
    Claim(
        "bounded_projection",
        "§4, Figure 2 (with projection)",
        "ensures the global boundedness of all closed-loop signals with uncertainties",
        "Every config of configs/paper/bounded/ (the paper's runs with K̂⁻¹ ∈ [0.5, 1.5] K⁻¹, K̂ ∈ [0.5, 2] K, "
        "Ĵ ∈ [0.75, 2] J projected, the paper's leakage) runs 20 s without diverging and without a torque burst "
        "(as in row bounded_20s).",
        checks.bounded_projection,
        note="The projection is fjdsc's addition (controller.projection), not the paper's law: it shows what "
        "bounds the bursts, with estimates that start clipped into the intervals. The measured column names the "
        "estimates that end the run resting on a bound of their interval, and from when: those runs stay bounded "
        "because the projection holds those estimates, not because they converged inside the intervals.",
        if_not="this projection setting does not keep every paper run bounded over 20 s.",
    ),
    Claim(
        "beginning_15",
        "§4, after Figure 5",
        "the errors of links are less than 15% of desired amplitude in the beginning phase whether the inertia "
        "parameters, control laws parameters or external disturbance are changed or not",
        f"{_BEGIN}. In every paper run, max |e_j| over it < 15 % of A_j, on both links.",
        checks.beginning,
        if_not=_START_CAUSE,
    ),
    Claim(
        "initial_arbitrary",
        "§4, item 1",
        "The initial values of θ̂i are not restrained theoretically, that is, they can be selected arbitrarily",
        "Runs baseline, initial_50, initial_80 (θ̂(0) = 0, 50, 80 % of nominal) all reach their end time without "
        "diverging.",
        checks.initial_arbitrary,
        note="Three initial vectors between 0 and nominal cannot show 'arbitrarily'; the verdict covers these three.",
        if_not="a run from one of these initial estimates diverged.",
    ),
    Claim(
        "fig3_decrease",
        "§4, Figure 3",
        "the tracking errors of Links 1 and 2 respectively decrease as the estimated values are closer to the "
        "nominal value of θi",
        "RMS of e_j over the whole run strictly decreases from θ̂(0) = 0 % to 50 % to 80 % of nominal, on both links "
        "(needs T ≥ 1 s).",
        checks.fig3_decrease,
        if_not="not established; note that with Γ_i = 5e-5 the estimates hardly move during a run (parameter table), "
        "while a larger θ̂(0) also makes the start-up torques larger (torque table).",
    ),
    Claim(
        "fig3_times",
        "§4, Figure 3",
        "their simulation computing times are equal almost",
        "Cannot be checked by fjdsc: its computing work is set by its own adaptive-step stiff integrator (CVODES' "
        "BDF), not by the paper's solver, which the paper does not state. Shown: the integrator's right-hand-side "
        "evaluations of the 0/50/80 % runs (each one evaluation of the control law and the plant, the dominant and "
        "same cost in every run) and whether each is within ±20 % of their mean, with wall and CPU times (which "
        "vary with the machine's load between identical runs).",
        checks.fig3_times,
        note="A variable-step integrator's step count follows the start-up transient, and θ̂(0) changes that "
        "transient (the peak motor torque grows by an order of magnitude from 0 % to 80 %, see the torque table); "
        "a fixed-step solver would make the times equal by construction. Either reading is the solver's, not the "
        "controller's.",
    ),
    Claim(
        "short_period",
        "§4, item 1 and Conclusions",
        "the tracking errors can be lower if the estimated values of inertia parameters are closer to the nominal "
        "values / the tracking performance in a short period of time can be better if the inertia parameters are "
        "selected precisely",
        f"{_BEGIN}. Max |e_j| over it strictly decreases from θ̂(0) = 0 % to 50 % to 80 % of nominal, on both links.",
        checks.short_period,
        if_not="the start-up error is not set by θ̂(0) alone; see the beginning-phase row.",
    ),
    Claim(
        "fig4_small",
        "§4, item 2, Figure 4",
        "the tracking errors of Links 1 and 2 are kept small, even though the parameters of adaptive laws are changed",
        f"Run varying_gains (Γ_i = 5e-5 sin(t), η_i = 5e-4 sin(t)) reaches its end without diverging and its "
        f"{_STEADY} ≤ {_SMALL}, on both links.",
        checks.fig4_small,
        note="sin(t) < 0 for π < t < 2π: from t = 3.14 s the paper's modulated adaptation gains are negative, "
        "outside the paper's own stability conditions (Γ_i diagonal positive definite in eq. 37, η_i > 0 under "
        "eq. 38): the laws of eq. 38 then push θ̂ away, and V3 of eq. (37) is not a Lyapunov term; the "
        "theorem does not cover this run and the paper does not comment. "
        "Γ_i(0) = 0, so the start differs most (beginning-phase row).",
        if_not="see the beginning-phase row: with gains starting at 0 the estimates that drive the arm grow slowly.",
    ),
    Claim(
        "fig5_slight",
        "§4, item 3, Figure 5",
        "the external disturbances cause the tracking errors of the links slightly",
        f"max over the run of |e_j(disturbance) − e_j(baseline)| ≤ {_SMALL}, on both links (needs T ≥ 1 s).",
        checks.fig5_slight,
        if_not="not established; compare the Figure 5 remake, where the difference e11 − e1 can be read.",
    ),
    Claim(
        "fig5_weak",
        "§4, item 3, Figure 5",
        "tracking errors become weak quickly in 0.1 sec",
        "Run disturbance: |e_j(t)| ≤ 7.5 % of A_j for every t ≥ 0.1 s, i.e. the last time |e_j| exceeds 7.5 % A_j "
        "is ≤ 0.1 s, on both links (needs T ≥ 1 s).",
        checks.fig5_weak,
        if_not="the start-up transient lasts longer than 0.1 s; see the beginning-phase row.",
    ),
    Claim(
        "gains_eq46",
        "§4, gains",
        "the controller parameters are chosen by Eq. (46)",
        "The baseline gains meet the constant parts of eq. (46)'s conditions (see its definitions of Λ2*, Λ3*, Λ4*, "
        "τ1*, τ2* > 0), with K_M = max_j K_j: Λ2 > K_M/2, Λ3 > K_M + 2, Λ4 > 1/4, 1/τ1 > K_M + 1, 1/τ2 > 5/4, "
        "on every joint.",
        checks.gains_eq46,
        note="These are sufficient conditions of the proof; they say nothing of the size of the error bound Φ/2λ.",
        if_not="the printed gains break one of the proof's own conditions.",
    ),
    Claim(
        "insignificant",
        "Conclusions",
        "the joint tracking errors could be very insignificant, even though the initial estimated conditions of the "
        "inertia parameters were set to be far away from the real ones, the parameters of the control laws were "
        "changed, or the external disturbances were added",
        f"Every paper run: not diverged and {_STEADY} ≤ {_SMALL}, on both links.",
        checks.insignificant,
        if_not="one of the runs keeps errors above the paper's level at its end.",
    ),
    Claim(
        "nn_error",
        "§4, after Figure 5",
        "In literature [14] ... based on NN; the maximum tracking errors of links are more than 20% of input "
        "amplitude",
        f"fjdsc's NN method ({NN}, defaults) on the baseline experiment: max over the run and the links "
        f"of |e_j| / A_j > {NN_ERROR_LEVEL:.0%} (or the run diverges).",
        comparison_checks.nn_error,
        note=_NN_NOTE,
        if_not="the NN method tracks better than [14] reports; its error depends on its centres, widths and "
               "learning rates (controller.network), set by the documented rule, not tuned.",
    ),
    Claim(
        "nn_time",
        "§4, after Figure 5",
        "time-consumption is at least twice what this paper suggests",
        f"CPU time of the baseline's closed-loop run (its integration, on a second run once the loop is compiled), "
        f"{NN} over {DSC}, same compiled engine, each timed in the process that ran it: "
        f"≥ {NN_TIME_FACTOR:g}.",
        comparison_checks.nn_time,
        note=_NN_NOTE + " The run's time includes the integrator's steps, which the loop's stiffness sets.",
        if_not="compiled, the networks' extra arithmetic costs less than the paper's Simulink runs suggested.",
    ),
    Claim(
        "abstract_faster",
        "Abstract",
        "The used method does not need the aid of Neural Network (NN); it is simpler and calculates faster than "
        "the other adaptive methods",
        f"Against fjdsc's other adaptive method ({NN}) on the baseline experiment: fewer operations in "
        "the law's graph, a faster law evaluation (the same CasADi evaluator for both) and less CPU time for the run.",
        comparison_checks.simpler_faster,
        note=_NN_NOTE,
        if_not="one of the three costs is not lower for the DSC.",
    ),
    Claim(
        "less_error",
        "Conclusions, 1",
        "Less tracking error, better tracking performance and robustness against model uncertainties",
        f"Against the other adaptive method ({NN}) on the baseline experiment: lower max, steady and RMS "
        "|e_j| on every link, the DSC not diverging. The controllers given the true model are shown for scale "
        "only; the robustness part is judged in rows initial_arbitrary, fig3_decrease, fig4_small, fig5_slight "
        "and insignificant.",
        comparison_checks.less_error,
        note=_NN_NOTE,
        if_not="the NN method tracks at least as well on some link or figure.",
    ),
    Claim(
        "simpler",
        "Conclusions, 2",
        "Simpler calculation to avoid high-order derivative and iterative regression matrix",
        "Counted on one evaluation of the control law: exactly one regressor evaluation Y(q, q̇, v1, a1) (a call of "
        "a RigidModel method named regressor*) and no "
        "call of D(q), C(q, q̇), G(q), forward or inverse dynamics; α̇1, α̇2 come from the filters (eqs. 12, 21). "
        "The comparison with the other adaptive method is row abstract_faster.",
        checks.simpler,
        if_not="the law calls the rigid model more than once per evaluation.",
    ),
    Claim(
        "faster",
        "Conclusions, 3",
        "Shorter computation time to respond",
        f"As row abstract_faster's cost part: a faster law evaluation and less CPU time per run than {NN}.",
        comparison_checks.faster,
        note=_NN_NOTE,
        if_not="the NN method's law or run costs no more than the DSC's.",
    ),
    Claim(
        "easier_gains",
        "Conclusions, 4",
        "Easier selection of control parameters",
        "A qualitative comparison with other methods; no measurement decides it.",
        checks.cannot_with(
            lambda ev: "the paper's gains meet eq. (46) (row gains_eq46); no other gain set was tried in this report"
        ),
    ),
)


def evaluate_claim(claim: Claim, evidence: Evidence) -> ClaimResult:
    """A claim's verdict; missing evidence gives "cannot be checked" with the reason.

    Args:
        claim: the claim.
        evidence: the finished runs and counts.

    Returns:
        The claim with its outcome.
    """
    try:
        outcome = claim.evaluate(evidence)
    except NotCheckable as e:
        outcome = Outcome(Verdict.CANNOT_BE_CHECKED, str(e))
    return ClaimResult(claim, outcome)


def evaluate_claims(evidence: Evidence, claims: tuple[Claim, ...] = CLAIMS) -> list[ClaimResult]:
    """Every claim's verdict, in the paper's order.

    Args:
        evidence: the finished runs and counts.
        claims: the claims to judge (default: all of ``CLAIMS``).
    """
    return [evaluate_claim(cl, evidence) for cl in claims]
