"""Declared loop parameters: the numbers a part lists in ``__parameters__`` are inputs of its compiled loop,
its other numbers are constants of the graph and part of the loop's key."""

from __future__ import annotations

import dataclasses

import casadi as ca
import numpy as np

from fjdsc.config import load_experiment
from fjdsc.controllers import Controller, LawOutput
from fjdsc.experiment.build import build
from fjdsc.reference import SinusoidDisturbance
from fjdsc.simulation import LoopCache, simulate
from fjdsc.simulation.compiled.graph import loop_functions
from fjdsc.simulation.compiled.parameters import undeclared_leaves


class FixedPhaseDisturbance(SinusoidDisturbance):
    """A sinusoidal disturbance whose phase is structure, not an input."""

    __parameters__ = ("amplitude", "frequency")


def _functions(setup, disturbance, cache):
    return loop_functions(setup.plant, setup.controller, setup.reference, disturbance, cache=cache)


def test_declared_numbers_are_inputs_and_undeclared_ones_are_structure():
    """Two phases share a loop when the phase is declared, and build two loops when it is not."""
    setup = build(load_experiment("paper/disturbance", {"simulation": {"duration": 0.1}}))
    declared = setup.disturbance
    other = dataclasses.replace(declared, phase=declared.phase + 0.1)
    cache = LoopCache()
    assert _functions(setup, declared, cache).rhs is _functions(setup, other, cache).rhs
    fixed = FixedPhaseDisturbance(declared.amplitude, declared.frequency, declared.phase)
    fixed_other = dataclasses.replace(fixed, phase=fixed.phase + 0.1)
    a, b = _functions(setup, fixed, cache), _functions(setup, fixed_other, cache)
    assert a.rhs is not b.rhs
    assert a.p.size1() == b.p.size1() == _functions(setup, declared, cache).p.size1() - setup.plant.n


def test_a_part_names_only_its_own_numbers():
    """The plant's K and J are declared; a part's undeclared arrays, and only those, are constants."""
    setup = build(load_experiment("paper/baseline", {"simulation": {"duration": 0.1}}))
    assert not {id(setup.plant.stiffness), id(setup.plant.motor_inertia)} & undeclared_leaves((setup.plant,))
    fixed = FixedPhaseDisturbance(np.ones(2), np.ones(2), np.zeros(2))
    assert undeclared_leaves((fixed,)) == {id(fixed.phase)}


class OutsidePD(Controller):
    """A motor PD defined outside fjdsc with a symbolic law that reads its gains as plain floats."""

    state_size = 0

    def __init__(self, rigid, Kp: float, Kd: float) -> None:
        self.rigid, self.n, self.Kp, self.Kd = rigid, rigid.n, Kp, Kd
        super().__init__()

    def initial_state(self, t, y, ref):
        return np.zeros(0)

    def law(self, t, x, y, ref):
        return LawOutput(self.Kp * (ref.q_d - y.q_m) + self.Kd * (ref.dq_d - y.dq_m), np.zeros(0))

    def advance(self, x, out, h):
        return x

    def symbolic_signals(self, t, x, y, ref, symbolic_model):
        return LawOutput(self.Kp * (ref.q_d - y.q_m) + self.Kd * (ref.dq_d - y.dq_m), ca.SX(0, 1))


def test_a_controller_defined_elsewhere_never_runs_on_another_runs_constants():
    """Two gains of a controller outside fjdsc on one cache give the runs each gives on a cache of its own."""
    setup = build(load_experiment("paper/baseline", {"simulation": {"duration": 0.05}}))
    options = setup.experiment.options
    shared = LoopCache()

    def run(Kp, cache):
        result = simulate(setup.plant, OutsidePD(setup.rigid, Kp, 5.0), setup.reference, setup.x0, options,
                          setup.disturbance, cache=cache)
        assert not result.diverged
        return result.q

    first, second = run(150.0, shared), run(300.0, shared)
    assert not np.array_equal(first, second)
    assert np.array_equal(second, run(300.0, LoopCache()))
