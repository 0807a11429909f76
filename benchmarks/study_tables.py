"""The README's study results, from runs of the bundled studies in ``configs/studies/``.

    python benchmarks/study_tables.py --run    # run the three studies (fjdsc study), save their figures, rewrite README
    python benchmarks/study_tables.py          # rewrite the README block from the saved figures
    python benchmarks/study_tables.py --check  # exit 1 when README.md is not what the saved figures give

The saved figures are ``benchmarks/results/studies.json``: per study what the README shows, the machine's
load, and a few rows with their values for a rerun. ``tests/docs/test_readme.py`` runs the check and reruns
those rows alone, as ``fjdsc run`` would, so the README cannot drift from what ``fjdsc study`` gives.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import tempfile
import time
from pathlib import Path

from readme_block import write_or_check

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "benchmarks" / "results" / "studies.json"
START, END = "<!-- study-tables:start (benchmarks/study_tables.py) -->", "<!-- study-tables:end -->"
STUDIES = ("paper_monte_carlo", "sample_rate", "computing_times")
#: Rows of the Monte Carlo kept for a rerun (their index in the study).
RERUN_ROWS = (0, 1, 2)


def worst(row: dict, stem: str) -> float:
    """The largest of a row's per-joint columns ``stem[0]``, ``stem[1]``, ... (NaN when it has none)."""
    values = [v for k, v in row.items() if k.startswith(stem + "[") and isinstance(v, (int, float)) and v == v]
    return float(max(values)) if values else math.nan


def _quantiles(values: list[float]) -> dict[str, float]:
    import numpy as np

    a = np.asarray([v for v in values if v == v], dtype=float)
    return {"median": float(np.median(a)), "p95": float(np.percentile(a, 95)), "max": float(a.max())}


def summarise(name: str, rows: list[dict], wall_s: float, executor: str) -> dict:
    """The README's figures of one study's table."""
    ok = [r for r in rows if r["status"] == "ok"]
    out = {"runs": len(rows), "ok": len(ok), "diverged": sum(r["status"] == "diverged" for r in rows),
           "error": sum(r["status"] == "error" for r in rows), "wall_s": round(wall_s, 1), "executor": executor}
    if name == "paper_monte_carlo":
        over = [worst(r, "max_abs_torque_to_limit") > 1 for r in ok]
        out.update(max_error=_quantiles([worst(r, "max_abs_error") for r in ok]),
                   steady_error=_quantiles([worst(r, "steady_max_abs_error") for r in ok]),
                   peak_torque=_quantiles([worst(r, "max_abs_torque") for r in ok]),
                   over_limit=sum(over) / max(len(over), 1),
                   reruns=[{k: v for k, v in rows[i].items() if k in ("index", "command", "status")
                            or k.startswith(("max_abs_error[", "mismatch.", "controller."))} for i in RERUN_ROWS])
    elif name == "sample_rate":
        cells: dict[str, dict[str, str]] = {}
        for r in rows:
            rate = f"{r['simulation.sample_rate']:g}"
            cells.setdefault(r["controller.type"], {})[rate] = (
                "diverged" if r["status"] != "ok" else f"{worst(r, 'max_abs_error'):.3g} / {worst(r, 'max_abs_torque'):.3g}")
        out["cells"] = cells
    else:
        by_fraction: dict[str, list[dict]] = {}
        for r in ok:
            by_fraction.setdefault(f"{r['controller.theta_hat0.fraction']:g}", []).append(r)
        out["fractions"] = {f: {"steps": sorted({r["solver.steps"] for r in rs}),
                                "wall_median_s": _quantiles([r["wall_time_s"] for r in rs])["median"]}
                            for f, rs in by_fraction.items()}
    return out


def run_all() -> dict:
    """Run the three bundled studies on all local cores and summarise each."""
    from fjdsc.study.runner import run_study
    from fjdsc.study.spec import load_study

    data = {"machine": {"date": time.strftime("%Y-%m-%d"), "cores": os.cpu_count(),
                        "load_before": round(os.getloadavg()[0], 2)}}
    with tempfile.TemporaryDirectory() as tmp:
        for name in STUDIES:
            print(f"fjdsc study studies/{name} ...", flush=True)
            outcome = run_study(load_study(ROOT / "configs" / "studies" / f"{name}.yaml"), Path(tmp) / name)
            data[name] = summarise(name, outcome.rows, outcome.wall_s, outcome.executor)
    data["machine"]["load_after"] = round(os.getloadavg()[0], 2)
    return data


def render(data: dict) -> str:
    """The Markdown of the study results."""
    m, mc, sr, ct = data["machine"], data["paper_monte_carlo"], data["sample_rate"], data["computing_times"]
    q = mc["max_error"]
    lines = [f"Run by `python benchmarks/study_tables.py --run` ({m['date']}, {m['cores']} cores, load "
             f"{m['load_before']:.2f} before and {m['load_after']:.2f} after):", "",
             f"- `fjdsc study studies/paper_monte_carlo`: {mc['runs']} runs in {mc['wall_s']:g} s on {mc['executor']}; "
             f"{mc['diverged']} diverged, {mc['error']} failed. Worst-joint max |e|: median {q['median']:.3g}, 95th "
             f"percentile {q['p95']:.3g}, max {q['max']:.3g} rad; last-second max |e|: median "
             f"{mc['steady_error']['median']:.3g}, max {mc['steady_error']['max']:.3g} rad; peak |u|: median "
             f"{mc['peak_torque']['median']:.3g}, max {mc['peak_torque']['max']:.3g} N.m, over the URDF's effort "
             f"limit in {100 * mc['over_limit']:.3g} % of the runs (the start-up transient).",
             f"- `fjdsc study studies/computing_times` ({ct['runs']} runs): integrator steps and median "
             "integration wall time per initial estimate: " + "; ".join(
                 f"{f} of nominal: {', '.join(format(n, '.0f') for n in v['steps'])} steps, "
                 f"{1e3 * v['wall_median_s']:.3g} ms"
                 for f, v in ct["fractions"].items()) + ".",
             f"- `fjdsc study studies/sample_rate` ({sr['runs']} runs, {sr['diverged']} diverged): worst-joint max "
             "|e| [rad] / peak |u| [N.m] per controller and control rate [Hz]:", ""]
    rates = sorted({rate for c in sr["cells"].values() for rate in c}, key=float)
    lines += ["| controller | " + " | ".join(rates) + " |", "| --- |" + " --- |" * len(rates)]
    lines += [f"| {kind} | " + " | ".join(cells.get(r, "—") for r in rates) + " |" for kind, cells in sr["cells"].items()]
    return "\n".join(lines)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--run", action="store_true", help="run the bundled studies and save their figures first")
    parser.add_argument("--check", action="store_true", help="fail when README.md differs from the saved figures")
    args = parser.parse_args()
    if args.run:
        RESULTS.write_text(json.dumps(run_all(), indent=1) + "\n")
    return write_or_check(START, END, render(json.loads(RESULTS.read_text())), args.check,
                          "README.md's study results differ from benchmarks/results/studies.json; "
                          "run python benchmarks/study_tables.py")


if __name__ == "__main__":
    sys.exit(main())
