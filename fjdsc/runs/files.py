"""A run on disk: ``metrics.json``, ``timeseries.csv``, ``config.yaml`` and plots, written atomically.

``timeseries.csv`` has a column ``t`` [s], then for each quantity and joint
j = 1..n a column ``<quantity>_<j>``: ``q_d``, ``q``, ``dq``, ``q_m``, ``dq_m``
[rad, rad/s], ``u``, ``spring_torque``, ``tau_ext`` [N.m], ``e`` = q − q_d
[rad]; then the controller's estimate blocks by name, ``<block>_1..size``
(``Controller.state_blocks``; the DSC: ``theta_hat1_1..p``, ``theta_hat2_1..n``,
``theta_hat3_1..n``, ``theta_hat4_1..n``); then its diagnostics by name
(``Controller.diagnostic_names``; the DSC: ``V1``, ``V2``, ``V3`` of eqs. 35-37).
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
import yaml

from fjdsc._resources import urdf_dir
from fjdsc.errors import ConfigError, RunFolderError, quoted
from fjdsc.files.folder import OutputFolder, prepare_output
from fjdsc.files.paths import shown
from fjdsc.runs.metrics import MAX_MAPPING_BYTES, Metrics, read_json_object
from fjdsc.runs.metrics import read_text as _text
from fjdsc.simulation.result import Result

JOINT_SERIES = ("q_d", "q", "dq", "q_m", "dq_m", "u", "e", "spring_torque", "tau_ext")


def timeseries_columns(result: Result) -> tuple[list[str], np.ndarray]:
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
    for block in result.estimate_blocks:
        names += [f"{block.name}_{j + 1}" for j in range(block.size)]
        blocks.append(result.estimate(block.name))
    if result.diagnostics is not None:
        names += list(result.diagnostic_names)
        blocks.append(result.diagnostics)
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
    section = setup.experiment.config.controller
    # defaults: the schema's
    ctrl = with_defaults(raw["controller"], section.model_dump(mode="json", exclude_none=True))
    if "gains" in type(section).model_fields:
        ctrl["gains"] = setup.gains_section  # the values used, also when they were suggested
    raw["controller"] = ctrl
    raw["simulation"] = {
        k: (float(v) if isinstance(v, (int, float)) else v) for k, v in asdict(setup.experiment.options).items()
    }
    return raw


def with_defaults(given: dict, defaults: dict) -> dict:
    """``given`` as written, each key of ``defaults`` it lacks added (mapping by mapping, in the defaults' order)."""
    out = dict(given)
    for key, value in defaults.items():
        if key not in out:
            out[key] = value
        elif isinstance(out[key], dict) and isinstance(value, dict):
            out[key] = with_defaults(out[key], value)
    return out


def write_run(out_dir: Path | OutputFolder, setup, result: Result, metrics: Metrics, plots: bool = True) -> Path:
    """Write a run into a folder, replacing an earlier fjdsc run there, all at once.

    The files are written into a temporary sibling and swapped in by rename (see ``fjdsc.files.folder``):
    an interrupt leaves the earlier run or the new one, never neither.

    Args:
        out_dir: the run folder, or one already prepared by ``prepare_output`` (then it stays locked).
        setup, result, metrics: the run.
        plots: also draw the PNG plots.

    Returns:
        The run folder.

    Raises:
        RunFolderError: the folder cannot be written or holds files fjdsc did not write.
    """
    if not isinstance(out_dir, OutputFolder):
        with prepare_output(out_dir) as folder:
            return write_run(folder, setup, result, metrics, plots)
    folder = out_dir
    try:
        tmp = folder.new_dir()
        names, table = timeseries_columns(result)
        np.savetxt(tmp / "timeseries.csv", table, delimiter=",", header=",".join(names), comments="", fmt="%.10g")
        (tmp / "metrics.json").write_text(json.dumps(metrics.to_json(), indent=2, allow_nan=False) + "\n",
                                          encoding="utf-8")
        (tmp / "config.yaml").write_text(yaml.safe_dump(_plain(resolved_config(setup)), sort_keys=False),
                                         encoding="utf-8")
        for name, text in setup.reference.run_files().items():  # a Cartesian path's joint trajectory, say
            (tmp / name).write_text(text, encoding="utf-8")
        if plots:
            from fjdsc.runs.plots import plot_run  # matplotlib only when plots are wanted

            plot_run(result, tmp, title=setup.experiment.name, units=setup.rigid.joint_units())
        return folder.commit()
    except OSError as e:
        raise RunFolderError(f"cannot write run folder {shown(folder.target)}: {e.strerror or e}",
                             path=str(folder.target)) from e
    finally:
        folder.discard()


def _plain(value):
    """Plain Python data for YAML (numpy arrays and scalars as lists and Python numbers)."""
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
        metrics: metrics.json, read back.
        series: every column of timeseries.csv by name.
    """

    path: Path
    config: dict
    metrics: Metrics
    series: dict[str, np.ndarray]

    @property
    def n(self) -> int:
        """Number of joints."""
        return len(self.metrics.joint_names)

    def joint_matrix(self, key: str) -> np.ndarray:
        """One quantity for every joint, shape (N, n), e.g. ``joint_matrix("q")``."""
        return np.column_stack([self.series[f"{key}_{j + 1}"] for j in range(self.n)])


def read_run(path: str | Path) -> RunData:
    """Read a run folder written by ``write_run``, checking each file.

    Raises:
        RunFolderError: the folder or one of its files is missing, not UTF-8, or not what fjdsc writes
            (naming the file and what is wrong in it).
    """
    path = Path(path)
    if not path.is_dir():
        raise RunFolderError(f"run folder not found: {shown(path)}", path=str(path))
    files = {name: path / name for name in ("timeseries.csv", "metrics.json", "config.yaml")}
    for name, f in files.items():
        if not f.is_file():
            raise RunFolderError(f"{shown(path)} has no {name}: not a run folder written by 'fjdsc run'", path=str(f))
    metrics = Metrics.from_json(_read_mapping(files["metrics.json"]), files["metrics.json"])
    config = _read_mapping(files["config.yaml"])
    header, table = read_table(files["timeseries.csv"])
    return RunData(path, config, metrics, {name: table[:, i] for i, name in enumerate(header)})


def _read_mapping(file: Path) -> dict:
    """metrics.json (JSON) or config.yaml (YAML, bounded as a config is) as a mapping, or an error naming the file."""
    from fjdsc.files.yaml_file import parse_yaml

    if file.suffix == ".json":
        return read_json_object(file)
    try:
        data = parse_yaml(_text(file, MAX_MAPPING_BYTES), shown(file))
    except ConfigError as e:  # not YAML, an alias bomb, too deep
        raise RunFolderError(f"{shown(file)}: not YAML fjdsc wrote ({e.message[:200]})", path=str(file)) from e
    if not isinstance(data, dict):
        raise RunFolderError(f"{shown(file)}: expected a mapping of config sections, got {type(data).__name__}",
                             path=str(file))
    return data


def read_table(file: Path) -> tuple[list[str], np.ndarray]:
    """The header and the rows of timeseries.csv, every row as long as the header and numeric.

    Raises:
        RunFolderError: naming the file, and the line and column of the first bad cell.
    """
    text = _text(file)
    lines = text.splitlines()
    header = lines[0].strip().split(",") if lines else []
    if not header or header[0] != "t" or len(set(header)) != len(header):
        raise RunFolderError(f"{shown(file)}: line 1: expected a header of unique column names starting with t",
                             path=str(file))
    if len(lines) < 2:
        raise RunFolderError(f"{shown(file)}: no rows after the header (truncated?)", path=str(file))
    if not text.endswith("\n"):
        raise RunFolderError(f"{shown(file)}: line {len(lines)}: cut short (no end of line): the file is truncated",
                             path=str(file))
    try:
        table = np.loadtxt(lines[1:], delimiter=",", ndmin=2)
    except ValueError:
        table = None
    if table is None or table.shape[1] != len(header):
        for number, line in enumerate(lines[1:], start=2):  # find the first bad row to name it
            cells = line.split(",")
            if len(cells) != len(header):
                raise RunFolderError(f"{shown(file)}: line {number}: {len(cells)} cells for {len(header)} columns",
                                     path=str(file))
            for name, cell in zip(header, cells):
                try:
                    float(cell)
                except ValueError:
                    raise RunFolderError(f"{shown(file)}: line {number}, column {name}: not a number: {quoted(cell)}",
                                         path=str(file)) from None
        raise RunFolderError(f"{shown(file)}: unreadable table", path=str(file))
    return header, table
