"""Study throughput and the compiled loop's per-run overhead, on this machine, with its load.

1. Per-run cost in one process, warm (after a first run), of the paper's 5 s run with K, J and
   the initial estimates drawn as in ``configs/studies/paper_monte_carlo.yaml``: the whole run
   (config, build, simulate, metrics), the integration alone (CVODES), the engine's overhead
   (``simulate`` minus the integration: finding the shared loop, the torque on the output grid and
   the refined torque peaks) and the lookup of the shared loop alone; and a cold run (the first).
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
from fjdsc.engine.graph import loop_functions  # noqa: E402
from fjdsc.experiment import build, run  # noqa: E402
from fjdsc.simulation import simulate  # noqa: E402
from fjdsc.study.plan import plan_runs  # noqa: E402
from fjdsc.study.runner import run_study  # noqa: E402
from fjdsc.study.spec import load_study  # noqa: E402

STUDY = ROOT / "configs" / "studies" / "paper_monte_carlo.yaml"


def load() -> dict:
    one, five, fifteen = os.getloadavg()
    return {"load_1min": one, "load_5min": five, "load_15min": fifteen, "cores": os.cpu_count()}


def per_run(count: int) -> dict:
    """Median costs [s] of ``count`` warm runs in this process, and the first (cold) run."""
    runs = plan_runs(load_study(STUDY))[: count + 1]
    rows = []
    for planned in runs:
        setup = build(parse_experiment(planned.data, source=STUDY))
        start = time.perf_counter()
        functions = loop_functions(setup.plant, setup.controller, setup.reference, setup.disturbance)
        lookup = time.perf_counter() - start
        start = time.perf_counter()
        result = simulate(setup.plant, setup.controller, setup.reference, setup.x0, setup.experiment.options,
                          setup.disturbance)
        sim = time.perf_counter() - start
        start = time.perf_counter()
        run(build(parse_experiment(planned.data, source=STUDY)), diagnostics=False)
        whole = time.perf_counter() - start
        rows.append((whole, sim, result.stats.wall_time_s, lookup, len(functions.values)))
    warm = np.array([r[:4] for r in rows[1:]])
    med = np.median(warm, axis=0)
    return {"runs": count, "cold_run_s": rows[0][0], "warm_run_s": med[0], "warm_simulate_s": med[1],
            "warm_integration_s": med[2], "engine_overhead_s": med[1] - med[2], "loop_lookup_s": med[3],
            "loop_inputs": rows[0][4]}


def throughput(count: int) -> dict:
    """runs/s of the study cut to ``count`` runs on 1 and 2 local processes and a 2-worker LocalCluster."""
    spec = load_study(STUDY, repeat=count)
    out = {"runs": count}
    for label, kwargs in (("local_1", {"workers": 1}), ("local_2", {"workers": 2}), ("dask_local_2", {"scheduler": "local:2"})):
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
    for key, value in costs.items():
        print(f"  {key:20s} {value:.4g}" if isinstance(value, float) else f"  {key:20s} {value}")
    print(f"2. study throughput, {args.runs} runs of 5 s {load()}")
    rates = throughput(args.runs)
    print(f"  2 local workers / 1: {rates['speedup_2_over_1']:.2f}x")
    if args.save:
        Path(args.save).write_text(json.dumps({"per_run": costs, "throughput": rates, "machine": load()}, indent=2) + "\n")


if __name__ == "__main__":
    main()
