"""The reference's path in the scene: where the ghost's tool frame goes, drawn as one line.

The tool frame is the end of the arm: by default the last frame Pinocchio lists on the last joint of the
chain (``tool0`` of the UR5, ``tip`` of the paper's arm), or any frame of the URDF by name (``frame``, the
``--frame`` option of ``fjdsc view`` and ``fjdsc export-html``). Its positions are the forward kinematics
FK(q_d) of the reference sampled along the run, at most ``MAX_POINTS`` of them, in the robot's base frame,
drawn under ``/meshcat/fjdsc/reference_path``. Any reference type is drawn alike: only its q_d is used
(the run's recorded column, or ``reference_q`` of any ``Reference`` through ``on_grid``).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin

from fjdsc.errors import ViewerError
from fjdsc.reference import Reference
from fjdsc.viewer.geometry import rgb_int

#: The meshcat node (below the scene's root) of the path.
PATH_NODE = "reference_path"
#: The path's colour: the ghost's green, darker so that it shows on the ghost.
PATH_RGB = (0.05, 0.55, 0.15)
#: The most points the path is drawn with.
MAX_POINTS = 2000


def tool_frame(model: pin.Model, frame: str | None = None) -> int:
    """The id of the frame whose path is drawn: ``frame`` by name, else the last frame on the last joint.

    Raises:
        ViewerError: no frame of that name (the message lists the frames on the last joint).
    """
    last_joint = model.njoints - 1
    on_last = [i for i, f in enumerate(model.frames) if f.parentJoint == last_joint]
    if frame is None:
        return on_last[-1]  # the joint's own frame at least is there
    if not model.existFrame(frame):
        names = ", ".join(f"'{model.frames[i].name}'" for i in on_last)
        raise ViewerError(f"frame '{frame}' is not a frame of the arm; frames on its last joint: {names}")
    return model.getFrameId(frame)


def sample_rows(count: int, points: int = MAX_POINTS) -> np.ndarray:
    """At most ``points`` row indices spread evenly over ``count`` rows, the first and the last included."""
    return np.unique(np.linspace(0, count - 1, min(count, points)).round().astype(int))


def frame_path(model: pin.Model, frame_id: int, q_path: np.ndarray) -> np.ndarray:
    """The positions [m, base frame] of a frame at every row of ``q_path`` (m, n), shape (m, 3)."""
    data = model.createData()
    points = np.empty((len(q_path), 3))
    for k, q in enumerate(np.asarray(q_path, dtype=float)):
        pin.forwardKinematics(model, data, q)
        points[k] = pin.updateFramePlacement(model, data, frame_id).translation
    return points


def reference_q(reference: Reference, start: float, stop: float, points: int = MAX_POINTS) -> np.ndarray:
    """q_d of any reference at ``points`` times evenly over [start, stop] [s], shape (points, n)."""
    return np.asarray(reference.on_grid(np.linspace(start, stop, points))[0], dtype=float)


def path_command(points: np.ndarray, path: Any) -> Any:
    """The meshcat command that draws ``points`` (m, 3) as one line at the meshcat ``path``."""
    import meshcat.geometry as mg
    from meshcat.commands import SetObject

    line = mg.Line(mg.PointsGeometry(np.asarray(points, dtype=np.float32).T),
                   mg.LineBasicMaterial(color=rgb_int(PATH_RGB), linewidth=2.0))
    return SetObject(line, path=path)
