"""Run one of the paper's experiments from Python, read its metrics, and vary one setting."""

if __name__ == "__main__":
    from pathlib import Path

    import numpy as np

    from fjdsc import build, load_experiment, run

    config = Path(__file__).resolve().parent.parent / "configs" / "paper" / "baseline.yaml"

    # The paper's nominal run (Figure 2), shortened to 2 s.
    setup = build(load_experiment(config, {"simulation": {"duration": 2.0}}))
    result, metrics = run(setup)
    print(f"{setup.experiment.name}: {setup.rigid.n} joints, {setup.base.count} base parameters")
    print("  base parameters:", ", ".join(setup.base.expressions()))
    print("  max |e| [rad]:", np.round(metrics.max_abs_error, 4),
          " last second [rad]:", np.round(metrics.steady_max_abs_error, 4))
    print("  peak |u| [N.m]:", np.round(metrics.max_abs_torque, 1),
          f" wall {metrics.wall_time_s:.2f} s, {metrics.solver.steps} {metrics.solver.method} steps")

    # The same experiment with the initial estimates at 0, 50 and 80 % of nominal (Figure 3).
    for fraction in (0.0, 0.5, 0.8):
        overrides = {"simulation": {"duration": 2.0}, "controller": {"theta_hat0": {"fraction": fraction}}}
        _, m = run(build(load_experiment(config, overrides)))
        print(f"  theta_hat(0) = {fraction:.0%} of nominal: max |e| = {np.round(m.max_abs_error, 4)} rad")

    # Everything along the run is in `result`: e.g. the spring deflection q_m - q [rad] at its largest.
    deflection = np.abs(result.q_m - result.q).max(axis=0)
    print("  largest spring deflection [rad]:", np.round(deflection, 3))
