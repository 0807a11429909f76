"""reference.type move: ruckig's jerk-limited moves as cubic pieces, checked against ruckig and their limits."""

from __future__ import annotations

import subprocess
import sys
from types import SimpleNamespace

import numpy as np
import pytest
import yaml
from ruckig import InputParameter, Ruckig, Trajectory

from fjdsc._extras import MissingExtra
from fjdsc._resources import configs_dir, urdf_dir
from fjdsc.config import load_experiment
from fjdsc.errors import ConfigError, FjdscWarning
from fjdsc.experiment.build import build
from fjdsc.model.rigid import RigidModel
from fjdsc.reference import MoveReference, plan_move
from fjdsc.reference.move import MoveSection, limits_of
from fjdsc.reference.plugin import TrajectoryContext
from fjdsc.simulation.compiled.parameters import undeclared_leaves, walk
from tests.reference.checks import (
    assert_derivatives,
    assert_engines_agree,
    assert_one_compiled_loop,
    assert_symbols_equal_numbers,
)

RNG = np.random.default_rng(11)
START = np.array([0.0, 0.5, -0.2])
TARGETS = np.array([[1.0, -0.5, 0.3], [0.2, 0.6, 0.3], [-0.7, 0.0, 1.1]])
V, A, J = np.array([1.0, 0.5, 2.0]), np.array([2.0, 3.0, 4.0]), np.array([20.0, 10.0, 50.0])
T0, DWELL = 0.3, 0.25


@pytest.fixture(scope="module")
def move() -> MoveReference:
    return plan_move(START, TARGETS, V, A, J, start_time=T0, dwell=DWELL)


def _ruckig(start, target):
    planner, data, trajectory = Ruckig(3), InputParameter(3), Trajectory(3)
    data.current_position, data.target_position = start.tolist(), target.tolist()
    data.max_velocity, data.max_acceleration, data.max_jerk = V.tolist(), A.tolist(), J.tolist()
    planner.calculate(data, trajectory)
    return trajectory


def _inside(move, count):
    """Random times inside the pieces, away from their breaks."""
    times = RNG.uniform(move.breaks[0], move.breaks[-1], count)
    return [t for t in times if np.abs(move.breaks - t).min() > 1e-4]


def test_equals_ruckig_at_random_times(move):
    """Each segment's pieces give ruckig's own at_time (p, v, a) to 1e-9, the segments chained with the dwell."""
    begin, here = T0, START
    for k, target in enumerate(TARGETS):
        trajectory = _ruckig(here, target)
        for tau in RNG.uniform(0.0, trajectory.duration, 50):
            for got, want in zip(move.sample(begin + tau), trajectory.at_time(tau)):
                np.testing.assert_allclose(got, want, atol=1e-9)
        assert move.arrivals[k] == pytest.approx(begin + trajectory.duration, abs=1e-12)
        begin, here = begin + trajectory.duration + DWELL, target


def test_cubic_pieces_on_every_joint_s_phases(move):
    """d = 4 (constant jerk per piece), and each segment is cut at every joint's phase boundaries."""
    assert move.order == 4 and move.pieces > 3 * 7  # at least 7 phases per segment, plus dwells


def test_only_its_pieces_are_inputs_of_the_compiled_loop(move):
    """Targets and arrivals are not read by the loop (graph_ignored): moves of as many pieces share one loop."""
    assert not undeclared_leaves((move,))
    assert not any("targets" in p or "arrivals" in p for p in walk(move).paths)
    limits = np.full(2, 3.0), np.full(2, 30.0), np.full(2, 300.0)
    assert_one_compiled_loop(plan_move(np.zeros(2), np.array([[0.4, -0.3]]), *limits),
                             plan_move(np.zeros(2), np.array([[-0.5, 0.1]]), *limits))


def test_derivatives_are_those_of_q_d(move):
    """q̇_d and q̈_d are the derivatives of q_d (central differences at random times)."""
    assert_derivatives(move, _inside(move, 40))


def test_continuous_up_to_acceleration_at_every_break(move):
    """q, q̇, q̈ at the end of each piece equal those at the start of the next (C²)."""
    c = move.coefficients.reshape(move.pieces, 4, -1)
    for k in range(move.pieces - 1):
        h = move.breaks[k + 1] - move.breaks[k]
        p, v, a2, j6 = c[k]
        end = (p + h * (v + h * (a2 + h * j6)), v + h * (2 * a2 + 3 * h * j6), 2 * a2 + 6 * h * j6)
        nxt = (c[k + 1, 0], c[k + 1, 1], 2 * c[k + 1, 2])
        for e, s in zip(end, nxt):
            np.testing.assert_allclose(e, s, atol=1e-9)


