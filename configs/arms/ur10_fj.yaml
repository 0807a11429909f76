# ur10 (example-robot-data) with flexible joints under the adaptive DSC, gains suggested by
# the procedure of docs/gain_selection.md at run time: every joint moves 0.3 rad at 0.5 Hz about
# a posture inside its limits; the estimates start at half their true values.
name: ur10_suggest
description: >-
  ur10 with joint flexibility (K, J below), a sinusoidal reference of 0.3 rad at 0.5 Hz
  on every joint, estimates from 50 % of nominal, gains from `gains: suggest`
  (docs/gain_selection.md, "Other arms").

robot:
  name: ur10                # example-robot-data's ur10_robot.urdf
  gravity: [0.0, 0.0, -9.81]  # [m/s^2], base z up

joints:
  # K [N.m/rad]. UR10 joints 1-2 are UR "size 4" (330 N.m, strain-wave gear ~ size 32-40, K1 ~ 4e4),
  # the elbow "size 3" (K1 ~ 2e4, as UR5's), the wrists "size 2" (~ size 20, K1 ~ 7e3). Known to a factor ~2.
  stiffness: [40000.0, 40000.0, 20000.0, 7000.0, 7000.0, 7000.0]
  # J [kg.m^2], reflected to the joint: N^2 J_rotor with N ~ 101, J_rotor ~ 4e-5 / 2e-5 / 1e-5 kg.m^2.
  motor_inertia: [0.4, 0.4, 0.2, 0.1, 0.1, 0.1]

# initial_state left out: q = q_d(0), dq = 0, q_m = q + K^-1 G(q) (static equilibrium), dq_m = 0.

reference:
  # q_d = offset + 0.3 sin(pi t - pi/2) [rad]: starts at rest. Posture: as configs/ur5_fj.yaml; smallest singular value of the tool0 Jacobian along the path 0.26.
  type: sinusoid
  amplitude: 0.3                                  # [rad]
  frequency: 0.5                                  # [Hz]
  phase: -1.5707963267948966                      # [rad]
  offset: [0.0, -1.2, 1.5, -1.9, -1.57, 0.0]      # [rad]

controller:
  type: adaptive_dsc
  gains:
    suggest: {bandwidth: 20.0}   # [rad/s]; the rest at the defaults of fjdsc.controllers.dsc.tuning.suggest.suggest_gains
  theta_hat0:
    fraction: 0.5           # every estimate (beta, K^-1, K, J) starts at 50 % of its true value

simulation:
  duration: 4.0             # [s]; the steady metrics are over the last second
  mode: continuous
  output_rate: 500.0        # [Hz]
  max_wall_time: 120.0      # [s]: a run going unstable stops instead of crawling
