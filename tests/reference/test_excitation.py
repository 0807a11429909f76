"""reference.type excitation: Swevers' Fourier series against its definition, its drawn coefficients within limits."""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from fjdsc._resources import configs_dir, urdf_dir
from fjdsc.config import load_experiment
from fjdsc.errors import ConfigError
from fjdsc.experiment.build import build
from fjdsc.reference import ExcitationReference, draw_excitation
from fjdsc.simulation.compiled.parameters import undeclared_leaves
from tests.reference.checks import (
    assert_derivatives,
    assert_engines_agree,
    assert_one_compiled_loop,
    assert_symbols_equal_numbers,
)

RNG = np.random.default_rng(5)
F = 0.4  # f_f [Hz]
A_, B_ = RNG.normal(size=(3, 4)), RNG.normal(size=(3, 4))
OFFSET = np.array([0.1, -0.3, 0.5])


@pytest.fixture(scope="module")
def excitation() -> ExcitationReference:
    return ExcitationReference(A_, B_, OFFSET, F)


def _definition(t):
    """Swevers et al. (1997) eq. (13), written out term by term."""
    q = OFFSET.copy()
    for i in range(3):
        for l in range(1, 5):  # noqa: E741
            w = 2 * np.pi * F * l
            q[i] += A_[i, l - 1] / w * np.sin(w * t) - B_[i, l - 1] / w * np.cos(w * t)
    return q


def test_is_the_fourier_series_of_its_definition(excitation):
    for t in RNG.uniform(-3.0, 20.0, 20):
        np.testing.assert_allclose(excitation.sample(t)[0], _definition(t), atol=1e-12)


def test_derivatives_are_those_of_q_d(excitation):
    assert_derivatives(excitation, RNG.uniform(0.0, 10.0, 20))


def test_on_grid_equals_sample(excitation):
    t = RNG.uniform(0.0, 10.0, 15)
    for grid, rows in zip(excitation.on_grid(t), zip(*(excitation.sample(ti) for ti in t))):
        np.testing.assert_allclose(grid, np.array(rows), atol=1e-12)


def test_periodic_with_mean_the_offset(excitation):
    """q_d(t + 1/f_f) = q_d(t) for q, q̇, q̈; the mean over a period is the offset; q_d(0) = q0 − Σ b/(ω l)."""
    for t in RNG.uniform(0.0, 10.0, 10):
        for a, b in zip(excitation.sample(t), excitation.sample(t + 1.0 / F)):
            np.testing.assert_allclose(a, b, atol=1e-11)
    grid = np.linspace(0.0, 1.0 / F, 4001)[:-1]
    np.testing.assert_allclose(excitation.on_grid(grid)[0].mean(axis=0), OFFSET, atol=1e-12)
    w = 2 * np.pi * F * np.arange(1, 5)
    np.testing.assert_allclose(excitation.sample(0.0)[0], OFFSET - (B_ / w).sum(axis=1), atol=1e-12)


def test_on_symbols_it_equals_the_numbers(excitation):
    assert_symbols_equal_numbers(excitation, [0.0, *RNG.uniform(0.0, 10.0, 10)])


def test_its_coefficients_and_offset_are_inputs_of_the_compiled_loop(excitation):
    """Every array is declared in __parameters__: drawn coefficients share one compiled loop."""
    assert not undeclared_leaves((excitation,))
    assert set(ExcitationReference.__parameters__) == {"a", "b", "offset"}
    n2 = (slice(0, 2), slice(None))
    assert_one_compiled_loop(ExcitationReference(A_[n2], B_[n2], OFFSET[:2], F),
                             ExcitationReference(B_[n2], A_[n2], -OFFSET[:2], F))


LOWER, UPPER = np.array([-0.5, -3.0, -np.inf]), np.array([3.0, 0.2, np.inf])


def _drawn(amplitude, seed=3, max_velocity=None, margin=0.05):
    return draw_excitation(np.array([0.2, -1.0, 0.0]), 5, 0.1, np.asarray(amplitude, dtype=float), seed,
                           np.where(np.isfinite(LOWER), LOWER, np.nan), np.where(np.isfinite(UPPER), UPPER, np.nan),
                           max_velocity, margin)


def test_drawn_reaches_the_amplitude_where_the_limits_allow():
    """Small amplitudes are met exactly (peak |q − q0| = A); the draw is reproducible and depends on the seed."""
    r = _drawn([0.1, 0.2, 2.0])
    q = r.on_grid(np.linspace(0.0, 10.0, 200001))[0] - r.offset
    np.testing.assert_allclose(np.abs(q).max(axis=0), [0.1, 0.2, 2.0], rtol=1e-4)
    assert np.array_equal(_drawn([0.1, 0.2, 2.0]).a, r.a)
    assert not np.allclose(_drawn([0.1, 0.2, 2.0], seed=4).a, r.a)


