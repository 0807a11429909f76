"""The DSC's backbone, eqs. (9)-(22) and θ̂2's law of eq. (38): the lines every DSC-shaped controller shares.

The adaptive DSC (``dsc_law``) and the RBF-NN DSC (``rbf_law``) differ only in
the model term of u_r (eq. 11: Y θ̂1 for the DSC, Ŵ1ᵀS1 for the network) and
in the motor torque (eq. 28). The rest is written here once: the tracking
errors after eq. (10), the two surfaces and their first-order filters of
eqs. (9), (12), (13), (20)-(22), and the θ̂2 = K̂⁻¹ adaptation of eq. (38).

The gains arrive in the law's namespace (numpy arrays, or CasADi SX), as
diagonals: Λ r is ``Lambda * r``. Signs as in ``dsc_law``'s note.
"""

from __future__ import annotations

from typing import NamedTuple, Protocol

from fjdsc.controllers.ops import Array


class BackboneGains(Protocol):
    """The gains the backbone reads: Λ1 [1/s], Λ3 [1/s], τ1 [s], τ2 [s], Γ2 and η2 of θ̂2's law (read only)."""

    @property
    def Lambda1(self) -> Array: ...
    @property
    def Lambda3(self) -> Array: ...
    @property
    def tau1(self) -> Array: ...
    @property
    def tau2(self) -> Array: ...
    @property
    def Gamma2(self) -> Array: ...
    @property
    def eta2(self) -> Array: ...


class TrackingErrors(NamedTuple):
    """q̃ [rad], v1 [rad/s], a1 = v̇1 [rad/s^2] and r1 [rad/s], after eq. (10)."""

    q_tilde: Array
    v1: Array
    a1: Array
    r1: Array


class Surfaces(NamedTuple):
    """ᾱ1, α̇1, z1 of the first surface and ᾱ2, α̇2, z2 of the second (eqs. 9-22)."""

    alpha1_bar: Array
    dalpha1: Array
    z1: Array
    alpha2_bar: Array
    dalpha2: Array
    z2: Array


def tracking_errors(g: BackboneGains, y, ref) -> TrackingErrors:
    """q̃, v1, a1, r1 for measurement y = (q, q̇, q_m, q̇_m) and reference ref = (q_d, q̇_d, q̈_d)."""
    q, dq = y[0], y[1]
    q_d, dq_d, ddq_d = ref
    q_tilde = q - q_d  # q̃, after eq. (10)
    v1 = dq_d - g.Lambda1 * q_tilde  # v1 = q̇_d − Λ1 q̃
    a1 = ddq_d - g.Lambda1 * (dq - dq_d)  # a1 = v̇1
    r1 = dq - v1  # r1 = q̇ − v1
    return TrackingErrors(q_tilde, v1, a1, r1)


def surfaces(g: BackboneGains, y, u_r: Array, theta2: Array, alpha1: Array, alpha2: Array) -> Surfaces:
    """The two surfaces and their filters for the torque demand u_r [N.m] (eq. 11 or the network's).

    Args:
        g: the gains.
        y: the measurement (q, q̇, q_m, q̇_m) [rad, rad/s]; q_m, q̇_m are x1, x2 of the paper.
        u_r: the link torque demand [N.m].
        theta2: θ̂2 = K̂⁻¹ [rad/(N.m)].
        alpha1, alpha2: the filter states [rad], [rad/s].
    """
    q, _, x1, x2 = y
    alpha1_bar = q + u_r * theta2  # eq. (9) with K̂⁻¹ u_r = diag(u_r) θ̂2, eq. (16)
    dalpha1 = (alpha1_bar - alpha1) / g.tau1  # eq. (12): τ1 α̇1 + α1 = ᾱ1
    z1 = x1 - alpha1  # eq. (13)
    alpha2_bar = dalpha1 - g.Lambda3 * z1  # eq. (20)
    dalpha2 = (alpha2_bar - alpha2) / g.tau2  # eq. (21): τ2 α̇2 + α2 = ᾱ2
    z2 = x2 - alpha2  # eq. (22)
    return Surfaces(alpha1_bar, dalpha1, z1, alpha2_bar, dalpha2, z2)


def theta2_rate(g: BackboneGains, u_r: Array, r1: Array, theta2: Array) -> Array:
    """θ̂2̇ of eq. (38) for the torque demand u_r [N.m] and r1 [rad/s]."""
    return -g.Gamma2 * (u_r * r1) - g.eta2 * g.Gamma2 * theta2  # eq. (38), θ̂2
