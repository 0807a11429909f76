"""Declared loop parameters: the numbers a part lists in ``__parameters__`` are inputs of its compiled loop,
its other numbers are constants of the graph and part of the loop's key."""

from __future__ import annotations

import dataclasses

import numpy as np

from fjdsc.config import load_experiment
from fjdsc.experiment.build import build
from fjdsc.reference import SinusoidDisturbance
from fjdsc.simulation import LoopCache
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