def test_limits_are_respected(move):
    """|q̇| ≤ v_max, |q̈| ≤ a_max on a fine grid, |q⃛| ≤ j_max per piece and by differences of q̈."""
    t = np.linspace(move.breaks[0], move.breaks[-1], 40001)
    _, dq, ddq = move.on_grid(t)
    assert np.all(np.abs(dq) <= V * (1 + 1e-9)) and np.all(np.abs(ddq) <= A * (1 + 1e-9))
    moving = np.concatenate([[T0], move.arrivals[:-1] + DWELL])
    for begin, end in zip(moving, move.arrivals):  # time-optimal: in each move a joint reaches a limit
        now = (t > begin) & (t < end)
        assert max((np.abs(dq[now]) / V).max(), (np.abs(ddq[now]) / A).max()) == pytest.approx(1.0, rel=1e-3)
    jerk = 6.0 * move.coefficients.reshape(move.pieces, 4, -1)[:, 3]
    assert np.all(np.abs(jerk) <= J * (1 + 1e-12))
    assert np.all(np.abs(np.diff(ddq, axis=0) / np.diff(t)[:, None]) <= J * (1 + 1e-6))


def test_reaches_each_target_at_rest_and_dwells(move):
    """At each arrival q_d is the target, at rest, and stays there for the dwell; before start_time the start."""
    for k, target in enumerate(TARGETS):
        for t in (move.arrivals[k], move.arrivals[k] + (0.5 * DWELL if k < len(TARGETS) - 1 else 5.0)):
            q, dq, ddq = move.sample(t)
            np.testing.assert_allclose(q, target, atol=1e-12)
            np.testing.assert_allclose(dq, 0.0, atol=1e-12)
            np.testing.assert_allclose(ddq, 0.0, atol=1e-9)
    np.testing.assert_array_equal(move.sample(0.0)[0], START)
    assert move.duration == move.arrivals[-1]


def test_on_symbols_it_equals_the_numbers(move):
    assert_symbols_equal_numbers(move, [*_inside(move, 10), *move.arrivals, 0.0, move.duration + 1.0])


def test_a_target_where_the_arm_stands_is_a_dwell():
    """Moving to where it is costs no time; every target the start: the posture is held."""
    move = plan_move(START, np.vstack([START, TARGETS[0]]), V, A, J, dwell=0.5)
    assert move.arrivals[0] == 0.0 and move.sample(0.4)[0].tolist() == START.tolist()
    still = plan_move(START, START[None], V, A, J)
    assert still.duration == 0.0 and np.array_equal(still.sample(3.0)[0], START)


@pytest.mark.parametrize("config", ["paper/baseline", "configs/sampled/paper_arm_1khz.yaml"])
def test_every_engine_tracks_the_same_move(config):
    """The compiled engines (CVODES continuous, compiled sampled) run a move as the scipy engines do."""
    assert_engines_agree(config, lambda x0: plan_move(x0[:2], np.array([[0.4, -0.3], [0.0, 0.2]]), np.full(2, 3.0),
                                                      np.full(2, 30.0), np.full(2, 300.0), start_time=0.02))


def _config(tmp_path, reference, initial_q=None):
    """The paper's arm with ``reference``, written to a file (initial_state.q given or left out)."""
    data = yaml.safe_load((configs_dir() / "paper" / "baseline.yaml").read_text())
    data["robot"]["urdf"] = str(urdf_dir() / "two_link_fj.urdf")
    data["reference"] = reference
    data["simulation"]["duration"] = 0.2
    data.pop("initial_state")
    if initial_q is not None:
        data["initial_state"] = {"q": initial_q}
    path = tmp_path / "move.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_config_starts_at_the_initial_posture_or_the_first_row(tmp_path):
    """With initial_state.q every row is a target; without it the first row is the start. Defaults: the URDF's
    velocity limit (100 rad/s) x velocity_scale, a = 2/s v, j = 10/s a."""
    section = {"type": "move", "positions": [[0.1, 0.2], [2.1, -1.3]], "velocity_scale": 0.01}
    with pytest.warns(FjdscWarning, match="after the run ends"):
        given = build(load_experiment(_config(tmp_path, section, [0.0, 0.0]))).reference
    np.testing.assert_array_equal(given.targets, section["positions"])
    np.testing.assert_array_equal(given.sample(0.0)[0], [0.0, 0.0])
    first_row = build(load_experiment(_config(tmp_path, section))).reference
    np.testing.assert_array_equal(first_row.targets, [section["positions"][1]])
    np.testing.assert_array_equal(first_row.sample(0.0)[0], section["positions"][0])
    _, dq, ddq = first_row.on_grid(np.linspace(0.0, first_row.duration, 20001))
    assert np.abs(dq).max() == pytest.approx(1.0, rel=1e-3) and np.abs(ddq).max() == pytest.approx(2.0, rel=1e-3)


def test_a_target_outside_the_urdf_limits_is_warned_naming_its_row(tmp_path):
    path = _config(tmp_path, {"type": "move", "positions": [[0.0, 0.0], [0.1, 0.1], [7.0, 0.0]], "max_velocity": 50})
    with pytest.warns(FjdscWarning, match=r"positions row 3: joint 'joint1' at 7 is outside its URDF limits"):
        build(load_experiment(path))


