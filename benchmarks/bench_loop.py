"""Speed of fjdsc's closed loop, side by side in one process: CVODES engine, scipy engine, a plain implementation.

Printed, with the machine's load (``os.getloadavg``) before each block:

1. The paper's 5 s baseline run three ways: ``engine: cvodes`` (the compiled
   graph on SUNDIALS CVODES), ``engine: scipy`` (scipy's BDF on the numpy law),
   and a plain independent implementation (scipy BDF, Pinocchio's ``aba`` for
   the plant, the law as ``tests/oracles/paper_dsc.py`` writes it, no care for speed).
   Wall time of the whole ``simulate`` call (graph building included) and
   max |Δq| of each against a tight run (CVODES, rtol 1e-10, atol 1e-12).
2. UR5 and Panda 4 s runs (``configs/ur5_fj.yaml``, ``configs/panda_fj.yaml``).
3. Chains of 2, 6, 12, 24 short links under ``gains: suggest``: wall time per
   simulated second of a 1 s run, and the growth exponent of that time in n.
4. ``Controller.step``: median and p99 against the plain twin's step.

Run from the checkout:  python benchmarks/bench_loop.py [--quick] [--chains 2 6 12 24] [--no-plain] [--save JSON]
The README's speed tables: python benchmarks/bench_loop.py --save benchmarks/results/bench_loop.json, then
python tools/docs.py --write (a test holds the README equal to the rendering of that file).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pinocchio as pin
import yaml
from scipy.integrate import solve_ivp

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

from bench_step import inputs, time_steps  # noqa: E402

from fjdsc.config import load_experiment  # noqa: E402
from fjdsc.controllers.base import Measurement, ReferenceSample  # noqa: E402
from fjdsc.experiment.build import build  # noqa: E402
from fjdsc.simulation import simulate  # noqa: E402
from tests.oracles.paper_dsc import PlainDSC  # noqa: E402  (the plain twin of the tests)

CONFIGS = ROOT / "configs"
PLANAR = False


def load() -> str:
    one, five, fifteen = os.getloadavg()
    return f"[load {one:.2f} {five:.2f} {fifteen:.2f} on {os.cpu_count()} cores]"


def timed_run(setup, **simulation):
    """(wall time of the whole simulate call [s], the Result) with simulation options overridden."""
    options = setup.experiment.options.__class__(**{**setup.experiment.options.__dict__, **simulation})
    start = time.perf_counter()
    result = simulate(setup.plant, setup.controller, setup.reference, setup.x0, options, setup.disturbance)
    return time.perf_counter() - start, result


def plain_run(setup, duration: float, rtol: float = 1e-6, atol: float = 1e-8):
    """The same loop written plainly: scipy BDF, pin.aba for eqs. (1)-(2), PlainDSC's law."""
    c, plant = setup.controller, setup.plant
    law = PlainDSC(c.rigid, c.base, c.gains, c.theta_hat0, c.reference)
    model, data = plant.rigid.model, plant.rigid.model.createData()
    n, K, J = plant.n, plant.stiffness, plant.motor_inertia

    def rhs(t, y):
        q, dq, q_m, dq_m, xc = y[:n], y[n:2 * n], y[2 * n:3 * n], y[3 * n:4 * n], y[4 * n:]
        out = law.law(t, xc, Measurement(q, dq, q_m, dq_m), ReferenceSample(*setup.reference.sample(t)))
        tau_ext = setup.disturbance(t) if setup.disturbance is not None else np.zeros(n)
        ddq = pin.aba(model, data, q, dq, K * (q_m - q) + tau_ext)  # eq. (1)
        ddq_m = (out.u - K * (q_m - q)) / J  # eq. (2)
        return np.concatenate([dq, ddq, dq_m, ddq_m, out.dx])

    y0 = np.concatenate([setup.x0, law.initial_state(0.0, Measurement(*plant.split(setup.x0)),
                                                     ReferenceSample(*setup.reference.sample(0.0)))])
    grid = np.arange(int(round(duration * 1000)) + 1) / 1000.0
    start = time.perf_counter()
    sol = solve_ivp(rhs, (0.0, duration), y0, method="BDF", t_eval=grid, rtol=rtol, atol=atol)
    return time.perf_counter() - start, sol.y[:n].T


