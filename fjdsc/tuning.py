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
group has the time constant ``adaptation_time`` along the reference, and the
leakages η bias the estimates by at most ``leakage_bias``. The procedure and
its derivation are in ``docs/gain_selection.md``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .controllers.dsc_gains import DSCGains
from .errors import FjdscError
from .model.base_parameters import BaseParameters, compute_base_parameters
from .model.rigid import RigidModel
from .reference import Reference, SinusoidReference
from .schedule import Constant

#: Smallest number of control samples per filter time constant τ in sampled use.
SAMPLES_PER_TAU = 2.0
#: A joint's excitation counts as at least this fraction of the largest joint's (steps 4-5):
#: a joint that carries almost no torque gets no huge Γ, which a transient would exploit.
EXCITATION_FLOOR = 0.01
#: A base parameter whose nominal value is ~0 counts as large enough to carry this fraction of
#: the torque of a joint it acts on (its drift bound, step 4).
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
        return DSCGains(**{k: (v if k.startswith("tau") else Constant(v)) for k, v in g.items()})

    def to_yaml(self, joint_names: tuple[str, ...] = ()) -> str:
        """A ``controller:`` section to paste into an experiment file, with the derivation as comments."""
        lines = ["controller:", "  type: adaptive_dsc", "  gains:"]
        units = {"Lambda1": "[1/s]", "Lambda2": "[N.m.s/rad]", "Lambda3": "[1/s]", "Lambda4": "[N.m.s/rad]",
                 "tau1": "[s]", "tau2": "[s]", "Gamma1": "one per base parameter"}
        for name, value in self.gains.items():
            lines.append(f"    {name}: {_yaml_number(value)}" + (f"  # {units[name]}" if name in units else ""))
        head = ["# DSC gains from fjdsc.tuning.suggest_gains (docs/gain_selection.md)"]
        if joint_names:
            head.append(f"# joints: {', '.join(joint_names)}")
        head.append(f"# link bandwidth omega_i [rad/s]: {_yaml_number(self.bandwidth)}")
        head.append(f"# link inertia d_i = min D_ii along the reference [kg.m^2]: {_yaml_number(self.link_inertia)}")
        head.append(f"# predicted steady error / amplitude (linear model): {_yaml_number(self.predicted_error_ratio)}")
        head.append(f"# ideal-motion torque |u| [N.m]: {_yaml_number(self.steady_torque)}"
                    f" (effort limits: {_yaml_number(self.effort_limits)})")
        head.extend(f"# NOTE: {n}" for n in self.notes)
        lines.append("  theta_hat0:")
        lines.append("    fraction: 1.0    # start from the URDF's inertial data and the K, J given; lower it to test the adaptation")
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


def joint_closed_loop(
    d: float, k: float, j: float, Lambda1: float, Lambda2: float, Lambda3: float, Lambda4: float,
    tau1: float, tau2: float,
) -> tuple[np.ndarray, np.ndarray]:
    """The linear closed loop of one joint under the DSC with exact estimates (no gravity, D = d).

    State ``(q, q̇, q_m, q̇_m, α1, α2)``, input ``(q_d, q̇_d, q̈_d)``; the law is eqs. (9)-(28)
    with θ̂ = θ, the plant eqs. (1)-(2) for one joint.

    Args:
        d: link inertia [kg.m^2].
        k: joint stiffness [N.m/rad].
        j: motor inertia reflected to the joint [kg.m^2].
        Lambda1, Lambda2, Lambda3, Lambda4, tau1, tau2: the joint's gains (units of ``DSCGains``).

    Returns:
        (A, B) with ẋ = A x + B (q_d, q̇_d, q̈_d).
    """
    rows = np.eye(9)
    q, dq, qm, dqm, al1, al2, qd, dqd, ddqd = rows
    q_tilde = q - qd  # eq. (10)
    v1 = dqd - Lambda1 * q_tilde
    a1 = ddqd - Lambda1 * (dq - dqd)
    r1 = dq - v1
    u_r = d * a1 - Lambda2 * r1  # eq. (10), C = G = 0
    alpha1_bar = q + u_r / k  # eq. (9)
    dalpha1 = (alpha1_bar - al1) / tau1  # eq. (12)
    z1 = qm - al1  # eq. (13)
    alpha2_bar = dalpha1 - Lambda3 * z1  # eq. (20)
    dalpha2 = (alpha2_bar - al2) / tau2  # eq. (21)
    z2 = dqm - al2  # eq. (22)
    u = k * (qm - q) + j * dalpha2 - Lambda4 * z2  # eq. (26)
    ddq = k * (qm - q) / d  # eq. (1)
    ddqm = (u - k * (qm - q)) / j  # eq. (2)
    M = np.vstack([dq, ddq, dqm, ddqm, dalpha1, dalpha2])
    return M[:, :6], M[:, 6:]


