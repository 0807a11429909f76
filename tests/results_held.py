"""The metrics of every bundled config and of three shortened studies, saved and compared.

A change that should leave every result as it is (a move, a refactoring) is checked
with it twice: bit for bit on the machine that saved the figures, and by
``tests/test_results_held.py`` at the integrator's accuracy anywhere else::

    python -m tests.results_held --save FILE      # before the change
    python -m tests.results_held --compare FILE   # after it: rtol 0, bit for bit

The configs are every experiment file of ``configs/`` (top level, ``paper/``, ``arms/``,
``sampled/``, ``real_loop/``); the studies run with a few repeats on one worker process.
Wall and CPU times are dropped; the solver's counters are kept for the bit-for-bit check
and left out of the comparison at accuracy (their step sequence moves with the CPU).
"""

from __future__ import annotations

import argparse
import csv
import json
import subprocess
import sys
import tempfile
import warnings
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
CONFIGS = ROOT / "configs"
#: bundled study -> repeats per grid point (a few runs each, not the study's own count)
STUDIES = {"paper_monte_carlo": 6, "computing_times": 1, "sample_rate": 1}
#: study table columns that measure the machine or name the run, not its result
UNCOMPARED_COLUMNS = {"cost_s", "wall_time_s", "cpu_time_s", "run_id", "warnings"}


def config_files() -> list[Path]:
    """Every experiment file of configs/ but the studies, in a fixed order."""
    files = sorted(CONFIGS.glob("*.yaml")) + sorted(CONFIGS.glob("paper/**/*.yaml"))
    for sub in ("arms", "sampled", "real_loop"):
        files += sorted((CONFIGS / sub).glob("*.yaml"))
    return files


def run_config(file: Path) -> dict[str, Any]:
    """The metrics of one config as strict JSON, wall and CPU times dropped, and the run's rtol [-]."""
    import fjdsc

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", fjdsc.FjdscWarning)
        setup = fjdsc.build(fjdsc.load_experiment(file))
        _, metrics = fjdsc.run(setup)
    data = metrics.to_json()
    for key in fjdsc.Metrics.machine_dependent_keys():
        data.pop(key, None)
    data["rtol"] = setup.experiment.options.rtol
    return data


def run_study(name: str, repeat: int) -> list[dict[str, str]]:
    """The rows of a bundled study run with ``repeat`` runs per grid point, empty cells dropped."""
    with tempfile.TemporaryDirectory() as tmp:
        command = ["-q", "study", f"studies/{name}", "--repeat", str(repeat), "--workers", "1", "-o", f"{tmp}/study"]
        subprocess.run([sys.executable, "-m", "fjdsc.cli.main", *command], check=True, cwd=ROOT)
        with open(f"{tmp}/study/table.csv", newline="") as fh:
            return [{k: v for k, v in row.items() if v != "" and k not in UNCOMPARED_COLUMNS}
                    for row in csv.DictReader(fh)]


def run_all() -> dict[str, Any]:
    """Every config's metrics and every study's rows, keyed by the config's path under configs/ or 'study:NAME'."""
    out: dict[str, Any] = {str(f.relative_to(CONFIGS)): run_config(f) for f in config_files()}
    out.update({f"study:{name}": run_study(name, repeat) for name, repeat in STUDIES.items()})
    return out


def differences(saved: Any, fresh: Any, rtol: float, path: str = "", skip: frozenset[str] = frozenset()) -> list[str]:
    """Where two saved trees differ: numbers by more than rtol relative, anything else at all."""
    if isinstance(saved, dict) and isinstance(fresh, dict):
        found = [f"{path}/{k}: only in the {'saved' if k in saved else 'fresh'} figures"
                 for k in sorted(set(saved) ^ set(fresh)) if k not in skip]
        for key in sorted((set(saved) & set(fresh)) - skip):
            found += differences(saved[key], fresh[key], rtol, f"{path}/{key}", skip)
        return found
    if isinstance(saved, list) and isinstance(fresh, list):
        if len(saved) != len(fresh):
            return [f"{path}: {len(saved)} entries saved, {len(fresh)} now"]
        return [d for i, (a, b) in enumerate(zip(saved, fresh)) for d in differences(a, b, rtol, f"{path}[{i}]", skip)]
    try:
        a, b = float(saved), float(fresh)
    except (TypeError, ValueError):
        return [] if saved == fresh else [f"{path}: {saved!r} saved, {fresh!r} now"]
    if a == b or abs(a - b) <= rtol * max(abs(a), abs(b)):
        return []
    return [f"{path}: {saved!r} saved, {fresh!r} now"]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m tests.results_held", description=__doc__.splitlines()[0])
    group = parser.add_mutually_exclusive_group(required=True)
    group.add_argument("--save", type=Path, help="write the figures to this JSON file")
    group.add_argument("--compare", type=Path, help="compare fresh figures with this JSON file, bit for bit")
    args = parser.parse_args(argv)
    fresh = json.loads(json.dumps(run_all(), sort_keys=True))
    if args.save:
        args.save.write_text(json.dumps(fresh, sort_keys=True, separators=(",", ":")) + "\n")
        print(f"{len(fresh)} entries -> {args.save}")
        return 0
    found = differences(json.loads(args.compare.read_text()), fresh, 0.0)
    print("\n".join(found) or f"all {len(fresh)} entries equal, bit for bit")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
