"""The closed loop as one CasADi SX graph: plant, DSC law, reference and disturbance.

State ``y = (q, q̇, q_m, q̇_m, x_c)`` at time t:

- the reference and the disturbance as expressions of t (``SinusoidReference``,
  ``SinusoidDisturbance``);
- the law: the package's one ``dsc_law``, evaluated on SX
  (``AdaptiveDSC.symbolic_signals``) with the regressor of the symbolic model;
- the plant, eqs. (1)-(2), with the rigid dynamics of the symbolic model
  (generated from the Pinocchio model, true inertial parameters).

CasADi differentiates the graph exactly (the integrator's Jacobian) and
evaluates it in its SX virtual machine: no C compiler is needed.
The functions of one loop are built once and kept with the controller.
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..controllers.base import Measurement, ReferenceSample
from ..errors import SimulationError
from ..model.symbolic import SymbolicRigidModel
from ..reference import SinusoidDisturbance, SinusoidReference, ramped


def symbolic_reference(reference, t) -> ReferenceSample:
    """(q_d, q̇_d, q̈_d) at symbolic time t, as ``SinusoidReference.sample`` computes them."""
    if not isinstance(reference, SinusoidReference):
        raise SimulationError(f"the compiled engines know sinusoid references only, not {type(reference).__name__}; "
                              "use simulation.engine: scipy")
    A, w = ca.DM(reference.amplitude), ca.DM(2.0 * np.pi * np.asarray(reference.frequency, dtype=float))
    arg = w * t + ca.DM(reference.phase)
    s, c = ca.sin(arg), ca.cos(arg)
    base = (ca.DM(reference.offset) + A * s, A * w * c, -A * w * w * s)
    T = float(reference.start_ramp)
    if T <= 0.0:
        return ReferenceSample(*base)
    blend = ramped(ca.DM(reference.start), T, ca.fmin(ca.fmax(t / T, 0.0), 1.0), *base)  # the smooth start
    return ReferenceSample(*(ca.if_else(t >= T, b, r) for b, r in zip(base, blend)))


def symbolic_disturbance(disturbance, t, n: int):
    """τ_ext at symbolic time t [N.m] (zero without a disturbance)."""
    if disturbance is None:
        return ca.DM.zeros(n, 1)
    if not isinstance(disturbance, SinusoidDisturbance):
        raise SimulationError(f"the compiled engines know sinusoid disturbances only, not {type(disturbance).__name__}; "
                              "use simulation.engine: scipy")
    w = ca.DM(2.0 * np.pi * np.asarray(disturbance.frequency, dtype=float))
    return ca.DM(disturbance.amplitude) * ca.sin(w * t + ca.DM(disturbance.phase))


def plant_derivative(sym: SymbolicRigidModel, K, J, x, u, tau_ext, friction=None):
    """ẋ of the flexible-joint plant, eqs. (1)-(2), for state x = (q, q̇, q_m, q̇_m) (SX), with the plant's
    friction (``fjdsc.loop.Friction``) when given."""
    n = sym.n
    q, dq, q_m, dq_m = x[:n], x[n : 2 * n], x[2 * n : 3 * n], x[3 * n : 4 * n]
    spring = ca.DM(K) * (q_m - q)
    tau, motor = spring + tau_ext, u - spring
    if friction is not None:  # loop effect: friction (fjdsc.loop.friction)
        tau, motor = tau - friction.link_torque(dq, ca), motor - friction.motor_torque(dq_m, ca)
    ddq = sym.forward_dynamics(q, dq, tau)  # eq. (1)
    ddq_m = motor / ca.DM(J)  # eq. (2)
    return ca.vertcat(dq, ddq, dq_m, ddq_m)


@dataclass
class LoopFunctions:
    """The compiled pieces of one closed loop.

    Attributes:
        rhs: (t, y) -> ẏ, the closed loop's right-hand side.
        torque: (t, y) -> u [N.m], the law's motor torque.
        law: (t, y) -> (u, ẋ_c) with the plant state of y as measurement (a sampled loop's sample).
        plant: (t, x, u) -> ẋ, the plant alone (u held).
        t, y: the SX symbols of time and state.
        signals: the law's intermediates as SX expressions of (t, y).
        sym: the symbolic rigid model.
    """

    rhs: ca.Function
    torque: ca.Function
    law: ca.Function
    plant: ca.Function
    t: ca.SX
    y: ca.SX
    signals: object
    sym: SymbolicRigidModel


_CACHE: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()


def loop_functions(plant, controller, reference, disturbance, effects=None) -> LoopFunctions:
    """The closed loop's functions, built on first use and kept with the controller.

    With ``effects`` (``fjdsc.loop.LoopEffects``), ``rhs`` and ``torque`` give the plant the saturated
    torque; ``law`` stays the law's own command (a sampled loop applies the effects itself).

    Raises:
        SimulationError: a controller without a symbolic form, or a reference or
            disturbance the graph does not know.
    """
    key = (id(plant), id(reference), id(disturbance), id(effects))
    kept = _CACHE.get(controller)
    if kept is not None and kept[0] == key:
        return kept[1]
    if not hasattr(controller, "symbolic_signals"):
        raise SimulationError(f"{type(controller).__name__} has no symbolic law; use simulation.engine: scipy")
    n, k = plant.n, plant.state_size
    sym = SymbolicRigidModel(plant.rigid.model)
    t = ca.SX.sym("t")
    y = ca.SX.sym("y", k + controller.state_size)
    x, xc = y[:k], y[k:]
    meas = Measurement(x[:n], x[n : 2 * n], x[2 * n : 3 * n], x[3 * n : 4 * n])
    nominal = getattr(controller, "rigid", None)  # the model the law was sized from (not the plant's, under mismatch)
    law_sym = sym if nominal is None or nominal.model is plant.rigid.model else SymbolicRigidModel(nominal.model)
    sig = controller.symbolic_signals(t, xc, meas, symbolic_reference(reference, t), law_sym)
    tau_ext = symbolic_disturbance(disturbance, t, n)
    friction = getattr(plant, "friction", None)
    u = sig.u if effects is None else effects.applied_symbolic(sig.u)  # loop effect: saturation
    xdot = plant_derivative(sym, plant.stiffness, plant.motor_inertia, x, u, tau_ext, friction)
    u_held = ca.SX.sym("u", n)
    x_plant = ca.SX.sym("x", k)
    functions = LoopFunctions(
        rhs=ca.Function("closed_loop", [t, y], [ca.vertcat(xdot, sig.dx)]),
        torque=ca.Function("torque", [t, y], [u]),
        law=ca.Function("law", [t, y], [sig.u, sig.dx]),
        plant=ca.Function("plant", [t, x_plant, u_held],
                          [plant_derivative(sym, plant.stiffness, plant.motor_inertia, x_plant, u_held, tau_ext,
                                            friction)]),
        t=t, y=y, signals=sig, sym=sym,
    )
    _CACHE[controller] = (key, functions)
    return functions


def on_grid(function: ca.Function, t: np.ndarray, y: np.ndarray) -> list[np.ndarray]:
    """A function of (t, y) evaluated at every row of (t, y) in one mapped call; each output shape (N, m)."""
    if len(t) == 0:
        return [np.zeros((0, function.size1_out(i))) for i in range(function.n_out())]
    out = function.map(len(t))(t[None, :], y.T)
    out = out if isinstance(out, (list, tuple)) else [out]
    return [np.array(o).T for o in out]
