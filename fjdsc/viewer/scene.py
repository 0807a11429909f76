"""The 3-D scene of a run, shared by the live viewer and the HTML export.

Three things are drawn, each in its own folder of the meshcat tree (the
viewer's "Scene" menu can hide each one):

- ``arm``: the arm at the measured link positions q(t), in the URDF's colours;
- ``desired``: a translucent green ghost at the reference q_d(t), so the
  tracking error e = q - q_d is the gap between the two;
- ``deflection``: at every joint a dark needle fixed to the link (angle q_j)
  and a red needle at the motor angle q_m_j, both drawn on top of everything,
  so the angle between them is the joint deflection q_m_j - q_j (the spring
  torque is K (q_m - q), eq. (1));
- ``reference_path``: a dark green line through FK(q_d) of the ghost's tool
  frame along the run (the last frame of the chain, or ``frame``), so the
  path the reference asks of the end of the arm is seen whole
  (``fjdsc.viewer.trace``).

The scene is a list of meshcat commands (built without any server, so the
HTML export needs no port) and, for any instant, the pose of every moving
node. Geometry hangs below one node per joint with a fixed placement, so a
frame moves n nodes per copy, not one per mesh. Gravity is drawn pointing
down: the robot's base frame is rotated so that ``robot.gravity`` is -z.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin

from fjdsc.errors import ViewerError
from fjdsc.viewer.geometry import box_corners, material, meshcat_geometry
from fjdsc.viewer.trace import PATH_NODE, frame_path, path_command, sample_rows, tool_frame

#: The meshcat path under which the whole scene lives.
ROOT = ("meshcat", "fjdsc")
#: Colour and opacity of the reference ghost.
DESIRED_RGBA = (0.18, 0.80, 0.25, 0.35)
#: Colours of the link needle and the motor needle.
LINK_NEEDLE_RGB = (0.12, 0.12, 0.12)
MOTOR_NEEDLE_RGB = (0.90, 0.12, 0.10)


@dataclass(frozen=True)
class RunMotion:
    """The joint trajectories of a run.

    Attributes:
        t: sample times [s], increasing, shape (N,).
        q: link positions [rad or m], shape (N, n).
        q_d: reference positions [rad or m], shape (N, n).
        q_m: motor positions [rad or m], shape (N, n).
        dropped_rows: rows cut from the first non-finite value on (a diverged run), 0 if none.
    """

    t: np.ndarray
    q: np.ndarray
    q_d: np.ndarray
    q_m: np.ndarray
    dropped_rows: int = 0

    @property
    def span(self) -> float:
        """Duration covered by the samples [s]."""
        return float(self.t[-1] - self.t[0])

    def at(self, time: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """q, q_d and q_m at one instant [s], linearly interpolated (held at the ends)."""
        def interp(x: np.ndarray) -> np.ndarray:
            return np.array([np.interp(time, self.t, x[:, j]) for j in range(x.shape[1])])

        return interp(self.q), interp(self.q_d), interp(self.q_m)


def read_motion(run: Any) -> RunMotion:
    """Take q, q_d and q_m out of a run read by ``fjdsc.runs.files.read_run``.

    Rows from the first non-finite value on (a diverged run) are dropped.

    Raises:
        ViewerError: a column is missing, or no finite row is left.
    """
    names = ["t"] + [f"{key}_{j + 1}" for key in ("q", "q_d", "q_m") for j in range(run.n)]
    missing = [name for name in names if name not in run.series]
    if missing:
        raise ViewerError(f"{run.path / 'timeseries.csv'} lacks the columns {', '.join(missing)}")
    t = np.asarray(run.series["t"], dtype=float)
    q, q_d, q_m = (run.joint_matrix(key) for key in ("q", "q_d", "q_m"))
    finite = np.isfinite(t) & np.all(np.isfinite(np.hstack([q, q_d, q_m])), axis=1)
    bad = np.flatnonzero(~finite)
    stop = int(bad[0]) if bad.size else len(t)
    if stop == 0:
        raise ViewerError(f"{run.path / 'timeseries.csv'} has no finite row of q, q_d and q_m to show")
    if np.any(np.diff(t[:stop]) < 0):
        raise ViewerError(f"{run.path / 'timeseries.csv'}: the times t do not increase")
    return RunMotion(t[:stop], q[:stop], q_d[:stop], q_m[:stop], dropped_rows=len(t) - stop)


def _node(name: str) -> str:
    """A meshcat path segment: no slash, no space."""
    return re.sub(r"[^A-Za-z0-9_.:-]", "_", name) or "_"


def scene_path(*parts: str):
    """The meshcat path of a node of the scene, e.g. ``scene_path("arm", "joint1")``."""
    from meshcat.path import Path as MeshcatPath

    return MeshcatPath(ROOT + tuple(parts))


def gravity_up_rotation(gravity) -> np.ndarray:
    """The rotation that turns a gravity vector [m/s^2] into -z (identity without gravity)."""
    g = np.asarray(gravity, dtype=float)
    if np.linalg.norm(g) < 1e-12:
        return np.eye(3)
    g_hat = g / np.linalg.norm(g)
    if np.dot(g_hat, [0.0, 0.0, 1.0]) > 1.0 - 1e-12:
        return np.diag([1.0, -1.0, -1.0])
    return pin.Quaternion.FromTwoVectors(g_hat, np.array([0.0, 0.0, -1.0])).toRotationMatrix()


@dataclass
class ArmScene:
    """The scene of one run: static meshcat commands, and node poses at any instant.

    Attributes:
        name: the run's experiment name.
        model: the Pinocchio model of the arm (locked joints removed).
        visuals: its visual geometry.
        motion: the run's trajectories.
        gravity: gravity in the base frame [m/s^2] (drawn pointing down).
        deflection_scale: the motor needle is drawn at q + scale (q_m - q) (1 = true size).
        diverged: the run was marked diverged in metrics.json.
        frame: the frame whose path is drawn (None: the last frame on the last joint, ``trace.tool_frame``).
        path_q: the q_d (m, n) the path goes through (None: the run's q_d, at most ``trace.MAX_POINTS`` rows
            of it); ``trace.reference_q`` gives it for any ``Reference``.
    """

    name: str
    model: pin.Model
    visuals: pin.GeometryModel
    motion: RunMotion
    gravity: tuple[float, float, float] = (0.0, 0.0, -9.81)
    deflection_scale: float = 1.0
    diverged: bool = False
    frame: str | None = None
    path_q: np.ndarray | None = None
    _data: Any = field(init=False, repr=False)

    def __post_init__(self) -> None:
        if not (np.isfinite(self.deflection_scale) and self.deflection_scale > 0):
            raise ViewerError(f"deflection scale must be a positive number, got {self.deflection_scale}")
        self._data = self.model.createData()
        self.up = gravity_up_rotation(self.gravity)
        self.joint_nodes = [_node(name) for name in self.model.names]
        self.joint_nodes[0] = "base"
        # motion subspace of each 1-dof joint, constant in the joint frame (revolute or prismatic)
        self._axes = []
        for j in range(1, self.model.njoints):
            jmodel = self.model.joints[j]
            jdata = jmodel.createData()
            jmodel.calc(jdata, pin.neutral(self.model))
            self._axes.append(np.asarray(jdata.S, dtype=float).reshape(6))
        self.frame_id = tool_frame(self.model, self.frame)
        path_q = self.motion.q_d[sample_rows(len(self.motion.t))] if self.path_q is None else self.path_q
        #: the reference's path of the tool frame [m, base frame], shape (m, 3)
        self.path_points = frame_path(self.model, self.frame_id, np.atleast_2d(path_q))
        self.center, self.radius, self.floor = self._bounds()

    # -- poses ----------------------------------------------------------------
    def _joint_poses(self, q: np.ndarray) -> list[np.ndarray]:
        pin.forwardKinematics(self.model, self._data, q)
        return [self._data.oMi[j].homogeneous.copy() for j in range(self.model.njoints)]

    def poses(self, q: np.ndarray, q_d: np.ndarray, q_m: np.ndarray) -> list[tuple[tuple[str, ...], np.ndarray]]:
        """The pose (4x4, base frame [m]) of every moving node for one state.

        Args:
            q: link positions [rad or m], shape (n,).
            q_d: reference positions [rad or m], shape (n,).
            q_m: motor positions [rad or m], shape (n,).

        Returns:
            (path below ROOT, pose) pairs.
        """
        arm = self._joint_poses(q)
        desired = self._joint_poses(q_d)
        out: list[tuple[tuple[str, ...], np.ndarray]] = []
        for j in range(1, self.model.njoints):
            node = self.joint_nodes[j]
            out.append((("arm", node), arm[j]))
            out.append((("desired", node), desired[j]))
            out.append((("deflection", node, "link"), arm[j]))
            # the motor side of joint j: the link's parent pose, the joint placement, then the motor angle
            idx = self.model.joints[j].idx_v
            angle = q[idx] + self.deflection_scale * (q_m[idx] - q[idx])
            motion = pin.exp6(pin.Motion(self._axes[j - 1] * angle)).homogeneous
            parent = arm[self.model.parents[j]]
            out.append((("deflection", node, "motor"), parent @ self.model.jointPlacements[j].homogeneous @ motion))
        return out

    def poses_at(self, time: float) -> list[tuple[tuple[str, ...], np.ndarray]]:
        """``poses`` at one instant of the run [s]."""
        return self.poses(*self.motion.at(time))

    # -- framing --------------------------------------------------------------
    def root_transform(self) -> np.ndarray:
        """The pose (4x4) of the robot's base in meshcat's world.

        Gravity turned to -z, the arm's centre at the origin.
        """
        root = np.eye(4)
        root[:3, :3] = self.up
        root[:3, 3] = -self.center
        return root

    def _bounds(self) -> tuple[np.ndarray, float, float]:
        """Centre [m], radius [m] and lowest height [m] of the arm and ghost over the run (drawn frame).

        Also keeps the swept points (bounding-box corners of every visual at up to 60
        instants) for ``camera_eye``.
        """
        corners = [
            (obj.parentJoint, obj.placement.homogeneous, box_corners(obj)) for obj in self.visuals.geometryObjects
        ]
        rows = np.unique(np.linspace(0, len(self.motion.t) - 1, min(len(self.motion.t), 60)).astype(int))
        points = []
        for i in rows:
            for q in (self.motion.q[i], self.motion.q_d[i]):
                poses = self._joint_poses(q)
                for parent, placement, local in corners:
                    T = poses[parent] @ placement
                    points.append(local @ T[:3, :3].T + T[:3, 3])
        points.append(self.path_points)
        self._swept = np.vstack(points) @ self.up.T
        lo, hi = self._swept.min(axis=0), self._swept.max(axis=0)
        radius = max(0.5 * float(np.linalg.norm(hi - lo)), 0.05)
        return 0.5 * (lo + hi), radius, float(lo[2])

    #: meshcat's camera: vertical field of view [deg]; the width assumed is 4:3 of the height.
    FIELD_OF_VIEW_DEG = 75.0
    ASPECT = 4.0 / 3.0

    def camera_eye(self, margin: float = 0.85) -> np.ndarray:
        """Where the camera is put [m, base frame turned by ``up``]: in front, right and above the centre, just far
        enough that every swept point is inside ``margin`` of the picture's half-height and half-width."""
        w = np.array([0.55, -1.0, 0.5])
        w /= np.linalg.norm(w)  # from the centre towards the eye
        right = np.cross(-w, [0.0, 0.0, 1.0])
        right /= np.linalg.norm(right)
        up = np.cross(right, -w)
        rel = self._swept - self.center
        tan_v = margin * np.tan(np.radians(self.FIELD_OF_VIEW_DEG / 2))
        # a point at depth (distance - rel.w) must satisfy |rel.up| <= tan_v depth and |rel.right| <= tan_v aspect depth
        need = rel @ w + np.maximum(np.abs(rel @ up) / tan_v, np.abs(rel @ right) / (tan_v * self.ASPECT))
        distance = max(float(need.max()), 0.2 * self.radius, 0.05)
        return self.center + distance * w

    # -- commands ---------------------------------------------------------------
    def static_commands(self) -> list[Any]:
        """The meshcat commands that build the scene: objects, fixed transforms, camera, floor grid."""
        from meshcat.commands import SetObject, SetProperty, SetTransform
        from meshcat.path import Path as MeshcatPath

        cmds: list[Any] = [SetTransform(self.root_transform(), scene_path())]
        ghost = material(DESIRED_RGBA)
        for obj in self.visuals.geometryObjects:
            geometry, intrinsic = meshcat_geometry(obj)
            placement = obj.placement.homogeneous @ intrinsic
            copies = [("arm", material(obj.meshColor))]
            if obj.parentJoint != 0:  # the fixed base needs no ghost
                copies.append(("desired", ghost))
            for folder, look in copies:
                path = scene_path(folder, self.joint_nodes[obj.parentJoint], _node(obj.name))
                cmds.append(SetObject(geometry, look, path))
                cmds.append(SetTransform(placement, path))
        cmds += self._needle_commands()
        cmds.append(path_command(self.path_points, scene_path(PATH_NODE)))
        for path, pose in self.poses_at(float(self.motion.t[0])):
            cmds.append(SetTransform(pose, scene_path(*path)))
        # meshcat's orbit camera always looks at the world origin, where the root put the arm's centre;
        # the camera object lives in a frame turned by +90 deg about x: world (x, y, z) is (x, z, -y) there
        eye = self.camera_eye() - self.center
        cmds.append(SetProperty("position", [float(eye[0]), float(eye[2]), float(-eye[1])],
                                MeshcatPath(("Cameras", "default", "rotated", "<object>"))))
        axes = np.eye(4)
        axes[:3, 3] = -self.center  # meshcat's axes mark the robot's base
        cmds.append(SetTransform(axes, MeshcatPath(("Axes",))))
        floor = axes.copy()
        floor[2, 3] = min(self.floor, 0.0) - self.center[2]  # the grid is a floor under the lowest point
        cmds.append(SetTransform(floor, MeshcatPath(("Grid",))))
        return cmds

    def _needle_commands(self) -> list[Any]:
        """One link needle, one motor needle and a hub per joint, sized from the arm."""
        import meshcat.geometry as mg
        from meshcat.commands import SetObject, SetTransform

        length = 0.2 * self.radius
        width = 0.08 * length
        cmds = []
        for j in range(1, self.model.njoints):
            axis = self._axes[j - 1][3:] if np.linalg.norm(self._axes[j - 1][3:]) > 0 else self._axes[j - 1][:3]
            axis = axis / np.linalg.norm(axis)
            u = self._needle_direction(j, axis)
            frame = np.eye(4)
            frame[:3, :3] = np.column_stack([u, np.cross(axis, u), axis])
            node = self.joint_nodes[j]
            for part, rgb, size in (("link", LINK_NEEDLE_RGB, (length, width, width)),
                                    ("motor", MOTOR_NEEDLE_RGB, (1.3 * length, 0.6 * width, 0.6 * width))):
                shift = np.eye(4)
                shift[0, 3] = 0.5 * size[0]
                path = scene_path("deflection", node, part, "needle")
                cmds.append(SetObject(mg.Box(list(size)), material((*rgb, 1.0), on_top=True), path))
                cmds.append(SetTransform(frame @ shift, path))
            path = scene_path("deflection", node, "link", "hub")
            cmds.append(SetObject(mg.Sphere(1.2 * width), material((*LINK_NEEDLE_RGB, 1.0), on_top=True), path))
        return cmds

    def _needle_direction(self, j: int, axis: np.ndarray) -> np.ndarray:
        """A unit vector normal to joint j's axis, pointing along its link where the link shows a direction."""
        candidates = [self.model.jointPlacements[k].translation for k in range(j + 1, self.model.njoints)
                      if self.model.parents[k] == j]
        candidates += [obj.placement.homogeneous[:3, :3] @ box_corners(obj).mean(axis=0) + obj.placement.translation
                       for obj in self.visuals.geometryObjects if obj.parentJoint == j]
        candidates += [np.eye(3)[i] for i in np.argsort(np.abs(axis))]
        for c in candidates:
            v = np.asarray(c, dtype=float) - np.dot(c, axis) * axis
            if np.linalg.norm(v) > 1e-6:
                return v / np.linalg.norm(v)
        raise AssertionError("unreachable: a basis vector is always off the axis")  # pragma: no cover


