"""RBF-NN adaptive backstepping / DSC: the paper's four steps with the model replaced by RBF networks.

Sources: C. Li, W. Cui et al., "Neural network adaptive backstepping control of
multi-link flexible-joint robots", J. Shanghai Jiaotong Univ. 50(7), 2016 (the
paper's ref. [14]); S. J. Yoo, J. B. Park, Y. H. Choi, "Adaptive output feedback
control of flexible-joint robots using neural networks: dynamic surface design
approach", IEEE TNN 19(10), 2008. The structure is the paper's DSC (``dsc_law``,
eqs. 9-29); the model term Y θ̂1 and the motor-side unknowns K, J are each
replaced by a Gaussian RBF network with an online weight law and σ-modification:

- e = q − q_d, v1 = q̇_d − Λ1 e, a1 = q̈_d − Λ1 (q̇ − q̇_d), r1 = q̇ − v1.
- Link network, Z1 = (q, q̇, v1, a1) (4n inputs): f̂1 = Ŵ1ᵀ S1(Z1), Ŵ1 ∈ R^(l1×n), approximates
  f1 = D a1 + C v1 + G; τ_d = Ŵ1ᵀ S1 − Λ2 r1 (replaces eq. 11);
  Ŵ1̇ = −Γ_W1 (S1 r1ᵀ + σ1 Ŵ1).
- ᾱ1 = q + diag(τ_d) θ̂2 with θ̂2 = K̂⁻¹ adapted by eq. (38)'s θ̂2 law (kept from the paper,
  with τ_d for u_r): θ̂2̇ = −Γ2 (τ_d r1) − η2 Γ2 θ̂2.
- Filters and surfaces exactly as eqs. (12), (13), (20)-(22): τ1 α̇1 + α1 = ᾱ1, z1 = q_m − α1,
  ᾱ2 = α̇1 − Λ3 z1, τ2 α̇2 + α2 = ᾱ2, z2 = q̇_m − α2.
- Motor network per joint i, Z2_i = (q_m,i − q_i, α̇2,i): f̂2_i = Ŵ2_iᵀ S2(Z2_i) approximates
  f2_i = K_i (q_m,i − q_i) + J_i α̇2,i; u_i = f̂2_i − Λ4_i z2_i (replaces eq. 28);
  Ŵ2_i̇ = −Γ_W2 (S2 z2_i + σ2 Ŵ2_i). (J ż2 = u − f2: with V = ½ J z2² + ½ W̃ᵀΓ⁻¹W̃,
  W̃ = Ŵ − W*, V̇ = −Λ4 z2² − σ2 W̃ᵀŴ + ε z2, the usual bounded-error result.)

Choices the sources leave open (each a documented rule, not tuned to a plot):

- Centres: the link net's l1 centres lie on the diagonal of its input box (c_j,k = ξ_j range_k,
  ξ_j evenly spaced in [−1, 1]): a grid in 4n dimensions is not feasible and diagonal centres are
  what this literature uses. Its cost: with z the inputs in units of their ranges, every s_j
  depends on z only through ‖z‖² and the mean of z, so f̂1 can only be a function of those two
  numbers, and the residual is left to −Λ2 r1 (the link error stays near 10 % of the amplitude
  on the paper arm). The motor net (2 inputs) has a full grid of nodes_per_input² centres.
- Ranges per input signal (link: q, q̇, v1, a1; motor: δ = q_m − q, α̇2), default from the ideal
  motion q = q_d: max |q_d|, max |q̇_d|, max |q̇_d|, max |q̈_d|; max |τ_i / K_i| with
  τ = D q̈_d + C q̇_d + G along q_d; max |q̈_d| (α̇2 ≈ q̈_m ≈ q̈_d). Each at least 1e-3.
- Widths: b_k = range_k √m (m inputs of the net), so the exponent is the mean squared distance
  to the centre in units of the ranges: the nets' coverage does not shrink as n grows.
- Nodes: l1 = 11, nodes_per_input = 5 (l2 = 25). Initial weights 0.
- Weight gains: Γ_W1 = Λ1 Λ2 / l1 and Γ_W2 = Λ3 Λ4 / l2 per joint. Quasi-statically (r1 ≈ W̃ᵀS / Λ2)
  a weight error decays at the rate Γ_W1 |S1|² / Λ2, and |S|² ≤ l: so no input makes the weights
  adapt faster than the loop they serve (rates Λ1, Λ3). (Γ = Λ1 Λ2, the same for |S| ≈ 1, diverged
  on the paper arm within 1 s: the weight and θ̂2 laws are bilinear and the fast one ran away.)
- Leakage: σ1 = σ2 = ε A_i Λ1,i / F_i, ε = 0.005 (the gain procedure's error budget), A_i the
  amplitude (at least 1e-3 rad), F_i = max |τ_i| of the ideal motion (at least 1 % of the largest
  and 1e-6): the steady error the leakage causes, ≈ σ F / Λ1, is about ε A.
- θ̂2(0) = fraction × K⁻¹, fraction 0 by default (as ``adaptive_dsc``'s ``theta_hat0``).
- Λ1..Λ4, τ1, τ2, Γ2: given, or the suggested gains of the DSC (``fjdsc gains``) at a link bandwidth of
  10 rad/s (``RBF_DEFAULT_BANDWIDTH``; at the DSC's own default of 20 rad/s the paper arm diverges within 0.1 s).
- η2 (θ̂2's leakage), when not given, is not the DSC's suggestion: with τ_d = f̂1 − Λ2 r1 the θ̂2
  law contains +Γ2 Λ2 r1², which pumps θ̂2 up as long as r1 ≠ 0, and a network leaves a larger r1
  than the DSC's exact regressor. With the DSC's η2 (30 on the paper arm) K θ̂2 climbed past the
  loops' spacing ρ and the paper arm diverged at about 3 s, with or without the networks. The rule:
  the leakage balances that pumping at θ̂2 = K⁻¹ when the error is e_p = 5 % of the amplitude
  (r1 ≈ Λ1 e_p): η2,i = K_i Λ2,i (Λ1,i e_p,i)², per joint (K is the nominal stiffness, which
  fjdsc's configs give; the law itself does not use it).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import partial
from typing import Any, NamedTuple

import numpy as np

from fjdsc.controllers.base import Controller, LawOutput, Measurement, ReferenceSample, StateBlock
from fjdsc.controllers.baselines.stateless import gain_vector
from fjdsc.controllers.dsc.backbone import surfaces, theta2_rate, tracking_errors
from fjdsc.controllers.filtered import FilteredState
from fjdsc.controllers.ops import NUMPY, ArrayOps, casadi_ops
from fjdsc.controllers.plugin import ControllerType
from fjdsc.controllers.rbf_nn.basis import RANGE_FLOOR, GaussianBasis, diagonal_centres, grid_centres, ideal_motion
from fjdsc.controllers.rbf_nn.build import rbf_nn
from fjdsc.controllers.rbf_nn.section import RBF_GAIN_NAMES, RBFNNSection
from fjdsc.errors import ConfigError, GainError
from fjdsc.validation.arguments import per_joint

#: Signals of the link net's input (each n entries) and of the motor net's (one per joint).
LINK_SIGNALS = ("q", "dq", "v1", "a1")
MOTOR_SIGNALS = ("deflection", "dalpha2")
DEFAULT_LINK_NODES = 11
DEFAULT_MOTOR_NODES = 5
#: ε of the leakage rule (module docstring): the steady error σ-modification may cause, / amplitude.
LEAKAGE_ERROR_BUDGET = 0.005
#: e_p of the η2 rule (module docstring), as a fraction of the amplitude.
THETA2_PUMPING_ERROR = 0.05


@dataclass(frozen=True)
class RBFGains:
    """The gains of the law, each an array per joint.

    Attributes:
        Lambda1 [1/s], Lambda2 [N.m.s/rad], Lambda3 [1/s], Lambda4 [N.m.s/rad], tau1 [s], tau2 [s]:
            as for the DSC (``DSCGains``).
        Gamma2: adaptation gain of θ̂2 = K̂⁻¹; eta2: its leakage.
        Gamma_W1 [N.m/rad], sigma1 [rad/(N.m.s)]: weight gain and leakage of the link net.
        Gamma_W2 [N.m/rad], sigma2 [rad/(N.m.s)]: the same for the motor net.
    """

    Lambda1: np.ndarray
    Lambda2: np.ndarray
    Lambda3: np.ndarray
    Lambda4: np.ndarray
    tau1: np.ndarray
    tau2: np.ndarray
    Gamma2: np.ndarray
    eta2: np.ndarray
    Gamma_W1: np.ndarray
    Gamma_W2: np.ndarray
    sigma1: np.ndarray
    sigma2: np.ndarray


class RBFSignals(NamedTuple):
    """Every intermediate of the law at one instant."""

    q_tilde: Any
    v1: Any
    a1: Any
    r1: Any
    S1: Any
    f1_hat: Any
    tau_d: Any
    alpha1_bar: Any
    dalpha1: Any
    z1: Any
    alpha2_bar: Any
    dalpha2: Any
    z2: Any
    f2_hat: Any
    u: Any
    dx: Any


class BackboneGainValues(NamedTuple):
    """The gains of the DSC's backbone (``dsc.backbone``) in the law's namespace."""

    Lambda1: Any
    Lambda3: Any
    tau1: Any
    tau2: Any
    Gamma2: Any
    eta2: Any


def _dot(ops: ArrayOps, a, b, size: int):
    """aᵀ b as a length-1 vector (numpy) or 1×1 SX."""
    return ops.const(np.ones((1, size))) @ (a * b)


def rbf_law(ops: ArrayOps, link: GaussianBasis, motor: GaussianBasis, g: RBFGains, x, y, ref, n: int) -> RBFSignals:
    """u and ẋ_c of the RBF-NN DSC (module docstring), with every intermediate.

    Args:
        ops: the array namespace (``NUMPY`` or ``casadi_ops()``).
        link, motor: the two bases S1 (4n inputs), S2 (2 inputs).
        g: the gains.
        x: x_c = (α1, α2, θ̂2, Ŵ1 by joint, Ŵ2 by joint), length 3n + (l1 + l2) n.
        y: (q, q̇, q_m, q̇_m) [rad, rad/s]; ref: (q_d, q̇_d, q̈_d).
        n: number of joints.
    """
    c = ops.const
    q, dq, x1, x2 = y
    l1, l2 = link.size, motor.size
    alpha1, alpha2, theta2 = x[:n], x[n : 2 * n], x[2 * n : 3 * n]
    w1 = 3 * n  # Ŵ1 column i at w1 + i l1
    w2 = w1 + l1 * n

    b = BackboneGainValues(c(g.Lambda1), c(g.Lambda3), c(g.tau1), c(g.tau2), c(g.Gamma2), c(g.eta2))
    e = tracking_errors(b, y, ref)  # q̃, v1, a1, r1 as the DSC's
    S1 = link(ops, ops.concat([q, dq, e.v1, e.a1]))  # S1(Z1)
    W1 = [x[w1 + i * l1 : w1 + (i + 1) * l1] for i in range(n)]
    f1_hat = ops.concat([_dot(ops, W1[i], S1, l1) for i in range(n)])  # Ŵ1ᵀ S1
    tau_d = f1_hat - c(g.Lambda2) * e.r1  # replaces eq. (11)
    s = surfaces(b, y, tau_d, theta2, alpha1, alpha2)  # eqs. (9), (12), (13), (20)-(22) with τ_d for u_r
    delta = x1 - q
    S2 = [motor(ops, ops.concat([delta[i : i + 1], s.dalpha2[i : i + 1]])) for i in range(n)]  # S2(Z2_i)
    W2 = [x[w2 + i * l2 : w2 + (i + 1) * l2] for i in range(n)]
    f2_hat = ops.concat([_dot(ops, W2[i], S2[i], l2) for i in range(n)])
    u = f2_hat - c(g.Lambda4) * s.z2  # replaces eq. (28)

    dtheta2 = theta2_rate(b, tau_d, e.r1, theta2)  # eq. (38), θ̂2, τ_d for u_r
    dW1 = [-float(g.Gamma_W1[i]) * (S1 * e.r1[i : i + 1] + float(g.sigma1[i]) * W1[i]) for i in range(n)]
    dW2 = [-float(g.Gamma_W2[i]) * (S2[i] * s.z2[i : i + 1] + float(g.sigma2[i]) * W2[i]) for i in range(n)]
    dx = ops.concat([s.dalpha1, s.dalpha2, dtheta2] + dW1 + dW2)
    return RBFSignals(e.q_tilde, e.v1, e.a1, e.r1, S1, f1_hat, tau_d, s.alpha1_bar, s.dalpha1, s.z1, s.alpha2_bar,
                      s.dalpha2, s.z2, f2_hat, u, dx)


def signal_values(value, names: tuple[str, ...], key: str) -> np.ndarray:
    """A range or width given as one positive number or one per input signal (``names``), as an array.

    Raises:
        ConfigError: a wrong count or a non-positive entry, naming ``key``.
    """
    try:
        return per_joint(value, len(names), f"{key} (one number or one per signal {', '.join(names)})", positive=True)
    except ConfigError as e:
        raise ConfigError(str(e), key=key, expected=e.expected, got=e.got) from None


class RBFNNBackstepping(FilteredState, Controller):
    """The RBF-NN DSC of a flexible-joint arm with D, C, G, K, J unknown (module docstring).

    Args:
        n: number of joints.
        gains: every gain (``RBFGains``).
        link: the link net's basis (4n inputs, ordered q, q̇, v1, a1).
        motor: the motor net's basis (2 inputs: δ, α̇2).
        theta2_0: θ̂2(0) per joint [rad/(N.m)].
        reference: the desired trajectory used when ``step`` is given none.
    """

    #: The numbers that are inputs of a compiled loop (``fjdsc.simulation.compiled.parameters``).
    __parameters__ = ("gains",)

    def __init__(self, n: int, gains: RBFGains, link: GaussianBasis, motor: GaussianBasis, theta2_0,
                 reference=None) -> None:
        self.n = n
        self.gains = gains
        self.link, self.motor = link, motor
        self.theta2_0 = np.asarray(theta2_0, dtype=float)
        self.state_size = 3 * n + (link.size + motor.size) * n
        self._tau = np.concatenate([gains.tau1, gains.tau2])
        super().__init__(reference)

    @classmethod
    def for_arm(cls, rigid, plant, reference, gains: dict, network: dict | None = None,
                fraction: float = 0.0) -> RBFNNBackstepping:
        """The controller on an arm: the DSC gains given, the network's defaults by the module's rules.

        Args:
            rigid, plant, reference: the arm, its true K (for θ̂2(0) and the δ range) and q_d.
            gains: Λ1..Λ4, τ1, τ2, Γ2, η2 (numbers or per-joint lists).
            network: ``controller.network`` keys that were given (``link``/``motor`` dicts of
                nodes, range, width; Gamma_W1, Gamma_W2, sigma1, sigma2).
            fraction: θ̂2(0) as a fraction of K⁻¹.

        Raises:
            GainError, ConfigError: a value of the wrong size or sign, naming its key.
        """
        n, network = rigid.n, dict(network or {})
        amplitude = np.maximum(np.abs(reference.amplitude_per_joint()), RANGE_FLOOR)
        gains = dict(gains)
        if gains.get("eta2") is None:  # the pumping rule (module docstring)
            L1, L2 = (gain_vector(_scalar_if_single(gains[k]), n, k, "") for k in ("Lambda1", "Lambda2"))
            gains["eta2"] = plant.stiffness * L2 * (L1 * THETA2_PUMPING_ERROR * amplitude) ** 2
        g = {k: gain_vector(_scalar_if_single(gains[k]), n, k, "") for k in RBF_GAIN_NAMES}
        ideal = ideal_motion(rigid, reference)
        link_cfg, motor_cfg = dict(network.get("link") or {}), dict(network.get("motor") or {})
        link = _basis(link_cfg, "link", LINK_SIGNALS, ideal.link_ranges, n, DEFAULT_LINK_NODES, diagonal_centres)
        motor = _basis(motor_cfg, "motor", MOTOR_SIGNALS, ideal.motor_ranges(plant.stiffness), 1, DEFAULT_MOTOR_NODES,
                       grid_centres)
        budget = LEAKAGE_ERROR_BUDGET * amplitude
        F = np.maximum(ideal.torque, max(0.01 * float(np.max(ideal.torque)), 1e-6))
        sigma = budget * g["Lambda1"] / F
        defaults = {"Gamma_W1": g["Lambda1"] * g["Lambda2"] / link.size,
                    "Gamma_W2": g["Lambda3"] * g["Lambda4"] / motor.size,
                    "sigma1": sigma, "sigma2": sigma}
        for k, default in defaults.items():
            value = network.get(k)
            g[k] = default if value is None else _network_gain(value, n, k)
        theta2_0 = fraction / np.asarray(plant.stiffness, dtype=float)
        return cls(n, RBFGains(**g), link, motor, theta2_0, reference)

    def gains_used(self) -> dict[str, Any]:
        """The gains and networks as applied (for the run's resolved config)."""
        g = {k: np.asarray(v).tolist() for k, v in self.gains.__dict__.items()}
        g["link_centres"], g["link_widths"] = self.link.centres.tolist(), self.link.widths.tolist()
        g["motor_centres"], g["motor_widths"] = self.motor.centres.tolist(), self.motor.widths.tolist()
        return g

    # -- the law ------------------------------------------------------------------
    def signals(self, t: float, x, y: Measurement, ref: ReferenceSample) -> RBFSignals:
        """The law at time t [s] with every intermediate (numpy)."""
        return rbf_law(NUMPY, self.link, self.motor, self.gains, np.asarray(x, dtype=float), y, ref, self.n)

    def law(self, t: float, x: np.ndarray, y: Measurement, ref: ReferenceSample) -> LawOutput:
        s = self.signals(t, x, y, ref)
        return LawOutput(s.u, s.dx)

    def symbolic_signals(self, t, x, y, ref, symbolic_model) -> RBFSignals:
        """The same law on CasADi SX (the model is not used: the networks replace it)."""
        return rbf_law(casadi_ops(), self.link, self.motor, self.gains, x, y, ref, self.n)

    # -- sampled use ----------------------------------------------------------------
    def initial_state(self, t: float, y: Measurement, ref: ReferenceSample) -> np.ndarray:
        """x_c(t0): α1(0) = ᾱ1(0), α2(0) = ᾱ2(0), θ̂2(0) = fraction K⁻¹, weights 0."""
        n = self.n
        x = np.zeros(self.state_size)
        x[2 * n : 3 * n] = self.theta2_0
        x[:n] = self.signals(t, x, y, ref).alpha1_bar  # ᾱ1 does not depend on α1, α2
        x[n : 2 * n] = self.signals(t, x, y, ref).alpha2_bar  # with α̇1 = 0 now
        return x

    def state_blocks(self) -> tuple[StateBlock, ...]:
        """x_c = (α1, α2, θ̂2, Ŵ1, Ŵ2); Ŵ1 and Ŵ2 joint by joint (l1, l2 weights each)."""
        n = self.n
        return (
            StateBlock("alpha1", n, "rad"),
            StateBlock("alpha2", n, "rad/s"),
            StateBlock("theta_hat2", n, "rad/(N.m)", estimate=True),
            StateBlock("W_hat1", self.link.size * n, "N.m", estimate=True),
            StateBlock("W_hat2", self.motor.size * n, "N.m", estimate=True),
        )

    def initial_estimates(self) -> np.ndarray:
        """θ̂2(0), then the weights (0)."""
        return np.concatenate([self.theta2_0, np.zeros((self.link.size + self.motor.size) * self.n)])


def _network_gain(value, n: int, name: str) -> np.ndarray:
    """A weight gain or leakage of ``controller.network``, one positive number or one per joint."""
    try:
        return per_joint(value, n, f"network gain {name}", positive=True)
    except ConfigError as e:
        raise GainError(str(e), gain=name, key=f"controller.network.{name}", expected=e.expected, got=e.got) from None


def _scalar_if_single(value):
    """A one-entry list as its number (the gain procedure writes η2 as [η2])."""
    arr = np.asarray(value, dtype=float) if isinstance(value, (list, tuple, np.ndarray)) else None
    return float(arr.ravel()[0]) if arr is not None and arr.size == 1 else value


def _basis(cfg: dict, net: str, names: tuple[str, ...], default_ranges: np.ndarray, repeat: int, default_nodes: int,
           centres) -> GaussianBasis:
    """A net's basis from its config keys (range, width per signal; nodes) and the defaults of the rules."""
    key = f"controller.network.{net}"
    ranges = default_ranges if cfg.get("range") is None else signal_values(cfg["range"], names, f"{key}.range")
    widths = ranges * np.sqrt(len(names) * repeat) if cfg.get("width") is None else \
        signal_values(cfg["width"], names, f"{key}.width")
    nodes = cfg.get("nodes", cfg.get("nodes_per_input")) or default_nodes
    per_input = np.repeat(ranges, repeat)
    return GaussianBasis(centres(int(nodes), per_input), np.repeat(widths, repeat))


#: ``controller.type: rbf_nn_backstepping``: the paper's competitor, RBF networks for the model.
TYPE = ControllerType("rbf_nn_backstepping", RBFNNSection, partial(rbf_nn, RBFNNBackstepping), "learning",
                      RBFNNBackstepping)
