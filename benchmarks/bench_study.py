"""Study throughput and the compiled loop's per-run overhead, on this machine, with its load.

1. Per-run cost in one process of the paper's 5 s run with K, J and the initial estimates drawn
   as in ``configs/studies/paper_monte_carlo.yaml``, warm (median over runs after the first) and
   cold (the first: the loop built): the run (config checked, built, simulated), ``simulate``
   alone, in it the integration (CVODES), the torque on the output grid, the refined torque
   peaks, the lookup of the shared loop, and the engine's overhead: ``simulate`` minus those
   three (initial state, result assembly, the rest of the engine's Python).
2. Study throughput: the Monte Carlo study cut to ``--runs`` runs, on 1 and on 2 local worker
   processes and on a 2-worker Dask LocalCluster (runs/s over the whole ``run_study`` call, pool
   or cluster start included), and the 2-worker speed-up over one worker.

Run from the checkout:  python benchmarks/bench_study.py [--runs 200] [--save benchmarks/results/bench_study.json]
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from fjdsc.config import parse_experiment  # noqa: E402
from fjdsc.experiment.build import build  # noqa: E402
from fjdsc.simulation import simulate  # noqa: E402
from fjdsc.simulation.compiled.graph import loop_functions  # noqa: E402
from fjdsc.study.plan import plan_runs  # noqa: E402
from fjdsc.study.runner import run_study  # noqa: E402
from fjdsc.study.spec import load_study  # noqa: E402

STUDY = ROOT / "configs" / "studies" / "paper_monte_carlo.yaml"


def load() -> dict:
    one, five, fifteen = os.getloadavg()
    return {"load_1min": one, "load_5min": five, "load_15min": fifteen, "cores": os.cpu_count()}


def per_run(count: int) -> dict:
    """Median costs [s] of ``count`` warm runs in this process (after a first, cold one), and the cold run's."""
    import fjdsc.simulation.compiled.cvodes as cvodes

    spent = {"peaks": 0.0, "torque": 0.0}

    def timed(name, fn):
        def wrapper(*args, **kwargs):
            start = time.perf_counter()
            try:
                return fn(*args, **kwargs)
            finally:
                spent[name] += time.perf_counter() - start
        return wrapper

    cvodes._refined_peaks = timed("peaks", cvodes._refined_peaks)
    cvodes.torque_on_grid = timed("torque", cvodes.torque_on_grid)
    rows = []
    for planned in plan_runs(load_study(STUDY))[: count + 1]:
        spent.update(peaks=0.0, torque=0.0)
        start = time.perf_counter()
        setup = build(parse_experiment(planned.data, source=STUDY))
        built = time.perf_counter()
        functions = loop_functions(setup.plant, setup.controller, setup.reference, setup.disturbance)
        lookup = time.perf_counter() - built
        built = time.perf_counter()
        result = simulate(setup.plant, setup.controller, setup.reference, setup.x0, setup.experiment.options,
                          setup.disturbance)
        sim = time.perf_counter() - built
        rows.append({"run_s": time.perf_counter() - start, "simulate_s": sim + lookup,
                     "integration_s": result.stats.wall_time_s, "loop_lookup_s": lookup,
                     "torque_on_grid_s": spent["torque"], "peak_refinement_s": spent["peaks"],
                     "loop_inputs": len(functions.values)})
    warm = {key: float(np.median([r[key] for r in rows[1:]])) for key in rows[0]}
    warm["engine_overhead_s"] = (warm["simulate_s"] - warm["integration_s"] - warm["torque_on_grid_s"]
                                 - warm["peak_refinement_s"])
    return {"runs": count, "cold": rows[0], "warm": warm}


def throughput(count: int) -> dict:
    """runs/s of the study cut to ``count`` runs on 1 and 2 local processes and a 2-worker LocalCluster."""
    spec = load_study(STUDY, repeat=count)
    out = {"runs": count}
    for label, kwargs in (("local_1", {"workers": 1}), ("local_2", {"workers": 2}),
                          ("dask_local_2", {"scheduler": "local:2"})):
        with tempfile.TemporaryDirectory() as tmp:
            outcome = run_study(spec, Path(tmp) / "study", **kwargs)
        bad = sum(r["status"] != "ok" for r in outcome.rows)
        out[label] = {"wall_s": outcome.wall_s, "runs_per_s": outcome.ran / outcome.wall_s, "not_ok": bad,
                      "median_cost_s": float(np.median([r["cost_s"] for r in outcome.rows])), **load()}
        print(f"  {label:13s} {outcome.ran} runs in {outcome.wall_s:6.2f} s = {out[label]['runs_per_s']:5.2f} runs/s "
              f"(median run {out[label]['median_cost_s']:.3f} s in its worker; {bad} not ok) {load()}", flush=True)
    out["speedup_2_over_1"] = out["local_2"]["runs_per_s"] / out["local_1"]["runs_per_s"]
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=200, help="runs of each throughput measurement")
    parser.add_argument("--per-run", type=int, default=30, help="warm runs timed in one process")
    parser.add_argument("--save", help="write the figures as JSON here")
    args = parser.parse_args()
    warnings.simplefilter("ignore")
    print(f"1. per-run cost of the paper's 5 s run, one process {load()}")
    costs = per_run(args.per_run)
    for key in costs["warm"]:
        print(f"  {key:20s} warm {costs['warm'][key]:.4g}   cold {costs['cold'].get(key, float('nan')):.4g}")
    print(f"2. study throughput, {args.runs} runs of 5 s {load()}")
    rates = throughput(args.runs)
    print(f"  2 local workers / 1: {rates['speedup_2_over_1']:.2f}x")
    if args.save:
        saved = {"per_run": costs, "throughput": rates, "machine": load()}
        Path(args.save).write_text(json.dumps(saved, indent=2) + "\n")


if __name__ == "__main__":
    main()
