"""Loops of a tabled reference or disturbance: MX compositions of an SX core and the table lookups, whose
Jacobian evaluates the lookup once (no derivative of it), with the numbers of the pure SX graph."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from fjdsc.config import load_experiment
from fjdsc.experiment.build import build
from fjdsc.reference import quintic_hermite
from fjdsc.reference.disturbance_file import SampledDisturbance
from fjdsc.simulation import LoopCache, simulate
from fjdsc.simulation.compiled.cvodes import _new_integrator
from fjdsc.simulation.compiled.graph import loop_functions
from fjdsc.simulation.compiled.sampled import sample_period_function

RNG = np.random.default_rng(3)
TIMES = np.array([0.0, 0.1, 0.2, 0.4])


@pytest.fixture(scope="module")
def setup():
    return build(load_experiment("paper/baseline", {"simulation": {"duration": 0.2}}))


def _reference(start: np.ndarray):
    rng = np.random.default_rng(11)
    q = np.vstack([start, start + rng.uniform(-0.2, 0.2, (len(TIMES) - 1, len(start)))])
    return quintic_hermite(TIMES, q, np.zeros_like(q), np.zeros_like(q))


def _disturbance(n: int):
    return SampledDisturbance.from_samples(TIMES, np.random.default_rng(12).normal(scale=1.0, size=(len(TIMES), n)))


def _called(function: ca.Function) -> list[str]:
    """The names of the functions an MX function calls, one per call instruction."""
    return [function.instruction_MX(i).which_function().name() for i in range(function.n_instructions())
            if function.instruction_id(i) == ca.OP_CALL]


def _sx_twin(function: ca.Function) -> ca.Function:
    """The same function traced on SX symbols: the pure SX graph, the lookups as call nodes in it."""
    inputs = [ca.SX.sym(f"a{i}", function.sparsity_in(i)) for i in range(function.n_in())]
    return ca.Function(f"{function.name()}_sx", inputs, function.call(inputs))


def _outputs(function: ca.Function, *args) -> list[np.ndarray]:
    return [np.array(v) for v in function.call(list(args))]


def _state(setup, functions) -> np.ndarray:
    return np.concatenate([setup.x0 + 0.05, RNG.normal(scale=0.1, size=functions.y.numel() - setup.x0.size)])


@pytest.mark.parametrize("tabled", ["reference", "disturbance", "both"])
def test_the_jacobian_calls_each_lookup_once_and_never_its_derivative(setup, tabled):
    """CVODES's ∂ẏ/∂y of a composed loop: one call of each table lookup and no derivative call (of a lookup, or of
    the whole rhs seeding its tables), with the numbers of the SX graph's Jacobian (which calls the lookup's
    derivative once per direction, copying the table each time)."""
    n = setup.plant.n
    reference = _reference(setup.x0[:n]) if tabled != "disturbance" else setup.reference
    disturbance = _disturbance(n) if tabled != "reference" else None
    f = loop_functions(setup.plant, setup.controller, reference, disturbance, cache=LoopCache())
    assert f.composed and isinstance(f.y, ca.MX)
    called = _called(_new_integrator(f, 1e-6, 1e-8, np.inf, np.array([0.1])).get_function("jacF"))
    assert sorted(called) == sorted(["fjdsc_pieces_3x6x2"] * (tabled != "disturbance")
                                    + ["fjdsc_pieces_3x2x2"] * (tabled != "reference") + ["jac_closed_loop_y_core"])
    jacobian = ca.Function("J", [f.t, f.y, f.p], [ca.jacobian(f.rhs_in_y(f.t, f.y, f.p), f.y)])
    sx = _sx_twin(f.rhs)
    sx_jacobian = ca.Function("J_sx", sx.sx_in(), [ca.jacobian(sx.call(sx.sx_in())[0], sx.sx_in()[1])])
    assert "fwd1_fjdsc_pieces" in str(sx_jacobian.call(sx.sx_in())[0])  # the copies the composition avoids
    y = _state(setup, f)
    for t in (0.0, 0.13, 0.37, 0.5):
        want = np.array(sx_jacobian(t, y, f.values))
        np.testing.assert_allclose(np.array(jacobian(t, y, f.values)), want, rtol=1e-12, atol=1e-9 * np.abs(want).max())


def test_composed_functions_equal_the_sx_graph_and_the_baked_loop(setup):
    """rhs, torque, law and plant of a shared composed loop give the numbers of their SX twins and of a loop
    built for the run alone (every number a constant)."""
    n = setup.plant.n
    reference, disturbance = _reference(setup.x0[:n]), _disturbance(n)
    f = loop_functions(setup.plant, setup.controller, reference, disturbance, cache=LoopCache())
    alone = loop_functions(setup.plant, setup.controller, reference, disturbance, cache=LoopCache(share=False))
    assert alone.composed and alone.p.numel() == 0
    assert _called(f.plant) == ["fjdsc_pieces_3x2x2", "plant_core"]  # the disturbance's table, not the reference's
    assert sorted(_called(f.torque)) == ["fjdsc_pieces_3x6x2", "torque_core"]
    y, u = _state(setup, f), RNG.normal(size=n)
    for t in (0.0, 0.21, 0.4, 0.6):
        plant_args = (t, y[: setup.plant.state_size], u)
        for name, args in (("rhs", (t, y)), ("torque", (t, y)), ("law", (t, y)), ("plant", plant_args)):
            function = getattr(f, name)
            got = _outputs(function, *args, f.values)
            baked = _outputs(getattr(alone, name), *args, alone.values)
            for want in (_outputs(_sx_twin(function), *args, f.values), baked):
                for a, b in zip(got, want):
                    np.testing.assert_allclose(a, b, rtol=1e-13, atol=1e-12 * max(1.0, np.abs(b).max()))


def test_closed_form_loops_stay_one_sx_graph(setup):
    """The paper's sinusoid is no table: its loop is the pure SX graph, as before compositions."""
    f = loop_functions(setup.plant, setup.controller, setup.reference, setup.disturbance, cache=LoopCache())
    assert not f.composed and isinstance(f.y, ca.SX) and f.rhs.is_a("SXFunction")


