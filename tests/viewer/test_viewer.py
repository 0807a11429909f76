"""The viewer: scene poses follow the run, one-line errors, and the HTML and live viewer in a real browser.

The browser tests drive a chromium (``$FJDSC_CHROMIUM``, else the first of
chromium, chromium-browser, google-chrome on PATH) through Playwright (the
``browser`` fixture of conftest.py); they skip only where chromium or
Playwright is missing, and fail instead when the environment variable CI is set.
"""

from __future__ import annotations

import shutil
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
import yaml

from fjdsc._resources import configs_dir, example_robot_data_share, urdf_dir
from fjdsc.cli.main import main
from fjdsc.errors import FjdscError, ViewerError
from fjdsc.runs.files import read_run
from fjdsc.viewer.html import export_html, frame_times
from fjdsc.viewer.scene import load_scene, read_motion
from tests.conftest import BROWSER_HANG_GUARD_S

ARM_NODE = ["meshcat", "fjdsc", "arm"]

pytestmark = pytest.mark.filterwarnings("ignore:zmq.eventloop.ioloop is deprecated:DeprecationWarning")


# -- fixtures ---------------------------------------------------------------------
@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """Two short runs written by ``fjdsc run``: the paper's arm (1 s) and a UR5 with meshes (0.3 s)."""
    root = tmp_path_factory.mktemp("viewer_runs")
    assert main(["run", "paper/baseline", "--out", str(root / "paper"), "--duration", "1", "--no-plots"]) == 0
    config = yaml.safe_load((configs_dir() / "paper" / "baseline.yaml").read_text())
    config.update(name="ur5_view", robot={"name": "ur5", "gravity": [0.0, 0.0, -9.81]},
                  joints={"stiffness": 5000.0, "motor_inertia": 0.5},
                  initial_state={key: [0.0] * 6 for key in ("q", "dq", "q_m", "dq_m")})
    config["reference"]["amplitude"] = [0.2] * 6
    config["controller"]["gains"].update(Lambda1=10.0, Lambda2=50.0, Lambda3=50.0, Lambda4=5.0, tau1=0.005, tau2=0.005)
    config["simulation"]["duration"] = 0.3
    (root / "ur5.yaml").write_text(yaml.safe_dump(config))
    assert main(["run", str(root / "ur5.yaml"), "--out", str(root / "ur5"), "--no-plots"]) in (0, 3)
    return {"paper": root / "paper", "ur5": root / "ur5"}


@pytest.fixture(scope="module")
def html_files(runs):
    """The HTML animation of each run, written by ``fjdsc export-html`` to its default place."""
    for run in runs.values():
        assert main(["export-html", str(run)]) == 0
    return {name: run / "animation.html" for name, run in runs.items()}


class Page:
    """A browser page that records every request, console error and page error."""

    def __init__(self, browser):
        self.page = browser.new_page(viewport={"width": 960, "height": 600})
        self.requests: list[str] = []
        self.errors: list[str] = []
        self.page.on("request", lambda r: self.requests.append(r.url))
        self.page.on("console", lambda m: self.errors.append(f"{m.text} ({m.location.get('url', '')})")
                     if m.type == "error" else None)
        self.page.on("pageerror", lambda e: self.errors.append(str(e)))

    def goto(self, url: str) -> None:
        """Open url, not waiting for its load event: each test then waits for the state it reads (the page's
        scripts, its meshes and its first frames take minutes of a loaded machine's CPU)."""
        self.page.goto(url, wait_until="commit")

    def pose(self, node: str) -> tuple[float, np.ndarray]:
        """The animator's time [s] and the pose (4x4) of one arm node in meshcat's z-up world, read through
        ``viewer``."""
        t, m, scene = self.page.evaluate(
            """(path) => { const o = viewer.scene_tree.find(path).object; o.updateWorldMatrix(true, false);
                           return [viewer.animator.time, o.matrixWorld.toArray(),
                                   viewer.scene.matrixWorld.toArray()]; }""",
            ARM_NODE + [node])
        # three.js is y-up: meshcat turns its whole scene; undo that to compare with the z-up poses
        return t, np.linalg.solve(np.array(scene).reshape(4, 4).T, np.array(m).reshape(4, 4).T)

    def moves(self, node: str, within_s: float = BROWSER_HANG_GUARD_S) -> bool:
        """Whether the node's world matrix changes, polled until it does; ``within_s`` [s] only guards a hang."""
        _, first = self.pose(node)
        end = time.monotonic() + within_s
        while time.monotonic() < end:
            self.page.wait_for_timeout(50)
            if not np.allclose(self.pose(node)[1], first, atol=1e-6):
                return True
        return False

    def path_points(self) -> int | None:
        """The number of points of the reference's path (a three.js Line), None if there is none."""
        return self.page.evaluate("""(p) => { let n = null; viewer.scene_tree.find(p).object.traverse((o) => {
                                       if (o.isLine) n = o.geometry.attributes.position.count; }); return n; }""",
                                  ["meshcat", "fjdsc", "reference_path"])

    def screenshot(self, scene_visible: bool) -> np.ndarray:
        """An RGB screenshot with the run's scene shown or hidden (the grid and background stay)."""
        import io

        from PIL import Image

        self.page.evaluate("""(v) => new Promise((done) => {
                               viewer.scene_tree.find(["meshcat", "fjdsc"]).object.visible = v;
                               viewer.set_dirty(); requestAnimationFrame(() => requestAnimationFrame(done)); })""",
                           scene_visible)
        return np.asarray(Image.open(io.BytesIO(self.page.screenshot())).convert("RGB"), dtype=int)


