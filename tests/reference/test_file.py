"""reference.type: file and disturbance.type: file: samples of a CSV, NPZ or Parquet file as C² pieces (or linear
torques), the same on every engine; a hostile set of files, each refused in one line naming the file, the
column and the row."""

from __future__ import annotations

import warnings
from pathlib import Path

import casadi as ca
import numpy as np
import pytest
from scipy.interpolate import CubicSpline

from fjdsc.config import load_experiment
from fjdsc.errors import ConfigError, FjdscWarning
from fjdsc.experiment.build import build
from fjdsc.reference import SampledDisturbance, read_trajectory
from fjdsc.simulation.compiled.graph import symbolic_ops
from tests.reference.checks import CONFIGS, assert_engines_agree, assert_symbols_equal_numbers

RNG = np.random.default_rng(5)
JOINTS = ("joint1", "joint2")  # the paper's arm
T = np.array([0.0, 0.07, 0.15, 0.2, 0.31, 0.4, 0.52])
Q = RNG.uniform(-0.5, 0.5, (len(T), 2))
SHIPPED = Path(__file__).resolve().parents[2] / "configs" / "trajectories"


def write_csv(path: Path, columns: dict[str, np.ndarray]) -> Path:
    """``columns`` as a CSV file at ``path`` (a header line, then one line per row)."""
    names = list(columns)
    rows = np.column_stack([columns[n] for n in names])
    path.write_text(",".join(names) + "\n" + "\n".join(",".join(repr(float(v)) for v in row) for row in rows) + "\n")
    return path


def samples(dq: bool = False, ddq: bool = False) -> dict[str, np.ndarray]:
    """The columns t, joint1, joint2 (and .dq, .ddq) of the test's samples."""
    columns = {"t": T, "joint1": Q[:, 0], "joint2": Q[:, 1]}
    for wanted, suffix in ((dq, ".dq"), (ddq, ".ddq")):
        if wanted:
            columns.update({f"{j}{suffix}": RNG.uniform(-1, 1, len(T)) for j in JOINTS})
    return columns


def build_file(path: Path, duration: float = 0.3, **more):
    """The paper's arm tracking the file at ``path`` over ``duration`` [s]."""
    return build(load_experiment("paper/baseline", {"reference": {"type": "file", "path": str(path)},
                                                    "simulation": {"duration": duration}, **more}))


def test_positions_are_a_not_a_knot_cubic_spline_through_the_samples(tmp_path):
    """Positions only: q_d is scipy's not-a-knot cubic spline of the samples, through each, C² at each knot."""
    r = read_trajectory(write_csv(tmp_path / "q.csv", samples()), JOINTS)
    spline = CubicSpline(T, Q, bc_type="not-a-knot")
    for t in RNG.uniform(T[0], T[-1], 15):
        for order, got in enumerate(r.sample(t)):
            np.testing.assert_allclose(got, spline(t, order), atol=1e-9)
    for t, q in zip(T, Q):
        np.testing.assert_allclose(r.sample(t)[0], q, atol=1e-12)
    for t in T[1:-1]:
        for a, b, scale in zip(r.sample(t - 1e-9), r.sample(t + 1e-9), (1.0, 10.0, 1000.0)):
            np.testing.assert_allclose(a, b, atol=1e-6 * scale)


def test_derivatives_are_the_finite_differences(tmp_path):
    """q̇_d and q̈_d are central differences of q_d and q̇_d, with positions only and with given derivatives."""
    for name, columns in (("q.csv", samples()), ("qd.csv", samples(dq=True, ddq=True))):
        r, h = read_trajectory(write_csv(tmp_path / name, columns), JOINTS), 1e-6
        for t in RNG.uniform(T[0] + 1e-3, T[-1] - 1e-3, 15):
            (qp, dqp, _), (qm, dqm, _), (_, dq, ddq) = r.sample(t + h), r.sample(t - h), r.sample(t)
            np.testing.assert_allclose((qp - qm) / (2 * h), dq, atol=1e-6 * (1 + np.abs(dq).max()))
            np.testing.assert_allclose((dqp - dqm) / (2 * h), ddq, atol=1e-4 * (1 + np.abs(ddq).max()))


