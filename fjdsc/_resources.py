"""Where fjdsc finds its bundled URDFs and configs, and example-robot-data's arms.

The bundled files sit at the top of a checkout (``urdf/``, ``configs/``) and
inside the wheel (``fjdsc/bundled/``) after a non-editable install; both are
looked up, the checkout first.
"""

from __future__ import annotations

import importlib.metadata
from functools import lru_cache
from pathlib import Path

from fjdsc.errors import ConfigError, FjdscError, RobotModelError

#: The installed package folder; the bundled folders sit beside it (a checkout) or in it (a wheel).
PACKAGE_DIR = Path(__file__).resolve().parent

#: Short names of example-robot-data arms, mapped to their URDF inside ``robots/``.
EXAMPLE_ROBOT_ARMS: dict[str, str] = {
    "ur3": "ur_description/urdf/ur3_robot.urdf",
    "ur5": "ur_description/urdf/ur5_robot.urdf",
    "ur10": "ur_description/urdf/ur10_robot.urdf",
    "panda": "panda_description/urdf/panda.urdf",
    "kinova": "kinova_description/robots/kinova.urdf",
    "xarm7": "xarm_description/urdf/xarm7.urdf",
    "z1": "z1_description/urdf/z1.urdf",
    "so100": "so_arm_description/urdf/so100.urdf",
    "so101": "so_arm_description/urdf/so101.urdf",
    "double_pendulum": "double_pendulum_description/urdf/double_pendulum.urdf",
}


#: Gravity [m/s^2] when none is given: base z up.
DEFAULT_GRAVITY: tuple[float, float, float] = (0.0, 0.0, -9.81)

#: Gravity [m/s^2] of bundled arms whose source states another: the paper's two-link arm of section 4
#: moves in the vertical x-y plane, gravity (0, -9.8, 0), as its URDF's comment and configs/paper/ say.
BUNDLED_GRAVITY: dict[str, tuple[float, float, float]] = {"two_link_fj": (0.0, -9.8, 0.0)}


def arm_gravity(name: str | None = None, urdf: str | Path | None = None) -> tuple[tuple[float, float, float], str]:
    """The gravity an arm gets when none is given [m/s^2], and where it comes from (for messages).

    Args:
        name: a robot name (``two_link_fj``, ``ur5``), or None.
        urdf: a URDF path, or None; a path to a bundled URDF counts as its name.

    Returns:
        (gravity, source): the arm's own (``BUNDLED_GRAVITY``) for the bundled paper arm, else
        ``DEFAULT_GRAVITY`` ("base z up").
    """
    stem = name
    if urdf is not None:
        try:
            bundled = bundled_urdf(Path(urdf).stem)
            same = bundled is not None and Path(urdf).resolve() == bundled.resolve()
        except (OSError, RuntimeError, ValueError):  # not a path fjdsc bundles (the URDF check names it later)
            same = False
        stem = Path(urdf).stem if same else None
    if stem in BUNDLED_GRAVITY:
        return BUNDLED_GRAVITY[stem], f"the paper arm's (section 4: {stem} moves in the vertical x-y plane)"
    return DEFAULT_GRAVITY, "the default, base z up"


def _bundled_dir(name: str, error: type[FjdscError], package_dir: Path) -> Path:
    for candidate in (package_dir.parent / name, package_dir / "bundled" / name):
        if candidate.is_dir():
            return candidate
    raise error(f"fjdsc's bundled '{name}/' folder is missing from {package_dir}: reinstall fjdsc")


def urdf_dir(package_dir: Path = PACKAGE_DIR) -> Path:
    """The folder of the bundled URDFs (the paper's two-link arm), beside or inside ``package_dir``.

    Raises:
        RobotModelError: the folder is missing (a broken install).
    """
    return _bundled_dir("urdf", RobotModelError, package_dir)


def configs_dir(package_dir: Path = PACKAGE_DIR) -> Path:
    """The folder of the bundled experiment configs (``paper/*.yaml``, arm configs), beside or inside ``package_dir``.

    Raises:
        ConfigError: the folder is missing (a broken install).
    """
    return _bundled_dir("configs", ConfigError, package_dir)


def bundled_urdf(stem: str, package_dir: Path = PACKAGE_DIR) -> Path | None:
    """The bundled URDF ``<stem>.urdf``, or None when fjdsc bundles no such file (or no URDF folder)."""
    try:
        candidate = urdf_dir(package_dir) / f"{stem}.urdf"
    except RobotModelError:
        return None
    return candidate if candidate.is_file() else None


@lru_cache(maxsize=1)
def example_robot_data_share() -> Path:
    """The ``share`` folder that holds ``example-robot-data/robots`` (for ``package://`` URIs)."""
    try:
        dist = importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError as e:  # pragma: no cover - a dependency
        raise RobotModelError(
            "example-robot-data is not installed; install it with 'pip install example-robot-data'"
        ) from e
    share = Path(str(dist.locate_file("cmeel.prefix/share")))
    if not (share / "example-robot-data" / "robots").is_dir():  # pragma: no cover
        raise RobotModelError(f"example-robot-data has no robots folder under {share}")
    return share


def example_robot_urdf(name: str) -> Path:
    """The URDF of an example-robot-data robot, by short name (``ur5``) or file stem (``ur5_robot``).

    Raises:
        RobotModelError: the name is neither a known arm nor a URDF stem in example-robot-data.
    """
    robots = example_robot_data_share() / "example-robot-data" / "robots"
    if name in EXAMPLE_ROBOT_ARMS:
        return robots / EXAMPLE_ROBOT_ARMS[name]
    stems = {p.stem: p for p in sorted(robots.glob("*/*/*.urdf"))}
    if name in stems:
        return stems[name]
    known = ", ".join(sorted(EXAMPLE_ROBOT_ARMS))
    raise RobotModelError(
        f"unknown robot '{name}': expected a URDF path, one of the arms {known}, "
        f"or the file stem of a URDF in {robots}"
    )
