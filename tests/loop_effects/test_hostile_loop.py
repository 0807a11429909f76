"""Hostile arguments to the loop parts of a user's own loop (``fjdsc.loop_effects``): fjdsc's own error naming the
argument, never ValueError, TypeError, MemoryError or a silently wrong result; a refused sample leaves the part as it
was."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fjdsc.errors import ConfigError, MeasurementError
from fjdsc.loop_effects import (
    DelayLine,
    Friction,
    Sensors,
    saturate,
    saturated_fraction,
    torque_limits,
    true_plant,
    with_payload,
)
from fjdsc.loop_effects.delay import MAX_DELAY_SAMPLES
from fjdsc.plant import FlexibleJointPlant

N = 2
X = np.linspace(-0.4, 0.4, 4 * N)  # a plant state (q, q̇, q_m, q̇_m)
PAYLOAD = {"frame": "link2", "mass": 0.5}
HOSTILE_VECTORS = {
    "text": "ab", "numeric strings": ["1", "2"], "none": None, "bools": [True, False], "complex": np.zeros(N, complex),
    "object": object(), "nan": np.full(N, np.nan), "huge int": [10**400, 0], "2-d": np.zeros((N, 1)),
}


@pytest.fixture(scope="module")
def plant(paper_arm):
    """The paper arm with K = 100 N.m/rad and J = 0.02 kg.m^2."""
    return FlexibleJointPlant(paper_arm, np.full(N, 100.0), np.full(N, 0.02))


def _one_line(info, *names):
    message = str(info.value)
    assert "\n" not in message and len(message) < 400, message
    assert all(name in message for name in names), message
    return message


SETTINGS = {  # (callable, error type, words the message must hold)
    "Sensors n text": (lambda: Sensors("a", 1e-3), ["Sensors", "n"]),
    "Sensors n 0": (lambda: Sensors(0, 1e-3), ["n", "[1, 10,000]"]),
    "Sensors n negative": (lambda: Sensors(-1, 1e-3), ["n"]),
    "Sensors n not whole": (lambda: Sensors(1.5, 1e-3), ["n", "whole"]),
    "Sensors n 10^12": (lambda: Sensors(10**12, 1e-3, noise={"q": 1.0}), ["n", "[1, 10,000]"]),
    "period text": (lambda: Sensors(N, "a"), ["sample_period"]),
    "period 0": (lambda: Sensors(N, 0.0, velocity="backward_difference"), ["sample_period", "> 0"]),
    "period negative": (lambda: Sensors(N, -1e-3), ["sample_period"]),
    "period nan": (lambda: Sensors(N, float("nan")), ["sample_period"]),
    "period inf": (lambda: Sensors(N, float("inf")), ["sample_period"]),
    "noise text": (lambda: Sensors(N, 1e-3, noise="abc"), ["sensors.noise", "mapping"]),
    "noise list": (lambda: Sensors(N, 1e-3, noise=[1, 2]), ["sensors.noise", "mapping"]),
    "counts below 1": (lambda: Sensors(N, 1e-3, link_counts=0.5), ["sensors.encoder.link_counts", "at least 1"]),
    "filter text": (lambda: Sensors(N, 1e-3, velocity="filtered", velocity_filter_hz="a"),
                    ["sensors.velocity_filter_hz"]),
    "filter inf": (lambda: Sensors(N, 1e-3, velocity="filtered", velocity_filter_hz=float("inf")),
                   ["sensors.velocity_filter_hz", "finite"]),
    "filter without filtered": (lambda: Sensors(N, 1e-3, velocity_filter_hz=5.0), ["sensors.velocity_filter_hz"]),
    "velocity list": (lambda: Sensors(N, 1e-3, velocity=["measured"]), ["sensors.velocity"]),
    "seed negative": (lambda: Sensors(N, 1e-3, noise={"q": 0.1}, seed=-1), ["seed", "[0, 2^62]"]),
    "seed text": (lambda: Sensors(N, 1e-3, seed="a"), ["seed"]),
    "seed not whole": (lambda: Sensors(N, 1e-3, seed=1.5), ["seed"]),
    "seed bool": (lambda: Sensors(N, 1e-3, seed=True), ["seed", "bool"]),
    "seed nan": (lambda: Sensors(N, 1e-3, seed=float("nan")), ["seed"]),
    "seed of 400 digits": (lambda: Sensors(N, 1e-3, noise={"q": 0.1}, seed=10**400), ["seed"]),
    "delay 10^9": (lambda: DelayLine(10**9, N), ["samples", f"{MAX_DELAY_SAMPLES:,}"]),
    "delay 2^62": (lambda: DelayLine(2**62, N), ["samples", f"{MAX_DELAY_SAMPLES:,}"]),
    "delay text": (lambda: DelayLine("3", N), ["samples"]),
    "delay bool": (lambda: DelayLine(True, N), ["samples"]),
    "delay n text": (lambda: DelayLine(1, "a"), ["DelayLine", "n"]),
    "delay n 0": (lambda: DelayLine(1, 0), ["n"]),
    "delay n negative": (lambda: DelayLine(1, -1), ["n"]),
    "limit text": (lambda: saturate(np.zeros(N), "a"), ["saturate", "limit"]),
    "limit negative": (lambda: saturate(np.ones(N), -np.ones(N)), ["limit", "positive"]),
    "limit 0": (lambda: saturate(np.ones(N), np.zeros(N)), ["limit"]),
    "limit nan": (lambda: saturate(np.ones(N), np.full(N, np.nan)), ["limit"]),
    "torque_limit other text": (lambda: torque_limits("urdf2", N, np.ones(N)), ["torque limit"]),
    "Friction n text": (lambda: Friction.per_joint("a"), ["Friction", "n"]),
    "Friction n 0": (lambda: Friction.per_joint(0), ["n"]),
    "Friction n negative": (lambda: Friction.per_joint(-1), ["n"]),
    "Friction direct text": (lambda: Friction("a", 1.0, 1.0, 1.0), ["motor_viscous"]),
    "Friction direct negative": (lambda: Friction(-np.ones(N), np.zeros(N), np.ones(N), np.zeros(N)),
                                 ["motor_viscous", ">= 0"]),
    "Friction direct lengths": (lambda: Friction(np.zeros(2), np.zeros(3), np.ones(2), np.zeros(2)), ["motor_coulomb"]),
    "Friction direct width 0": (lambda: Friction(0.0, 0.0, 0.0, 0.0), ["coulomb_width", "> 0"]),
}
PLANT_SETTINGS = {
    "nominal not a plant": (lambda p: true_plant("plant"), ["nominal", "FlexibleJointPlant"]),
    "payload text": (lambda p: true_plant(p, payload="abc"), ["mismatch.payload", "mapping"]),
    "payload list": (lambda p: true_plant(p, payload=[1, 2]), ["mismatch.payload"]),
    "payload unknown key": (lambda p: true_plant(p, payload={**PAYLOAD, "colour": 2}), ["colour", "frame, mass"]),
    "payload without mass": (lambda p: true_plant(p, payload={"frame": "link2"}), ["missing", "mass"]),
    "payload mass text": (lambda p: true_plant(p, payload={**PAYLOAD, "mass": "a"}), ["mismatch.payload.mass"]),
    "payload mass negative": (lambda p: true_plant(p, payload={**PAYLOAD, "mass": -1.0}), ["mismatch.payload.mass"]),
    "payload mass 0": (lambda p: true_plant(p, payload={**PAYLOAD, "mass": 0.0}), ["mismatch.payload.mass"]),
    "payload mass nan": (lambda p: true_plant(p, payload={**PAYLOAD, "mass": float("nan")}), ["mismatch.payload.mass"]),
    "payload mass inf": (lambda p: true_plant(p, payload={**PAYLOAD, "mass": float("inf")}), ["mismatch.payload.mass"]),
    "payload mass bool": (lambda p: true_plant(p, payload={**PAYLOAD, "mass": True}), ["mismatch.payload.mass"]),
    "payload com of 2": (lambda p: true_plant(p, payload={**PAYLOAD, "com": (0, 0)}), ["mismatch.payload.com", "3"]),
    "payload com text": (lambda p: true_plant(p, payload={**PAYLOAD, "com": "abc"}), ["mismatch.payload.com"]),
    "payload com nan": (lambda p: true_plant(p, payload={**PAYLOAD, "com": (0, 0, np.nan)}), ["mismatch.payload.com"]),
    "payload inertia of 5": (lambda p: true_plant(p, payload={**PAYLOAD, "inertia": (0,) * 5}),
                             ["mismatch.payload.inertia", "6"]),
    "payload inertia text": (lambda p: true_plant(p, payload={**PAYLOAD, "inertia": "abcdef"}),
                             ["mismatch.payload.inertia"]),
    "payload inertia negative": (lambda p: true_plant(p, payload={**PAYLOAD, "inertia": (-1, 0, 0, -1, 0, -1)}),
                                 ["mismatch.payload.inertia", "positive semi-definite"]),
    "payload frame not text": (lambda p: with_payload(p.rigid, ["link2"], 1.0), ["mismatch.payload.frame"]),
    "scale text": (lambda p: true_plant(p, link_mass_scale="a"), ["link_mass_scale"]),
    "scale negative": (lambda p: true_plant(p, stiffness_scale=-1), ["stiffness_scale"]),
}


@pytest.mark.parametrize("case", list(SETTINGS))
def test_a_bad_setting_is_a_config_error_naming_the_argument(case):
    """Sensors, DelayLine, saturate's limit, Friction: a bad setting is one ConfigError line naming the argument."""
    build, words = SETTINGS[case]
    with pytest.raises(ConfigError) as info:
        build()
    _one_line(info, *words)


