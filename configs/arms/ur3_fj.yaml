# ur3 (example-robot-data) with flexible joints under the adaptive DSC, gains suggested by
# the procedure of docs/gain_selection.md at run time: every joint moves 0.3 rad at 0.5 Hz about
# a posture inside its limits; the estimates start at half their true values.
name: ur3_suggest
description: >-
  ur3 with joint flexibility (K, J below), a sinusoidal reference of 0.3 rad at 0.5 Hz
  on every joint, estimates from 50 % of nominal, gains from `gains: suggest`
  (docs/gain_selection.md, "Other arms").

robot:
  name: ur3                 # example-robot-data's ur3_robot.urdf (its effort limits are the UR10's)
  gravity: [0.0, 0.0, -9.81]  # [m/s^2], base z up

joints:
  # K [N.m/rad]. UR3 joints 1-3 are UR "size 1" drives (strain-wave gear ~ size 14, K1 ~ 3e3),
  # wrists "size 0" (~ size 11, K1 ~ 1e3). Known to a factor ~2.
  stiffness: [3000.0, 3000.0, 3000.0, 1000.0, 1000.0, 1000.0]
  # J [kg.m^2], reflected to the joint: N^2 J_rotor with N ~ 101, J_rotor ~ 5e-6 / 2e-6 kg.m^2.
  motor_inertia: [0.05, 0.05, 0.05, 0.02, 0.02, 0.02]

# initial_state left out: q = q_d(0), dq = 0, q_m = q + K^-1 G(q) (static equilibrium), dq_m = 0.

reference:
  # q_d = offset + 0.3 sin(pi t - pi/2) [rad]: starts at rest. Posture: as configs/ur5_fj.yaml; smallest singular value of the tool0 Jacobian along the path 0.10.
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
