"""Hostile experiment files: every bad value is one ConfigError naming the file, the key and what was expected.

The cases are generated: each key of the paper's baseline gets the wrong kinds of
value for it (text, booleans, NaN, infinities, huge integers, lists where a number
goes, mappings, negative and zero values where a positive one is needed), plus
hostile YAML (alias bombs, deep nesting, binary, huge files) and structural errors.
"""

from __future__ import annotations

import copy
import time

import pytest
import yaml

from fjdsc._resources import configs_dir, urdf_dir
from fjdsc.config import load_experiment, parse_assignment
from fjdsc.errors import ConfigError
from fjdsc.experiment.build import build


def _baseline() -> dict:
    data = yaml.safe_load((configs_dir() / "paper" / "baseline.yaml").read_text())
    data["robot"]["urdf"] = str(urdf_dir() / "two_link_fj.urdf")
    return data


BASELINE = _baseline()

#: Values that are never a number.
NOT_NUMBERS = ["abc", True, None, {"a": 1}, [[1.0]], ".nan", "1e400", "", "0x10", "inf"]
#: Numbers that are never a positive finite one.
NOT_POSITIVE = [0.0, -1.0, -1e-300, float("nan"), float("inf"), float("-inf"), 10**400]

POSITIVE_KEYS = [
    "joints.stiffness", "joints.motor_inertia", "reference.frequency",
    "controller.gains.Lambda1", "controller.gains.Lambda2", "controller.gains.Lambda3", "controller.gains.Lambda4",
    "controller.gains.tau1", "controller.gains.tau2", "controller.gains.Gamma1", "controller.gains.Gamma4",
    "controller.gains.eta1", "controller.gains.eta4",
    "simulation.duration", "simulation.rtol", "simulation.atol", "simulation.output_rate",
]
FINITE_KEYS = ["reference.amplitude", "reference.phase", "reference.offset", "initial_state.q", "initial_state.dq_m"]
TEXT_KEYS = {"simulation.mode": "continuous or sampled", "simulation.method": "BDF", "reference.type": "sinusoid",
             "controller.type": "adaptive_dsc"}


def _set(data: dict, dotted: str, value) -> dict:
    data = copy.deepcopy(data)
    node = data
    *parents, last = dotted.split(".")
    for key in parents:
        node = node.setdefault(key, {})
    node[last] = value
    return data


def _delete(data: dict, dotted: str) -> dict:
    data = copy.deepcopy(data)
    node = data
    *parents, last = dotted.split(".")
    for key in parents:
        node = node[key]
    del node[last]
    return data


def _load(tmp_path, data):
    path = tmp_path / "hostile.yaml"
    path.write_text(yaml.safe_dump(data))
    return path, load_experiment(path)


def _refused(tmp_path, data, key: str, *, build_too: bool = False) -> ConfigError:
    path = tmp_path / "hostile.yaml"
    path.write_text(yaml.safe_dump(data, allow_unicode=True))
    before = sorted(p.name for p in tmp_path.iterdir())
    with pytest.raises(ConfigError) as info:
        exp = load_experiment(path)
        if build_too:
            build(exp)
    message = str(info.value)
    assert "\n" not in message and len(message) < 400, message
    assert str(path) in message, message
    assert key in message, message
    assert sorted(p.name for p in tmp_path.iterdir()) == before  # nothing written
    return info.value


@pytest.mark.parametrize("key", POSITIVE_KEYS)
@pytest.mark.parametrize("value", NOT_NUMBERS + NOT_POSITIVE, ids=repr)
def test_positive_keys_refuse_what_is_not_positive(tmp_path, key, value):
    """A gain, stiffness, inertia, frequency or simulation option that is not a positive number is refused by key."""
    err = _refused(tmp_path, _set(BASELINE, key, value), key)
    assert err.key is not None and err.key.startswith(key)


@pytest.mark.parametrize("key, value", [
    (key, value) for key in FINITE_KEYS
    for value in NOT_NUMBERS + [float("nan"), float("inf"), 10**400, [1.0, "x"], []]
    if not (value is None and key.startswith("initial_state."))  # null: the initial state's default
], ids=repr)
def test_vector_keys_refuse_what_is_not_finite(tmp_path, key, value):
    """A per-joint vector with text, NaN, inf, a huge integer or an empty list is refused by key."""
    _refused(tmp_path, _set(BASELINE, key, value), key)