@pytest.mark.parametrize("case", list(PLANT_SETTINGS))
def test_a_bad_true_plant_is_a_config_error_naming_the_key(plant, case):
    """true_plant and with_payload: a bad payload, scale or nominal plant is a ConfigError naming its key."""
    build, words = PLANT_SETTINGS[case]
    with pytest.raises(ConfigError) as info:
        build(plant)
    _one_line(info, *words)


def _sensors():
    return Sensors(N, 1e-3, noise={"q": 1e-3, "dq_m": 1e-2}, link_counts=2**12, velocity="filtered",
                   velocity_filter_hz=100.0, seed=3)


@pytest.mark.parametrize("case", list(HOSTILE_VECTORS) + ["short", "long"])
def test_measure_refuses_a_bad_state_and_keeps_its_estimator(case):
    """Sensors.measure of a state that is not 4n finite real numbers: MeasurementError naming x; the estimator
    goes on as if the call had not been made."""
    bad = {**HOSTILE_VECTORS, "short": X[:-1], "long": np.r_[X, 0.0]}[case]
    sensors, twin = _sensors(), _sensors()
    for s in (sensors, twin):
        s.measure(X, 0)
    with pytest.raises(MeasurementError) as info:
        sensors.measure(bad, 1)
    assert info.value.name == "x"
    _one_line(info, "Sensors.measure", "x", f"({4 * N},)")
    for a, b in zip(sensors.measure(0.5 * X, 1), twin.measure(0.5 * X, 1)):
        np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("k", ["0", None, True, 1.5, -1, 10**400, object()], ids=repr)