def paper_block(with_plain: bool) -> dict:
    print(f"\n1. paper baseline, 5 s simulated {load()}")
    block = {"load": os.getloadavg()[0], "rows": []}
    setup = build(load_experiment(CONFIGS / "paper" / "baseline.yaml"))
    _, tight = timed_run(setup, engine="cvodes", rtol=1e-10, atol=1e-12)
    rows = [("cvodes (rtol 1e-6)", *timed_run(setup, engine="cvodes")),
            ("scipy BDF engine", *timed_run(setup, engine="scipy"))]
    rows = [(name, wall, r.q) for name, wall, r in rows]
    if with_plain:
        rows.append(("plain scipy+pinocchio", *plain_run(setup, 5.0)))
    plain_wall = rows[-1][1] if with_plain else None
    print(f"   {'implementation':24s} {'wall [s]':>9s} {'x plain':>8s} {'max|dq - q_tight| [rad]':>24s}")
    for name, wall, q in rows:
        speedup = f"{plain_wall / wall:7.1f}x" if plain_wall else "       -"
        print(f"   {name:24s} {wall:9.3f} {speedup} {np.max(np.abs(q - tight.q)):24.2e}")
        block["rows"].append({"name": name, "wall_s": wall, "speedup": plain_wall / wall if plain_wall else None,
                              "max_dq_rad": float(np.max(np.abs(q - tight.q)))})
    return block


def arms_block() -> dict:
    print(f"\n2. UR5 and Panda, 4 s simulated {load()}")
    block = {"load": os.getloadavg()[0], "rows": []}
    for name in ("ur5_fj", "panda_fj"):
        setup = build(load_experiment(CONFIGS / f"{name}.yaml"))
        for engine in ("cvodes", "scipy"):
            wall, r = timed_run(setup, engine=engine)
            s = r.stats
            print(f"   {name:9s} {engine:7s} {wall:7.3f} s  (integration {s.wall_time_s:.3f} s, {s.steps} steps, "
                  f"{s.nfev} right-hand sides, {s.njev} Jacobians)")
            block["rows"].append({"arm": name, "engine": engine, "wall_s": wall, "steps": s.steps})
    return block


def chain_urdf(n: int) -> str:
    """n revolute joints, axes alternating z / y, 0.1 m links of 0.5 kg (a snake of short links)."""
    parts = ['<?xml version="1.0"?>\n<robot name="chain">\n<link name="l0"/>']
    for i in range(1, n + 1):
        axis = "0 0 1" if i % 2 or PLANAR else "0 1 0"
        parts.append(f'<link name="l{i}"><inertial><origin xyz="0.05 0 0"/><mass value="0.5"/>'
                     f'<inertia ixx="1e-4" ixy="0" ixz="0" iyy="5e-4" iyz="0" izz="5e-4"/></inertial></link>')
        parts.append(f'<joint name="j{i}" type="revolute"><parent link="l{i - 1}"/><child link="l{i}"/>'
                     f'<origin xyz="{0.1 if i > 1 else 0.0} 0 0"/><axis xyz="{axis}"/>'
                     f'<limit lower="-3" upper="3" effort="50" velocity="5"/></joint>')
    return "\n".join(parts) + "\n</robot>\n"


def chain_config(folder: Path, n: int, duration: float) -> Path:
    (folder / f"chain{n}.urdf").write_text(chain_urdf(n))
    config = {
        "name": f"chain{n}", "robot": {"urdf": f"chain{n}.urdf", "gravity": [0.0, 0.0, -9.81]},
        "joints": {"stiffness": 2000.0, "motor_inertia": 0.01},
        "reference": {"type": "sinusoid", "amplitude": 0.2, "frequency": 0.5, "phase": -1.5707963267948966,
                      "offset": 0.3},
        "controller": {"type": "adaptive_dsc", "gains": {"suggest": {"bandwidth": 10.0}},
                       "theta_hat0": {"fraction": 0.5}},
        "simulation": {"duration": duration, "mode": "continuous", "output_rate": 500.0, "max_wall_time": 600.0},
    }
    path = folder / f"chain{n}.yaml"
    path.write_text(yaml.safe_dump(config))
    return path


def graph_costs(setup) -> tuple[float, float, int]:
    """Median time [s] of one right-hand side and one exact Jacobian of the compiled loop, and the graph's size."""
    import casadi as ca

    from fjdsc.simulation.compiled.graph import loop_functions

    f = loop_functions(setup.plant, setup.controller, setup.reference, setup.disturbance)
    jac = ca.Function("loop_jacobian", [f.t, f.y, f.p], [ca.jacobian(f.rhs(f.t, f.y, f.p), f.y)])
    y = np.concatenate([setup.x0, np.zeros(setup.controller.state_size)])
    costs = []
    for fn in (f.rhs, jac):
        times = []
        for _ in range(20):
            start = time.perf_counter()
            fn(0.1, y, f.values)
            times.append(time.perf_counter() - start)
        costs.append(float(np.median(times)))
    return costs[0], costs[1], f.rhs.n_instructions()


