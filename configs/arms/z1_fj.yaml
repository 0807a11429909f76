# z1 (example-robot-data) with flexible joints under the adaptive DSC, gains suggested by
# the procedure of docs/gain_selection.md at run time: every joint moves 0.3 rad at 0.5 Hz about
# a posture inside its limits; the estimates start at half their true values.
name: z1_suggest
description: >-
  z1 with joint flexibility (K, J below), a sinusoidal reference of 0.3 rad at 0.5 Hz
  on every joint, estimates from 50 % of nominal, gains from `gains: suggest`
  (docs/gain_selection.md, "Other arms").

robot:
  name: z1                  # example-robot-data's z1.urdf (Unitree Z1)
  locked_joints: [jointGripper]
  gravity: [0.0, 0.0, -9.81]  # [m/s^2], base z up

joints:
  # K [N.m/rad]. Z1 joints are quasi-direct drives (planetary gears, low ratio): stiffer than a
  # strain-wave gear of the same torque, 1e4 N.m/rad on joints 1-3, 3e3 on the wrist. Known to a factor ~3.
  stiffness: [10000.0, 10000.0, 10000.0, 3000.0, 3000.0, 3000.0]
  # J [kg.m^2], reflected to the joint: N^2 J_rotor with a low ratio: small, 0.01-0.05 kg.m^2.
  motor_inertia: [0.02, 0.05, 0.02, 0.01, 0.01, 0.01]

# initial_state left out: q = q_d(0), dq = 0, q_m = q + K^-1 G(q) (static equilibrium), dq_m = 0.

reference:
  # q_d = offset + 0.3 sin(pi t - pi/2) [rad]: starts at rest. Posture: elbow bent, wrist pitched (joint 5 at 0.9 rad); smallest singular value of the gripper Jacobian 0.06.
  type: sinusoid
  amplitude: 0.3                                  # [rad]
  frequency: 0.5                                  # [Hz]
  phase: -1.5707963267948966                      # [rad]
  offset: [0.0, 1.5, -1.0, -0.5, 0.9, 0.0]      # [rad]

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
