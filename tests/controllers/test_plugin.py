"""A controller added in one module and one line: its class, section and ``TYPE`` here, one entry in ``MODULES``.

The controller is a motor-side PD with gravity feed-forward, written against the public interface only
(``Controller``, ``ControllerType``, ``Section``). Once registered, a YAML config names it, ``fjdsc.run``
runs it, the run's config.yaml records it, and ``compare`` lists and runs it.
"""

from __future__ import annotations

import copy
from typing import Literal

import numpy as np
import pytest
import yaml

import fjdsc
from fjdsc.compare.run import compare, compared_kinds
from fjdsc.controllers import (
    Controller,
    LawOutput,
    Measurement,
    ReferenceSample,
    plugin,
)
from fjdsc.controllers.plugin import BuildContext, ControllerType
from fjdsc.errors import ConfigError, SimulationError
from fjdsc.runs.files import resolved_config
from fjdsc.schema_types.section import Section
from fjdsc.schema_types.values import PositiveNumber


class MotorPD(Controller):
    """u = Kp (q_d − q_m) + Kd (q̇_d − q̇_m) + G(q_d): no internal state (Kp [N.m/rad], Kd [N.m.s/rad])."""

    state_size = 0

    def __init__(self, rigid, Kp: float, Kd: float, reference=None) -> None:
        self.rigid, self.n, self.Kp, self.Kd = rigid, rigid.n, Kp, Kd
        super().__init__(reference)

    def initial_state(self, t: float, y: Measurement, ref: ReferenceSample) -> np.ndarray:
        return np.zeros(0)

    def law(self, t: float, x: np.ndarray, y: Measurement, ref: ReferenceSample) -> LawOutput:
        u = self.Kp * (ref.q_d - y.q_m) + self.Kd * (ref.dq_d - y.dq_m) + self.rigid.gravity(ref.q_d)
        return LawOutput(u, np.zeros(0))

    def advance(self, x: np.ndarray, out: LawOutput, h: float) -> np.ndarray:
        return x

    def gains_used(self) -> dict[str, float]:
        return {"Kp": self.Kp, "Kd": self.Kd}


class MotorPDSection(Section):
    """``controller`` of type ``motor_pd``: its two gains."""

    type: Literal["motor_pd"]
    Kp: PositiveNumber = 200.0
    Kd: PositiveNumber = 5.0


def build_motor_pd(ctx: BuildContext, section: MotorPDSection) -> tuple[MotorPD, dict]:
    controller = MotorPD(ctx.rigid, section.Kp, section.Kd, ctx.reference)
    return controller, controller.gains_used()


TYPE = ControllerType("motor_pd", MotorPDSection, build_motor_pd, "model_based", MotorPD)


@pytest.fixture
def registered(monkeypatch):
    """The one line: this module appended to ``MODULES``."""
    monkeypatch.setattr(plugin, "MODULES", plugin.MODULES + (__name__,))


@pytest.fixture
def config_file(tmp_path):
    """The paper's baseline with ``controller: {type: motor_pd, Kp: 150}``, 0.2 s on the scipy engine."""
    data = copy.deepcopy(fjdsc.load_experiment("paper/baseline").raw)
    data["controller"] = {"type": "motor_pd", "Kp": 150.0}
    data["simulation"] = {"duration": 0.2, "engine": "scipy", "output_rate": 200.0}
    data.pop("name", None)
    path = tmp_path / "motor_pd.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_an_unregistered_type_is_refused(config_file):
    """Without its line in MODULES the type is unknown to the schema (so the test below can fail)."""
    with pytest.raises(ConfigError, match=r"controller.type: unknown value 'motor_pd'"):
        fjdsc.load_experiment(config_file)


def test_a_registered_type_loads_runs_and_is_compared(registered, config_file, tmp_path):
    """Registered, the type is in the schema, built through its record, run by fjdsc.run and listed by compare."""
    exp = fjdsc.load_experiment(config_file)
    assert isinstance(exp.config.controller, MotorPDSection) and exp.config.controller.Kd == 5.0
    setup = fjdsc.build(exp)
    assert isinstance(setup.controller, MotorPD) and setup.controller.Kp == 150.0
    result, metrics = fjdsc.run(setup)
    assert not result.diverged and np.all(np.isfinite(metrics.max_abs_error))
    y = Measurement(result.q[0], result.dq[0], result.q_m[0], result.dq_m[0])
    np.testing.assert_allclose(result.u[0], setup.controller.law(0.0, np.zeros(0), y,
                                                                 ReferenceSample(*setup.reference.sample(0.0))).u)
    assert resolved_config(setup)["controller"] == {"type": "motor_pd", "Kp": 150.0, "Kd": 5.0}

    assert compared_kinds(exp)[-1] == "motor_pd"
    outcome = compare(exp, kinds=["motor_pd", "computed_torque_rigid"], out_dir=tmp_path / "cmp", plots=False)
    rows = {r.controller: r for r in outcome.rows}
    assert rows["motor_pd"].status == "ok" and rows["motor_pd"].graph_ops is None  # no symbolic law declared
    assert rows["computed_torque_rigid"].status == "ok"


def test_the_contract_has_defaults_that_say_none(paper_arm):
    """What a controller does not declare has a default: no clip, no projection, no gains, no symbolic law."""
    bare = MotorPD(paper_arm, 1.0, 1.0)
    x = object()
    assert bare.symbolic_clipped(x) is x and bare.projection is None and Controller.rigid is None
    assert Controller.gains_used(bare) == {} and bare.graph_ignored == ()
    with pytest.raises(SimulationError, match="MotorPD has no symbolic law; use simulation.engine: scipy"):
        bare.symbolic_signals(0.0, None, None, None, None)
    with pytest.raises(SimulationError, match="MotorPD declares no advance factors"):
        bare.advance_factors(1e-3)
