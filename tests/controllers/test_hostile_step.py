"""Hostile inputs to ``Controller.step`` of every controller type: each raises MeasurementError naming the input,
its expected shape and dtype, and leaves the state as it was (the next good step equals a fresh controller's)."""

from __future__ import annotations

import copy
from decimal import Decimal
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fjdsc.config import load_experiment
from fjdsc.config.loading import parse_experiment
from fjdsc.controllers import CONTROLLER_TYPES
from fjdsc.errors import MeasurementError
from fjdsc.experiment.build import build

KINDS = tuple(CONTROLLER_TYPES)
NAMES = ("q", "dq", "q_m", "dq_m")
REFERENCE_NAMES = ("q_d", "dq_d", "ddq_d")
N = 2  # the paper arm
#: A good sample, every entry exact in float16 (so that the accepted forms below give the same numbers).
GOOD = {"q": [0.25, -0.5], "dq": [0.5, 0.125], "q_m": [0.25, -0.375], "dq_m": [0.5, 0.0]}
GOOD_REFERENCE = ([0.25, -0.5], [0.5, 0.25], [0.0, 1.0])
T0, T1 = 0.0, 1e-3
pytestmark = pytest.mark.filterwarnings("ignore:the matrix subclass:PendingDeprecationWarning")


class Sub(np.ndarray):
    """An ndarray subclass (accepted as its data)."""


def _arr(values, dtype=float):
    return np.array(values, dtype=dtype)


#: Values that are not n finite real numbers: (builder of the value from a good one, kind of refusal).
BAD_VECTORS = {
    "nan": lambda v: _arr([np.nan, *v[1:]]),
    "inf": lambda v: _arr([*v[:-1], np.inf]),
    "-inf": lambda v: np.full(N, -np.inf),
    "past float": lambda v: np.full(N, float("1e309")),
    "longdouble past float64": lambda v: np.full(N, np.longdouble("1e400")),
    "short": lambda v: _arr(v[:-1]),
    "long": lambda v: _arr([*v, 0.0]),
    "a list of a million": lambda v: [0.0] * 10**6,
    "an array of a million": lambda v: np.zeros(10**6),
    "2-d column": lambda v: _arr(v).reshape(N, 1),
    "2-d row": lambda v: _arr([v]),
    "matrix": lambda v: np.matrix(v),
    "0-d array": lambda v: np.array(v[0]),
    "scalar": lambda v: v[0],
    "none": lambda v: None,
    "text": lambda v: "0 0",
    "numeric text": lambda v: "12",
    "numeric strings": lambda v: [str(x) for x in v],
    "numeric string array": lambda v: np.array([str(x) for x in v]),
    "strings": lambda v: ["a"] * N,
    "bytes": lambda v: b"\x00" * N,
    "bytes items": lambda v: [b"1"] * N,
    "bools": lambda v: [True] * N,
    "bool array": lambda v: np.ones(N, dtype=bool),
    "a bool among floats": lambda v: [True, *v[1:]],
    "numpy bool item": lambda v: [np.bool_(True), *v[1:]],
    "complex array": lambda v: _arr(v, complex),
    "complex items": lambda v: [complex(x) for x in v],
    "int of 400 digits": lambda v: [10**400, *v[1:]],
    "int beyond float": lambda v: [2**1024, *v[1:]],
    "object": lambda v: object(),
    "object array": lambda v: _arr(v, object),
    "dict": lambda v: dict(enumerate(v)),
    "set": lambda v: set(v),
    "generator": lambda v: (x for x in v),
    "nested": lambda v: [[x] for x in v],
    "ragged": lambda v: [[v[0]], v[1]],
    "decimal items": lambda v: [Decimal(str(x)) for x in v],
    "None item": lambda v: [None, *v[1:]],
    "masked entry": lambda v: np.ma.array(v, mask=[True] + [False] * (N - 1)),
    "dates": lambda v: np.array(["2026-01-01"] * N, dtype="datetime64[D]"),
}
#: Other forms of the same numbers: accepted, and the same torque as float64 arrays.
GOOD_FORMS = {
    "list": lambda v: list(v),
    "tuple": lambda v: tuple(v),
    "float32": lambda v: _arr(v, np.float32),
    "float16": lambda v: _arr(v, np.float16),
    "longdouble": lambda v: _arr(v, np.longdouble),
    "read-only": lambda v: _readonly(_arr(v)),
    "non-contiguous": lambda v: np.repeat(_arr(v), 2)[::2],
    "subclass": lambda v: _arr(v).view(Sub),
    "numpy scalars": lambda v: [np.float64(x) for x in v],
    "fractions": lambda v: [Fraction(x) for x in v],
    "masked, nothing masked": lambda v: np.ma.array(v, mask=False),
}
BAD_TIMES = {
    "nan": float("nan"), "inf": float("inf"), "-inf": -float("inf"), "numeric string": "0.001", "text": "soon",
    "bytes": b"1", "bool": True, "numpy bool": np.bool_(True), "complex": 1e-3 + 0j, "int of 400 digits": 10**400,
    "none": None, "list": [T1], "array of one": np.array([T1]), "decimal": Decimal("0.001"), "object": object(),
    "same time": T0, "earlier": -1.0, "longdouble past float64": np.longdouble("1e400"),
}
BAD_REFERENCES = {
    "empty": (), "one": (np.zeros(N),), "two": (np.zeros(N),) * 2, "four": (np.zeros(N),) * 4, "text": "abc",
    "int": 5, "a class": float, "generator": (np.zeros(N) for _ in range(3)),
    "dict": {"q_d": 0, "dq_d": 0, "ddq_d": 0}, "1-d array": np.zeros(3),
}


