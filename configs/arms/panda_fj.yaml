# panda (example-robot-data) with flexible joints under the adaptive DSC, gains suggested by
# the procedure of docs/gain_selection.md at run time: every joint moves 0.3 rad at 0.5 Hz about
# a posture inside its limits; the estimates start at half their true values.
name: panda_suggest
description: >-
  panda with joint flexibility (K, J below), a sinusoidal reference of 0.3 rad at 0.5 Hz
  on every joint, estimates from 50 % of nominal, gains from `gains: suggest`
  (docs/gain_selection.md, "Other arms").

robot:
  name: panda               # example-robot-data's panda.urdf
  locked_joints: [panda_finger_joint1, panda_finger_joint2]   # the gripper is held shut
  gravity: [0.0, 0.0, -9.81]  # [m/s^2], base z up

joints:
  # K [N.m/rad], J [kg.m^2]: as configs/panda_fj.yaml (whose comments give the sources).
  stiffness: [10000.0, 10000.0, 10000.0, 10000.0, 2000.0, 2000.0, 2000.0]
  motor_inertia: [0.1, 0.1, 0.1, 0.1, 0.03, 0.03, 0.03]

# initial_state left out: q = q_d(0), dq = 0, q_m = q + K^-1 G(q) (static equilibrium), dq_m = 0.

reference:
  # q_d = offset + 0.3 sin(pi t - pi/2) [rad]: starts at rest. Posture: the "ready" posture, as configs/panda_fj.yaml.
  type: sinusoid
  amplitude: 0.3                                  # [rad]
  frequency: 0.5                                  # [Hz]
  phase: -1.5707963267948966                      # [rad]
  offset: [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]   # [rad]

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
