"""The README's table of every controller on the paper arm and on UR5, from ``fjdsc compare``.

    python benchmarks/compare_tables.py --run    # run fjdsc compare on both configs, save the data, rewrite README
    python benchmarks/compare_tables.py          # rewrite the README block from the saved data
    python benchmarks/compare_tables.py --check  # exit 1 when README.md is not what the saved data give

The saved data are ``benchmarks/results/compare_<config>.json``: ``compare.json`` of each run with the
machine's load. ``tests/docs/test_readme.py`` runs the check and reruns some rows, so the table cannot drift
from what ``fjdsc compare`` gives.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import tempfile
import time
from pathlib import Path

from readme_block import write_or_check

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "benchmarks" / "results"
START, END = "<!-- compare-tables:start (benchmarks/compare_tables.py) -->", "<!-- compare-tables:end -->"
#: The configs compared, by the name of their saved data.
CONFIGS = {"paper": "configs/paper/baseline.yaml", "ur5": "configs/ur5_fj.yaml"}


def results_path(name: str) -> Path:
    """Where the data of config ``name`` are saved."""
    return RESULTS / f"compare_{name}.json"


def run(name: str) -> dict:
    """``fjdsc compare`` of config ``name`` (every controller), its compare.json with the machine and load."""
    from fjdsc.compare.run import compare
    from fjdsc.config import load_experiment

    with tempfile.TemporaryDirectory() as tmp:
        load = os.getloadavg()[0]
        outcome = compare(load_experiment(ROOT / CONFIGS[name]), None, Path(tmp) / "out", plots=False)
        data = json.loads((outcome.out_dir / "compare.json").read_text())
    data["config"] = CONFIGS[name]
    data["machine"] = {"date": time.strftime("%Y-%m-%d"), "cores": os.cpu_count(), "load": round(load, 2),
                       "python": platform.python_version()}
    return data


def _worst(values) -> str:
    finite = [v for v in values or [] if v is not None]
    return f"{max(finite):.3g}" if finite else "—"


def _num(value, fmt: str = ".3g") -> str:
    return "—" if value is None else format(value, fmt)


def render(tables: dict[str, dict]) -> str:
    """The Markdown of the comparison tables, one per config."""
    lines = []
    for name, data in tables.items():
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


def saved() -> dict[str, dict]:
    """The saved data of every config."""
    return {name: json.loads(results_path(name).read_text()) for name in CONFIGS}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--run", action="store_true", help="run fjdsc compare on each config and save the data first")
    parser.add_argument("--check", action="store_true", help="fail when README.md differs from the saved data")
    args = parser.parse_args()
    if args.run:
        for name in CONFIGS:
            print(f"fjdsc compare {CONFIGS[name]} ...", flush=True)
            results_path(name).write_text(json.dumps(run(name), indent=2) + "\n")
    return write_or_check(START, END, render(saved()), args.check,
                          "README.md's comparison tables differ from benchmarks/results/compare_*.json; "
                          "run python benchmarks/compare_tables.py")


if __name__ == "__main__":
    sys.exit(main())