def _readonly(a):
    a.setflags(write=False)
    return a


def _controller(kind: str):
    """A controller of type ``kind`` on the paper arm: paper/baseline with its controller section replaced."""
    exp = load_experiment("paper/baseline")
    raw = copy.deepcopy(exp.raw)
    if kind != "adaptive_dsc":
        raw["controller"] = {"type": kind}
    return build(parse_experiment(raw, exp.source)).controller


@pytest.fixture(scope="module")
def pairs():
    """Per type: a controller to attack, and the torque at T1 of a fresh twin stepped (T0, T1) with good inputs."""
    out = {}
    for kind in KINDS:
        twin = _controller(kind)
        twin.step(T0, **_good())
        out[kind] = (_controller(kind), twin.step(T1, **_good()))
    return out


def _good(**replace):
    inputs = {name: _arr(v) for name, v in GOOD.items()}
    inputs["reference"] = tuple(_arr(v) for v in GOOD_REFERENCE)
    inputs.update(replace)
    return inputs


def _refused(pairs, kind, t, inputs, name):
    """The call is a one-line MeasurementError naming ``name``; time and state unchanged; the next good step as
    fresh."""
    controller, want = pairs[kind]
    controller.reset()
    controller.step(T0, **_good())
    before_t, before_x = controller.time, controller.state
    with pytest.raises(MeasurementError) as info:
        controller.step(t, **inputs)
    assert controller.time == before_t and np.array_equal(controller.state, before_x)
    message = str(info.value)
    assert "\n" not in message and len(message) < 400, message
    assert info.value.name == name, message
    np.testing.assert_array_equal(controller.step(T1, **_good()), want)
    return message


def _rotated(cases, names):
    """(case, name) pairs: each case once, on the names in turn (every name meets several cases)."""
    return [(case, names[i % len(names)]) for i, case in enumerate(cases)]


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize(("case", "name"), _rotated(list(BAD_VECTORS), NAMES))
def test_bad_measurement_is_named_and_state_kept(pairs, kind, name, case):
    """Text (numeric or not), bools, complex, huge ints, objects, wrong shapes, NaN, inf: refused naming the input,
    the shape and the dtype expected."""
    message = _refused(pairs, kind, T1, _good(**{name: BAD_VECTORS[case](GOOD[name])}), name)
    assert message.startswith(f"{name} must be {N} finite real numbers"), message
    assert f"shape ({N},)" in message and "float or integer dtype" in message, message


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("which", range(3), ids=REFERENCE_NAMES)
@pytest.mark.parametrize("case", ["nan", "short", "numeric strings", "bools", "complex array", "int of 400 digits",
                                  "none", "object array", "2-d column"])
def test_bad_reference_entry_is_named(pairs, kind, which, case):
    """A bad reference sample names which of q_d, q̇_d, q̈_d is wrong."""
    reference = [_arr(v) for v in GOOD_REFERENCE]
    reference[which] = BAD_VECTORS[case](GOOD_REFERENCE[which])
    name = f"reference {REFERENCE_NAMES[which]}"
    message = _refused(pairs, kind, T1, _good(reference=tuple(reference)), name)
    assert message.startswith(name + " must be"), message


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("case", list(BAD_REFERENCES))
def test_reference_of_the_wrong_form(pairs, kind, case):
    """A reference that is not (q_d, q̇_d, q̈_d) is refused, naming ``reference``."""
    message = _refused(pairs, kind, T1, _good(reference=BAD_REFERENCES[case]), "reference")
    assert "reference" in message and "(q_d, dq_d, ddq_d)" in message


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("case", list(BAD_TIMES))
def test_bad_or_repeated_times(pairs, kind, case):
    """A time that is not a finite real number, or does not increase, is refused naming t."""
    message = _refused(pairs, kind, BAD_TIMES[case], _good(), "t")
    assert "time" in message


