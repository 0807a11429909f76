"""What one controller's law costs, measured the same way for every controller in one process.

Three figures, each per evaluation of the law u, ẋ_c = law(t, x_c, y, ref):

- ``graph_ops``: the operations of the law's symbolic graph (CasADi SX instructions, with the
  measurement and the reference as inputs): how much arithmetic the law is, independent of machine
  and load; the size of "simpler";
- ``graph_eval_us``: CPU time of one evaluation of that graph in CasADi's virtual machine, the same
  evaluator for every law, timed over a batch of samples (``Function.map``), so Python's call
  overhead is not counted;
- ``law_cpu_us`` and ``step_cpu_us``: CPU time of ``Controller.law`` (numpy and Pinocchio, as
  written) and of ``Controller.step`` (the user's call, which the DSC runs as compiled C), timed on a
  run's own samples after one untimed call.

CPU times come from ``time.process_time``: less sensitive to other load than wall time, but still
machine-dependent; compare them within one table, not across machines.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from fjdsc.controllers.base import Measurement, ReferenceSample
from fjdsc.errors import FjdscError, SimulationError
from fjdsc.simulation.result import Result

#: Samples timed per controller.
SAMPLES = 300
#: Repeats of the batched graph evaluation (the median is kept).
REPEATS = 5


@dataclass(frozen=True)
class LawCost:
    """Cost of one law evaluation (None where it could not be measured).

    Attributes:
        state_size: length of the controller's internal state x_c.
        graph_ops: instructions of the law's CasADi graph.
        graph_eval_us: CPU time of one graph evaluation in CasADi's virtual machine [µs].
        law_cpu_us: CPU time of one ``Controller.law`` call (numpy) [µs].
        step_cpu_us: CPU time of one ``Controller.step`` call [µs].
    """

    state_size: int
    graph_ops: int | None = None
    graph_eval_us: float | None = None
    law_cpu_us: float | None = None
    step_cpu_us: float | None = None


def _samples(setup, result: Result, count: int) -> list[tuple]:
    """(t, q, q̇, q_m, q̇_m, reference) at the run's first ``count + 1`` output samples."""
    return [(float(result.t[i]), result.q[i], result.dq[i], result.q_m[i], result.dq_m[i],
             setup.reference.sample(float(result.t[i]))) for i in range(count + 1)]


def law_graph(controller, plant):
    """The law as a CasADi function (t, x_c, q, q̇, q_m, q̇_m, q_d, q̇_d, q̈_d) -> (u, ẋ_c)."""
    import casadi as ca

    from fjdsc.model.symbolic import SymbolicRigidModel

    n = plant.n
    t, xc = ca.SX.sym("t"), ca.SX.sym("x_c", controller.state_size)
    y = Measurement(*(ca.SX.sym(name, n) for name in ("q", "dq", "q_m", "dq_m")))
    ref = ReferenceSample(*(ca.SX.sym(name, n) for name in ("q_d", "dq_d", "ddq_d")))
    sig = controller.symbolic_signals(t, xc, y, ref, SymbolicRigidModel(plant.rigid.model))
    return ca.Function("law", [t, xc, *y, *ref], [sig.u, sig.dx])


def _graph_cost(setup, result: Result, rows: list[tuple]) -> tuple[int | None, float | None]:
    ctrl = setup.controller
    try:
        f = law_graph(ctrl, setup.plant)
    except SimulationError:  # no symbolic law (``Controller.symbolic_signals``' default)
        return None, None
    count = len(rows)
    batch = f.map(count)
    states = np.asarray(result.controller_state[:count], dtype=float).T.reshape(ctrl.state_size, count)
    args = [np.array([r[0] for r in rows])[None, :], states]
    args += [np.column_stack([r[i] for r in rows]) for i in range(1, 5)]
    args += [np.column_stack([r[5][i] for r in rows]) for i in range(3)]
    batch(*args)  # untimed: first call
    times = []
    for _ in range(REPEATS):
        start = time.process_time()
        batch(*args)
        times.append(time.process_time() - start)
    return int(f.n_instructions()), 1e6 * float(np.median(times)) / count


def _python_cost(ctrl, rows: list[tuple], call) -> float | None:
    """Mean CPU time of ``call`` over the rows after the first [µs]; the calls before a refusal count (a
    law replayed open-loop at the output rate may blow up), None when fewer than 10 were made."""
    ctrl.reset()
    made, start = 0, None
    try:
        call(0, rows[0])
        start = time.process_time()
        for i, row in enumerate(rows[1:], start=1):
            call(i, row)
            made += 1
    except FjdscError:
        pass
    finally:
        spent = time.process_time() - start if start is not None else 0.0
        ctrl.reset()
    return 1e6 * spent / made if made >= 10 else None


def law_cost(setup, result: Result, samples: int = SAMPLES) -> LawCost:
    """The cost figures of ``setup.controller`` on the run's first output samples.

    Args:
        setup: the experiment's objects (``fjdsc.experiment.build.Setup``).
        result: its run; its samples (and the controller's states along it) are the inputs timed.
        samples: how many samples are timed.
    """
    ctrl = setup.controller
    count = min(samples, len(result.t) - 1)
    if count < 10:
        return LawCost(ctrl.state_size)
    rows = _samples(setup, result, count)
    ops, graph_us = _graph_cost(setup, result, rows)
    states = np.asarray(result.controller_state, dtype=float)

    def law(i: int, row: tuple) -> None:  # x_c as it was at that sample of the run
        ctrl.law(row[0], states[i], Measurement(*row[1:5]), ReferenceSample(*row[5]))

    def step(i: int, row: tuple) -> None:
        ctrl.step(*row[:5], reference=row[5])

    return LawCost(ctrl.state_size, ops, graph_us, _python_cost(ctrl, rows, law), _python_cost(ctrl, rows, step))
