"""The bundled studies of ``configs/studies/``, run by ``fjdsc study`` and summarised for the README.

    python benchmarks/study_runs.py   # run the three studies and save their figures

The saved figures are ``benchmarks/results/studies.json``: per study what the README shows, the machine's
load, and a few rows with their values for a rerun; ``python tools/docs.py --write`` renders them.
``tests/docs/test_readme.py`` reruns those rows alone, as ``fjdsc run`` would, so the README cannot drift
from what ``fjdsc study`` gives.
"""

from __future__ import annotations

import math
import os
import sys
import tempfile
import time
from pathlib import Path

from saved_data import save

ROOT = Path(__file__).resolve().parent.parent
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
                "diverged" if r["status"] != "ok"
                else f"{worst(r, 'max_abs_error'):.3g} / {worst(r, 'max_abs_torque'):.3g}")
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


def main() -> int:
    save(run_all(), "studies.json")
    return 0


if __name__ == "__main__":
    sys.exit(main())