def test_given_derivatives_are_met_from_both_sides(tmp_path):
    """With <joint>.dq and <joint>.ddq columns every sample's (q, q̇, q̈) is met from the left and the right."""
    columns = samples(dq=True, ddq=True)
    r = read_trajectory(write_csv(tmp_path / "qd.csv", columns), JOINTS)
    for i, t in enumerate(T):
        want = [np.array([columns[f"{j}{s}"][i] for j in JOINTS]) for s in ("", ".dq", ".ddq")]
        for side in (-1e-12, 1e-12):
            if T[0] <= t + side <= T[-1]:
                for got, w in zip(r.sample(t + side), want):
                    np.testing.assert_allclose(got, w, atol=1e-6)  # q̈ moves by the jerk (~1e5) x 1e-12 s


def test_velocities_alone_are_met(tmp_path):
    """With <joint>.dq only, q̇_d(t_k) is the given velocity (q̈ from its central differences)."""
    columns = samples(dq=True)
    r = read_trajectory(write_csv(tmp_path / "dq.csv", columns), JOINTS)
    for i, t in enumerate(T):
        np.testing.assert_allclose(r.sample(t)[1], [columns["joint1.dq"][i], columns["joint2.dq"][i]], atol=1e-12)


def test_npz_and_parquet_give_what_the_csv_gives(tmp_path):
    """The same samples as CSV, as NPZ columns, as NPZ (t, q, joint_names) and as Parquet: one trajectory."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    columns = samples(dq=True, ddq=True)
    np.savez(tmp_path / "columns.npz", **columns)
    np.savez(tmp_path / "arrays.npz", t=T, q=Q, joint_names=np.array(JOINTS),
             dq=np.column_stack([columns["joint1.dq"], columns["joint2.dq"]]),
             ddq=np.column_stack([columns["joint1.ddq"], columns["joint2.ddq"]]))
    pq.write_table(pa.table(columns), tmp_path / "samples.parquet")
    want = read_trajectory(write_csv(tmp_path / "samples.csv", columns), JOINTS)
    for name in ("columns.npz", "arrays.npz", "samples.parquet"):
        got = read_trajectory(tmp_path / name, JOINTS)
        np.testing.assert_array_equal(got.breaks, want.breaks)
        np.testing.assert_allclose(got.coefficients, want.coefficients, rtol=1e-14, atol=1e-12)


def test_csv_comments_blank_lines_and_extra_columns(tmp_path):
    """'#' lines and blank lines are skipped; a column that is no joint's is ignored with a warning naming it."""
    path = tmp_path / "rec.csv"
    body = "".join(f"{float(t)!r},{float(q[0])!r},{float(q[1])!r},1.0\n\n" for t, q in zip(T, Q))
    path.write_text("# recorded 2026-12-22\nt,joint1,joint2,torque1\n" + body, encoding="utf-8-sig")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        r = build_file(path).reference
    assert any(issubclass(w.category, FjdscWarning) and "'torque1'" in str(w.message) for w in caught)
    np.testing.assert_allclose(r.sample(T[3])[0], Q[3], atol=1e-12)


def test_on_symbols_it_equals_the_numbers(tmp_path):
    """The compiled engines' q_d(t) is the numeric one, inside and outside the samples."""
    r = read_trajectory(write_csv(tmp_path / "q.csv", samples()), JOINTS)
    assert_symbols_equal_numbers(r, [*RNG.uniform(-0.2, 0.7, 12), *T])


@pytest.mark.parametrize("config", CONFIGS)
def test_every_engine_tracks_the_shipped_recording(config):
    """The shipped recording on CVODES (continuous) and the compiled sampled loop, as on the scipy engines."""
    path = SHIPPED / "data" / "paper_arm_recorded.csv"
    assert_engines_agree(config, overrides={"reference": {"type": "file", "path": str(path)},
                                            "initial_state": {"q": [0, 0]}})


def test_shipped_config_passes_through_its_samples():
    """configs/trajectories/paper_arm_file.yaml: q_d at each recorded time is the recorded position."""
    setup = build(load_experiment(SHIPPED / "paper_arm_file.yaml"))
    data = np.loadtxt(SHIPPED / "data" / "paper_arm_recorded.csv", delimiter=",", skiprows=1)
    assert data.shape == (601, 3) and setup.experiment.options.duration == 5.0
    q, dq, _ = setup.reference.on_grid(data[:, 0])
    np.testing.assert_allclose(q, data[:, 1:], atol=1e-12)
    np.testing.assert_allclose(dq[0], 0.0, atol=1e-3)  # the recording starts at rest


