"""Your own fixed-rate loop: read the joints, call ``Controller.step``, hold the torque, integrate the arm."""

if __name__ == "__main__":
    import time
    from pathlib import Path

    import numpy as np

    from fjdsc import (
        AdaptiveDSC,
        FlexibleJointPlant,
        MeasurementError,
        RobotSpec,
        SinusoidReference,
        ThetaHat,
        compute_base_parameters,
        load_robot,
    )
    from fjdsc.controllers.dsc.tuning.suggest import suggest_gains

    # The arm: any fixed-base URDF on disk (here the paper's two-link arm, found next to this file).
    urdf = Path(__file__).resolve().parent.parent / "urdf" / "two_link_fj.urdf"
    rigid = load_robot(RobotSpec(urdf=str(urdf), gravity=(0.0, -9.8, 0.0)))  # gravity [m/s^2]
    base = compute_base_parameters(rigid)
    n = rigid.n

    # The "real" flexible-joint arm the loop drives (in a lab: the robot and its drivers).
    K = np.full(n, 100.0)  # joint stiffness [N.m/rad] (the paper's)
    J = np.full(n, 0.0197)  # motor inertia reflected to the joint [kg.m^2]
    plant = FlexibleJointPlant(rigid, K, J)

    rate = 1000.0  # control rate [Hz]
    h = 1.0 / rate  # control period [s]
    substeps = 10  # RK4 steps of the arm per control period (0.1 ms each)
    duration = 4.0  # [s]

    # What to track: q_d = offset + amplitude sin(2 pi f t + phase), starting at rest.
    reference = SinusoidReference(
        amplitude=np.full(n, 0.5),  # [rad]
        frequency=np.full(n, 0.5),  # [Hz]
        phase=np.full(n, -np.pi / 2),  # [rad]: q_d'(0) = 0
        offset=np.array([0.3, 0.6]),  # [rad]
    )

    # Gains by the bandwidth ladder (docs/gain_selection.md), sized for a 1 kHz loop:
    # the DSC filters need tau >= 2 / rate, and rho = 2 keeps the loops fast within that cap.
    suggestion = suggest_gains(rigid, K, J, reference, bandwidth=10.0, ratio=2.0, sample_rate=rate, base=base)
    units = {"Lambda1": "1/s", "Lambda2": "N.m.s/rad", "Lambda3": "1/s", "Lambda4": "N.m.s/rad",
             "tau1": "s", "tau2": "s"}
    for name, unit in units.items():
        print(f"{name:8s} = {np.round(suggestion.gains[name], 5)} [{unit}]")
    print("Gamma1..4, eta1..4: adaptation gains normalised to a 1 s adaptation time [1/(units of the excitation^2 s)]")
    for note in suggestion.notes:
        print(f"note: {note}")

    # Estimates start 20 % below the truth: the URDF and the drive data are a little off.
    # (At 1 kHz this arm's loop does not survive a start at 50 %; docs/gain_selection.md says why.)
    nominal = ThetaHat(base.nominal, 1.0 / K, K, J)
    controller = AdaptiveDSC(rigid, base, suggestion.dsc_gains(), ThetaHat.fraction_of(nominal, 0.8), reference)

    # Start at rest on q_d(0), the springs already holding gravity and the first acceleration.
    q_d0, dq_d0, ddq_d0 = reference.sample(0.0)
    q_m0 = q_d0 + (rigid.gravity(q_d0) + rigid.inertia(q_d0) @ ddq_d0) / K
    x = np.concatenate([q_d0, dq_d0, q_m0, dq_d0])  # plant state (q, dq, q_m, dq_m)

    u = np.zeros(n)
    errors, step_times, rejected = [], [], 0
    for k in range(int(round(duration * rate))):
        t = k * h
        q, dq, q_m, dq_m = (v.copy() for v in plant.split(x))  # read the encoders [rad, rad/s]
        if k == 1500:
            dq[0] = np.nan  # a sensor glitch: step rejects it and keeps its state
        start = time.perf_counter()
        try:
            u = controller.step(t, q, dq, q_m, dq_m)  # motor torque [N.m], held for one period
        except MeasurementError as e:
            rejected += 1
            print(f"t = {t:.3f} s: sample rejected ({e}); holding the previous torque")
        step_times.append(time.perf_counter() - start)
        errors.append(q - reference.sample(t)[0])
        x = plant.integrate_held(x, u, h, substeps)  # the arm moves for one period with u held (RK4 substeps)
        if not np.all(np.isfinite(x)) or np.max(np.abs(x)) > 1e4:
            print(f"t = {t:.3f} s: the arm left its bounds; stopping")
            break
        if k % 500 == 0:
            print(f"t = {t:4.2f} s  |q - q_d| = {np.round(np.abs(errors[-1]), 5)} rad  u = {np.round(u, 2)} N.m")

    errors = np.abs(np.array(errors))
    last_second = errors[-int(rate):].max(axis=0)
    print(f"max |q - q_d| over the last second: {np.round(last_second, 5)} rad "
          f"({np.round(100 * last_second / reference.amplitude, 3)} % of the amplitude)")
    print(f"samples rejected: {rejected}; Controller.step median {1e6 * np.median(step_times):.1f} us")
