# kinova (example-robot-data) with flexible joints under the adaptive DSC, gains suggested by
# the procedure of docs/gain_selection.md at run time: every joint moves 0.3 rad at 0.5 Hz about
# a posture inside its limits; the estimates start at half their true values.
name: kinova_suggest
description: >-
  kinova with joint flexibility (K, J below), a sinusoidal reference of 0.3 rad at 0.5 Hz
  on every joint, estimates from 50 % of nominal, gains from `gains: suggest`
  (docs/gain_selection.md, "Other arms").

robot:
  name: kinova              # example-robot-data's kinova.urdf (Jaco 2, 6 joints, j2s6s200)
  gravity: [0.0, 0.0, -9.81]  # [m/s^2], base z up

joints:
  # K [N.m/rad]. Jaco 2 actuators are strain-wave geared (ratio 100): KA-75+ on joints 1-3 (40-80 N.m,
  # K1 ~ 8e3), KA-58 on the wrists (20 N.m, K1 ~ 2e3). Known to a factor ~2.
  stiffness: [8000.0, 8000.0, 8000.0, 2000.0, 2000.0, 2000.0]
  # J [kg.m^2], reflected to the joint: N^2 J_rotor with N = 100, J_rotor ~ 1e-5 / 3e-6 kg.m^2.
  motor_inertia: [0.1, 0.1, 0.1, 0.03, 0.03, 0.03]

# initial_state left out: q = q_d(0), dq = 0, q_m = q + K^-1 G(q) (static equilibrium), dq_m = 0.

reference:
  # q_d = offset + 0.3 sin(pi t - pi/2) [rad]: starts at rest. Posture: Kinova's home posture; smallest singular value of the finger-tip Jacobian 0.07. The URDF's velocity limits (0.63-0.84 rad/s) are below the reference's 0.94 rad/s peak.
  type: sinusoid
  amplitude: 0.3                                  # [rad]
  frequency: 0.5                                  # [Hz]
  phase: -1.5707963267948966                      # [rad]
  offset: [0.0, 2.9, 1.3, -2.07, 1.4, 0.0]      # [rad]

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
