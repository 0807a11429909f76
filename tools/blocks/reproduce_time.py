"""README.md's sentences on how long ``fjdsc reproduce`` takes, from ``benchmarks/results/bench_reproduce.json``
(saved by ``python benchmarks/bench_reproduce.py --save``)."""

from __future__ import annotations


def render(data: dict) -> str:
    """The README's sentences on how long ``fjdsc reproduce`` takes, from the saved benchmark."""
    m, by = data["machine"], {r["label"]: r for r in data["runs"]}
    par, ser, first = by["parallel"], by["serial"], by["first"]

    def run(r: dict) -> str:
        return f"{r['wall_s']:.0f} s ({r['cpu_s']:.0f} s of CPU, load {r['load_before']:.1f})"

    text = (f"On this project's {m['cores']}-core shared machine, measured {m['date']} by "
            f"`python benchmarks/bench_reproduce.py --save`: a second `fjdsc reproduce` took {run(par)}, its runs, "
            f"checks and figures in {data['jobs']} worker processes; one after the other (`--jobs 1`) {run(ser)}, "
            f"{data['serial_over_parallel']:.1f}x longer")
    if "before" in by:
        text += (f"; before its work ran in parallel (commit {by['before']['commit']}) {run(by['before'])}, "
                 f"{data['before_over_parallel']:.1f}x longer")
        changed = sorted(k for k, v in by["before"]["verdicts"].items() if par["verdicts"].get(k) != v)
        if changed:
            text += f" (that commit's criteria gave other verdicts on {', '.join(changed)})"
    text += (f". The first run after an install, compiling each controller's loop once, took {run(first)}. "
             "The load is the 1-minute average when each run started")
    busy = max(r["load_before"] for r in data["runs"]) > m["cores"]
    text += (f"; above {m['cores']}, other work held the cores, which the worker processes then share with it."
             if busy else ".")
    if not data["verdicts_agree"]:
        text += " The runs' verdicts differed."
    return text