@pytest.mark.parametrize("section, match", [
    ({"positions": [[0.0, 0.0, 1.0]]}, r"reference\.positions: expected rows of 2 entries"),
    ({"positions": [[0.0, 0.0], [1.0]]}, r"row 2 has 1 entries, row 1 has 2"),
    ({"positions": [[0.0, "x"]]}, r"row 1, entry 2: expected a finite number"),
    ({"positions": [[0.1, 0.0]], "max_velocity": [1.0, -1.0]}, r"max_velocity.*entry 2 of 2: expected a positive"),
    ({"positions": [[0.1, 0.0]], "max_jerk": 0}, r"max_jerk.*expected a positive"),
    ({"positions": [[0.1, 0.0]], "max_velocity": 1.0, "velocity_scale": 0.5}, r"velocity_scale: give max_velocity"),
    ({"positions": [[0.1, 0.0]], "max_acceleration": [1.0, 2.0, 3.0]}, r"max_acceleration.*3"),
    ({"positions": [[0.1, 0.0]], "dwell": -1}, r"dwell.*expected a number >= 0"),
    ({"positions": [[1e9, 0.0]], "max_velocity": 1, "max_acceleration": 1, "max_jerk": 1},
     r"reference\.positions: ruckig could not plan the move to row 1: result -101 \(ErrorTrajectoryDuration\)"),
    ({"positions": [[1.0, 0.0]], "max_velocity": 1e-30}, r"reference\.positions: ruckig refused the move to row 1"),
])
def test_bad_sections_are_one_line_errors_naming_the_key(tmp_path, section, match):
    with pytest.raises(ConfigError, match=match) as caught:
        build(load_experiment(_config(tmp_path, {"type": "move", **section}, [0.0, 0.0])))
    assert "\n" not in str(caught.value)


def test_one_row_without_an_initial_posture_is_refused(tmp_path):
    with pytest.raises(ConfigError, match=r"reference\.positions: expected at least 2 rows"):
        build(load_experiment(_config(tmp_path, {"type": "move", "positions": [[0.1, 0.0]]})))


def test_a_joint_without_a_urdf_velocity_limit_needs_max_velocity():
    """velocityLimit 0 (none in the URDF) and no max_velocity: an error naming the joint and the key."""
    model = SimpleNamespace(velocityLimit=np.array([0.0, 2.0]))
    rigid = SimpleNamespace(model=model, joint_names=("j1", "j2"), n=2)
    rigid.velocity_limits = lambda: RigidModel.velocity_limits(rigid)  # the arm's own rule on this model
    ctx = TrajectoryContext("x", rigid, 1.0, lambda key: "file.yaml")  # type: ignore[arg-type]
    with pytest.raises(ConfigError, match=r"file.yaml: reference.max_velocity: joint\(s\) 'j1' have no URDF velocity"):
        limits_of(ctx, MoveSection(type="move", positions=((0.0, 0.0),)))
    v, a, j = limits_of(ctx, MoveSection(type="move", positions=((0.0, 0.0),), max_velocity=[1.0, 3.0]))
    assert v.tolist() == [1.0, 3.0] and a.tolist() == [2.0, 6.0] and j.tolist() == [20.0, 60.0]


def test_the_cli_says_a_bad_move_in_one_line(tmp_path):
    path = _config(tmp_path, {"type": "move", "positions": [[0.1, 0.0, 0.0]]}, [0.0, 0.0])
    done = subprocess.run([sys.executable, "-m", "fjdsc.cli.main", "run", str(path), "--no-plots", "--out",
                           str(tmp_path / "out")], capture_output=True, text=True)
    assert done.returncode == 2
    assert done.stderr.strip().count("\n") == 0 and "reference.positions: expected rows of 2" in done.stderr


def test_bundled_ur5_move_builds_inside_its_limits():
    """configs/trajectories/ur5_move.yaml: three targets, 0.3 of the URDF's velocity limits, done before the run."""
    setup = build(load_experiment("trajectories/ur5_move"))
    move = setup.reference
    assert len(move.targets) == 3 and move.duration < setup.experiment.options.duration
    _, dq, _ = move.on_grid(np.linspace(0.0, move.duration, 20001))
    assert np.all(np.abs(dq) <= 0.3 * np.array(setup.rigid.model.velocityLimit) * (1 + 1e-9))


def test_without_ruckig_the_error_says_how_to_install_it(monkeypatch):
    monkeypatch.setitem(sys.modules, "ruckig", None)  # import ruckig now raises ImportError
    with pytest.raises(MissingExtra, match=r"reference.type: move needs ruckig: pip install 'fjdsc\[trajectories\]'"):
        plan_move(START, TARGETS, V, A, J)