def sinusoid_error_ratio(A: np.ndarray, B: np.ndarray, omega: float) -> float:
    """|q − q_d| / |q_d| in steady state for q_d = sin(ω t) through the linear loop (A, B)."""
    b = B[:, 0] + 1j * omega * B[:, 1] - omega**2 * B[:, 2]
    x = np.linalg.solve(1j * omega * np.eye(A.shape[0]) - A, b)
    return float(abs(x[0] - 1.0))


def _reference_samples(reference: Reference, n: int, samples: int) -> tuple[np.ndarray, ...]:
    if isinstance(reference, SinusoidReference):
        f = np.asarray(reference.frequency, dtype=float)
        horizon = 1.0 / float(np.min(f[f > 0])) if np.any(f > 0) else 1.0
    else:
        horizon = 10.0
    t = np.linspace(0.0, horizon, samples, endpoint=False)
    qd, dqd, ddqd = (np.array(x) for x in zip(*(reference.sample(ti) for ti in t)))
    if qd.shape[1] != n:
        raise FjdscError(f"the reference has {qd.shape[1]} joints, the arm {n}")
    return t, qd, dqd, ddqd


def _joint_vector(name: str, value, n: int, unit: str) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    arr = np.full(n, float(arr)) if arr.ndim == 0 else arr
    if arr.shape != (n,) or not np.all(np.isfinite(arr)) or np.any(arr <= 0):
        raise FjdscError(f"{name} must be a positive scalar or {n} positive entries [{unit}], got {np.atleast_1d(arr).tolist()}")
    return arr


