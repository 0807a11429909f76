"""``fjdsc check CONFIG``: can the arm follow the reference? Its limits against the URDF's, before any run.

Loads and builds each experiment as ``fjdsc run`` would (a bad config is the same one-line error, exit 2),
then prints, per joint, the range of q_d against the position limits, the peak |q̇_d| against the velocity
limit and the peak torque (rigid inverse dynamics along q_d, and the motor torque estimate τ_rigid + J q̈_d,
``fjdsc.experiment.feasibility``) against the effort limit, each with its margin in % (100 % = no use of the
range, 0 % = at the limit, negative = beyond). Every broken limit is also a ``fjdsc: warning:`` line.
Nothing is simulated and no file is written.

Exit codes: 0 (also when a limit is broken: the check informs), 1 with ``--strict`` when any limit is
broken, 2 a bad config.
"""

from __future__ import annotations

import argparse

import numpy as np

from fjdsc.cli.arguments import add_config_overrides

#: Exit code of ``fjdsc check --strict`` when a reference breaks a limit.
EXIT_INFEASIBLE = 1


def register(subparsers) -> None:
    """Add ``fjdsc check CONFIG... [--strict] [--duration S] [--set KEY=VALUE]``."""
    p = subparsers.add_parser(
        "check", help="check a reference against the arm's URDF position, velocity and effort limits (no run)",
        description="Builds each experiment (no simulation, no file written) and prints per joint the range "
                    "of q_d, the peak |dq_d| and the peak torque the reference needs (rigid inverse dynamics "
                    "along q_d, plus J ddq_d for the motor) against the URDF's limits, with margins in %. "
                    "Exit 0; with --strict, 1 when any limit is broken.")
    p.add_argument("config", nargs="+", help="YAML files, or bundled config names such as arms/ur5_fj")
    add_config_overrides(p)
    p.add_argument("--strict", action="store_true",
                   help=f"exit {EXIT_INFEASIBLE} when the reference breaks any limit (for scripts and CI)")
    p.set_defaults(func=cmd_check)


def cmd_check(args: argparse.Namespace) -> int:
    """Build every config, print its feasibility table; the exit code as the module says."""
    from dataclasses import replace

    from fjdsc.config import command_overrides, load_experiment
    from fjdsc.experiment.build import build
    from fjdsc.files.paths import run_folder_name

    overrides = command_overrides(args.set, args.duration)
    experiments = [load_experiment(config, overrides) for config in args.config]  # every config checked first
    # named as `fjdsc run` names them (the file's stem), so the warnings read the same
    experiments = [replace(exp, name=run_folder_name(exp.name, exp.source)) for exp in experiments]
    broken = 0
    for exp in experiments:
        setup = build(exp)
        feasibility = setup.feasibility
        assert feasibility is not None  # build always checks
        print(f"{exp.name}: reference '{exp.config.reference.type}' over [0, {feasibility.duration:g}] s "
              f"({feasibility.samples} samples) against {setup.rigid.urdf.path}")
        print(feasibility_table(feasibility))
        violations = feasibility.violations()
        broken += len(violations)
        print(f"{exp.name}: " + (f"{len(violations)} limit{'s' if len(violations) != 1 else ''} broken"
                                 if violations else "within every URDF limit"))
    return EXIT_INFEASIBLE if args.strict and broken else 0


def _number(value: float, digits: int = 4) -> str:
    return "none" if not np.isfinite(value) else f"{value:.{digits}g}"


def _margin(value: float) -> str:
    return "-" if not np.isfinite(value) else f"{value:.0f}%"


def feasibility_table(f) -> str:
    """The per-joint table of a ``Feasibility``: q_d range, peak |q̇_d|, peak torques, limits and margins.

    Units stand in the header when every joint shares them, else beside each number. An effort limit of
    ``PLACEHOLDER_LIMIT`` or more is starred (a URDF's placeholder, not a drive).
    """
    from fjdsc.model.urdf_values import PLACEHOLDER_LIMIT

    same = len(set(f.units)) == 1
    unit, effort = f.units[0] if same else ("", "")

    def u(text: str, j: int, index: int, suffix: str = "") -> str:
        return text if same or text in ("none", "-") else f"{text} {f.units[j][index]}{suffix}"

    head = (f"[{unit}]" if same else "", f"[{unit}/s]" if same else "", f"[{effort}]" if same else "")
    rows = [("joint", f"q_d range {head[0]}", f"limits {head[0]}", "margin", f"|dq_d| {head[1]}", "limit", "margin",
             f"|tau_rigid| {head[2]}", f"|tau+J ddq| {head[2]}", "limit", "margin")]
    placeholder = False
    for j, name in enumerate(f.joint_names):
        limits = "none" if not np.isfinite(f.lower[j]) else f"[{f.lower[j]:.4g}, {f.upper[j]:.4g}]"
        effort_limit = u(_number(f.effort_limit[j], 6), j, 1)
        if f.effort_limit[j] >= PLACEHOLDER_LIMIT:
            effort_limit += "*"
            placeholder = True
        rows.append((name, u(f"[{f.low[j]:.4g}, {f.high[j]:.4g}]", j, 0), u(limits, j, 0),
                     _margin(f.position_margin()[j]), u(_number(f.speed[j]), j, 0, "/s"),
                     u(_number(f.velocity_limit[j], 6), j, 0, "/s"), _margin(f.velocity_margin()[j]),
                     u(_number(f.rigid_torque[j]), j, 1), u(_number(f.torque[j]), j, 1), effort_limit,
                     _margin(f.torque_margin()[j])))
    widths = [max(len(row[i]) for row in rows) for i in range(len(rows[0]))]
    lines = ["  " + "  ".join(cell.ljust(w) if i == 0 else cell.rjust(w) for i, (cell, w) in
                              enumerate(zip(row, widths))).rstrip() for row in rows]
    if placeholder:
        lines.append("  * the URDF's placeholder effort limit, not a drive")
    return "\n".join(lines)
