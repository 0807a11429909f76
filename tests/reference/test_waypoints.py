"""reference.type: waypoints: through its via points, C² at each, at rest at the ends (and at every point for
``stop``), the same on every engine; bad via points refused in one line naming the key and the row."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from fjdsc.config import load_experiment
from fjdsc.errors import ConfigError, FjdscWarning
from fjdsc.experiment.build import build
from fjdsc.reference import waypoints
from tests.reference.checks import CONFIGS, assert_engines_agree, assert_symbols_equal_numbers

RNG = np.random.default_rng(11)
TIMES = np.array([0.0, 0.15, 0.5, 1.1, 1.4, 2.0])
POSITIONS = RNG.uniform(-1.0, 1.0, (6, 3))
SECTION = {"type": "waypoints", "times": [0.0, 0.1, 0.2, 0.3], "positions": [[0.0, 0.0], [0.3, -0.2], [0.1, 0.4],
                                                                           [0.2, 0.1]]}


def _limits(reference, t, eps=1e-9):
    """(q, q̇, q̈) just left and just right of t."""
    return reference.sample(t - eps), reference.sample(t + eps)


@pytest.mark.parametrize("blend", ["spline", "stop"])
def test_passes_through_every_via_point(blend):
    """q_d(t_k) = positions[k] at every via point."""
    r = waypoints(TIMES, POSITIONS, blend)
    for t, q in zip(TIMES, POSITIONS):
        np.testing.assert_allclose(r.sample(t)[0], q, atol=1e-12)


@pytest.mark.parametrize("blend", ["spline", "stop"])
def test_continuous_to_the_second_derivative_at_every_via_point(blend):
    """Left and right limits of q_d, q̇_d, q̈_d agree at every via point (C²), the ends included (held at rest)."""
    r = waypoints(TIMES, POSITIONS, blend)
    for t in TIMES:
        left, right = _limits(r, t)
        for a, b, scale in zip(left, right, (1.0, 10.0, 100.0)):
            np.testing.assert_allclose(a, b, atol=1e-6 * scale)


@pytest.mark.parametrize("blend", ["spline", "stop"])
def test_derivatives_are_the_finite_differences(blend):
    """q̇_d and q̈_d are the central differences of q_d and q̇_d at random times."""
    r, h = waypoints(TIMES, POSITIONS, blend), 1e-6
    for t in RNG.uniform(TIMES[0] + 1e-3, TIMES[-1] - 1e-3, 20):
        (qp, dqp, _), (qm, dqm, _), (_, dq, ddq) = r.sample(t + h), r.sample(t - h), r.sample(t)
        np.testing.assert_allclose((qp - qm) / (2 * h), dq, atol=1e-6 * (1 + np.abs(dq).max()))
        np.testing.assert_allclose((dqp - dqm) / (2 * h), ddq, atol=1e-5 * (1 + np.abs(ddq).max()))


def test_spline_is_at_rest_at_its_ends_and_moves_through_the_middle():
    """spline: q̇_d = q̈_d = 0 at the first and last point, not at the inner ones (it does not stop)."""
    r = waypoints(TIMES, POSITIONS, "spline")
    for t in (TIMES[0], TIMES[-1], TIMES[0] - 1.0, TIMES[-1] + 1.0):
        _, dq, ddq = r.sample(t)
        np.testing.assert_allclose(dq, 0.0, atol=1e-12)
        np.testing.assert_allclose(ddq, 0.0, atol=1e-11)
    assert np.abs(r.sample(TIMES[2])[1]).max() > 0.1


def test_stop_is_at_rest_at_every_via_point():
    """stop: q̇_d = q̈_d = 0 at every via point."""
    r = waypoints(TIMES, POSITIONS, "stop")
    for t in TIMES:
        _, dq, ddq = r.sample(t)
        np.testing.assert_allclose(dq, 0.0, atol=1e-12)
        np.testing.assert_allclose(ddq, 0.0, atol=1e-9)


def test_given_velocities_are_met():
    """spline with velocities: q̇_d(t_k) is the given velocity, and q̈_d is still continuous."""
    velocities = RNG.uniform(-1.0, 1.0, POSITIONS.shape)
    r = waypoints(TIMES, POSITIONS, "spline", velocities)
    for t, v in zip(TIMES[1:-1], velocities[1:-1]):
        np.testing.assert_allclose(r.sample(t)[1], v, atol=1e-12)
        left, right = _limits(r, t)
        np.testing.assert_allclose(left[2], right[2], atol=1e-4)


def test_two_points_are_one_rest_to_rest_quintic():
    """With 2 points both blends are the rest-to-rest quintic q0 + (q1 − q0)(10s³ − 15s⁴ + 6s⁵)."""
    q0, q1 = np.array([0.2, -0.4]), np.array([1.0, 0.3])
    for blend in ("spline", "stop"):
        r = waypoints([0.5, 2.5], [q0, q1], blend)
        s = 0.3
        np.testing.assert_allclose(r.sample(0.5 + 2.0 * s)[0], q0 + (q1 - q0) * (10 * s**3 - 15 * s**4 + 6 * s**5),
                                   atol=1e-12)


def test_on_symbols_it_equals_the_numbers():
    """The compiled engines' q_d(t) (one lookup on CasADi symbols) is the numeric one."""
    r = waypoints(TIMES, POSITIONS)
    assert_symbols_equal_numbers(r, [*RNG.uniform(-0.5, 2.5, 12), *TIMES])


@pytest.mark.parametrize("config", CONFIGS)
def test_every_engine_tracks_the_same_waypoints(config):
    """CVODES (continuous) and the compiled sampled loop run the waypoints as the scipy engines do."""
    assert_engines_agree(config, overrides={"reference": SECTION, "initial_state": {"q": [0.0, 0.0]}})