def suggest_gains(
    rigid: RigidModel,
    stiffness,
    motor_inertia,
    reference: Reference,
    bandwidth: float,
    *,
    ratio: float = 3.0,
    error_budget: float = 0.005,
    adaptation_time: float = 1.0,
    leakage_bias: float = 0.01,
    sample_rate: float | None = None,
    drift_fraction: float = 0.5,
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
    4. Γ from the excitation along the ideal motion (q = q_d, u_r = τ_d = D q̈_d + C q̇_d + G):
       Γ1 = c / diag(M1), M1 = mean(Y_bᵀ Λ2⁻¹ Y_b), c such that the fastest mode of Γ1 M1 is
       1 / adaptation_time; Γ2 = Λ2 / (T_a K mean(τ_d²)); Γ3 = Λ4 / (T_a mean((τ_d/K)²));
       Γ4 = Λ4 / (T_a mean(q̈_m²)) with q_m = q_d + τ_d / K.
    5. η_i = leakage_bias × the smallest excitation of its group (leakage bias ≤ leakage_bias).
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
        base: the arm's base parameters (computed when not given).
        samples: points along the reference for the averages.

    Returns:
        The gains, with the linear model's predicted error and poles per joint.

    Raises:
        FjdscError: a non-positive K, J, bandwidth, ratio ≤ 1, or a reference of another size.
    """
    n = rigid.n
    K = _joint_vector("stiffness K", stiffness, n, "N.m/rad")
    J = _joint_vector("motor inertia J", motor_inertia, n, "kg.m^2")
    for name, value in (("bandwidth", bandwidth), ("error_budget", error_budget),
                        ("adaptation_time", adaptation_time), ("leakage_bias", leakage_bias)):
        if not np.isfinite(value) or value <= 0:
            raise FjdscError(f"{name} must be positive, got {value}")
    if not ratio > 1:
        raise FjdscError(f"ratio must be > 1 (each loop faster than the one it serves), got {ratio}")
    if sample_rate is not None and not sample_rate > 0:
        raise FjdscError(f"sample_rate must be positive [Hz], got {sample_rate}")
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
                f"at {sample_rate:g} Hz the filters need tau >= {SAMPLES_PER_TAU:g}/f_s, so omega <= {w_max:.3g} rad/s; "
                f"capped on {', '.join(capped)}: the error budget {error_budget:g} is not met there"
            )
            w = np.minimum(w, w_max)

    # 3. The ladder.
    L1, L2, L3, L4 = w, rho * w * d, rho**2 * w, rho**3 * w * J
    tau = 1.0 / (rho**4 * w)

    # 4. Adaptation gains from the excitation along the ideal motion.
    Yb = np.array([rigid.regressor(q, v, v, a)[:, base.columns] for q, v, a in zip(qd, dqd, ddqd)])
    tau_d = Yb @ base.nominal  # D q̈_d + C q̇_d + G along the reference
    M1 = np.einsum("kij,i,kil->jl", Yb, 1.0 / L2, Yb) / len(Yb)
    m1 = np.maximum(np.diag(M1), 1e-9 * np.max(np.diag(M1)))
    S = 1.0 / np.sqrt(m1)
    c1 = 1.0 / (adaptation_time * np.max(np.linalg.eigvalsh(S[:, None] * M1 * S[None, :])))
    Gamma1 = c1 / m1
    tau2_mean = np.mean(tau_d**2, axis=0)
    tau2_mean = np.maximum(tau2_mean, EXCITATION_FLOOR * np.max(tau2_mean))  # weakly loaded joints
    defl2 = tau2_mean / K**2
    q_m = qd + tau_d / K
    dt = t[1] - t[0]
    ddq_m = np.gradient(np.gradient(q_m, dt, axis=0), dt, axis=0)
    acc2 = np.mean(ddq_m**2, axis=0)
    acc2 = np.maximum(acc2, EXCITATION_FLOOR * np.max(acc2) + 1e-12)
    # Excitations (mean squares) per joint: θ̂2's regressor u_r carries τ_d and the filter-lag torque
    # K τ1 q̇_d that the link loop supplies as feedback; θ̂3's is the deflection, θ̂4's the motor acceleration.
    lag2 = np.mean((K * tau * dqd) ** 2, axis=0)
    u_d2 = np.mean((tau_d + J * ddq_m) ** 2, axis=0)  # the motor torque of the ideal motion
    u_d2 = np.maximum(u_d2, EXCITATION_FLOOR * np.max(u_d2))
    ur2 = tau2_mean + lag2
    m2, m3, m4 = K * ur2 / L2, defl2 / L4, acc2 / L4  # excitation of θ̂2, θ̂3, θ̂4 per joint
    # Drift bound: with the loop's whole torque as error signal (r1 ≈ u_r / Λ2, z2 ≈ u_d / Λ4),
    # |θ̂'| T_a ≤ f |θ|:  Γ = f |θ| Λ / (T_a rms(regressor) rms(loop torque)).
    f = drift_fraction
    Gamma2 = f * (1.0 / K) * L2 / (adaptation_time * ur2)
    Gamma3 = f * K * L4 / (adaptation_time * np.sqrt(defl2 * u_d2))
    Gamma4 = f * J * L4 / (adaptation_time * np.sqrt(acc2 * u_d2))
    # θ̂1: each base parameter is excited on every joint it acts on, r1_i ≈ u_r,i / Λ2,i.
    T1 = np.sqrt(ur2)
    Y_rms = np.sqrt(np.mean(Yb**2, axis=0))  # (n, p)
    E1 = (Y_rms * (T1 / L2)[:, None]).sum(axis=0)
    with np.errstate(divide="ignore"):
        floor = PARAMETER_FLOOR * np.min(np.where(Y_rms > 0, T1[:, None] / Y_rms, np.inf), axis=0)
    S1 = np.maximum(np.abs(base.nominal), np.where(np.isfinite(floor), floor, 0.0))
    with np.errstate(divide="ignore", invalid="ignore"):
        bound1 = np.where(E1 > 0, f * S1 / (adaptation_time * E1), np.inf)
    Gamma1 = np.minimum(Gamma1, bound1)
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
    # θ̂2's law holds +Γ2 Λ2 r1² (u_r contains −Λ2 r1): the lag feedback pushes K̂⁻¹ up on every
    # joint, balanced by its excitation where τ_d dominates and only by the leakage where the lag
    # does. Averaged, with x = K θ̂2 and s the lag's share of mean(u_r²):
    #   x' ∝ (1 − x)(1 − s) + s / x² − (η2 / m2) x;  η2 keeps x ≤ 1 + f on every joint.
    share = lag2 / ur2
    x_max = 1.0 + f
    mu = (share / x_max**2 - f * (1.0 - share)) / x_max
    eta2 = max(eta2, float(np.max(mu * m2)))

    gains = {
        "Lambda1": L1, "Lambda2": L2, "Lambda3": L3, "Lambda4": L4, "tau1": tau, "tau2": tau.copy(),
        "Gamma1": Gamma1, "Gamma2": Gamma2, "Gamma3": Gamma3, "Gamma4": Gamma4,
        "eta1": eta1, "eta2": eta2, "eta3": eta3, "eta4": eta4,
    }
    gains = {k: (np.round(np.atleast_1d(v).astype(float), 12).tolist() if np.ndim(v) else float(v)) for k, v in gains.items()}

    # The linear single-joint model: predicted error at ω_ref and the poles.
    errors, poles = [], []
    for i in range(n):
        A, B = joint_closed_loop(d[i], K[i], J[i], L1[i], L2[i], L3[i], L4[i], tau[i], tau[i])
        poles.append(np.linalg.eigvals(A))
        errors.append(sinusoid_error_ratio(A, B, w_ref[i]) if moving[i] else 0.0)
    errors = np.array(errors)
    if np.any(errors > error_budget * 1.5):
        worst = int(np.argmax(errors))
        notes.append(f"predicted error ratio {errors[worst]:.3g} on {rigid.joint_names[worst]} exceeds the budget {error_budget:g}")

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
