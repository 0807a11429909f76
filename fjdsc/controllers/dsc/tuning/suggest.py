"""DSC gains from an arm's own D(q), K and J: a bandwidth ladder with an error budget.

With exact estimates the adaptive DSC decouples each joint into a cascade of
first-order loops (section 3, eqs. 17, 23, 29, 31):

.. math::
    \\dot{\\tilde q} = -\\Lambda_1 \\tilde q + r_1, \\quad
    D \\dot r_1 = -\\Lambda_2 r_1 + K z_1 + K s_1, \\quad
    \\dot z_1 = -\\Lambda_3 z_1 + z_2 + s_2, \\quad
    J \\dot z_2 = -\\Lambda_4 z_2

with the filter errors ``s_i = -τ_i α̇_i`` (eq. 31). ``suggest_gains`` puts the
poles of that cascade on a geometric ladder ω, ρω, ρ²ω, ρ³ω and the filters
at ρ⁴ω, per joint, from the link inertia d_i = min D_ii(q) along the
reference:

    Λ1 = ω_i, Λ2 = ρ ω_i d_i, Λ3 = ρ² ω_i, Λ4 = ρ³ ω_i J_i, τ1 = τ2 = 1/(ρ⁴ ω_i)

The filter lag makes the motor trail ᾱ1 by τ1, which the link feels as a
viscous torque −K τ1 q̇: a tracking error of about
``K τ1 ω_ref / (Λ1 Λ2) = K ω_ref / (ρ⁵ d ω³)`` of the amplitude. ω_i is the
asked bandwidth, raised where that error would exceed the budget. The
adaptation gains Γ are normalised so that the fastest mode of each estimate
group has the time constant ``adaptation_time`` along the reference, and
bounded so that no estimate can move by more than ``drift_fraction`` times its
own size in that time when the error signals carry the loop's whole torque
(the estimates whose terms carry a small share of the torque, Ĵ and the wrist
inertias, would otherwise swing through zero). The leakages η bias the
estimates by at most ``leakage_bias``, η2 also holding K̂⁻¹ against the drift
the filter-lag torque causes. The procedure and its derivation are in
``docs/gain_selection.md``.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from fjdsc.controllers import DSCGains
from fjdsc.controllers.dsc.schedule import Constant
from fjdsc.controllers.dsc.tuning.defaults import SUGGEST_DEFAULTS
from fjdsc.controllers.dsc.tuning.joint_model import joint_closed_loop, sinusoid_error_ratio
from fjdsc.errors import ConfigError
from fjdsc.model.base_parameters import BaseParameters, compute_base_parameters
from fjdsc.model.rigid import RigidModel
from fjdsc.reference import Reference
from fjdsc.validation.arguments import per_joint, positive_number

#: Smallest number of control samples per filter time constant τ in sampled use.
SAMPLES_PER_TAU = 2.0
#: A joint's excitation counts as at least this fraction of the largest joint's (steps 4-5):
#: a joint that carries almost no torque gets no huge Γ, which a transient would exploit.
EXCITATION_FLOOR = 0.01
#: Step 4's drift bound on θ̂1: a base parameter's size counts as at least this fraction of the
#: largest |β| of its kind (the URDF gives many as 0), its excitation as at least this fraction
#: of the largest parameter's (one barely seen along the reference is seen in every transient).
PARAMETER_FLOOR = 0.01
#: In sampled use θ̂2 = K̂⁻¹ and θ̂4 = Ĵ adapt this many times slower (docs/gain_selection.md, step 6).
SAMPLED_SLOWDOWN = {"Gamma2": 10.0, "Gamma4": 1000.0}


@dataclass(frozen=True)
class GainSuggestion:
    """Gains from ``suggest_gains`` with what they were derived from and what they predict.

    Attributes:
        gains: the ``controller.gains`` section (per-joint lists; Γ1 one entry per base parameter).
        bandwidth: ω_i, the link bandwidth used per joint [rad/s].
        link_inertia: d_i, the smallest D_ii(q) along the reference [kg.m^2].
        reference_rate: ω_ref,i = max |q̇_d| / amplitude per joint [rad/s].
        predicted_error_ratio: steady error / amplitude of the linear single-joint model at ω_ref,i.
        poles: closed-loop poles of the linear single-joint model, one array per joint [1/s].
        steady_torque: max |u| per joint of the ideal (exact-model) motion [N.m]: |τ_d + J q̈_m|.
        effort_limits: the URDF's effort limit per joint [N.m], NaN where none is stated.
        notes: warnings (error budget not met at this sample rate, torque above a limit, ...).
    """

    gains: dict
    bandwidth: np.ndarray
    link_inertia: np.ndarray
    reference_rate: np.ndarray
    predicted_error_ratio: np.ndarray
    poles: list
    steady_torque: np.ndarray
    effort_limits: np.ndarray
    notes: list = field(default_factory=list)

    def dsc_gains(self) -> DSCGains:
        """The gains as ``DSCGains`` (constant schedules)."""
        g = {k: np.atleast_1d(np.asarray(v, dtype=float)) for k, v in self.gains.items()}
        schedules: dict[str, Any] = {k: (v if k.startswith("tau") else Constant(v)) for k, v in g.items()}
        return DSCGains(**schedules)

    def to_yaml(self, joint_names: tuple[str, ...] = ()) -> str:
        """A ``controller:`` section to paste into an experiment file, with the derivation as comments."""
        lines = ["controller:", "  type: adaptive_dsc", "  gains:"]
        units = {"Lambda1": "[1/s]", "Lambda2": "[N.m.s/rad]", "Lambda3": "[1/s]", "Lambda4": "[N.m.s/rad]",
                 "tau1": "[s]", "tau2": "[s]", "Gamma1": "one per base parameter"}
        for name, value in self.gains.items():
            lines.append(f"    {name}: {_yaml_number(value)}" + (f"  # {units[name]}" if name in units else ""))
        head = ["# DSC gains from fjdsc.controllers.dsc.tuning.suggest.suggest_gains (docs/gain_selection.md)"]
        if joint_names:
            head.append(f"# joints: {', '.join(joint_names)}")
        head.append(f"# link bandwidth omega_i [rad/s]: {_yaml_number(self.bandwidth)}")
        head.append(f"# link inertia d_i = min D_ii along the reference [kg.m^2]: {_yaml_number(self.link_inertia)}")
        head.append(f"# predicted steady error / amplitude (linear model): {_yaml_number(self.predicted_error_ratio)}")
        head.append(f"# ideal-motion torque |u| [N.m]: {_yaml_number(self.steady_torque)}"
                    f" (effort limits: {_yaml_number(self.effort_limits)})")
        head.extend(f"# NOTE: {n}" for n in self.notes)
        lines.append("  theta_hat0:")
        lines.append("    fraction: 1.0    # start from the URDF's inertial data and the K, J given; "
                     "lower it to test the adaptation")
        return "\n".join(head + lines) + "\n"


def _yaml_float(x: float) -> str:
    """x to 4 digits in a form YAML 1.1 reads as a number (an exponent needs a dot: 3.0e+09)."""
    if not np.isfinite(x):
        return ".nan"
    text = f"{x:.4g}"
    mantissa, _, exponent = text.partition("e")
    if exponent and "." not in mantissa:
        text = f"{mantissa}.0e{exponent}"
    return text


def _yaml_number(value) -> str:
    arr = np.atleast_1d(np.asarray(value, dtype=float))
    items = [_yaml_float(x) for x in arr]
    if len(items) == 1:
        return items[0]
    return "[" + ", ".join(items) + "]"


def _reference_samples(reference: Reference, n: int, samples: int) -> tuple[np.ndarray, ...]:
    t = np.linspace(0.0, reference.horizon(), samples, endpoint=False)
    qd, dqd, ddqd = reference.on_grid(t)
    if qd.shape[1] != n:
        raise ConfigError(f"the reference has {qd.shape[1]} joints, the arm {n}", key="reference")
    return t, qd, dqd, ddqd


def _parameter_sizes(base: BaseParameters) -> np.ndarray:
    """|β_k|, floored at PARAMETER_FLOOR × the largest |β| of the same kind (m, first moments, inertias)."""
    kinds = np.array([_kind(base.names[c]) for c in base.columns])
    size = np.abs(np.asarray(base.nominal, dtype=float))
    for kind in set(kinds):
        mask = kinds == kind
        size[mask] = np.maximum(size[mask], PARAMETER_FLOOR * np.max(size[mask]))
    return size


def _kind(name: str) -> str:
    return "inertia" if name.startswith("I") else ("mass" if name.startswith("m") and name[1].isdigit() else "moment")


def _floored(mean_square: np.ndarray) -> np.ndarray:
    """A per-joint mean square, at least EXCITATION_FLOOR of the largest joint's."""
    return np.maximum(mean_square, EXCITATION_FLOOR * np.max(mean_square))


