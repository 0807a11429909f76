"""Which arm to load: a URDF path or a robot name, locked joints and gravity, checked when made."""

from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from fjdsc._resources import bundled_urdf, example_robot_data_share, example_robot_urdf
from fjdsc.errors import RobotModelError, quoted

#: A robot name: a bundled URDF stem or an example-robot-data arm (no path, no spaces).
_NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.\-]{0,63}")


#: Largest gravity accepted [m/s^2] (100 g): beyond it the model's numbers lose meaning (and precision).
MAX_GRAVITY = 981.0


def _finite_floats(values: Any, what: str, count: int | None, key: str) -> tuple[float, ...]:
    """A tuple of finite floats from a sequence, or a one-line error naming ``what``."""
    if isinstance(values, (str, bytes)) or not hasattr(values, "__len__"):
        raise RobotModelError(f"{what} must be a list of numbers, got {quoted(values)}", key=key)
    if count is not None and len(values) != count:
        raise RobotModelError(f"{what} must have {count} entries, got {len(values)}", key=key)
    out = []
    for v in values:
        try:
            f = float(v)
        except (TypeError, ValueError, OverflowError):
            raise RobotModelError(f"{what} must hold numbers, got {quoted(v)}", key=key) from None
        if isinstance(v, bool) or not math.isfinite(f):
            raise RobotModelError(f"{what} must hold finite numbers, got {quoted(v)}", key=key)
        out.append(f)
    return tuple(out)


def _check_name(name: Any) -> None:
    if not isinstance(name, str):
        raise RobotModelError(f"robot name must be a short string (e.g. 'ur5'), got {quoted(name)}", key="name")
    if not _NAME.fullmatch(name):
        why = "has a path separator; give a path as 'urdf'" if ("/" in name or "\\" in name) else \
            "expected up to 64 letters, digits, '_', '-' or '.'"
        raise RobotModelError(f"robot name {quoted(name, 40)} is not a robot name: {why}", key="name")


def _check_path(urdf: Any) -> str:
    if isinstance(urdf, os.PathLike):
        urdf = os.fspath(urdf)
    if not isinstance(urdf, str) or not urdf or "\0" in urdf or len(urdf) > 4096:
        raise RobotModelError(f"robot urdf must be a file path, got {quoted(urdf)}", key="urdf")
    return urdf