@pytest.mark.parametrize("key", list(TEXT_KEYS))
@pytest.mark.parametrize("value", ["nonsense", 3, None, ["BDF"], {"a": 1}, ""], ids=repr)
def test_choice_keys_list_the_choices(tmp_path, key, value):
    """A mode, method or type outside its choices is refused, naming the key."""
    _refused(tmp_path, _set(BASELINE, key, value), key)


@pytest.mark.parametrize("section", ["robot", "joints", "reference", "controller", "controller.gains",
                                     "simulation", "initial_state", "controller.theta_hat0"])
@pytest.mark.parametrize("value", [[1, 2], "text", 5, True], ids=repr)
def test_sections_must_be_mappings(tmp_path, section, value):
    """A section given as a list, a string or a number is refused, naming the section."""
    _refused(tmp_path, _set(BASELINE, section, value), section)


@pytest.mark.parametrize("dotted", ["colour", "robot.colour", "joints.damping", "reference.amplitdue",
                                    "controller.gains.Lambda5", "controller.gains.gamma1", "simulation.solver",
                                    "initial_state.ddq", "controller.theta_hat0.theta5"])
def test_unknown_keys_are_named(tmp_path, dotted):
    """A key that does not exist is named with the keys that do."""
    err = _refused(tmp_path, _set(BASELINE, dotted, 1.0), dotted)
    assert "unknown key" in str(err) and "expected one of" in str(err)


def test_misspelt_key_gets_a_suggestion(tmp_path):
    """A near-miss of a real key says which one was probably meant."""
    err = _refused(tmp_path, _set(BASELINE, "reference.amplitdue", 1.0), "reference.amplitdue")
    assert "did you mean 'amplitude'" in str(err)


@pytest.mark.parametrize("dotted", ["robot", "joints", "joints.stiffness", "joints.motor_inertia", "reference",
                                    "reference.amplitude", "reference.frequency", "controller", "controller.gains",
                                    "controller.gains.Lambda1", "controller.gains.tau2", "controller.gains.eta4"])
def test_missing_required_keys(tmp_path, dotted):
    """A required key that is left out is named as missing."""
    err = _refused(tmp_path, _delete(BASELINE, dotted), dotted)
    assert "missing" in str(err)


@pytest.mark.parametrize("name", ["../x", "/abs/path", "a/b", "a\\b", ".hidden", "..", ".", "", "x" * 101,
                                  "tab\there", "nul\0", ["a", "b"], 5, None, {"a": 1}, "new\nline"], ids=repr)
def test_names_that_are_not_folder_names(tmp_path, name):
    """An experiment name that would leave --out, hide, or is not a string is refused."""
    data = _set(BASELINE, "name", name)
    if name is None:
        data["name"] = None
        path, exp = _load(tmp_path, data)  # no name: the file's stem
        assert exp.name == "hostile"
        return
    _refused(tmp_path, data, "name")


@pytest.mark.parametrize("robot, key", [
    ({"name": ["a", "b"]}, "robot.name"), ({"name": "u" * 300}, "robot.name"), ({"name": "a/b"}, "robot.name"),
    ({"name": 5}, "robot.name"), ({"urdf": 5}, "robot.urdf"), ({"urdf": ""}, "robot.urdf"),
    ({"urdf": "missing.urdf"}, "robot.urdf"), ({}, "robot"), ({"name": "ur5", "urdf": "x.urdf"}, "robot"),
    ({"name": "ur5", "gravity": [0, 0]}, "robot.gravity"), ({"name": "ur5", "gravity": "down"}, "robot.gravity"),
    ({"name": "ur5", "gravity": [0, 0, float("nan")]}, "robot.gravity"),
    ({"name": "ur5", "locked_joints": "wrist"}, "robot.locked_joints"),
    ({"name": "ur5", "locked_joints": [1]}, "robot.locked_joints"),
    ({"name": "ur5", "locked_joints": ["a", "a"]}, "robot.locked_joints"),
    ({"name": "ur5", "locked_joints": ["a"], "locked_positions": [0, 1]}, "robot"),
], ids=repr)
def test_robot_section(tmp_path, robot, key):
    """Robot names, URDF paths, gravity and locked joints of the wrong form are refused by key."""
    _refused(tmp_path, _set(BASELINE, "robot", robot), key)