def load_scene(run_dir: str | Path, *, deflection_scale: float = 1.0, frame: str | None = None) -> ArmScene:
    """Read a run folder and build its scene (the arm is loaded from the run's resolved config).

    Args:
        run_dir: a folder written by ``fjdsc run``.
        deflection_scale: the motor needle shows q + scale (q_m - q); 1 draws the true deflection.
        frame: the frame whose reference path is drawn (None: the last frame of the chain).

    Raises:
        FjdscError: the folder is not a run, its robot cannot be loaded, or its joints differ from the robot's.
        ViewerError: the time series lacks q, q_d or q_m, the visual geometry cannot be built, or ``frame``
            is not a frame of the arm.
    """
    from fjdsc.config import parse_experiment
    from fjdsc.model.rigid import load_robot
    from fjdsc.runs.files import read_run

    run = read_run(run_dir)
    experiment = parse_experiment(run.config, source=Path(run_dir) / "config.yaml")
    rigid = load_robot(experiment.robot)
    names = list(run.metrics.joint_names)
    if names != list(rigid.joint_names):
        raise ViewerError(f"{run_dir}: the run's joints {names} are not the robot's {list(rigid.joint_names)} "
                          f"({experiment.robot.urdf_path()}): was the URDF changed after the run?")
    motion = read_motion(run)
    try:
        visuals = rigid.visual_model()
    except (RuntimeError, ValueError, OSError) as e:
        raise ViewerError(f"{experiment.robot.urdf_path()}: the visual geometry cannot be loaded: {e}") from e
    if visuals.ngeoms == 0:
        raise ViewerError(f"{experiment.robot.urdf_path()}: the URDF has no <visual> geometry to draw")
    return ArmScene(name=str(run.config.get("name", Path(run_dir).name)), model=rigid.model, visuals=visuals,
                    motion=motion, gravity=experiment.robot.gravity, deflection_scale=deflection_scale,
                    diverged=run.metrics.diverged or motion.dropped_rows > 0, frame=frame)
