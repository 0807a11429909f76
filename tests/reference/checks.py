"""What every reference type is checked for: derivatives of q_d, symbols equal to numbers, one run on every engine."""

from __future__ import annotations

import casadi as ca
import numpy as np

from fjdsc.config import load_experiment
from fjdsc.experiment.build import build
from fjdsc.simulation import simulate
from fjdsc.simulation.compiled.graph import symbolic_ops


def assert_derivatives(reference, times, h=1e-6):
    """q̇_d and q̈_d are central differences of q_d and q̇_d at ``times`` (away from jumps of q⃛_d)."""
    for t in times:
        _, dq, ddq = reference.sample(t)
        (qp, dqp, _), (qm, dqm, _) = reference.sample(t + h), reference.sample(t - h)
        np.testing.assert_allclose((qp - qm) / (2 * h), dq, atol=1e-7 * (1 + np.abs(dq).max()))
        np.testing.assert_allclose((dqp - dqm) / (2 * h), ddq, atol=1e-6 * (1 + np.abs(ddq).max()))


def assert_symbols_equal_numbers(reference, times):
    """``sample(t, ops)`` on CasADi symbols gives what ``sample(t)`` gives."""
    t = ca.SX.sym("t")
    f = ca.Function("f", [t], list(reference.sample(t, symbolic_ops())))
    for ti in times:
        for got, want in zip(f(ti), reference.sample(ti)):
            np.testing.assert_allclose(np.array(got).ravel(), want, rtol=1e-12, atol=1e-12)


#: The paper's arm in continuous mode (CVODES) and sampled at 1 kHz (the compiled sampled C loop).
CONFIGS = ["paper/baseline", "configs/sampled/paper_arm_1khz.yaml"]


def runs_on_engines(config, make_reference=None, duration=0.3, overrides=None):
    """The run of ``config`` (with the config layer ``overrides``) on the cvodes and the scipy engine, its
    reference the config's or ``make_reference(x0)``."""
    runs = {}
    for engine in ("cvodes", "scipy"):
        layer = {**(overrides or {}), "simulation": dict(duration=duration, engine=engine, rtol=1e-9, atol=1e-11)}
        setup = build(load_experiment(config, layer))
        reference = setup.reference if make_reference is None else make_reference(setup.x0)
        runs[engine] = simulate(setup.plant, setup.controller, reference, setup.x0, setup.experiment.options,
                                setup.disturbance)
    return runs["cvodes"], runs["scipy"]


def assert_engines_agree(config, make_reference=None, duration=0.3, overrides=None):
    """The compiled engine (CVODES continuous, or compiled sampled C) runs the loop as scipy's does: the reference
    ``make_reference(x0)``, or the config's with ``overrides`` (a config layer: a reference or disturbance section)."""
    a, b = runs_on_engines(config, make_reference, duration, overrides)
    assert not a.diverged and not b.diverged
    assert np.ptp(b.q, axis=0).max() > 1e-3  # the arm moved
    np.testing.assert_allclose(a.q, b.q, atol=1e-7)
    np.testing.assert_allclose(a.u, b.u, atol=1e-5 * np.abs(b.u).max())


def assert_one_compiled_loop(first, second, config="paper/baseline"):
    """Two references of one structure run on one compiled loop (its functions built once), each with its numbers."""
    from fjdsc.simulation.compiled.cache import LoopCache
    from fjdsc.simulation.compiled.graph import loop_functions

    setup = build(load_experiment(config, {"simulation": {"duration": 0.1}}))
    cache = LoopCache()
    one, two = (loop_functions(setup.plant, setup.controller, r, None, cache=cache) for r in (first, second))
    assert one.rhs is two.rhs and not np.array_equal(one.values, two.values)