@pytest.mark.parametrize("key, value", [
    ("joints.stiffness", [100.0, 100.0, 100.0]), ("joints.motor_inertia", [0.1]),
    ("reference.amplitude", [1.0, 1.0, 1.0]), ("reference.offset", [0.0]), ("initial_state.q", [0.0, 0.0, 0.0]),
    ("initial_state.q_m", [0.0]), ("controller.gains.Lambda1", [1.0, 2.0, 3.0]),
    ("controller.gains.Gamma1", [1e-5] * 5), ("controller.gains.Gamma2", [1e-5] * 3),
    ("controller.gains.eta1", [1e-4, 1e-4]), ("controller.gains.tau1", [1e-3] * 3),
])
def test_lengths_are_checked_against_the_arm(tmp_path, key, value):
    """A vector whose length does not fit the arm (2 joints, 6 base parameters) names the key and the size."""
    err = _refused(tmp_path, _set(BASELINE, key, value), key, build_too=True)
    assert "entries" in str(err)


@pytest.mark.parametrize("estimate, key", [
    ({"fraction": -0.1}, "controller.theta_hat0.fraction"), ({"fraction": "half"}, "controller.theta_hat0.fraction"),
    ({"fraction": 0.5, "theta1": [0.0] * 6}, "controller.theta_hat0"), ({"theta1": [0.0] * 6}, "controller.theta_hat0"),
    ({}, "controller.theta_hat0"), ([0.5], "controller.theta_hat0"),
    ({"theta1": [0.0] * 5, "theta2": 0.0, "theta3": 0.0, "theta4": 0.0}, "controller.theta_hat0.theta1"),
    ({"theta1": [0.0] * 6, "theta2": [0.0] * 3, "theta3": 0.0, "theta4": 0.0}, "controller.theta_hat0.theta2"),
], ids=repr)
def test_initial_estimates(tmp_path, estimate, key):
    """θ̂(0) as a negative fraction, both forms, a partial set or wrong lengths is refused by key."""
    _refused(tmp_path, _set(BASELINE, "controller.theta_hat0", estimate), key, build_too=True)


@pytest.mark.parametrize("gain, key", [
    ({"schedule": "cos", "amplitude": 1.0}, "controller.gains.Gamma1.schedule"),
    ({"schedule": "sin"}, "controller.gains.Gamma1.amplitude"),
    ({"schedule": "sin", "amplitude": -1.0}, "controller.gains.Gamma1.amplitude"),
    ({"schedule": "sin", "amplitude": 1.0, "omega": "fast"}, "controller.gains.Gamma1.omega"),
    ({"schedule": "sin", "amplitude": 1.0, "period": 2.0}, "controller.gains.Gamma1.period"),
    ({"amplitude": 1.0}, "controller.gains.Gamma1.schedule"),
], ids=repr)
def test_gain_schedules(tmp_path, gain, key):
    """A gain schedule with an unknown form or a bad field is refused by key."""
    _refused(tmp_path, _set(BASELINE, "controller.gains.Gamma1", gain), key)


@pytest.mark.parametrize("suggest, key", [
    ({"bandwidth": -1.0}, "controller.gains.suggest.bandwidth"), ({"ratio": 0.5}, "controller.gains.suggest"),
    ({"drift_fraction": 2.0}, "controller.gains.suggest"), ({"bandwith": 10.0}, "controller.gains.suggest.bandwith"),
    ("fast", "controller.gains.suggest"),
], ids=repr)
def test_suggested_gains_options(tmp_path, suggest, key):
    """``gains: {suggest: ...}`` with a bad or unknown option is refused by key."""
    _refused(tmp_path, _set(BASELINE, "controller.gains", {"suggest": suggest}), key)


def test_suggest_beside_explicit_gains_is_refused(tmp_path):
    """``suggest`` mixed with explicit gains is ambiguous."""
    _refused(tmp_path, _set(BASELINE, "controller.gains.suggest", {"bandwidth": 10.0}), "controller.gains")