def _reported(procedure):
    """``suggest_gains`` whose numerical failures (K, J or a bandwidth far out of range) are one ConfigError."""

    @functools.wraps(procedure)
    def checked(*args, **kwargs) -> GainSuggestion:
        try:
            with np.errstate(all="ignore"):
                suggestion = procedure(*args, **kwargs)
        except np.linalg.LinAlgError as e:
            raise ConfigError(f"the gain procedure failed ({e}): K, J, the reference or the bandwidth are far out "
                              "of range for this arm; check their sizes and units", key="controller.gains") from e
        bad = [name for name, value in suggestion.gains.items() if not np.all(np.isfinite(np.asarray(value, float)))]
        if bad:
            raise ConfigError(f"the gain procedure gave non-finite {', '.join(bad)}: K, J, the reference or the "
                              "bandwidth are far out of range for this arm; check their sizes and units",
                              key="controller.gains")
        return suggestion

    return checked


@_reported
def suggest_gains(
    rigid: RigidModel,
    stiffness,
    motor_inertia,
    reference: Reference,
    bandwidth: float = SUGGEST_DEFAULTS["bandwidth"],
    *,
    ratio: float = SUGGEST_DEFAULTS["ratio"],
    error_budget: float = SUGGEST_DEFAULTS["error_budget"],
    adaptation_time: float = SUGGEST_DEFAULTS["adaptation_time"],
    leakage_bias: float = SUGGEST_DEFAULTS["leakage_bias"],
    sample_rate: float | None = None,
    drift_fraction: float = SUGGEST_DEFAULTS["drift_fraction"],
    base: BaseParameters | None = None,
    samples: int = 200,
) -> GainSuggestion:
    """Gains of the adaptive DSC for an arm, from its D(q), K, J and the reference it will track.

    The procedure of ``docs/gain_selection.md``:

    1. d_i = min D_ii(q_d(t)) along the reference; ω_ref,i = max |q̇_d,i| / amplitude_i.
    2. ω_i = max(bandwidth, (K_i ω_ref,i / (ε ρ⁵ d_i))^(1/3)): the filter-lag error
       K τ1 ω_ref / (Λ1 Λ2) stays within the budget ε. With a sample rate f_s, ρ⁴ ω_i is
       capped at f_s / SAMPLES_PER_TAU (then the budget may be missed; a note says so).
    3. Λ1 = ω_i, Λ2 = ρ ω_i d_i, Λ3 = ρ² ω_i, Λ4 = ρ³ ω_i J_i, τ1 = τ2 = 1/(ρ⁴ ω_i).
    4. Γ from the excitation along the ideal motion (q = q_d, τ_d = D q̈_d + C q̇_d + G,
       q_m = q_d + τ_d / K, u = τ_d + J q̈_m, link torque ms(u_r) = ms(τ_d) + ms(K τ1 q̇_d)),
       each the smaller of a convergence rate 1 / T_a and a drift bound f = ``drift_fraction``:
       Γ1 = min(c / diag(M1), f S² / (T_a e)), M1 = mean(Y_bᵀ Λ2⁻¹ Y_b), c such that the fastest
       mode of Γ1 M1 is 1 / T_a, S = |β| (at least PARAMETER_FLOOR of the largest of its kind),
       e = S Σ_i rms(Y_b,ik) rms(u_r,i) / Λ2,i (at least PARAMETER_FLOOR of the largest);
       Γ2 = f Λ2 / (T_a K ms(u_r)); Γ3 = f Λ4 / (T_a ms(τ_d / K));
       Γ4 = min(Λ4 / (T_a ms(q̈_m)), f J Λ4 / (T_a rms(q̈_m) rms(u))).
    5. η_i = leakage_bias × the smallest excitation of its group (leakage bias ≤ leakage_bias);
       η2 at least what keeps K θ̂2 ≤ 1 + f against the filter-lag drift on every joint.
    6. With a sample rate, Γ2 and Γ4 are divided by ``SAMPLED_SLOWDOWN``.

    Args:
        rigid: the arm.
        stiffness: K, per joint or scalar [N.m/rad].
        motor_inertia: J, per joint or scalar, reflected to the joint [kg.m^2].
        reference: the trajectory to track (sizes the error budget and the adaptation).
        bandwidth: the smallest link bandwidth ω [rad/s] (Λ1).
        ratio: ρ > 1, the spacing of the nested loops.
        error_budget: ε, the allowed filter-lag error as a fraction of the amplitude.
        adaptation_time: T_a [s], time constant of the fastest adaptation mode.
        leakage_bias: the largest relative bias the σ-modification may cause.
        sample_rate: the rate [Hz] of a sampled loop that will call ``Controller.step``,
            or None for the continuous-time law.
        drift_fraction: f in (0, 1], the largest move of an estimate within T_a, as a fraction
            of its own size, when the error signals carry the loop's whole torque.
        base: the arm's base parameters (computed when not given).
        samples: points along the reference for the averages.

    Returns:
        The gains, with the linear model's predicted error and poles per joint.

    Raises:
        ConfigError: a non-positive K, J, bandwidth, ratio ≤ 1, drift_fraction outside (0, 1],
            or a reference of another size.
    """
    n = rigid.n
    K = per_joint(stiffness, n, "stiffness K", "N.m/rad", positive=True)
    J = per_joint(motor_inertia, n, "motor inertia J", "kg.m^2", positive=True)
    for name, value in (("bandwidth", bandwidth), ("error_budget", error_budget),
                        ("adaptation_time", adaptation_time), ("leakage_bias", leakage_bias)):
        positive_number(value, name)
    if not ratio > 1:
        raise ConfigError(f"must be > 1 (each loop faster than the one it serves), got {ratio}", key="ratio")
    if not 0 < drift_fraction <= 1:
        raise ConfigError(f"must be in (0, 1], got {drift_fraction}", key="drift_fraction")
    if sample_rate is not None:
        positive_number(sample_rate, "sample_rate [Hz]")
    base = base if base is not None else compute_base_parameters(rigid)
    rho = float(ratio)
    notes: list[str] = []

    # 1. Link inertia and reference rate along the reference.
    t, qd, dqd, ddqd = _reference_samples(reference, n, samples)
    d = np.min([np.diag(rigid.inertia(q)) for q in qd], axis=0)
    amplitude = 0.5 * (qd.max(axis=0) - qd.min(axis=0))
    moving = amplitude > 1e-9
    w_ref = np.where(moving, np.max(np.abs(dqd), axis=0) / np.where(moving, amplitude, 1.0), 0.0)

    # 2. Bandwidth per joint from the filter-lag error budget.
    w_budget = np.cbrt(K * w_ref / (error_budget * rho**5 * d))
    w = np.maximum(float(bandwidth), w_budget)
    if sample_rate is not None:
        w_max = sample_rate / (SAMPLES_PER_TAU * rho**4)
        if np.any(w > w_max):
            capped = [rigid.joint_names[i] for i in np.flatnonzero(w > w_max)]
            notes.append(
                f"at {sample_rate:g} Hz the filters need tau >= {SAMPLES_PER_TAU:g}/f_s, "
                f"so omega <= {w_max:.3g} rad/s; "
                f"capped on {', '.join(capped)}: the error budget {error_budget:g} is not met there"
            )
            w = np.minimum(w, w_max)

    # 3. The ladder.
    L1, L2, L3, L4 = w, rho * w * d, rho**2 * w, rho**3 * w * J
    tau = 1.0 / (rho**4 * w)

    # 4. Adaptation gains: each estimate converges in T_a along the ideal motion (Γ M = 1/T_a), and
    #    none can move by more than f times its own size in T_a when the error signal carries the
    #    loop's whole torque (r1 ≈ u_r / Λ2, z2 ≈ u / Λ4). The second bound is the binding one for an
    #    estimate whose term carries a small share of the torque: Ĵ, the wrist inertias.
    f, T_a = drift_fraction, adaptation_time
    Yb = np.array([rigid.regressor(q, v, v, a)[:, base.columns] for q, v, a in zip(qd, dqd, ddqd)])
    tau_d = Yb @ base.nominal  # D q̈_d + C q̇_d + G along the reference
    q_m = qd + tau_d / K
    dt = t[1] - t[0]
    ddq_m = np.gradient(np.gradient(q_m, dt, axis=0), dt, axis=0)
    # Mean squares per joint (each at least EXCITATION_FLOOR of the largest joint's): the link torque
    # u_r carries τ_d and the filter-lag torque K τ1 q̇_d the link loop supplies as feedback (step 2).
    ur2 = _floored(np.mean(tau_d**2, axis=0)) + np.mean((K * tau * dqd) ** 2, axis=0)
    lag_share = np.mean((K * tau * dqd) ** 2, axis=0) / ur2
    u2 = _floored(np.mean((tau_d + J * ddq_m) ** 2, axis=0))  # motor torque u = τ_d + J q̈_m
    defl2 = _floored(np.mean(tau_d**2, axis=0)) / K**2  # deflection x1 − q = τ_d / K
    acc2 = _floored(np.mean(ddq_m**2, axis=0)) + 1e-12  # motor acceleration ≈ α̇2
    # θ̂1 = β: convergence over the coupled matrix M1, drift bound per parameter of size S1.
    M1 = np.einsum("kij,i,kil->jl", Yb, 1.0 / L2, Yb) / len(Yb)
    m1 = np.maximum(np.diag(M1), 1e-9 * np.max(np.diag(M1)))
    S = 1.0 / np.sqrt(m1)
    c1 = 1.0 / (T_a * np.max(np.linalg.eigvalsh(S[:, None] * M1 * S[None, :])))
    S1 = _parameter_sizes(base)
    # |θ̂1'| ≤ Γ1 Σ_i rms(Y_ik) rms(u_r,i) / Λ2,i =: Γ1 e1 / S1; e1 in torque units, floored: a
    # parameter barely seen along the reference is seen in every transient.
    e1 = S1 * (np.sqrt(np.mean(Yb**2, axis=0)) * (np.sqrt(ur2) / L2)[:, None]).sum(axis=0)
    e1 = np.maximum(e1, PARAMETER_FLOOR * np.max(e1))
    Gamma1 = np.minimum(c1 / m1, f * S1**2 / (T_a * e1))
    # θ̂2 = K̂⁻¹ (regressor u_r, loop Λ2), θ̂3 = K̂ (x1 − q, Λ4), θ̂4 = Ĵ (α̇2, Λ4):
    # Γ = min(Λ / (T_a ms(φ)), f |θ| Λ / (T_a rms(φ) rms(loop torque))); for θ̂2, θ̂3 the two agree
    # up to f, for θ̂4 the second is smaller by about J rms(q̈_m) / rms(u), the share of Ĵ's term.
    m2, m3, m4 = K * ur2 / L2, defl2 / L4, acc2 / L4  # excitation of θ̂2, θ̂3, θ̂4 per joint
    Gamma2 = f / (T_a * m2)
    Gamma3 = f / (T_a * m3)
    Gamma4 = np.minimum(1.0 / (T_a * m4), f * J * L4 / (T_a * np.sqrt(acc2 * u2)))
    if sample_rate is not None:
        # 6. Euler-stepped in a sampled loop, θ̂2 and θ̂4 are the first estimates to run away while the
        #    loop corrects a wrong start: θ̂2's law holds +Γ2 Λ2 r1² (u_r contains −Λ2 r1), θ̂4's
        #    excitation α̇2 is a filtered motor acceleration, 10-100 times its steady level then.
        Gamma2 = Gamma2 / SAMPLED_SLOWDOWN["Gamma2"]
        Gamma4 = Gamma4 / SAMPLED_SLOWDOWN["Gamma4"]
        notes.append(f"sampled loop: theta2 (K-hat^-1) adapts {SAMPLED_SLOWDOWN['Gamma2']:g} times slower and "
                     f"theta4 (J-hat) {SAMPLED_SLOWDOWN['Gamma4']:g} times slower; start J-hat from the drive's data")

    # 5. Leakage: bias η/m ≤ leakage_bias on every well-excited estimate.
    strong = np.diag(M1) >= 1e-3 * np.max(np.diag(M1))
    eta1 = leakage_bias * float(np.min(np.diag(M1)[strong]))
    eta2, eta3, eta4 = (leakage_bias * float(np.min(m)) for m in (m2, m3, m4))
    # θ̂2's law holds +Γ2 Λ2 r1² (u_r contains −Λ2 r1): the lag torque pushes K̂⁻¹ up, held back by
    # the excitation where τ_d dominates, only by the leakage where the lag does. Averaged, with
    # x = K θ̂2 and s the lag's share of ms(u_r):  x' ∝ (1 − x)(1 − s) + s / x² − (η2 / m2) x.
    # η2 keeps the balance x ≤ 1 + f on every joint.
    x_max = 1.0 + f
    need = (lag_share / x_max**2 - (x_max - 1.0) * (1.0 - lag_share)) / x_max
    eta2 = max(eta2, float(np.max(need * m2)))

    gains = {
        "Lambda1": L1, "Lambda2": L2, "Lambda3": L3, "Lambda4": L4, "tau1": tau, "tau2": tau.copy(),
        "Gamma1": Gamma1, "Gamma2": Gamma2, "Gamma3": Gamma3, "Gamma4": Gamma4,
        "eta1": eta1, "eta2": eta2, "eta3": eta3, "eta4": eta4,
    }
    gains = {k: (np.round(np.atleast_1d(v).astype(float), 12).tolist() if np.ndim(v) else float(v))
             for k, v in gains.items()}

    # The linear single-joint model: predicted error at ω_ref and the poles.
    ratios: list[float] = []
    poles = []
    for i in range(n):
        A, B = joint_closed_loop(d[i], K[i], J[i], L1[i], L2[i], L3[i], L4[i], tau[i], tau[i])
        poles.append(np.linalg.eigvals(A))
        ratios.append(sinusoid_error_ratio(A, B, w_ref[i]) if moving[i] else 0.0)
    errors = np.array(ratios)
    if np.any(errors > error_budget * 1.5):
        worst = int(np.argmax(errors))
        notes.append(f"predicted error ratio {errors[worst]:.3g} on {rigid.joint_names[worst]} "
                     f"exceeds the budget {error_budget:g}")

    steady_torque = np.max(np.abs(tau_d + J * ddq_m), axis=0)
    limits = rigid.effort_limits()
    over = np.isfinite(limits) & (steady_torque > limits)
    if np.any(over):
        names = ", ".join(rigid.joint_names[i] for i in np.flatnonzero(over))
        notes.append(f"the ideal motion alone needs more torque than the effort limit on {names}")
    return GainSuggestion(
        gains=gains, bandwidth=w, link_inertia=d, reference_rate=w_ref, predicted_error_ratio=errors,
        poles=poles, steady_torque=steady_torque, effort_limits=limits, notes=notes,
    )
