"""README.md's tables of every controller on the paper arm and on UR5, from the ``compare.json`` of each
(``benchmarks/results/compare_{paper,ur5}.json``, saved by ``python benchmarks/compare_runs.py``)."""

from __future__ import annotations


def _worst(values) -> str:
    finite = [v for v in values or [] if v is not None]
    return f"{max(finite):.3g}" if finite else "—"


def _num(value, fmt: str = ".3g") -> str:
    return "—" if value is None else format(value, fmt)


def render(*tables: dict) -> str:
    """The Markdown of the comparison tables, one per config's saved ``compare.json``."""
    lines = []
    for data in tables:
        m = data["machine"]
        lines += [f"`fjdsc compare {data['config']}` ({data['duration_s']:g} s, {data['mode']}, engine "
                  f"{data['engine']}; {m['date']}, {m['cores']} cores, load {m['load']:.2f}). Errors and torques "
                  "are the worst joint; CPU figures come from this machine and load:", "",
                  "| controller | status | max \\|e\\| [rad] | steady max \\|e\\| [rad] | RMS e [rad] | peak \\|u\\| "
                  "[N.m] | peak \\|q_m − q\\| [rad] | law ops | law eval [µs] | run CPU [s] |",
                  "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
        for r in data["controllers"]:
            status = {"ok": "ok", "diverged": "DIVERGED", "failed": "FAILED"}[r["status"]]
            lines.append(f"| {r['controller']} | {status} | {_worst(r['max_abs_error'])} | "
                         f"{_worst(r['steady_max_abs_error'])} | {_worst(r['rms_error'])} | "
                         f"{_worst(r['max_abs_torque'])} | {_worst(r['max_abs_deflection'])} | "
                         f"{_num(r.get('graph_ops'), 'd')} | {_num(r.get('graph_eval_us'))} | "
                         f"{_num(r.get('run_cpu_s'))} |")
        notes = [f"{r['controller']}: {r['message']}" for r in data["controllers"] if r.get("message")]
        lines += ([""] + ["- " + n for n in notes] if notes else []) + [""]
    return "\n".join(lines).rstrip()