@pytest.mark.parametrize("sim, key", [
    ({"output_rate": 1e12}, "simulation"), ({"mode": "sampled", "sample_rate": 1e12}, "simulation"),
    ({"max_step": 0.0}, "simulation.max_step"), ({"max_wall_time": -1.0}, "simulation.max_wall_time"),
    ({"divergence_limit": 0}, "simulation.divergence_limit"), ({"plant_substep": "small"}, "simulation.plant_substep"),
], ids=repr)
def test_simulation_bounds(tmp_path, sim, key):
    """Work too large to allocate or run, and non-positive limits, are refused before anything runs."""
    _refused(tmp_path, _set(BASELINE, "simulation", {**BASELINE["simulation"], **sim}), key)


# -- hostile YAML ---------------------------------------------------------------------------------

def _bomb(levels: int = 9) -> str:
    lines = ['a0: &a0 ["lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol"]']
    for i in range(1, levels):
        lines.append(f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 9) + "]")
    return "\n".join(lines) + f"\nname: *a{levels - 1}\n"


HOSTILE_TEXTS = {
    "alias bomb": _bomb(),
    "alias bomb in gains": yaml.safe_dump(_baseline()) + "\n" + _bomb().replace("name:", "description:"),
    "deep nesting": "[" * 3000 + "]" * 3000,
    "deep mapping": "".join(f"{' ' * i}k{i}:\n" for i in range(60)) + " " * 60 + "v: 1\n",
    "python tag": "robot: !!python/object/apply:os.system ['echo pwned']\n",
    "binary tag": "robot: !!binary aGVsbG8=\n",
    "unclosed": "robot: [unclosed\n",
    "tab indent": "robot:\n\t urdf: x\n",
    "empty": "",
    "only comment": "# nothing\n",
    "a list": "- robot\n- joints\n",
    "a number": "42\n",
    "a string": "hello\n",
    "integer key": "1: 2\n",
    "null key": "null: 2\n",
    "bool key": "yes: 2\n",
    "unhashable key": "? [a, b]\n: 1\n",
    "duplicate anchor use": "x: *undefined\n",
    "huge integer": "joints: {stiffness: " + "9" * 5000 + "}\n",
    "control characters": "robot: \x07\n",
    "two documents": "a: 1\n---\nb: 2\n",
}


@pytest.mark.parametrize("label", list(HOSTILE_TEXTS))
def test_hostile_yaml_is_one_line_and_cheap(tmp_path, label):
    """Hostile YAML is refused with one line naming the file, never echoed whole, and within a bound on this
    process's CPU time (not the wall clock: other work on the machine does not count; an alias bomb that were
    expanded would take far more)."""
    path = tmp_path / "hostile.yaml"
    path.write_text(HOSTILE_TEXTS[label])
    start = time.process_time()  # this process's CPU time: the work done, whatever else runs on the machine
    with pytest.raises(ConfigError) as info:
        load_experiment(path)
    assert time.process_time() - start < 60.0  # a guard against an expansion, with room for a CPU 3-4x slower
    message = str(info.value)
    assert "\n" not in message and len(message) < 400 and str(path) in message


@pytest.mark.parametrize("data", [b"\xff\xfe\x00garbage", b"robot: \x80\x81\n", bytes(range(256)),
                                  b"\x00" * 100, b"PK\x03\x04" + b"\x00" * 50], ids=["utf16ish", "latin1", "all-bytes",
                                                                                   "nuls", "zip"])
def test_binary_files_are_refused(tmp_path, data):
    """A binary or non-UTF-8 file is refused as not a text file."""
    path = tmp_path / "binary.yaml"
    path.write_bytes(data)
    with pytest.raises(ConfigError, match="binary.yaml: not"):
        load_experiment(path)


def test_huge_file_is_refused_unread(tmp_path):
    """A file over 1 MiB is refused by its size."""
    path = tmp_path / "big.yaml"
    path.write_text("# " + "x" * (2 << 20) + "\n")
    with pytest.raises(ConfigError, match="bytes, expected at most"):
        load_experiment(path)


@pytest.mark.parametrize("target", ["", "paper/nope", "../../etc/passwd", "\0", "x" * 5000])
def test_config_names_that_do_not_exist(target):
    """A config that is neither a file nor a bundled name lists the bundled ones (or says what is wrong)."""
    with pytest.raises(ConfigError) as info:
        load_experiment(target)
    assert "\n" not in str(info.value) and len(str(info.value)) < 2000