def test_config_replaces_the_sinusoid_and_warns_off_the_path():
    """A layer naming type: waypoints replaces the sinusoid's keys; initial_state.q off the first point warns."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        setup = build(load_experiment("paper/baseline", {"reference": SECTION, "initial_state": {"q": [0.1, 0.0]}}))
    np.testing.assert_allclose(setup.reference.sample(0.2)[0], [0.1, 0.4], atol=1e-12)
    assert any(issubclass(w.category, FjdscWarning) and "off the path" in str(w.message) for w in caught)


BAD = {
    "times not increasing": ({"times": [0.0, 0.2, 0.2, 0.3]}, r"reference\.times: row 3: times must increase"),
    "times decreasing": ({"times": [0.0, 0.2, 0.1, 0.3]}, r"reference\.times: row 3: .*0\.1 s after 0\.2 s"),
    "negative start": ({"times": [-0.1, 0.2, 0.3, 0.4]}, r"reference\.times: row 1: the first time must be >= 0"),
    "one point": ({"times": [0.0], "positions": [[0.0, 0.0]]}, r"reference\.times: expected at least 2 via points"),
    "short row": ({"positions": [[0.0, 0.0], [0.3], [0.1, 0.4], [0.2, 0.1]]},
                  r"reference\.positions: row 2 of 4 has 1 entries, expected 2 \(one per joint: joint1, joint2\)"),
    "long row": ({"positions": [[0.0, 0.0], [0.3, 1, 2], [0.1, 0.4], [0.2, 0.1]]}, r"positions: row 2 of 4 has 3"),
    "rows and times": ({"positions": [[0.0, 0.0], [0.1, 0.4]]}, r"reference\.positions: 2 rows for 4 times"),
    "nan": ({"positions": [[0.0, 0.0], [0.3, float("nan")], [0.1, 0.4], [0.2, 0.1]]},
            r"reference\.positions: row 2 of 4: entry 2 of 2: expected a finite number"),
    "inf time": ({"times": [0.0, float("inf"), 0.2, 0.3]}, r"reference\.times: entry 2 of 4: expected a finite"),
    "text": ({"positions": [[0.0, 0.0], "up", [0.1, 0.4], [0.2, 0.1]]}, r"positions: row 2 of 4: expected a list"),
    "not rows": ({"positions": 3.0}, r"reference\.positions: expected a list of rows"),
    "velocity row": ({"velocities": [[0.0, 0.0], [0.0], [0.0, 0.0], [0.0, 0.0]]}, r"velocities: row 2 of 4 has 1"),
    "unknown blend": ({"blend": "smooth"}, r"reference\.blend: unknown value 'smooth'"),
    "unknown key": ({"speed": 2.0}, r"reference\.speed: unknown key"),
    "missing times": ({"times": None}, r"reference\.times"),
}


@pytest.mark.parametrize("label", list(BAD))
def test_bad_waypoints_are_refused_in_one_line(label):
    """Each bad section is one ConfigError naming the key (and the row where there is one)."""
    change, pattern = BAD[label]
    section = {k: v for k, v in {**SECTION, **change}.items() if v is not None}
    with pytest.raises(ConfigError, match=pattern) as caught:
        build(load_experiment("paper/baseline", {"reference": section}))
    assert "\n" not in str(caught.value)


def test_bad_waypoints_in_code():
    """The Python API refuses what the config refuses (rows numbered from 1)."""
    with pytest.raises(ConfigError, match=r"row 2: times must increase"):
        waypoints([1.0, 1.0], [[0.0], [1.0]])
    with pytest.raises(ConfigError, match=r"reference\.blend"):
        waypoints([0.0, 1.0], [[0.0], [1.0]], blend="jump")
    with pytest.raises(ConfigError, match=r"reference\.positions: expected 2 rows"):
        waypoints([0.0, 1.0], [[0.0], [1.0], [2.0]])


def test_a_study_grid_varies_the_via_points(tmp_path):
    """A study's grid over reference.positions (lists of rows) runs each table and sums it up per table."""
    import yaml

    from fjdsc.study.runner import run_study
    from fjdsc.study.spec import load_study

    tables = [SECTION["positions"], [[0.0, 0.0], [-0.3, 0.2], [0.1, 0.0], [0.0, 0.0]]]
    study = {"name": "via_points", "base": "paper/baseline",
             "set": {"simulation.duration": 0.1, **{f"reference.{k}": SECTION[k] for k in ("type", "times")}},
             "grid": {"reference.positions": tables}}
    path = tmp_path / "study.yaml"
    path.write_text(yaml.safe_dump(study))
    outcome = run_study(load_study(path), tmp_path / "out", workers=1, summary=True)
    assert [row["status"] for row in outcome.rows] == ["ok", "ok"]
    summary = (tmp_path / "out" / "study.md").read_text()
    for table in tables:
        line = next(line for line in summary.splitlines() if line.startswith(f"| {table} |"))
        assert "—" not in line, line  # a median per table of via points


@pytest.mark.parametrize("change, says", [
    ({"blend": "stop", "velocities": [[0.0, 0.0]] * 4}, "velocities are ignored with blend: stop"),
    ({"velocities": [[0.0, 0.0], [1.0, 0.0], [0.0, 0.0], [0.0, 0.5]]}, "q̇_d jumps there"),
])
def test_velocities_that_cannot_be_met_warn(change, says):
    """Velocities with stop (ignored), or not 0 at an end (the hold at rest steps from them): a warning."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        build(load_experiment("paper/baseline", {"reference": {**SECTION, **change}}))
    assert any(says in str(w.message) for w in caught)
