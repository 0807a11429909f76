"""What ``fjdsc compare`` shows: the printed table (header, aligned columns) and the joint figures (axes, styles)."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import to_hex

from fjdsc.compare.figures import PALETTE, error_limit, joint_figure
from fjdsc.compare.run import HEADERS, CompareOutcome, CompareRow, describe, table_rows
from fjdsc.simulation.result import Result, SolverStats


def _rows() -> list[CompareRow]:
    """Rows whose cells differ in width: a long name, a failure, a divergence, small and large figures."""
    return [
        CompareRow("adaptive_dsc", "ok", max_abs_error=[0.172, 0.12], steady_max_abs_error=[0.0118, 0.008],
                   rms_error=[0.017, 0.011], max_abs_torque=[12519.8, 3368.1], rms_torque=[284.4, 92.2],
                   max_abs_deflection=[8.86, 3.09], step_cpu_us=8.92),
        CompareRow("computed_torque_rigid", "diverged", "state left |x| <= 10000", max_abs_error=[7.85, 1.0],
                   steady_max_abs_error=[7.85, 1.0], rms_error=[2.0, 0.5], max_abs_torque=[8.82e4, 10.0],
                   rms_torque=[1e3, 1.0], max_abs_deflection=[1.0, 1.0], step_cpu_us=123.456),
        CompareRow("pd_gravity", "failed", "RuntimeError: planted"),
        CompareRow("rbf_nn_backstepping", "ok", max_abs_error=[0.38, 0.2], steady_max_abs_error=[0.121, 0.1],
                   rms_error=[0.1, 0.05], max_abs_torque=[365.0, 20.0], rms_torque=[50.0, 5.0],
                   max_abs_deflection=[0.5, 0.2], step_cpu_us=41.0),
    ]


def test_printed_table_has_a_header_and_aligned_columns():
    """describe() prints a header naming every column, a rule, and rows whose column boundaries all align:
    cut at the rule's column spans, every line gives back its cells."""
    rows = _rows()
    lines = describe(CompareOutcome(Path("runs/compare_x"), rows, {})).splitlines()
    header, rule, body = lines[0], lines[1], lines[2:-1]
    assert lines[-1].startswith("-> ")
    spans, start = [], 0
    for dashes in rule.split("  "):
        spans.append((start, start + len(dashes)))
        start += len(dashes) + 2
    assert all(set(d) == {"-"} for d in rule.split("  ")) and len(spans) == len(HEADERS) + 1
    assert len({len(line) for line in [header, rule, *body]}) == 1  # every line ends at the same column

    def cut(line: str) -> list[str]:
        assert all(line[b:b + 2].strip() == "" for _, b in spans[:-1])  # the gaps between columns are blank
        return [line[a:b].strip() for a, b in spans]

    assert cut(header) == [*HEADERS, "step [µs]"]
    expected = [list(cells) + [step] for cells, step in zip(table_rows(rows), ("8.92", "123", "—", "41"))]
    assert [cut(line) for line in body] == expected


def _result(error: float, diverged: bool = False, names=("joint1", "joint2")) -> Result:
    """A 1 s result whose error is error · sin(2πt) on every joint."""
    t = np.linspace(0.0, 1.0, 101)
    n = len(names)
    z = np.zeros((len(t), n))
    e = error * np.sin(2 * np.pi * t)[:, None] * np.ones(n)
    return Result(joint_names=list(names), t=t, q_d=z, dq_d=z, q=e, dq=z, q_m=z, dq_m=z, u=e * 10, spring_torque=z,
                  tau_ext=z, controller_state=np.zeros((len(t), 0)), theta_hat=np.zeros((len(t), 0)),
                  peak_abs_torque=np.zeros(n), stats=SolverStats("BDF"), diverged=diverged,
                  message="diverged" if diverged else "")


def test_error_axis_ignores_an_outlier_and_marks_it():
    """One controller's 3 rad error (or a diverged one) is clipped off the error axis, which spans the others; the
    clipped ones are marked in the legend; each controller has its own palette colour and line style; the title
    names the joint once."""
    results = {"adaptive_dsc": _result(0.17), "dsc_known": _result(0.25), "singular_perturbation": _result(0.3),
               "pd_gravity": _result(3.06), "computed_torque_rigid": _result(7.85, diverged=True),
               "rbf_nn_backstepping": _result(0.38)}
    fig = joint_figure(results, 0, "baseline")
    try:
        ax_e = fig.axes[0]
        low, high = ax_e.get_ylim()
        assert high == -low and 0.38 <= high <= 0.5  # the largest on-scale error, with a margin
        labels = [t.get_text() for t in fig.legends[0].get_texts()]
        assert [lb for lb in labels if "off scale" in lb] == [
            "pd_gravity (off scale, max |e| 3.06 rad)", "computed_torque_rigid (diverged, off scale, max |e| 7.85 rad)"]
        lines = ax_e.get_lines()
        assert len({to_hex(ln.get_color()) for ln in lines}) == len(results)
        assert {to_hex(ln.get_color()) for ln in lines} <= {to_hex(c) for c in PALETTE}
        assert len({str(ln.get_linestyle()) for ln in lines}) >= 4
        title = fig.legends[0].get_title().get_text()
        assert "joint joint" not in title and "joint1" in title
    finally:
        plt.close(fig)


def test_error_limit_keeps_every_controller_when_none_stands_out():
    """With errors of one size every controller is on scale; with every run diverged, the axis spans them all."""
    limit, off = error_limit({"a": 0.1, "b": 0.3, "c": 0.2}, set())
    assert off == set() and np.isclose(limit, 0.33)
    limit, off = error_limit({"a": 5.0, "b": 7.0}, {"a", "b"})
    assert off == set() and np.isclose(limit, 7.7)