def test_sampled_disturbance_is_linear_between_samples_and_zero_outside():
    """τ_ext: the samples at the sample times, the straight line between, 0 before and after; symbols alike."""
    tau = RNG.uniform(-5, 5, (len(T), 2))
    d = SampledDisturbance.from_samples(T, tau)
    for i, t in enumerate(T):
        np.testing.assert_allclose(d(t), tau[i], atol=1e-12)
    mid = 0.5 * (T[2] + T[3])
    np.testing.assert_allclose(d(mid), 0.5 * (tau[2] + tau[3]), atol=1e-12)
    assert not d(T[0] - 1e-6).any() and not d(T[-1] + 1e-6).any()
    t = ca.SX.sym("t")
    f = ca.Function("f", [t], [d(t, symbolic_ops())])
    for ti in [*RNG.uniform(-0.2, 0.7, 12), *T]:
        np.testing.assert_allclose(np.array(f(ti)).ravel(), d(ti), atol=1e-12)


@pytest.mark.parametrize("config", CONFIGS)
def test_every_engine_runs_the_sampled_disturbance(config, tmp_path):
    """disturbance.type: file on the compiled engines as on the scipy engines (a torque that steps at its ends)."""
    t = np.linspace(0.05, 0.25, 9)
    path = write_csv(tmp_path / "tau.csv", {"t": t, "joint1": 20 * np.sin(20 * t), "joint2": -10 * t})
    assert_engines_agree(config, overrides={"disturbance": {"type": "file", "path": str(path)}})


def test_disturbance_file_in_a_config(tmp_path):
    """disturbance.type: file builds the sampled torque; a bad file is refused naming disturbance.path."""
    path = write_csv(tmp_path / "tau.csv", {"t": T, "joint1": Q[:, 0], "joint2": Q[:, 1]})
    setup = build_file(SHIPPED / "data" / "paper_arm_recorded.csv", disturbance={"type": "file", "path": str(path)})
    np.testing.assert_allclose(setup.disturbance(T[2]), Q[2], atol=1e-12)
    path.write_text("t,joint1\n0,1\n1,2\n")
    with pytest.raises(ConfigError, match=r"disturbance\.path: .*tau\.csv: no column 'joint2'"):
        build_file(SHIPPED / "data" / "paper_arm_recorded.csv", disturbance={"type": "file", "path": str(path)})


def test_a_run_folder_and_a_study_name_the_file_wherever_they_are_read(tmp_path, monkeypatch):
    """reference.path is made absolute from the file that gives it (a config, --set from the working folder, a
    study file's grid from the study's folder), so a run folder's config.yaml and a study's rerun command work
    from any folder."""
    import yaml

    from fjdsc.config import command_overrides
    from fjdsc.study.runner import run_study
    from fjdsc.study.spec import load_study

    exp = load_experiment(SHIPPED / "paper_arm_file.yaml")
    assert exp.raw["reference"]["path"] == str(SHIPPED / "data" / "paper_arm_recorded.csv")
    (tmp_path / "data").mkdir()
    write_csv(tmp_path / "data" / "a.csv", {"t": T, "joint1": Q[:, 0], "joint2": Q[:, 1]})
    monkeypatch.chdir(tmp_path / "data")
    layer = command_overrides(["reference.path=a.csv", "simulation.duration=0.3"])
    assert load_experiment(SHIPPED / "paper_arm_file.yaml", layer).raw["reference"]["path"] == str(
        tmp_path / "data" / "a.csv")
    study = {"name": "files", "base": str(SHIPPED / "paper_arm_file.yaml"), "set": {"simulation.duration": 0.05},
             "grid": {"reference.path": ["data/a.csv", str(SHIPPED / "data" / "paper_arm_recorded.csv")]}}
    (tmp_path / "study.yaml").write_text(yaml.safe_dump(study))
    monkeypatch.chdir(SHIPPED)  # neither the study's folder nor the file's
    outcome = run_study(load_study(tmp_path / "study.yaml"), tmp_path / "out", workers=1)
    assert [row["status"] for row in outcome.rows] == ["ok", "ok"], [row["message"] for row in outcome.rows]
    assert str(tmp_path / "data" / "a.csv") in outcome.rows[0]["command"]


def test_a_file_disturbance_replaces_the_papers_sinusoid(tmp_path):
    """A layer naming disturbance type: file over paper/disturbance (a sinusoid) replaces the section whole."""
    path = write_csv(tmp_path / "tau.csv", {"t": T, "joint1": Q[:, 0], "joint2": Q[:, 1]})
    setup = build(load_experiment("paper/disturbance", {"disturbance": {"type": "file", "path": str(path)},
                                                        "simulation": {"duration": 0.3}}))
    assert isinstance(setup.disturbance, SampledDisturbance)
    assert not setup.disturbance(T[-1] + 0.01).any()
