"""Every controller on the paper arm and on UR5, by ``fjdsc compare``, for the README's tables.

    python benchmarks/compare_runs.py   # run fjdsc compare on both configs and save the data

The saved data are ``benchmarks/results/compare_<config>.json``: ``compare.json`` of each run with the
machine's load; ``python tools/docs.py --write`` renders them. ``tests/docs/test_readme.py`` reruns some
rows, so the table cannot drift from what ``fjdsc compare`` gives.
"""

from __future__ import annotations

import json
import os
import platform
import sys
import tempfile
import time
from pathlib import Path

from saved_data import RESULTS, save

ROOT = Path(__file__).resolve().parent.parent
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


def main() -> int:
    for name in CONFIGS:
        print(f"fjdsc compare {CONFIGS[name]} ...", flush=True)
        save(run(name), results_path(name).name, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
