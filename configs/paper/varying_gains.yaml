# Figure 4 of the paper: adaptation gains modulated by sin(t).
name: varying_gains
description: >-
  Section 4, Figure 4: as the baseline, with Gamma_i = diag(5e-5) sin(t) and
  eta_i = 5e-4 sin(t). sin(t) < 0 for t in (pi, 2 pi): from t = 3.14 s the
  adaptation gains are negative, as the paper's formula gives.

robot:
  urdf: ../../urdf/two_link_fj.urdf   # relative to this file; or `name: ur5` for example-robot-data
  gravity: [0.0, -9.8, 0.0]           # [m/s^2]; the arm moves in the vertical x-y plane

joints:
  stiffness: 100.0          # K [N.m/rad], one value for all joints or a list
  motor_inertia: 0.0197     # J [kg.m^2]

initial_state:              # [rad], [rad/s]; default: on the reference, q_m = q + K^-1 G(q)
  q: [0.0, 0.0]
  dq: [0.0, 0.0]
  q_m: [0.0, 0.0]
  dq_m: [0.0, 0.0]

reference:
  type: sinusoid            # q_d = offset + amplitude sin(2 pi frequency t + phase)
  amplitude: 1.0            # [rad]
  frequency: 1.0            # [Hz]
  phase: 0.0                # [rad]
  offset: 0.0               # [rad]

controller:
  type: adaptive_dsc
  gains:                    # a number (all joints), a list, or {schedule: sin, amplitude: A, omega: w}
    Lambda1: 60.0           # [1/s]
    Lambda2: 60.0           # [N.m.s/rad]
    Lambda3: 150.0          # [1/s]
    Lambda4: 5.0            # [N.m.s/rad]
    tau1: 0.001             # [s]
    tau2: 0.001             # [s]
    Gamma1: {schedule: sin, amplitude: 5.0e-5, omega: 1.0}
    Gamma2: {schedule: sin, amplitude: 5.0e-5, omega: 1.0}
    Gamma3: {schedule: sin, amplitude: 5.0e-5, omega: 1.0}
    Gamma4: {schedule: sin, amplitude: 5.0e-5, omega: 1.0}
    eta1: {schedule: sin, amplitude: 5.0e-4, omega: 1.0}
    eta2: {schedule: sin, amplitude: 5.0e-4, omega: 1.0}
    eta3: {schedule: sin, amplitude: 5.0e-4, omega: 1.0}
    eta4: {schedule: sin, amplitude: 5.0e-4, omega: 1.0}
  theta_hat0:
    fraction: 0.0           # of the nominal theta1..theta4; or theta1: [...], ..., theta4: [...]

simulation:
  duration: 5.0             # [s]
  mode: continuous          # continuous (co-simulation) or sampled (Controller.step at sample_rate)
  method: BDF               # stiff integrator: BDF, Radau or LSODA
  rtol: 1.0e-6
  atol: 1.0e-8
  output_rate: 1000.0       # [Hz], rows of timeseries.csv