def test_measure_refuses_a_sample_index_that_is_not_an_integer(k):
    """The sample index k is an integer >= 0 (bools and text refused), named in the error."""
    with pytest.raises(MeasurementError) as info:
        _sensors().measure(X, k)
    assert info.value.name == "k"
    _one_line(info, "k")


@pytest.mark.parametrize(("first", "count", "name"), [(-1, 1, "first"), ("a", 1, "first"), (0, -5, "count"),
                                                      (0, 10**12, "count"), (0, 2.5, "count")])
def test_noise_rows_are_bounded(first, count, name):
    """noise_rows refuses a negative or non-integer start and a count past its bound (10^12 rows: MemoryError
    before)."""
    with pytest.raises(MeasurementError) as info:
        _sensors().noise_rows(first, count)
    assert info.value.name == name


def test_noise_rows_of_none_is_empty():
    """Zero rows of noise is an empty (0, 4n) array."""
    assert _sensors().noise_rows(5, 0).shape == (0, 4 * N)


@pytest.mark.parametrize("case", list(HOSTILE_VECTORS) + ["short", "long"])
def test_push_refuses_a_bad_command_and_keeps_the_line(case):
    """DelayLine.push of a command that is not n finite real numbers: MeasurementError naming command; the line
    is unchanged (before, a command of another length silently changed the line's length)."""
    bad = {**HOSTILE_VECTORS, "short": np.zeros(N - 1), "long": np.zeros(N + 1)}[case]
    line, twin = DelayLine(2, N), DelayLine(2, N)
    for d in (line, twin):
        d.push(np.array([1.0, 2.0]))
    with pytest.raises(MeasurementError) as info:
        line.push(bad)
    assert info.value.name == "command"
    _one_line(info, "DelayLine.push", "command", f"({N},)")
    for u in (np.array([3.0, 4.0]), np.array([5.0, 6.0]), np.array([7.0, 8.0])):
        np.testing.assert_array_equal(line.push(u), twin.push(u))


