"""What each reference type costs in the compiled loop, for README.md's speed section, from
``benchmarks/results/bench_reference.json`` (saved by ``python benchmarks/bench_reference.py``)."""

from __future__ import annotations


def render(data: dict) -> str:
    head = [f"Measured by `python benchmarks/bench_reference.py` on {data['cores']} cores at load "
            f"{data['load']:.2f}: 5 s simulated on CVODES, the paper's arm unless the row names Panda; "
            "S is the number of polynomial pieces.",
            "", "| reference | S | q_d, q̇_d, q̈_d once | closed-loop right-hand side | whole run (no diagnostics) "
            "| CVODES steps |", "| --- | --- | --- | --- | --- | --- |"]
    rows = [f"| {r['type']} | {r['pieces'] or '—'} | {r['reference_us']:.2g} µs | {r['rhs_us']:.2g} µs "
            f"| {r['run_s']:.2g} s | {r['steps']} |" for r in data["rows"]]
    return "\n".join(head + rows)