def test_a_folder_is_not_a_config(tmp_path):
    """A folder given as a config says it is a folder."""
    with pytest.raises(ConfigError, match="is a folder"):
        load_experiment(tmp_path)


# -- extends ---------------------------------------------------------------------------------------

def test_extends_lays_a_file_over_another(tmp_path):
    """A file that extends the baseline states only what differs, and its URDF is found from the base file."""
    child = tmp_path / "child.yaml"
    child.write_text("extends: paper/baseline\nname: child\ncontroller: {theta_hat0: {fraction: 0.3}}\n")
    exp = load_experiment(child)
    base = load_experiment("paper/baseline")
    assert exp.name == "child" and exp.theta_hat0.fraction == 0.3
    assert exp.config.controller.gains == base.config.controller.gains
    assert exp.robot == base.robot


@pytest.mark.parametrize("text, match", [
    ("extends: self.yaml\n", "extends itself"),
    ("extends: nowhere.yaml\n", "extends: nowhere.yaml: no such file"),
    ("extends: [a, b]\n", "extends: expected a config file"),
])
def test_extends_errors(tmp_path, text, match):
    """A missing, self-referencing or malformed ``extends`` is refused naming the key."""
    path = tmp_path / "self.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError, match=match):
        load_experiment(path)


def test_extends_cycle_of_two(tmp_path):
    """Two files extending each other are a cycle, named."""
    (tmp_path / "a.yaml").write_text("extends: b.yaml\n")
    (tmp_path / "b.yaml").write_text("extends: a.yaml\n")
    with pytest.raises(ConfigError, match="extends itself through a.yaml -> b.yaml -> a.yaml"):
        load_experiment(tmp_path / "a.yaml")


# -- --set ----------------------------------------------------------------------------------------

@pytest.mark.parametrize("assignment, key", [
    ("simulation.duration=abc", "simulation.duration"), ("simulation.duration=-1", "simulation.duration"),
    ("joints.stiffness=[1, two]", "joints.stiffness"), ("controller.gains.Lambda9=1", "controller.gains.Lambda9"),
    ("reference.amplitude=.nan", "reference.amplitude"), ("name=../escape", "name"),
])
def test_bad_set_values_are_blamed_on_the_command_line(assignment, key):
    """A bad value given with --set names --set, not the config file it was laid over."""
    with pytest.raises(ConfigError) as info:
        load_experiment("paper/baseline", parse_assignment(assignment))
    assert str(info.value).startswith("--set: ") and key in str(info.value)
    assert "baseline.yaml" not in str(info.value)


@pytest.mark.parametrize("text", ["novalue", "=1", "a..b=1", ".a=1", "a.=1", "x=[unclosed",
                                  "x=" + "[" * 200 + "]" * 200])
def test_malformed_set_assignments(text):
    """A --set that is not KEY=VALUE (or whose value is not YAML) is one line naming --set."""
    with pytest.raises(ConfigError) as info:
        parse_assignment(text)
    assert str(info.value).startswith("--set") and "\n" not in str(info.value)


def test_errors_name_the_file_of_the_layer_that_wrote_the_value(tmp_path):
    """A bad value in the file a config extends is blamed on that file, not on the one that extends it."""
    parent = _set(BASELINE, "controller.gains.Lambda2", -1.0)
    (tmp_path / "parent.yaml").write_text(yaml.safe_dump(parent))
    (tmp_path / "child.yaml").write_text("extends: parent.yaml\nname: child\n")
    with pytest.raises(ConfigError) as info:
        load_experiment(tmp_path / "child.yaml")
    assert info.value.source == str(tmp_path / "parent.yaml") and info.value.key == "controller.gains.Lambda2"
    (tmp_path / "child.yaml").write_text("extends: parent.yaml\nname: child\ncontroller: {gains: {Lambda2: 5.0}}\n")
    assert load_experiment(tmp_path / "child.yaml").config.controller.gains.Lambda2 == 5.0  # the child's value wins


def test_unicode_digits_are_not_numbers(tmp_path):
    """Digits of other scripts (Arabic-Indic, full-width) are not read as numbers."""
    for text in ("٦٠", "６０"):
        _refused(tmp_path, _set(BASELINE, "controller.gains.Lambda1", text), "controller.gains.Lambda1")


