# so100 (example-robot-data) with flexible joints under the adaptive DSC, gains suggested by
# the procedure of docs/gain_selection.md at run time: every joint moves 0.3 rad at 0.5 Hz about
# a posture inside its limits; the estimates start at half their true values.
name: so100_suggest
description: >-
  so100 with joint flexibility (K, J below), a sinusoidal reference of 0.3 rad at 0.5 Hz
  on every joint, estimates from 50 % of nominal, gains from `gains: suggest`
  (docs/gain_selection.md, "Other arms").

robot:
  name: so100                 # example-robot-data's so100.urdf
  locked_joints: [gripper]
  gravity: [0.0, 0.0, -9.81]  # [m/s^2], base z up

joints:
  # K [N.m/rad]. SO-100 joints are Feetech STS3215 hobby servos: a 1:345 plastic/metal spur train
  # with backlash, tens of N.m/rad at the output (1.9 N.m stall torque). Known to a factor ~3.
  stiffness: [30.0, 30.0, 30.0, 15.0, 15.0]
  # J [kg.m^2], reflected to the joint: N^2 J_rotor with N = 345 and a ~4e-8 kg.m^2 coreless rotor.
  motor_inertia: [0.005, 0.005, 0.005, 0.003, 0.003]

# initial_state left out: q = q_d(0), dq = 0, q_m = q + K^-1 G(q) (static equilibrium), dq_m = 0.

reference:
  # q_d = offset + 0.3 sin(pi t - pi/2) [rad]: starts at rest. Posture: shoulder raised, elbow bent; smallest singular value of the jaw Jacobian 0.05. The URDF's 35 N.m effort limits are far above the servo's 1.9 N.m.
  type: sinusoid
  amplitude: 0.3                                  # [rad]
  frequency: 0.5                                  # [Hz]
  phase: -1.5707963267948966                      # [rad]
  offset: [0.0, 1.6, -1.6, -0.6, 0.0]      # [rad]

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
