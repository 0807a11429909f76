"""Experiment files: every validation branch raises its own clear error."""

from __future__ import annotations

import copy

import numpy as np
import pytest
import yaml

from fjdsc._resources import configs_dir, urdf_dir
from fjdsc.config import load_experiment, resolve_config_path
from fjdsc.errors import ConfigError, GainError, RobotModelError
from fjdsc.experiment.build import build

PAPER_CONFIGS = ["baseline", "initial_50", "initial_80", "varying_gains", "disturbance"]


@pytest.fixture(scope="module")
def baseline_dict():
    """The bundled baseline config as a dict, its URDF path made absolute."""
    data = yaml.safe_load((configs_dir() / "paper" / "baseline.yaml").read_text())
    data["robot"]["urdf"] = str(urdf_dir() / "two_link_fj.urdf")
    return data


def _write(tmp_path, data):
    path = tmp_path / "exp.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def _mutated(base, path_keys, value):
    data = copy.deepcopy(base)
    node = data
    for k in path_keys[:-1]:
        node = node.setdefault(k, {})
    if value is _DELETE:
        del node[path_keys[-1]]
    else:
        node[path_keys[-1]] = value
    return data


_DELETE = object()


@pytest.mark.parametrize("name", PAPER_CONFIGS)
def test_bundled_paper_configs_build(name):
    """Every paper config loads by bundled name and builds the paper's arm."""
    setup = build(load_experiment(f"paper/{name}"))
    assert setup.rigid.n == 2 and setup.base.count == 6


def test_paper_initial_fractions(base_sets):
    """initial_50 and initial_80 start every estimate at 50 % and 80 % of nominal."""
    for name, f in (("initial_50", 0.5), ("initial_80", 0.8)):
        setup = build(load_experiment(f"paper/{name}"))
        np.testing.assert_allclose(setup.controller.theta_hat0.stacked(), f * setup.nominal.stacked())


def test_overrides_apply():
    """An override replaces a value from the file (the CLI's --duration)."""
    assert load_experiment("paper/baseline", {"simulation": {"duration": 0.25}}).options.duration == 0.25


@pytest.mark.parametrize("keys, value, match", [
    (["colour"], "red", r"colour: unknown key; expected one of name, description, robot"),
    (["controller", "gains", "Lambda5"], 1.0, r"controller.gains.Lambda5: unknown key"),
    (["simulation", "solver"], "BDF", r"simulation.solver: unknown key"),
    (["robot", "urdf"], "missing.urdf", r"robot.urdf: URDF file not found"),
    (["joints", "stiffness"], -100.0, r"joints.stiffness: expected a positive number, got -100.0"),
    (["joints", "motor_inertia"], 0.0, r"joints.motor_inertia: expected a positive number, got 0.0"),
    (["controller", "gains", "Lambda2"], 0.0, r"controller.gains.Lambda2: expected a positive number, got 0.0"),
    (["controller", "gains", "tau1"], -0.001, r"controller.gains.tau1: expected a positive number, got -0.001"),
    (["controller", "gains", "Gamma1"], {"schedule": "cos", "amplitude": 1.0},
     r"controller.gains.Gamma1.schedule: unknown value 'cos', expected 'sin'"),
    (["controller", "gains", "eta1"], "big",
     r"controller.gains.eta1: expected a positive number or a list of them, got 'big'"),
    (["controller", "gains", "Lambda1"], _DELETE, r"controller.gains.Lambda1: missing required key"),
    (["controller", "type"], "pid", r"controller.type: unknown value 'pid', expected 'adaptive_dsc'"),
    (["controller", "theta_hat0"], {"fraction": -0.5},
     r"controller.theta_hat0.fraction: expected a number >= 0, got -0.5"),
    (["controller", "theta_hat0"], {"theta1": [0.0] * 6}, r"theta_hat0: missing theta2, theta3, theta4"),
    (["reference", "type"], "spline", r"reference.type: unknown value 'spline', expected 'sinusoid'"),
    (["reference", "frequency"], 0.0, r"reference.frequency: expected a positive number, got 0.0"),
    (["robot", "gravity"], [0.0, -9.8],
     r"robot.gravity: expected 3 numbers \(gx, gy, gz\) \[m/s\^2\], got \[0.0, -9.8\]"),
    (["simulation", "method"], "Euler",
     r"simulation.method: unknown value 'Euler', expected 'BDF', 'Radau' or 'LSODA'"),
    (["simulation", "duration"], 0.0, r"simulation.duration: expected a positive number, got 0.0"),
    (["simulation", "duration"], "long", r"simulation.duration: expected a positive number, got 'long'"),
    (["joints"], _DELETE, r"joints: missing required key"),
])
def test_bad_values_name_the_key(tmp_path, baseline_dict, keys, value, match):
    """Unknown keys, missing keys, wrong types, non-positive values: the error names file and key."""
    path = _write(tmp_path, _mutated(baseline_dict, keys, value))
    with pytest.raises(ConfigError, match=match) as info:
        build(load_experiment(path))
    assert str(path) in str(info.value)


