"""Tracking on the bundled arms, continuous and sampled, for README.md and docs/gain_selection.md, from
``benchmarks/results/arms.json`` (saved by ``python benchmarks/arm_runs.py``): per run and joint the
last-second max error over the amplitude, the peak motor torque and its ratio to the URDF's effort limit."""

from __future__ import annotations


def _pct(x: float | None) -> str:
    return "—" if x is None else f"{100 * x:.2g} %"


def _worst(values: list[float | None]) -> tuple[int, float | None]:
    known = [(v, i) for i, v in enumerate(values) if v is not None]
    if not known:
        return -1, None
    v, i = max(known)
    return i, v


def _outcome(r: dict) -> str:
    return f"diverged at t = {r['sim_time_s']:.3g} s" if r["diverged"] else "bounded"


def _row(label: str, r: dict) -> str:
    """A table row: label, outcome, worst steady error / amplitude, worst peak |u| / limit (joint)."""
    if r["diverged"]:
        return f"| {label} | {_outcome(r)} | — | — |"
    _, e = _worst(r["steady_error_ratio"])
    j, u = _worst(r["torque_to_limit"])
    limit = "—" if u is None else f"{u:.3g} ({r['joints'][j]})"
    return f"| {label} | {_outcome(r)} | {_pct(e)} | {limit} |"


_HEAD = ["| run | outcome | steady max error / amplitude (worst joint) "
         "| peak \\|u\\| / URDF effort limit (worst joint) |",
         "| --- | --- | --- | --- |"]


def _machine(data: dict) -> str:
    m = data["machine"]
    return (f"Run by `python benchmarks/arm_runs.py` ({m['date']}, {m['cores']} cores, load "
            f"{m['load_before']:.2f} before, {m['load_after']:.2f} after); each row reruns with the `fjdsc run` "
            "command of its config (the `--set` overrides are named in the row).")


def render_readme(data: dict) -> str:
    rows = [_row(f"`{k}`", r) for k, r in data["tuned"].items() if "from 0" not in k]
    rows += [_row(f"`arms/{a}_fj`", r) for a, r in data["arms"].items()]
    rows += [_row(f"`sampled/{k}`", r) for k, r in data["sampled"].items() if k != "paper_arm_1khz"]
    return "\n".join([_machine(data), "", *_HEAD, *rows])


def _section(data: dict, group: str, intro: str, label=lambda k: f"`{k}`") -> str:
    return "\n".join([intro, "", *_HEAD, *(_row(label(k), r) for k, r in data[group].items())])


def _compact(values: list[float]) -> str:
    """3000 x3, 1000 x3 for a per-joint list of runs of equal values."""
    out, i = [], 0
    while i < len(values):
        j = i
        while j < len(values) and values[j] == values[i]:
            j += 1
        out.append(f"{values[i]:g}" + (f" ×{j - i}" if j - i > 1 else ""))
        i = j
    return ", ".join(out)


def _sets(data: dict, group: str) -> list[str]:
    """The ``--set`` overrides of a group's runs (every run of a group has the same)."""
    return next(iter(data[group].values()))["sets"]


def gains_blocks(data: dict) -> dict[str, str]:
    """docs/gain_selection.md's blocks, by marker name."""
    per_joint = ["| run | steady error / amplitude, per joint | peak \\|u\\| / effort limit (max) |",
                 "| --- | --- | --- |"]
    for k, r in data["sampled"].items():
        errors = "diverged" if r["diverged"] else ", ".join(_pct(e) for e in r["steady_error_ratio"])
        _, u = _worst(r["torque_to_limit"])
        per_joint.append(f"| `{k}` | {errors} | {'—' if u is None or r['diverged'] else f'{u:.2g}'} |")
    kj = ["| arm | K [N.m/rad] | J [kg.m²] |", "| --- | --- | --- |"]
    kj += [f"| {a} | {_compact(r['stiffness'])} | {_compact(r['motor_inertia'])} |" for a, r in data["arms"].items()]
    return {
        "tuned": _section(data, "tuned", _machine(data) + " Continuous mode; `from 0` adds "
                          f"`--set {_sets(data, 'arms_from_zero')[0]}`, the paper's start:"),
        "sampled": "\n".join([_machine(data), "", *per_joint]),
        "arms-kj": "\n".join(kj),
        "arms": _section(data, "arms", _machine(data) + " Estimates from 50 %, continuous mode:"),
        "arms-from-zero": _section(data, "arms_from_zero",
                                   f"From θ̂(0) = 0 (`--set {_sets(data, 'arms_from_zero')[0]}`):"),
        "arms-sampled": _section(data, "arms_sampled_5k",
                                 "Sampled (`--set " + " --set ".join(_sets(data, "arms_sampled_5k")) + "`):"),
    }