@pytest.mark.parametrize("kind", KINDS)
def test_a_time_step_that_overflows_is_refused(pairs, kind):
    """From t = -1e308 to t = 1e308 the elapsed time is inf: refused, naming t, state kept."""
    controller, _ = pairs[kind]
    controller.reset()
    controller.step(-1e308, **_good())
    x = controller.state
    with pytest.raises(MeasurementError, match="overflows") as info:
        controller.step(1e308, **_good())
    assert info.value.name == "t" and controller.time == -1e308 and np.array_equal(controller.state, x)


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize(("form", "name"), _rotated(list(GOOD_FORMS), NAMES + ("reference",)))
def test_other_forms_of_the_same_numbers_give_the_same_torque(pairs, kind, name, form):
    """Lists, tuples, integer, float32/16 and longdouble arrays, read-only, strided and subclassed arrays are the
    numbers they hold: the same torque as float64 arrays."""
    controller, want = pairs[kind]
    controller.reset()
    controller.step(T0, **_good())
    if name == "reference":
        inputs = _good(reference=tuple(GOOD_FORMS[form](v) for v in GOOD_REFERENCE))
    else:
        inputs = _good(**{name: GOOD_FORMS[form](GOOD[name])})
    np.testing.assert_array_equal(controller.step(T1, **inputs), want)


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("dtype", [int, np.int8, np.uint16, np.int64])
def test_integer_arrays_are_their_floats(pairs, kind, dtype):
    """Integer measurements (of any integer dtype) step as the same numbers in float64."""
    controller, _ = pairs[kind]
    values = [np.array([1, 0]), np.array([0, 2]), np.array([1, 1]), np.array([0, 0])]
    torques = []
    for d in (dtype, float):
        controller.reset()
        controller.step(T0, **_good())
        torques.append(controller.step(T1, *(v.astype(d) for v in values), reference=_good()["reference"]))
    np.testing.assert_array_equal(torques[0], torques[1])


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("t", [np.float64(T1), np.float32(T1), np.array(T1), Fraction(1, 1000), np.longdouble(T1)],
                         ids=["float64", "float32", "0-d array", "fraction", "longdouble"])
def test_time_as_any_real_number(pairs, kind, t):
    """t may be any real number (numpy scalars, a 0-d array, a Fraction); it is read as a float."""
    controller, _ = pairs[kind]
    controller.reset()
    controller.step(T0, **_good())
    controller.step(t, **_good())
    assert controller.time == float(t) and type(controller.time) is float


_HOSTILE_ITEMS = st.one_of(
    st.text(max_size=5), st.binary(max_size=5), st.booleans(), st.none(),
    st.complex_numbers(allow_nan=False, allow_infinity=False).filter(lambda z: z.imag != 0),
    st.integers(min_value=2**1024, max_value=2**1100), st.integers(max_value=-(2**1024), min_value=-(2**1100)),
    st.sampled_from([float("nan"), float("inf"), -float("inf")]), st.just(object()), st.lists(st.floats(), max_size=2),
)


@pytest.mark.parametrize("kind", KINDS)
@settings(derandomize=True, max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(name=st.sampled_from(NAMES), index=st.integers(0, N - 1), item=_HOSTILE_ITEMS)
def test_one_hostile_entry_is_refused(pairs, kind, name, index, item):
    """One hostile entry anywhere in a measurement list: refused naming the input, state kept."""
    values = list(GOOD[name])
    values[index] = item
    _refused(pairs, kind, T1, _good(**{name: values}), name)


@pytest.mark.parametrize("kind", KINDS)
@settings(derandomize=True, max_examples=30, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(values=st.lists(st.lists(st.floats(-10, 10) | st.integers(-10, 10), min_size=N, max_size=N), min_size=4,
                       max_size=4))
def test_lists_of_real_numbers_are_their_arrays(pairs, kind, values):
    """Any finite floats or ints, given as lists, step as their float64 arrays do (on two fresh starts)."""
    controller, _ = pairs[kind]
    torques = []
    for form in (list, lambda v: np.array(v, dtype=float)):
        controller.reset()
        controller.step(T0, **_good())
        torques.append(controller.step(T1, *(form(v) for v in values), reference=_good()["reference"]))
    np.testing.assert_array_equal(torques[0], torques[1])