@pytest.mark.parametrize("keys, value, match", [
    (["joints", "stiffness"], [100.0, 100.0, 100.0],
     r"joints.stiffness: expected a scalar or 2 entries \(one per joint\), got 3"),
    (["initial_state", "q"], [0.0], r"initial_state.q: expected a scalar or 2 entries \(one per joint\), got 1"),
    (["reference", "amplitude"], [1.0, 1.0, 1.0],
     r"reference.amplitude: expected a scalar or 2 entries \(one per joint\), got 3"),
    (["controller", "gains", "Gamma1"], [1e-5] * 5,
     r"controller.gains.Gamma1: expected a scalar or 6 entries \(one per base parameter\), got 5"),
    (["controller", "theta_hat0"], {"theta1": [0.0] * 5, "theta2": 0.0, "theta3": 0.0, "theta4": 0.0},
     r"theta_hat0.theta1: expected 6 entries \(one per base parameter\), got 5"),
])
def test_wrong_vector_lengths_name_the_key(tmp_path, baseline_dict, keys, value, match):
    """A vector whose length does not fit the arm is reported with the expected length."""
    with pytest.raises(ConfigError, match=match):
        build(load_experiment(_write(tmp_path, _mutated(baseline_dict, keys, value))))


@pytest.mark.parametrize("name", ["Lambda1", "Lambda2", "Lambda3", "Lambda4"])
def test_a_schedule_on_a_lambda_is_refused(tmp_path, baseline_dict, name):
    """A time schedule on a Λ is one line naming its key: a1 = dv1/dt of the law holds for a constant Λ1 only."""
    schedule = {"schedule": "sin", "amplitude": 60.0, "offset": 60.0}
    path = _write(tmp_path, _mutated(baseline_dict, ["controller", "gains", name], schedule))
    with pytest.raises(GainError, match=rf"controller\.gains\.{name}: expected a constant .*only the Gamma and eta "
                                        "gains may vary in time") as info:
        load_experiment(path)
    assert info.value.gain == name and "\n" not in str(info.value)


def test_schedules_on_gamma_and_eta_are_accepted():
    """The paper's Figure 4 schedules Γ and η: the varying-gains config still builds, with time-varying gains."""
    setup = build(load_experiment("paper/varying_gains"))
    assert not setup.controller.gains.is_constant


def test_unknown_robot_name(tmp_path, baseline_dict):
    """A robot name that exists nowhere is a robot error listing the known arms."""
    data = _mutated(baseline_dict, ["robot", "urdf"], _DELETE)
    data["robot"]["name"] = "robby"
    with pytest.raises(RobotModelError, match="unknown robot 'robby'"):
        build(load_experiment(_write(tmp_path, data)))