def assert_draws_arm(shown: np.ndarray, hidden: np.ndarray) -> None:
    """The picture with the scene differs from the one without it over a sizeable, well-spread area."""
    changed = np.any(np.abs(shown - hidden) > 24, axis=2)
    assert changed.mean() > 0.005, f"the arm covers only {changed.mean():.2%} of the picture"
    rows, cols = np.nonzero(changed)
    height, width = changed.shape
    assert max((rows.max() - rows.min()) / height, (cols.max() - cols.min()) / width) > 0.2, "the arm looks too small"


def last_joint(run: Path) -> str:
    return read_run(run).metrics.joint_names[-1]


# -- scene -------------------------------------------------------------------------
def test_viewer_imports_do_not_load_meshcat():
    """Importing every viewer module and registering its subcommands loads neither meshcat nor zmq."""
    code = ("import argparse, sys, fjdsc.cli.view, fjdsc.viewer.html, fjdsc.viewer.live, fjdsc.viewer.scene; "
            "fjdsc.cli.view.register(argparse.ArgumentParser().add_subparsers()); "
            "print(any(m.split('.')[0] in ('meshcat', 'zmq') for m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


@pytest.mark.parametrize("arm", ["paper", "ur5"])
def test_scene_poses_follow_the_run(runs, arm):
    """Arm nodes sit at FK(q), ghost nodes at FK(q_d), and motor needles turn by scale (q_m - q) from the link's."""
    scale = 3.0
    scene = load_scene(runs[arm], deflection_scale=scale)
    run = read_run(runs[arm])
    data = scene.model.createData()
    for i in (0, len(run.series["t"]) // 2, len(run.series["t"]) - 1):
        t = run.series["t"][i]
        q, q_d, q_m = (run.joint_matrix(k)[i] for k in ("q", "q_d", "q_m"))
        poses = dict(scene.poses_at(t))
        for config, folder in ((q, "arm"), (q_d, "desired")):
            pin.forwardKinematics(scene.model, data, config)
            for j, name in enumerate(run.metrics.joint_names, start=1):
                np.testing.assert_allclose(poses[(folder, name)], data.oMi[j].homogeneous, atol=1e-9)
        for j, name in enumerate(run.metrics.joint_names):
            relative = np.linalg.inv(poses[("deflection", name, "link")]) @ poses[("deflection", name, "motor")]
            angle = pin.log3(relative[:3, :3])
            np.testing.assert_allclose(np.linalg.norm(angle), abs(scale * (q_m[j] - q[j])), atol=1e-9)


def test_gravity_is_drawn_down(runs):
    """The scene's root rotation turns the run's gravity vector into -z."""
    scene = load_scene(runs["paper"])
    g = np.array(read_run(runs["paper"]).config["robot"]["gravity"], dtype=float)
    np.testing.assert_allclose(scene.up @ g / np.linalg.norm(g), [0.0, 0.0, -1.0], atol=1e-12)


def test_frame_times_cover_the_run_at_the_speed(runs):
    """Key frames span the run in span/speed wall seconds, end on its last sample and hold it."""
    scene = load_scene(runs["paper"])
    for speed, fps in ((1.0, 30.0), (2.0, 30.0), (0.5, 24.0)):
        keys, times = frame_times(scene, speed, fps)
        assert times[0] == scene.motion.t[0] and times[-1] == times[-2] == scene.motion.t[-1]
        assert np.all(np.diff(keys) > 0) and np.all(np.diff(times) >= 0)
        np.testing.assert_allclose(keys[-2] / fps, scene.motion.span / speed)


def test_non_finite_rows_are_cut(runs):
    """A time series that turns non-finite (a diverged run) is shown up to its last finite row."""
    run = read_run(runs["paper"])
    cut = len(run.series["t"]) // 3
    run.series["q_1"] = run.series["q_1"].copy()
    run.series["q_1"][cut:] = np.nan
    motion = read_motion(run)
    assert len(motion.t) == cut and motion.dropped_rows == len(run.series["t"]) - cut


# -- one-line errors -----------------------------------------------------------------
def one_line_error(argv, capsys) -> str:
    capsys.readouterr()
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("fjdsc: error: ") and "\n" not in err and "Traceback" not in err
    return err


def test_folder_without_timeseries_is_one_line(runs, tmp_path, capsys):
    """export-html and view on a folder without timeseries.csv exit 2 with one line naming the file."""
    broken = tmp_path / "broken"
    shutil.copytree(runs["paper"], broken)
    (broken / "timeseries.csv").unlink()
    for command in ("export-html", "view"):
        assert "timeseries.csv" in one_line_error([command, str(broken)], capsys)


def test_missing_mesh_is_one_warning(runs, tmp_path, capsys):
    """A run whose URDF names a mesh that is gone is drawn without it, after one warning line naming the mesh
    (the dynamics never read meshes: a published URDF with a stale mesh path still runs and plays)."""
    mesh = tmp_path / "wrist3.dae"
    shutil.copy(example_robot_data_share() / "example-robot-data/robots/ur_description/meshes/ur5/visual/wrist3.dae",
                mesh)
    urdf = (urdf_dir() / "two_link_fj.urdf").read_text().replace(
        "<geometry><sphere radius=\"0.02\"/></geometry>", f"<geometry><mesh filename=\"{mesh}\"/></geometry>")
    (tmp_path / "arm.urdf").write_text(urdf)
    run = tmp_path / "run"
    shutil.copytree(runs["paper"], run)
    config = yaml.safe_load((run / "config.yaml").read_text())
    config["robot"].pop("name", None)
    config["robot"]["urdf"] = str(tmp_path / "arm.urdf")
    (run / "config.yaml").write_text(yaml.safe_dump(config))
    assert export_html(run).is_file()  # the mesh is there: it is drawn
    mesh.unlink()
    capsys.readouterr()
    assert main(["export-html", str(run)]) == 0
    warned = [line for line in capsys.readouterr().err.splitlines() if "warning" in line]
    assert len(warned) == 1 and "wrist3.dae" in warned[0], warned


def test_port_in_use_is_one_line(runs, capsys):
    """view on a port that something else holds on 127.0.0.1 exits 2 with one line naming the port."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        s.listen()
        port = s.getsockname()[1]
        err = one_line_error(["view", str(runs["paper"]), "--port", str(port)], capsys)
    assert f"port {port}" in err and "in use" in err


def test_view_run_prints_the_url_and_stops_its_server(runs, capsys):
    """view_run prints a 127.0.0.1 URL, and its server is gone once it returns."""
    from urllib.error import URLError
    from urllib.request import urlopen

    from fjdsc.viewer.live import view_run

    view_run(runs["paper"], stop_after=0.5)
    url = capsys.readouterr().out.split("meshcat viewer: ")[1].split()[0]
    assert url.startswith("http://127.0.0.1:")
    with pytest.raises(URLError):
        urlopen(url, timeout=2)


def test_run_html_writes_the_animation(tmp_path):
    """fjdsc run --html writes animation.html into the run folder."""
    out = tmp_path / "run"
    assert main(["run", "paper/baseline", "--out", str(out), "--duration", "0.1", "--no-plots", "--html"]) == 0
    assert (out / "animation.html").stat().st_size > 0


def test_bad_playback_options_raise(runs):
    """A speed or frame rate that is not a positive number raises ViewerError."""
    for kwargs in ({"speed": 0.0}, {"speed": float("nan")}, {"fps": -1.0}, {"fps": 1e4}):
        with pytest.raises(ViewerError):
            export_html(runs["paper"], **kwargs)
    with pytest.raises(FjdscError):
        export_html(runs["paper"].parent / "no_such_run")


# -- real browser ----------------------------------------------------------------------
@pytest.mark.parametrize("arm", ["paper", "ur5"])
def test_html_plays_offline_in_chromium(browser, runs, html_files, arm):
    """The exported page makes no request and no console error, animates the arm where the run puts it, and draws it."""
    page = Page(browser)
    url = html_files[arm].resolve().as_uri()
    page.goto(url)
    page.page.wait_for_function("typeof viewer !== 'undefined' && viewer.animator.playing "
                                "&& viewer.animator.duration > 0")
    node = last_joint(runs[arm])
    assert page.moves(node), "the arm does not move"
    # paused on a key frame, the browser's pose is the run's (scene root included)
    scene = load_scene(runs[arm])
    page.page.evaluate("viewer.animator.pause(); viewer.animator.seek(10 / 30)")
    _, m = page.pose(node)
    expected = scene.root_transform() @ dict(scene.poses_at(scene.motion.t[0] + 10 / 30))[("arm", node)]
    np.testing.assert_allclose(m, expected, atol=1e-4)
    assert_draws_arm(page.screenshot(True), page.screenshot(False))
    assert page.path_points() == len(scene.path_points)  # the reference's path is drawn whole
    assert page.requests == [url], f"requests besides the page itself: {page.requests[1:]}"
    assert page.errors == []
    page.page.close()


def test_live_viewer_serves_the_moving_arm(browser, runs):
    """view's server is on 127.0.0.1, the page gets the arm from it, and the arm moves while the run plays."""
    from fjdsc.viewer.live import LiveViewer

    class Stop(Exception):
        """Raised from the player's frame callback to end its loop."""

    stop = threading.Event()

    def play() -> None:
        """Play until ``stop`` is set (the player has no deadline: the page may be slow to come under load)."""
        def frame(_: float) -> None:
            if stop.is_set():
                raise Stop

        try:
            viewer.play(stop_after=BROWSER_HANG_GUARD_S, on_frame=frame)
        except Stop:
            pass

    scene = load_scene(runs["paper"])
    with LiveViewer(scene) as viewer:
        assert viewer.url.startswith("http://127.0.0.1:")
        player = threading.Thread(target=play, daemon=True)
        player.start()
        try:
            page = Page(browser)
            page.goto(viewer.url)
            node = last_joint(runs["paper"])
            page.page.wait_for_function(
                "(p) => typeof viewer !== 'undefined' && viewer.scene_tree.find(p).object.children.length > 0",
                arg=ARM_NODE + [node])
            moves = page.moves(node)
            path_points = page.path_points()
            shown, hidden = page.screenshot(True), page.screenshot(False)
        finally:
            stop.set()
            player.join()
    assert moves, "the arm does not move"
    assert path_points == len(scene.path_points)
    assert_draws_arm(shown, hidden)
    assert all(r.startswith((viewer.url.split("/static")[0], "ws://127.0.0.1")) for r in page.requests)
    assert page.errors == []
    page.page.close()


# -- finding chromium ----------------------------------------------------------------
def test_chromium_is_found_from_the_variable_or_path(tmp_path, monkeypatch):
    """FJDSC_CHROMIUM wins when executable and is reported when not; else PATH is searched in order."""
    from tests.conftest import find_chromium

    fake = tmp_path / "chromium-browser"
    fake.write_text("#!/bin/sh\n")
    fake.chmod(0o755)
    monkeypatch.setenv("PATH", str(tmp_path))
    monkeypatch.delenv("FJDSC_CHROMIUM", raising=False)
    assert find_chromium()[0] == str(fake)
    monkeypatch.setenv("FJDSC_CHROMIUM", str(tmp_path / "nothing"))
    found, why = find_chromium()
    assert found is None and "FJDSC_CHROMIUM" in why
    monkeypatch.setenv("FJDSC_CHROMIUM", str(fake))
    assert find_chromium()[0] == str(fake)
    fake.unlink()
    monkeypatch.delenv("FJDSC_CHROMIUM")
    assert find_chromium()[0] is None