@pytest.mark.parametrize("config", ["paper/baseline", "configs/sampled/paper_arm_1khz.yaml"])
def test_a_composed_loop_runs_as_scipy_runs_it(config):
    """A tabled reference and disturbance on the compiled engine (CVODES, or the sampled C) and on scipy."""
    runs = {}
    for engine in ("cvodes", "scipy"):
        setup = build(load_experiment(config, {"simulation": dict(duration=0.3, engine=engine, rtol=1e-9,
                                                                  atol=1e-11)}))
        n = setup.plant.n
        reference, disturbance = runs.get("tables") or (_reference(setup.x0[:n]), _disturbance(n))
        runs["tables"] = reference, disturbance
        runs[engine] = simulate(setup.plant, setup.controller, reference, setup.x0, setup.experiment.options,
                                disturbance)
    a, b = runs["cvodes"], runs["scipy"]
    assert not a.diverged and not b.diverged and np.ptp(b.q, axis=0).max() > 1e-3
    np.testing.assert_allclose(a.q, b.q, atol=1e-7)
    np.testing.assert_allclose(a.u, b.u, atol=1e-5 * np.abs(b.u).max())


def test_the_sampled_period_in_sx_equals_the_one_in_mx(setup):
    """The compiled sampled loop without a C compiler traces the composed law and plant on SX (the lookups as call
    nodes): one sample period gives the numbers of the MX period that native code is generated from."""
    n, k = setup.plant.n, setup.plant.state_size
    f = loop_functions(setup.plant, setup.controller, _reference(setup.x0[:n]), _disturbance(n), cache=LoopCache())
    sx, mx = (sample_period_function(f, setup.controller, n, k, 1e-3, 4, symbols) for symbols in (ca.SX, ca.MX))
    assert sx.is_a("SXFunction") and mx.is_a("MXFunction")
    z = np.random.default_rng(5).normal(scale=0.1, size=sx.size1_in(0))
    for t in (0.0, 0.15, 0.35):
        np.testing.assert_array_equal(np.array(sx(z, t, f.values)), np.array(mx(z, t, f.values)))
