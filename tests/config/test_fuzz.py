"""Property-based fuzzing of the config loader and ``build``: nothing but fjdsc's own errors escape.

Each example takes the paper's baseline and replaces a few values (anywhere in the
tree, including new keys) by arbitrary YAML-like data; loading and building must
then either succeed or raise a ``FjdscError`` with a one-line message.
"""

from __future__ import annotations

import copy
import warnings

import yaml
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from fjdsc._resources import configs_dir, urdf_dir
from fjdsc.config import parse_experiment
from fjdsc.errors import FjdscError, FjdscWarning
from fjdsc.experiment.build import build

BASELINE = yaml.safe_load((configs_dir() / "paper" / "baseline.yaml").read_text())
BASELINE["robot"]["urdf"] = str(urdf_dir() / "two_link_fj.urdf")
BASELINE["simulation"]["duration"] = 0.01

scalars = st.one_of(
    st.none(), st.booleans(), st.integers(min_value=-(10**30), max_value=10**30), st.integers(),
    st.floats(allow_nan=True, allow_infinity=True), st.floats(min_value=1e-6, max_value=1e3),
    st.text(max_size=12), st.sampled_from(["1e-3", "2.0e4", ".inf", "sin", "BDF", "sampled", "ur5", "two_link_fj", ""]),
)
#: Values of the right kind but perhaps the wrong size or range, so that many examples reach ``build``.
plausible = st.one_of(
    st.floats(min_value=1e-4, max_value=1e3),
    st.lists(st.floats(min_value=-3.0, max_value=300.0), min_size=1, max_size=7),
    st.just([1.0, 1.0]), st.just(0.0),
    st.sampled_from([{"fraction": 0.5}, {"suggest": {}}, {"suggest": {"bandwidth": 15.0}},
                     {"schedule": "sin", "amplitude": 1e-4}]),
)
arbitrary = st.recursive(scalars, lambda inner: st.one_of(st.lists(inner, max_size=4),
                                                       st.dictionaries(st.text(max_size=8), inner, max_size=3)),
                         max_leaves=8)
values = st.one_of(plausible, plausible, arbitrary)


def _paths(tree, prefix=()):
    """Every key path of a nested dict (the places a mutation may land)."""
    for key, value in tree.items():
        yield prefix + (key,)
        if isinstance(value, dict):
            yield from _paths(value, prefix + (key,))


PATHS = list(_paths(BASELINE)) + [("controller", "gains", "suggest"), ("disturbance",), ("extra",),
                                  ("robot", "name"), ("controller", "theta_hat0", "theta1")]


@st.composite
def mutated_configs(draw):
    data = copy.deepcopy(BASELINE)
    for _ in range(draw(st.integers(min_value=1, max_value=3))):
        path = draw(st.sampled_from(PATHS))
        node = data
        for key in path[:-1]:
            if not isinstance(node.get(key), dict):
                node[key] = {}
            node = node[key]
        if draw(st.booleans()) and path[-1] in node and len(path) > 1:
            del node[path[-1]]
        else:
            node[path[-1]] = copy.deepcopy(draw(values))  # a later change must not edit a drawn value
    return data


@settings(max_examples=1000, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mutated_configs())
def test_loader_and_build_raise_only_fjdsc_errors(data):
    """1,000 mutated configs: each loads and builds, or fails with one line of fjdsc's own error."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FjdscWarning)
        try:
            exp = parse_experiment(data)
            event("loaded")
            build(exp)
            event("built")
        except FjdscError as e:
            assert "\n" not in str(e) and 0 < len(str(e)) < 1000


def _value_at(tree: dict, path: tuple) -> object:
    for key in path:
        tree = tree[key]
    return tree


#: The baseline's values (not its sections): where a value of the right kind may go.
LEAVES = [path for path in _paths(BASELINE) if not isinstance(_value_at(BASELINE, path), dict)]


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.tuples(st.sampled_from(LEAVES), plausible), min_size=1, max_size=3))
def test_build_with_values_of_the_right_kind(changes):
    """300 configs whose leaves get numbers and lists of plausible kind but any size: build or a one-line error."""
    data = copy.deepcopy(BASELINE)
    for path, value in changes:
        node = data
        for key in path[:-1]:
            node = node[key]
        node[path[-1]] = value
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FjdscWarning)
        try:
            build(parse_experiment(data))
            event("built")
        except FjdscError as e:
            assert "\n" not in str(e) and 0 < len(str(e)) < 1000
