"""A run on disk: ``metrics.json``, ``timeseries.csv``, ``config.yaml`` and plots, written atomically.

``timeseries.csv`` has a column ``t`` [s], then for each quantity and joint
j = 1..n a column ``<quantity>_<j>``: ``q_d``, ``q``, ``dq``, ``q_m``, ``dq_m``
[rad, rad/s], ``u``, ``spring_torque``, ``tau_ext`` [N.m], ``e`` = q − q_d
[rad]; then ``theta_hat1_1..p``, ``theta_hat2_1..n``, ``theta_hat3_1..n``,
``theta_hat4_1..n``; then ``V1``, ``V2``, ``V3`` (eqs. 35-37).
"""

from __future__ import annotations

import json
import shutil
import tempfile
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
import yaml

from .errors import FjdscError
from .resources import urdf_dir
from .result import Result

JOINT_SERIES = ("q_d", "q", "dq", "q_m", "dq_m", "u", "e", "spring_torque", "tau_ext")


def timeseries_columns(result: Result, p: int) -> tuple[list[str], np.ndarray]:
    """Column names and the table of a run's time series."""
    n = result.n
    values = {
        "q_d": result.q_d, "q": result.q, "dq": result.dq, "q_m": result.q_m, "dq_m": result.dq_m,
        "u": result.u, "e": result.error, "spring_torque": result.spring_torque, "tau_ext": result.tau_ext,
    }
    names, blocks = ["t"], [result.t[:, None]]
    for key in JOINT_SERIES:
        names += [f"{key}_{j + 1}" for j in range(n)]
        blocks.append(values[key])
    sizes = (p, n, n, n)
    start = 0
    for block, size in enumerate(sizes, start=1):
        names += [f"theta_hat{block}_{j + 1}" for j in range(size)]
        blocks.append(result.theta_hat[:, start : start + size])
        start += size
    if result.lyapunov is not None:
        names += ["V1", "V2", "V3"]
        blocks.append(result.lyapunov)
    return names, np.hstack(blocks)


def resolved_config(setup) -> dict:
    """The experiment as run: the file's sections with every default filled in.

    A bundled URDF is written by name, any other as an absolute path, so the
    run folder can be moved.
    """
    raw = dict(setup.experiment.raw)
    raw["name"] = setup.experiment.name
    robot = dict(raw["robot"])
    if "urdf" in robot and Path(robot["urdf"]).parent == urdf_dir().resolve():
        robot["name"] = Path(robot.pop("urdf")).stem  # a bundled arm: found again wherever fjdsc is
    raw["robot"] = robot
    raw.setdefault("description", setup.experiment.description)
    q, dq, q_m, dq_m = setup.plant.split(setup.x0)
    raw["initial_state"] = {"q": q, "dq": dq, "q_m": q_m, "dq_m": dq_m}  # as used, defaults filled in
    ctrl = dict(raw["controller"])
    ctrl["gains"] = setup.gains_section  # the values used, also when they were suggested
    ctrl.setdefault("type", "adaptive_dsc")
    ctrl.setdefault("theta_hat0", {"fraction": 0.0})
    raw["controller"] = ctrl
    raw["simulation"] = {k: (float(v) if isinstance(v, (int, float)) else v) for k, v in asdict(setup.experiment.options).items()}
    return raw


def check_replaceable(out_dir: Path) -> None:
    """Refuse an output folder that holds something other than an earlier run (it would be replaced).

    Raises:
        FjdscError: out_dir is a file, or a non-empty folder without a ``metrics.json``.
    """
    if out_dir.exists() and not out_dir.is_dir():
        raise FjdscError(f"output folder {out_dir} is a file; choose another --out")
    if out_dir.is_dir() and any(out_dir.iterdir()) and not (out_dir / "metrics.json").is_file():
        raise FjdscError(f"output folder {out_dir} holds files that are not an fjdsc run; choose another --out")


def write_run(out_dir: Path, setup, result: Result, metrics: dict, plots: bool = True) -> Path:
    """Write a run into out_dir, replacing an earlier run there, all at once (no partial folder is left).

    Returns:
        out_dir.
    """
    out_dir = Path(out_dir)
    check_replaceable(out_dir)
    out_dir.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out_dir.name}.", dir=out_dir.parent))
    try:
        names, table = timeseries_columns(result, setup.base.count)
        np.savetxt(tmp / "timeseries.csv", table, delimiter=",", header=",".join(names), comments="", fmt="%.10g")
        (tmp / "metrics.json").write_text(json.dumps(metrics, indent=2) + "\n")
        (tmp / "config.yaml").write_text(yaml.safe_dump(_plain(resolved_config(setup)), sort_keys=False))
        if plots:
            from .plots import plot_run  # matplotlib only when plots are wanted

            plot_run(result, tmp, title=setup.experiment.name)
        if out_dir.exists():
            shutil.rmtree(out_dir)
        tmp.rename(out_dir)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return out_dir


def _plain(value):
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return _plain(value.tolist())
    if isinstance(value, np.generic):
        return value.item()
    return value


@dataclass
class RunData:
    """A run read back from disk.

    Attributes:
        path: the run folder.
        config: the resolved config (a dict).
        metrics: metrics.json.
        series: every column of timeseries.csv by name.
    """

    path: Path
    config: dict
    metrics: dict
    series: dict[str, np.ndarray]

    @property
    def n(self) -> int:
        """Number of joints."""
        return len(self.metrics["joint_names"])

    def joint_matrix(self, key: str) -> np.ndarray:
        """One quantity for every joint, shape (N, n), e.g. ``joint_matrix("q")``."""
        return np.column_stack([self.series[f"{key}_{j + 1}"] for j in range(self.n)])


def read_run(path: str | Path) -> RunData:
    """Read a run folder written by ``write_run``.

    Raises:
        FjdscError: the folder or one of its files is missing or unreadable.
    """
    path = Path(path)
    if not path.is_dir():
        raise FjdscError(f"run folder not found: {path}")
    files = {name: path / name for name in ("timeseries.csv", "metrics.json", "config.yaml")}
    for name, f in files.items():
        if not f.is_file():
            raise FjdscError(f"{path} has no {name}: not a run folder written by 'fjdsc run'")
    try:
        header = files["timeseries.csv"].open().readline().strip().split(",")
        table = np.loadtxt(files["timeseries.csv"], delimiter=",", skiprows=1, ndmin=2)
        metrics = json.loads(files["metrics.json"].read_text())
        config = yaml.safe_load(files["config.yaml"].read_text())
    except (ValueError, json.JSONDecodeError, yaml.YAMLError) as e:
        raise FjdscError(f"{path}: unreadable run files: {e}") from e
    if table.shape[1] != len(header):
        raise FjdscError(f"{files['timeseries.csv']}: {table.shape[1]} columns for {len(header)} names")
    return RunData(path, config, metrics, {name: table[:, i] for i, name in enumerate(header)})
