"""The reference's path in the viewer: one line through FK(q_d) of the tool frame, for any reference type."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from fjdsc.cli.main import main
from fjdsc.config import load_experiment
from fjdsc.errors import ViewerError
from fjdsc.model.rigid import load_robot
from fjdsc.reference.piecewise import quintic_hermite
from fjdsc.reference.sinusoid import SinusoidReference
from fjdsc.runs.files import read_run
from fjdsc.viewer.scene import ArmScene, RunMotion, load_scene
from fjdsc.viewer.trace import MAX_POINTS, PATH_NODE, reference_q

pytestmark = pytest.mark.filterwarnings("ignore:zmq.eventloop.ioloop is deprecated:DeprecationWarning")

POSTURE = np.array([0.0, -1.2, 1.5, -1.9, -1.57, 0.0])


@pytest.fixture(scope="module")
def ur5():
    rigid = load_robot(load_experiment("arms/ur5_fj").robot)
    return rigid, rigid.visual_model()


def ur5_scene(ur5, **kwargs) -> ArmScene:
    """A UR5 scene of a 3 s sinusoid sampled at 1 kHz (3,001 rows), the arm on its reference."""
    rigid, visuals = ur5
    reference = SinusoidReference(np.full(6, 0.5), np.full(6, 0.5), np.zeros(6), POSTURE)
    t = np.linspace(0.0, 3.0, 3001)
    q_d = reference.on_grid(t)[0]
    return ArmScene(name="ur5", model=rigid.model, visuals=visuals, motion=RunMotion(t, q_d, q_d, q_d), **kwargs)


def frame_positions(model: pin.Model, frame: str, q_rows: np.ndarray) -> np.ndarray:
    data = model.createData()
    out = []
    for q in q_rows:
        pin.framesForwardKinematics(model, data, q)
        out.append(data.oMf[model.getFrameId(frame)].translation.copy())
    return np.array(out)


def path_command(scene: ArmScene):
    """The one SetObject command of the scene at the path node, and its points (m, 3)."""
    found = [c for c in scene.static_commands() if type(c).__name__ == "SetObject"
             and c.path.lower().endswith(f"/fjdsc/{PATH_NODE}")]
    assert len(found) == 1
    assert type(found[0].object).__name__ == "Line"
    return found[0], np.asarray(found[0].object.geometry.position, dtype=float).T


def test_the_path_is_a_line_through_fk_of_q_d_of_the_tool_frame(ur5):
    """3,001 rows: the line has MAX_POINTS points, the first and last rows included, each at FK(q_d) of tool0."""
    scene = ur5_scene(ur5)
    assert scene.model.frames[scene.frame_id].name == "tool0"
    _, points = path_command(scene)
    assert points.shape == (MAX_POINTS, 3)
    rows = np.unique(np.linspace(0, 3000, MAX_POINTS).round().astype(int))
    expected = frame_positions(scene.model, "tool0", scene.motion.q_d[rows])
    np.testing.assert_allclose(points, expected, atol=1e-6)  # float32 in the command
    np.testing.assert_allclose(scene.path_points, expected, atol=1e-12)
    assert np.ptp(points, axis=0).max() > 0.1  # the tool moves: a path, not a dot


def test_the_path_of_any_reference_and_another_frame(ur5):
    """``path_q`` from ``reference_q`` of a piecewise reference, and ``frame`` naming another frame."""
    t = np.array([0.0, 1.0, 2.0])
    q = np.vstack([POSTURE, POSTURE + 0.4, POSTURE])
    pieces = quintic_hermite(t, q, np.zeros_like(q), np.zeros_like(q))
    path_q = reference_q(pieces, 0.0, 2.0, 50)
    scene = ur5_scene(ur5, path_q=path_q, frame="wrist_2_link")
    _, points = path_command(scene)
    np.testing.assert_allclose(points, frame_positions(scene.model, "wrist_2_link", path_q), atol=1e-6)
    assert points.shape == (50, 3)


def test_an_unknown_frame_names_the_frames_of_the_last_joint(ur5):
    with pytest.raises(ViewerError, match=r"frame 'nope' is not a frame of the arm.*'tool0'"):
        ur5_scene(ur5, frame="nope")


def test_export_html_draws_the_path_of_a_run(tmp_path, capsys):
    """A run's page holds the path of its recorded q_d (the paper arm's tip); --frame picks another frame,
    and a frame that is not there is one line, exit 2."""
    run = tmp_path / "run"
    assert main(["run", "paper/baseline", "--out", str(run), "--duration", "0.2", "--no-plots", "-q"]) == 0
    scene = load_scene(run)
    recorded = read_run(run).joint_matrix("q_d")
    assert scene.model.frames[scene.frame_id].name == "tip"
    np.testing.assert_allclose(scene.path_points, frame_positions(scene.model, "tip", recorded), atol=1e-12)
    page = tmp_path / "page.html"
    assert main(["export-html", str(run), "--out", str(page), "--frame", "link1"]) == 0
    assert page.stat().st_size > 0
    capsys.readouterr()
    assert main(["export-html", str(run), "--out", str(page), "--frame", "nope"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("fjdsc: error: frame 'nope'") and "'tip'" in err and "\n" not in err