@dataclass(frozen=True)
class RobotSpec:
    """Which arm to load.

    Attributes:
        urdf: a URDF path, or None when ``name`` is given.
        name: an example-robot-data robot name (``ur5``, ``panda``) or a bundled URDF stem
            (``two_link_fj``), or None when ``urdf`` is given.
        locked_joints: joints held fixed (grippers), removed from the model.
        locked_positions: position [rad or m] at which each locked joint is held (default 0).
        gravity: gravity vector in the base frame [m/s^2].
        balance_inertia: set the principal moments of a link's inertia that breaks the triangle
            inequality beyond rounding to their mean, as MuJoCo's ``balanceinertia`` does
            (otherwise it is kept, with a warning).

    Raises:
        RobotModelError: neither or both of urdf and name; a name that is not a short name;
            a gravity, locked joint or locked position that is not of the right kind.
    """

    urdf: str | None = None
    name: str | None = None
    locked_joints: tuple[str, ...] = ()
    locked_positions: tuple[float, ...] = ()
    gravity: tuple[float, float, float] = (0.0, 0.0, -9.81)
    balance_inertia: bool = False

    def __post_init__(self) -> None:
        if (self.urdf is None) == (self.name is None):
            raise RobotModelError("a robot needs exactly one of 'urdf' (a path) or 'name' (a robot name)")
        if self.urdf is not None:
            object.__setattr__(self, "urdf", _check_path(self.urdf))
        else:
            _check_name(self.name)
        locked = self.locked_joints
        if isinstance(locked, str) or not isinstance(locked, (tuple, list)) or \
                not all(isinstance(j, str) and j for j in locked):
            raise RobotModelError(f"locked joints must be a list of joint names, got {quoted(locked)}",
                                  key="locked_joints")
        object.__setattr__(self, "locked_joints", tuple(locked))
        gravity = _finite_floats(self.gravity, "gravity [m/s^2]", 3, "gravity")
        if math.hypot(*gravity) > MAX_GRAVITY:
            raise RobotModelError(f"gravity {quoted(list(gravity))} m/s^2 has a size over {MAX_GRAVITY:g} m/s^2 "
                                  "(Earth's is 9.81); give it in m/s^2", key="gravity")
        object.__setattr__(self, "gravity", gravity)
        positions = _finite_floats(self.locked_positions, "locked_positions [rad or m]", None, "locked_positions")
        if positions and len(positions) != len(self.locked_joints):
            raise RobotModelError(
                f"locked_positions has {len(positions)} entries, "
                f"expected one per locked joint ({len(self.locked_joints)})", key="locked_positions")
        object.__setattr__(self, "locked_positions", positions)
        if not isinstance(self.balance_inertia, bool):
            raise RobotModelError(f"balance_inertia must be true or false, got {quoted(self.balance_inertia)}",
                                  key="balance_inertia")

    @classmethod
    def from_argument(cls, target: str, locked_joints=None, gravity=None,
                      balance_inertia: bool = False) -> RobotSpec:
        """A spec from a command-line argument: a URDF path (``*.urdf``, a path, an existing file) or a robot name.

        Args:
            target: the path or name.
            locked_joints: joints to lock (``--lock``), or None.
            gravity: the three strings of ``--gravity`` [m/s^2], or None for (0, 0, −9.81).
            balance_inertia: ``--balance-inertia``.

        Raises:
            RobotModelError: a gravity that is not three finite numbers (naming ``--gravity``).
        """
        try:
            is_file = Path(target).is_file()
        except (OSError, ValueError):
            is_file = False
        is_path = is_file or target.endswith(".urdf") or "/" in target or os.sep in target
        if gravity:
            try:
                gravity = _finite_floats(gravity, "gravity", 3, "gravity")
            except RobotModelError as e:
                raise RobotModelError(f"--gravity: expected three finite numbers GX GY GZ [m/s^2], "
                                      f"got {quoted(' '.join(map(str, gravity)))}", key="--gravity") from e
        return cls(
            urdf=target if is_path else None,
            name=None if is_path else target,
            locked_joints=tuple(locked_joints or ()),
            gravity=tuple(gravity) if gravity else (0.0, 0.0, -9.81),
            balance_inertia=bool(balance_inertia),
        )

    def urdf_path(self) -> Path:
        """The URDF file this spec names."""
        if self.urdf is not None:
            return Path(self.urdf)
        if self.name is None:  # __post_init__ refuses a spec with neither
            raise RobotModelError("a robot needs exactly one of 'urdf' (a path) or 'name' (a robot name)")
        return bundled_urdf(self.name) or example_robot_urdf(self.name)

    def package_dirs(self) -> tuple[Path, ...]:
        """Folders searched for ``package://NAME/...`` mesh URIs.

        Every ancestor of the URDF's folder (so a package folder anywhere above the file is
        found, as in a ROS workspace ``src/NAME/urdf/arm.urdf``), then the folders of
        ``ROS_PACKAGE_PATH``, then example-robot-data's.
        """
        try:
            path = self.urdf_path().resolve()
        except (OSError, RuntimeError, ValueError):
            path = self.urdf_path().absolute()
        dirs = list(path.parents)
        dirs += [Path(p) for p in os.environ.get("ROS_PACKAGE_PATH", "").split(os.pathsep) if p]
        dirs.append(example_robot_data_share())
        dirs.append(example_robot_data_share() / "example-robot-data" / "robots")
        return tuple(dict.fromkeys(dirs))