def test_both_urdf_and_name(tmp_path, baseline_dict):
    """A robot given both as a file and as a name is ambiguous."""
    data = _mutated(baseline_dict, ["robot", "name"], "ur5")
    with pytest.raises(ConfigError, match="robot: give exactly one of 'urdf'"):
        load_experiment(_write(tmp_path, data))


def test_broken_yaml(tmp_path):
    """A file that is not YAML is reported as such."""
    path = tmp_path / "broken.yaml"
    path.write_text("robot: [unclosed\n")
    with pytest.raises(ConfigError, match="broken.yaml: not valid YAML"):
        load_experiment(path)


def test_missing_config_lists_bundled():
    """A config that does not exist, with no bundled name near it, lists the bundled ones of its folder."""
    with pytest.raises(ConfigError,
                       match="no such config file; none is near it; bundled configs in paper/: baseline, "):
        resolve_config_path("paper/nope")


def test_yaml_tags_are_not_executed(tmp_path):
    """A Python tag in a config is refused by safe_load, never run."""
    path = tmp_path / "evil.yaml"
    path.write_text("robot: !!python/object/apply:os.system ['echo pwned']\n")
    with pytest.raises(ConfigError, match="not valid YAML"):
        load_experiment(path)


def test_exponent_numbers_yaml_reads_as_strings(tmp_path, baseline_dict):
    """1e-3 and 2.0e4, which YAML 1.1 reads as strings, are taken as the numbers they spell."""
    text = (yaml.safe_dump(baseline_dict).replace("tau1: 0.001", "tau1: 1e-3")
            .replace("stiffness: 100.0", "stiffness: 1.0e2"))
    assert "tau1: 1e-3" in text and "stiffness: 1.0e2" in text
    path = tmp_path / "exp.yaml"
    path.write_text(text)
    exp = load_experiment(path)
    assert exp.raw["controller"]["gains"]["tau1"] == "1e-3"  # what YAML gave
    setup = build(exp)
    np.testing.assert_allclose(setup.controller.gains.tau1, 1e-3)
    np.testing.assert_allclose(setup.plant.stiffness, 100.0)


def test_schema_simulation_keys_are_the_simulation_options():
    """The schema's simulation section has exactly the fields (and defaults) of SimulationOptions."""
    from dataclasses import fields

    from fjdsc.config.schema import SimulationSection
    from fjdsc.simulation import SimulationOptions

    assert list(SimulationSection.model_fields) == [f.name for f in fields(SimulationOptions)]
    assert SimulationOptions(**SimulationSection().model_dump()) == SimulationOptions()


def test_gain_errors_carry_their_facts():
    """A bad gain raises GainError with the gain, the key, what was expected and what came."""
    from fjdsc.config import parse_assignment
    from fjdsc.errors import GainError

    with pytest.raises(GainError) as info:
        load_experiment("paper/baseline", parse_assignment("controller.gains.Lambda2=-1"))
    e = info.value
    assert (e.gain, e.key, e.source, e.expected, e.got) == ("Lambda2", "controller.gains.Lambda2", "--set",
                                                            "a positive number", "-1.0")
    with pytest.raises(GainError) as info:
        build(load_experiment("paper/baseline", parse_assignment("controller.gains.Gamma1=[1, 2]")))
    assert (info.value.gain, info.value.expected, info.value.got) == ("Gamma1", "6 entries", "2")


def test_extends_variants_equal_their_full_forms():
    """The paper variants written with ``extends: baseline.yaml`` differ from the baseline only where they say."""
    base = load_experiment("paper/baseline").config
    for name, section in (("initial_50", "controller"), ("initial_80", "controller"), ("varying_gains", "controller"),
                          ("disturbance", "disturbance")):
        variant = load_experiment(f"paper/{name}").config
        for field in ("robot", "joints", "initial_state", "reference", "simulation"):
            assert getattr(variant, field) == getattr(base, field), (name, field)
        assert getattr(variant, section) != getattr(base, section)
