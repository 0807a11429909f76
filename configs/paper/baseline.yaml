# Figure 2 of the paper: the two-link flexible-joint arm of section 4 under the
# adaptive DSC with the paper's gains, every estimate starting at 0.
name: baseline
description: >-
  Section 4, Figure 2: q_d = sin(2 pi t) on both links, q(0) = q_m(0) = 0,
  all estimates theta_hat(0) = 0, the paper's gains.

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
    Gamma1: 5.0e-5
    Gamma2: 5.0e-5
    Gamma3: 5.0e-5
    Gamma4: 5.0e-5
    eta1: 5.0e-4
    eta2: 5.0e-4
    eta3: 5.0e-4
    eta4: 5.0e-4
  theta_hat0:
    fraction: 0.0           # of the nominal theta1..theta4; or theta1: [...], ..., theta4: [...]
  # projection:             # optional, off by default (eq. 38 as printed): keep estimates in intervals, e.g.
  #   theta4: {lower_fraction: 0.75, upper_fraction: 2.0}   # of nominal; or {lower: [...], upper: [...]}
  # (theta1..theta4 each optional; configs/paper/bounded/ uses it)

simulation:
  duration: 5.0             # [s]
  mode: continuous          # continuous (co-simulation) or sampled (Controller.step at sample_rate)
  method: BDF               # stiff integrator: BDF, Radau or LSODA
  rtol: 1.0e-6
  atol: 1.0e-8
  output_rate: 1000.0       # [Hz], rows of timeseries.csv
