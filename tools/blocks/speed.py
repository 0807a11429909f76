"""README.md's speed tables, from ``benchmarks/results/bench_loop.json`` (``python benchmarks/bench_loop.py
--save ...``) and ``benchmarks/results/bench_study.json`` (``python benchmarks/bench_study.py --save ...``)."""

from __future__ import annotations


def render_both(loop: dict, study: dict) -> str:
    """The speed tables of the loop benchmark, then the study benchmark's."""
    return render(loop) + "\n\n" + render_study(study)


def _s(x: float) -> str:
    return f"{x:.3g} s" if x >= 0.01 else f"{x * 1e3:.2g} ms"


def render(results: dict) -> str:
    """The Markdown of the speed tables for one benchmark run."""
    m = results["machine"]
    paper, arms, step = results["paper"], results["arms"], results["step"]
    lines = [f"Measured {m['date']} on this project's {m['cores']}-core shared machine (Python {m['python']}, "
             f"pin {m['pin']}, casadi {m['casadi']}); the 1-minute load average is given with each table.", "",
             f"Paper baseline, 5 s simulated (load {paper['load']:.2f}); "
             "accuracy against a CVODES run at rtol 1e-10:", "",
             "| implementation | wall | speed-up vs plain | max \\|q − q_tight\\| [rad] |", "| --- | --- | --- | --- |"]
    for row in paper["rows"]:
        speedup = f"{row['speedup']:.1f}×" if row["speedup"] is not None else "-"
        lines.append(f"| {row['name']} | {_s(row['wall_s'])} | {speedup} | {row['max_dq_rad']:.1e} |")
    lines += ["", f"UR5 and Panda, 4 s simulated (load {arms['load']:.2f}):", "",
              "| config | engine: cvodes | engine: scipy |", "| --- | --- | --- |"]
    by_arm: dict[str, dict[str, float]] = {}
    for row in arms["rows"]:
        by_arm.setdefault(row["arm"], {})[row["engine"]] = row["wall_s"]
    for arm, walls in by_arm.items():
        lines.append(f"| `{arm}` | {_s(walls['cvodes'])} | {_s(walls['scipy'])} |")
    if "chains" in results:
        chains = results["chains"]
        lines += ["", f"Chains of short links under `gains: suggest`, 1 s simulated (load {chains['load']:.2f}):", "",
                  "| joints | exact Jacobian | wall per simulated second |", "| --- | --- | --- |"]
        for row in chains["rows"]:
            run = "stopped: the loop crawls under these gains" if row["stopped"] else _s(row["wall_per_sim_s"])
            lines.append(f"| {row['n']} | {row['jacobian_ms']:.2g} ms | {run} |")
    lines += ["", f"`Controller.step` (load {step['load']:.2f}), "
              "against the plain twin of the law in the same process:", "",
              "| arm | step median / p99 | plain median / p99 | speed-up (median) |", "| --- | --- | --- | --- |"]
    for row in step["rows"]:
        lines.append(f"| {row['arm']} | {row['median_us']:.1f} µs / {row['p99_us']:.0f} µs | "
                     f"{row['plain_median_us']:.0f} µs / {row['plain_p99_us']:.0f} µs | "
                     f"{row['plain_median_us'] / row['median_us']:.0f}× |")
    return "\n".join(lines)


def render_study(study: dict) -> str:
    """The Markdown of the study benchmark (``bench_study.py --save``)."""
    warm, rates = study["per_run"]["warm"], study["throughput"]
    rows = (("1 local worker", rates["local_1"]), ("2 local workers", rates["local_2"]),
            ("Dask LocalCluster, 2 workers", rates["dask_local_2"]))
    lines = [f"Studies (`benchmarks/bench_study.py`, {rates['runs']} runs of the paper-arm Monte Carlo, 5 s each): "
             f"a warm run costs {1e3 * warm['run_s']:.3g} ms, of which {1e3 * warm['integration_s']:.3g} ms "
             f"integration and {1e3 * warm['engine_overhead_s']:.2g} ms engine overhead "
             f"(finding the shared loop: {1e3 * warm['loop_lookup_s']:.2g} ms).", "",
             "| executor | runs/s | median run [s] | load (1 min) |", "| --- | --- | --- | --- |"]
    lines += [f"| {name} | {r['runs_per_s']:.3g} | {r['median_cost_s']:.3g} | {r['load_1min']:.2f} |"
              for name, r in rows]
    lines += ["", f"2 local workers over 1: {rates['speedup_2_over_1']:.2f}x."]
    return "\n".join(lines)