def chains_block(sizes: list[int], duration: float = 1.0, budget: float = 60.0) -> dict:
    print(f"\n3. chains of short links (gains: suggest), {duration:g} s simulated, engine cvodes, "
          f"wall-time budget {budget:g} s {load()}")
    walls, costs = [], []
    block = {"load": os.getloadavg()[0], "rows": []}
    with tempfile.TemporaryDirectory() as tmp:
        for n in sizes:
            setup = build(load_experiment(chain_config(Path(tmp), n, duration)))
            rhs_cost, jac_cost, size = graph_costs(setup)
            costs.append((n, jac_cost))
            wall, r = timed_run(setup, max_wall_time=budget)
            head = (f"   n={n:3d}  graph {size:6d} instructions, rhs {rhs_cost * 1e6:7.0f} us, "
                    f"Jacobian {jac_cost * 1e3:7.2f} ms;")
            block["rows"].append({"n": n, "jacobian_ms": jac_cost * 1e3, "stopped": bool(r.diverged),
                                  "wall_per_sim_s": None if r.diverged else wall / r.sim_time_s,
                                  "message": r.message if r.diverged else ""})
            if r.diverged:
                print(f"{head} run stopped after {wall:.1f} s at t={r.t[-1]:.4g} s: {r.message}")
                continue
            walls.append((n, wall / r.sim_time_s))
            print(f"{head} {walls[-1][1]:7.3f} s per simulated s ({r.stats.steps} steps)")
    for what, pairs in (("Jacobian evaluation", costs), ("wall per simulated s", walls)):
        if len(pairs) > 1:
            slope = np.polyfit(np.log([n for n, _ in pairs]), np.log([w for _, w in pairs]), 1)[0]
            print(f"   growth of the {what}: ~ n^{slope:.2f} (over n = {', '.join(str(n) for n, _ in pairs)})")
    return block


def step_block(steps: int) -> dict:
    print(f"\n4. Controller.step, {steps} samples at 1 kHz {load()}")
    block = {"load": os.getloadavg()[0], "rows": []}
    print(f"   {'arm':15s} {'median':>8s} {'p99':>8s} {'plain median':>13s} {'plain p99':>10s}")
    for name, path in (("paper (2 DoF)", CONFIGS / "paper" / "baseline.yaml"), ("ur5 (6 DoF)", CONFIGS / "ur5_fj.yaml"),
                       ("panda (7 DoF)", CONFIGS / "panda_fj.yaml")):
        setup = build(load_experiment(path))
        c = setup.controller
        c.compile_step()
        plain = PlainDSC(c.rigid, c.base, c.gains, c.theta_hat0, c.reference)
        samples = inputs(setup, steps)
        time_steps(c, samples[:200]), time_steps(plain, samples[:200])
        f, _ = time_steps(c, samples)
        p, _ = time_steps(plain, samples)
        f, p = f[100:], p[100:]
        print(f"   {name:15s} {np.median(f):6.1f}us {np.percentile(f, 99):6.1f}us {np.median(p):11.1f}us "
              f"{np.percentile(p, 99):8.1f}us")
        block["rows"].append({"arm": name, "median_us": float(np.median(f)), "p99_us": float(np.percentile(f, 99)),
                              "plain_median_us": float(np.median(p)), "plain_p99_us": float(np.percentile(p, 99))})
    return block


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="chains 2 and 6 only, 1000 step samples")
    parser.add_argument("--chains", type=int, nargs="*", default=None, help="chain sizes (default 2 6 12 24)")
    parser.add_argument("--no-plain", action="store_true", help="skip the plain implementation (slow)")
    parser.add_argument("--save", metavar="JSON", help="also write the figures to JSON (the README's speed tables are "
                        "rendered from benchmarks/results/bench_loop.json by tools/docs.py)")
    args = parser.parse_args()
    chains = args.chains if args.chains is not None else ([2, 6] if args.quick else [2, 6, 12, 24])
    import casadi

    print(f"fjdsc closed-loop benchmark, Python {sys.version.split()[0]}, pin {pin.__version__}")
    results = {"machine": {"python": sys.version.split()[0], "pin": pin.__version__, "casadi": casadi.__version__,
                           "cores": os.cpu_count(), "date": time.strftime("%Y-%m-%d")},
               "paper": paper_block(not args.no_plain), "arms": arms_block()}
    if chains:
        results["chains"] = chains_block(chains)
    results["step"] = step_block(1000 if args.quick else 3000)
    if args.save:
        Path(args.save).parent.mkdir(parents=True, exist_ok=True)
        Path(args.save).write_text(json.dumps(results, indent=1) + "\n")
        print(f"\nwritten: {args.save}")


if __name__ == "__main__":
    main()
