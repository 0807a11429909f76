"""How the law reaches the rigid model: the calls one evaluation of the DSC makes, counted.

The paper's claim that its controller is simpler rests on the law using the model only through the
regressor Y(q, q̇, v1, a1) of eq. (13). ``count_law_calls`` builds a twin of the run's controller on a
``CountingModel`` (the model is injected where the controller is made, ``AdaptiveDSC(rigid=...)``),
evaluates the law once on it, and reads the counts; the run's own controller is not touched.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from fjdsc.controllers import AdaptiveDSC
from fjdsc.controllers.base import Measurement, ReferenceSample
from fjdsc.experiment.build import Setup
from fjdsc.model.rigid import RigidModel
from fjdsc.simulation.result import Result

#: RigidModel methods that evaluate D, C, G or the dynamics directly (not through the regressor).
DYNAMICS_METHODS = ("inertia", "coriolis", "gravity", "forward_dynamics", "inverse_dynamics")


@dataclass(frozen=True)
class LawCount:
    """Calls into the rigid model during one evaluation of the control law.

    Attributes:
        regressor: calls of Y(q, q̇, v1, a1).
        model: calls of D(q), C(q, q̇), G(q), forward or inverse dynamics.
    """

    regressor: int
    model: int


class CountingModel:
    """A RigidModel that counts the calls of each of its methods, by name (``calls``)."""

    def __init__(self, model: RigidModel) -> None:
        self._model = model
        self.calls: dict[str, int] = {}

    def __getattr__(self, name: str) -> Any:
        attr = getattr(self._model, name)
        if not callable(attr):
            return attr

        def counted(*args: Any, **kwargs: Any) -> Any:
            self.calls[name] = self.calls.get(name, 0) + 1
            return attr(*args, **kwargs)

        return counted

    def count(self, kept: Callable[[str], bool]) -> int:
        """Calls of the methods whose name ``kept`` accepts."""
        return sum(n for name, n in self.calls.items() if kept(name))


def count_law_calls(setup: Setup, result: Result, index: int = -1) -> LawCount | None:
    """Calls into the rigid model made by one evaluation of the control law.

    The law of a twin of ``setup.controller``, made on a ``CountingModel`` of its rigid model, is
    evaluated at sample ``index`` of the run. Every method whose name starts with ``regressor`` is one
    evaluation of Y(q, q̇, v1, a1).

    Args:
        setup: the experiment's objects.
        result: its run (for a state to evaluate the law at).
        index: which sample.

    Returns:
        The counts, or None when the controller is not the paper's adaptive DSC.
    """
    ctrl = setup.controller
    if type(ctrl) is not AdaptiveDSC:
        return None
    if ctrl.rigid is None:  # an AdaptiveDSC is always made from its arm's rigid model
        raise TypeError("the adaptive DSC has no rigid model to count its law's operations on")
    model = CountingModel(ctrl.rigid)
    twin = AdaptiveDSC(model, ctrl.base, ctrl.gains, ctrl.theta_hat0, ctrl.reference,  # type: ignore[arg-type]
                       ctrl.projection)
    t = float(result.t[index])
    y = Measurement(result.q[index], result.dq[index], result.q_m[index], result.dq_m[index])
    twin.law(t, result.controller_state[index], y, ReferenceSample(*setup.reference.sample(t)))
    return LawCount(model.count(lambda name: name.startswith("regressor")),
                    model.count(lambda name: name in DYNAMICS_METHODS))