def test_a_first_command_of_the_wrong_length_is_refused():
    """The first push fills the line: one of n + 1 entries used to make a line of the wrong size."""
    with pytest.raises(MeasurementError, match="command"):
        DelayLine(1, N).push(np.zeros(N + 1))


def test_the_longest_delay_line_works():
    """A line of MAX_DELAY_SAMPLES gives back the first command until it is full, then the commands in order."""
    line = DelayLine(MAX_DELAY_SAMPLES, 1)
    out = [line.push(np.array([float(k)]))[0] for k in range(MAX_DELAY_SAMPLES + 3)]
    assert out[:MAX_DELAY_SAMPLES + 1] == [0.0] * (MAX_DELAY_SAMPLES + 1) and out[-2:] == [1.0, 2.0]


@pytest.mark.parametrize("case", ["text", "numeric strings", "none", "bools", "complex", "object", "huge int"])
def test_saturate_refuses_torques_that_are_not_numbers(case):
    """saturate(u, limit) of text, bools, complex or objects: MeasurementError naming u (numeric strings used to
    fail inside numpy's clip, complex torques were clipped as complex)."""
    with pytest.raises(MeasurementError) as info:
        saturate(HOSTILE_VECTORS[case], np.ones(N))
    assert info.value.name == "u"


def test_saturate_checks_the_joint_count_and_lets_nan_through():
    """u of another length than the limits is refused naming u; NaN (a diverging law) passes the clip unchanged."""
    with pytest.raises(MeasurementError, match="shape"):
        saturate(np.ones(N + 1), np.ones(N))
    out = saturate(np.array([np.nan, 5.0]), np.ones(N))
    assert np.isnan(out[0]) and out[1] == 1.0
    np.testing.assert_array_equal(saturate([[3.0, -3.0]], 2.0), [[2.0, -2.0]])


def test_saturated_fraction_checks_its_shapes():
    """saturated_fraction of rows with another joint count than the limits: MeasurementError naming u."""
    with pytest.raises(MeasurementError) as info:
        saturated_fraction(np.ones((3, 2)), np.ones(3))
    assert info.value.name == "u"


@settings(derandomize=True, max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(samples=st.one_of(st.integers(), st.floats(allow_nan=True), st.text(max_size=4), st.booleans(), st.none()),
       n=st.one_of(st.integers(-3, 3), st.floats(-3, 3), st.text(max_size=2)))
def test_any_delay_line_argument_is_accepted_or_refused_in_one_line(samples, n):
    """DelayLine(samples, n) for any integers, floats, text or bools: a working line, or one ConfigError line."""
    try:
        line = DelayLine(samples, n)
    except ConfigError as e:
        assert "\n" not in str(e) and ("samples" in str(e) or " n " in str(e))
        return
    assert 1 <= line.samples <= MAX_DELAY_SAMPLES and line.n >= 1
    assert line.push(np.zeros(line.n)).shape == (line.n,)