def test_drawn_stays_inside_the_limits_less_the_margin():
    """Large amplitudes are scaled down into the range shrunk by 5 % at each end and below 0.95 v_max."""
    v_max = np.array([0.3, 10.0, np.nan])
    r = _drawn([5.0, 5.0, 5.0], max_velocity=v_max)
    q, dq, _ = r.on_grid(np.linspace(0.0, 10.0, 200001))
    span = UPPER[:2] - LOWER[:2]
    assert np.all(q[:, :2] >= LOWER[:2] + 0.05 * span - 1e-4 * span)
    assert np.all(q[:, :2] <= UPPER[:2] - 0.05 * span + 1e-4 * span)
    assert np.abs(dq[:, 0]).max() == pytest.approx(0.95 * 0.3, rel=1e-4)  # joint 1: its speed binds
    gap = min(UPPER[1] - 0.05 * span[1] - q[:, 1].max(), q[:, 1].min() - (LOWER[1] + 0.05 * span[1]))
    assert gap == pytest.approx(0.0, abs=1e-4 * span[1])  # joint 2: one end of its range binds
    assert np.abs(q[:, 2]).max() == pytest.approx(5.0, rel=1e-4)  # joint 3 has no limits


def test_drawn_around_an_offset_outside_the_range_is_refused():
    with pytest.raises(ConfigError, match=r"reference.offset: joint 2: offset -1 is not inside its range"):
        draw_excitation(np.array([0.0, -1.0]), 3, 0.1, np.ones(2), 0, np.array([-1.0, -1.0]), np.array([1.0, 1.0]))


@pytest.mark.parametrize("config", ["paper/baseline", "configs/sampled/paper_arm_1khz.yaml"])
def test_every_engine_tracks_the_same_excitation(config):
    """The compiled engines (CVODES continuous, compiled sampled) run an excitation as the scipy engines do."""
    w = 2 * np.pi * 1.0 * np.arange(1, 4)
    a, b = np.array([[2.0, -1.0, 0.5], [1.0, 1.5, -0.5]]), np.array([[0.5, 0.3, -0.2], [-1.0, 0.4, 0.1]])
    assert_engines_agree(config, lambda x0: ExcitationReference(a, b, x0[:2] + (b / w).sum(axis=1), 1.0))


def _config(tmp_path, reference):
    data = yaml.safe_load((configs_dir() / "paper" / "baseline.yaml").read_text())
    data["robot"]["urdf"] = str(urdf_dir() / "two_link_fj.urdf")
    data["reference"] = {"type": "excitation", "base_frequency": 0.5, "harmonics": 2, **reference}
    data.pop("initial_state")
    data["simulation"]["duration"] = 0.2
    path = tmp_path / "excitation.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_config_with_given_coefficients_and_the_default_offset(tmp_path):
    """a, b as given; offset: the middle of the URDF range (0 on the paper's arm); the run starts on q_d(0)."""
    setup = build(load_experiment(_config(tmp_path, {"a": [[1.0, 0.0], [0.0, 2.0]], "b": [[0.0, 0.5], [0.0, 0.0]]})))
    r = setup.reference
    assert r.a.tolist() == [[1.0, 0.0], [0.0, 2.0]] and r.offset.tolist() == [0.0, 0.0]
    np.testing.assert_allclose(setup.x0[:4], np.concatenate(r.sample(0.0)[:2]))


@pytest.mark.parametrize("reference, match", [
    ({}, r"reference.a: give either the coefficients a and b, or draw"),
    ({"a": [[1.0, 0.0], [0.0, 2.0]], "b": [[0.0, 0.5], [0.0, 0.0]], "draw": {"amplitude": 1.0}},
     r"reference.draw: give either"),
    ({"a": [[1.0, 0.0], [0.0, 2.0]]}, r"reference.b: expected both a and b"),
    ({"a": [[1.0, 0.0, 1.0], [0.0, 2.0, 1.0]], "b": [[0.0, 0.5, 1.0], [0.0, 0.0, 1.0]]},
     r"reference.a: expected 2 rows \(one per joint\) of 2 entries \(harmonics\), got 2 of 3"),
    ({"harmonics": 0, "draw": {"amplitude": 1.0}}, r"reference.harmonics"),
    ({"harmonics": 2.5, "draw": {"amplitude": 1.0}}, r"reference.harmonics"),
    ({"base_frequency": -1.0, "draw": {"amplitude": 1.0}}, r"reference.base_frequency: expected a positive number"),
    ({"draw": {"amplitude": 1.0, "margin": 0.5}}, r"reference.draw.margin"),
    ({"draw": {"amplitude": -1.0}}, r"reference.draw.amplitude: expected a positive number"),
    ({"draw": {"amplitude": [1.0, 1.0, 1.0]}}, r"reference.draw.amplitude: expected a scalar or 2 entries"),
    ({"draw": {"amplitude": 1.0, "sed": 1}}, r"did you mean 'seed'"),
    ({"offset": 7.0, "draw": {"amplitude": 1.0}}, r"reference.offset: joint 1: offset 7 is not inside its range"),
])
def test_bad_sections_are_one_line_errors_naming_the_key(tmp_path, reference, match):
    with pytest.raises(ConfigError, match=match) as caught:
        build(load_experiment(_config(tmp_path, reference)))
    assert "\n" not in str(caught.value)


def test_bundled_paper_arm_excitation_is_drawn_within_the_limits():
    """configs/trajectories/paper_arm_excitation.yaml: 0.1 Hz, 5 harmonics, peak deviation 1 rad, 5 s."""
    setup = build(load_experiment("trajectories/paper_arm_excitation"))
    r = setup.reference
    assert (r.harmonics, r.base_frequency, setup.experiment.options.duration) == (5, 0.1, 5.0)
    low, high = r.position_range(10.0)
    np.testing.assert_allclose(np.maximum(high, -low), 1.0, rtol=1e-4)