def test_duplicate_keys_are_refused(tmp_path):
    """A key given twice in one mapping is refused (YAML would silently keep the last)."""
    path = tmp_path / "dup.yaml"
    path.write_text(yaml.safe_dump(BASELINE) + "simulation: {duration: 1.0}\n")
    with pytest.raises(ConfigError, match="'simulation' is given twice"):
        load_experiment(path)


@pytest.mark.parametrize("key", ["controller.gains.Lambda1", "joints.stiffness", "initial_state.q",
                                 "controller.theta_hat0.fraction", "controller.gains.tau1", "joints.motor_inertia"])
def test_numbers_beyond_any_physical_size_are_refused(tmp_path, key):
    """A finite number over 1e100 (1e300 gains, stiffness, times) is refused, not run into a divergence at t = 0."""
    err = _refused(tmp_path, _set(BASELINE, key, 1e300), key)
    assert "magnitude at most 1e+100" in str(err)


# -- the loop sections' integers and sizes ----------------------------------------------------------
def _sampled(**sections) -> dict:
    data = _set(BASELINE, "simulation", {**BASELINE["simulation"], "mode": "sampled", "sample_rate": 1000.0})
    return {**data, **sections}


@pytest.mark.parametrize("samples", [0, -1, 1001, 10**9, 2**62, 2**62 + 1, 10**400, 1.5, "1e9", "many", True, None,
                                     float("nan"), float("inf"), [1], {"a": 1}], ids=repr)
def test_delay_samples_are_bounded(tmp_path, samples):
    """delay.samples beyond 1,000 (2^62 used to pass and end in std::bad_alloc) or not an integer: refused naming
    the key and the range, before anything is built."""
    error = _refused(tmp_path, _sampled(delay={"samples": samples}), "delay.samples", build_too=True)
    assert "[1, 1,000]" in str(error), error


@pytest.mark.parametrize("samples", [1, 7, 1000, 1e3, "1e3"], ids=repr)
def test_delay_samples_in_range_build(tmp_path, samples):
    """A delay of 1 to 1,000 samples (YAML 1.1's 1e3 too) builds a sampled loop with that delay."""
    from fjdsc.experiment.build import build

    path, exp = _load(tmp_path, _sampled(delay={"samples": samples}))
    assert build(exp).effects.delay == int(float(samples))


@pytest.mark.parametrize("seed", [-1, 2**62 + 1, 10**400, 1.5, "a", True, float("nan"), "1e30"], ids=repr)
def test_sensor_seeds_are_bounded(tmp_path, seed):
    """sensors.seed outside [0, 2^62] or not an integer: refused naming the key and the range."""
    error = _refused(tmp_path, _sampled(sensors={"seed": seed}), "sensors.seed", build_too=True)
    assert "[0, 2^62]" in str(error), error


@pytest.mark.parametrize("counts", [0.5, 0, -4096, [4096, 0.25], 1e200, float("inf"), "many"], ids=repr)
def test_encoder_counts_are_at_least_one(tmp_path, counts):
    """sensors.encoder counts below one a revolution (or not numbers) are refused naming the key."""
    _refused(tmp_path, _sampled(sensors={"encoder": {"link_counts": counts}}), "sensors.encoder.link_counts",
             build_too=True)


def test_a_list_entry_past_the_magnitude_bound_says_so(tmp_path):
    """An entry of 1e200 in a list is refused with the bound named, not just 'expected a positive number'."""
    error = _refused(tmp_path, _sampled(sensors={"encoder": {"motor_counts": [4096, "1e200"]}}),
                     "sensors.encoder.motor_counts", build_too=True)
    assert "magnitude at most 1e+100" in str(error), error


@pytest.mark.parametrize("inertia", [[-1, 0, 0, -1, 0, -1], [1, 5, 0, 1, 0, 1]], ids=repr)
def test_a_payload_inertia_that_no_body_has_is_refused(tmp_path, inertia):
    """A payload inertia that is not positive semi-definite (Pinocchio's RuntimeError before) names its key."""
    data = _set(BASELINE, "mismatch", {"payload": {"frame": "link2", "mass": 0.5, "inertia": inertia}})
    error = _refused(tmp_path, data, "mismatch.payload.inertia", build_too=True)
    assert "positive semi-definite" in str(error), error
