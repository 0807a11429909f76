"""A real arm's loop from your own code: encoders, estimated velocities, a delay, a torque limit and friction."""

if __name__ == "__main__":
    from pathlib import Path

    import numpy as np

    from fjdsc import (
        AdaptiveDSC,
        FlexibleJointPlant,
        RobotSpec,
        SinusoidReference,
        ThetaHat,
        compute_base_parameters,
        load_robot,
    )
    from fjdsc.controllers.dsc.tuning.suggest import suggest_gains
    from fjdsc.loop_effects import DelayLine, Friction, Sensors, saturate

    urdf = Path(__file__).resolve().parent.parent / "urdf" / "two_link_fj.urdf"
    rigid = load_robot(RobotSpec(urdf=str(urdf), gravity=(0.0, -9.8, 0.0)))  # gravity [m/s^2]
    base = compute_base_parameters(rigid)
    n = rigid.n
    K, J = np.full(n, 100.0), np.full(n, 0.0197)  # stiffness [N.m/rad], motor inertia [kg.m^2]
    rate, substeps, duration = 1000.0, 10, 4.0  # control rate [Hz], RK4 steps per period, run [s]
    h = 1.0 / rate

    # The controller knows K, J and the URDF; the arm it drives also has friction it does not know.
    friction = Friction.per_joint(n, motor_viscous=0.02, motor_coulomb=0.2,  # [N.m.s/rad, N.m]
                                  coulomb_width=0.01)  # [rad/s]
    plant = FlexibleJointPlant(rigid, K, J, friction)
    reference = SinusoidReference(amplitude=np.full(n, 0.5), frequency=np.full(n, 0.5),  # [rad, Hz]
                                  phase=np.full(n, -np.pi / 2), offset=np.array([0.3, 0.6]))  # [rad]
    gains = suggest_gains(rigid, K, J, reference, bandwidth=10.0, ratio=2.0, sample_rate=rate, base=base).dsc_gains()
    theta_hat0 = ThetaHat.fraction_of(ThetaHat(base.nominal, 1 / K, K, J), 0.8)
    controller = AdaptiveDSC(rigid, base, gains, theta_hat0, reference)

    # What sits between the law and the arm: 17-bit link encoders, 17-bit motor encoders behind a 100:1
    # gear (so 2^17 * 100 counts per joint revolution of q_m), velocities by backward difference, one
    # sample of delay, and a 60 N.m limit. (With velocities through a 200 Hz filter instead, this loop
    # loses the arm: the filter's lag adds to the delay's.)
    sensors = Sensors(n, h, link_counts=2**17, motor_counts=2**17 * 100, velocity="backward_difference", seed=1)
    line = DelayLine(1, n)
    limit = np.full(n, 60.0)  # [N.m]

    q_d0, dq_d0, ddq_d0 = reference.sample(0.0)
    x = np.concatenate([q_d0, dq_d0, q_d0 + rigid.gravity(q_d0) / K, dq_d0])  # (q, dq, q_m, dq_m)
    errors, saturated = [], 0
    for k in range(int(round(duration * rate))):
        t = k * h
        q, dq, q_m, dq_m = sensors.measure(x, k)  # what the encoders and the estimator give [rad, rad/s]
        u = saturate(line.push(controller.step(t, q, dq, q_m, dq_m)), limit)  # applied torque [N.m]
        saturated += bool(np.any(np.abs(u) >= limit))
        errors.append(x[:n] - reference.sample(t)[0])
        x = plant.integrate_held(x, u, h, substeps)  # the arm moves for one period with u held (RK4 substeps)
        if k % 1000 == 0:
            print(f"t = {t:4.2f} s  |q - q_d| = {np.round(np.abs(errors[-1]), 5)} rad  u = {np.round(u, 2)} N.m")
    last_second = np.abs(np.array(errors[-int(rate):])).max(axis=0)
    print(f"max |q - q_d| over the last second: {np.round(last_second, 5)} rad; "
          f"samples at the torque limit: {saturated} of {len(errors)}")
