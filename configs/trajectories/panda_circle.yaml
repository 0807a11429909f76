# panda (example-robot-data) with flexible joints under the adaptive DSC: its flange (panda_link8) draws a
# horizontal circle of 0.1 m radius twice, at one turn per 3.5 s, between a smooth start and stop of 1 s
# each (8 s in all). The circle is solved into joint positions by pink's IK before the run
# (reference.type: cartesian); K, J, gains and estimates as configs/arms/panda_fj.yaml.
name: panda_circle
description: >-
  panda with joint flexibility (K, J below), its flange drawing a horizontal circle of radius 0.1 m
  twice in 8 s (reference.type: cartesian, IK by pink), estimates from 50 % of nominal, gains from
  `gains: suggest`.

robot:
  name: panda               # example-robot-data's panda.urdf
  locked_joints: [panda_finger_joint1, panda_finger_joint2]   # the gripper is held shut
  gravity: [0.0, 0.0, -9.81]  # [m/s^2], base z up

joints:
  # K [N.m/rad], J [kg.m^2]: as configs/panda_fj.yaml (whose comments give the sources).
  stiffness: [10000.0, 10000.0, 10000.0, 10000.0, 2000.0, 2000.0, 2000.0]
  motor_inertia: [0.1, 0.1, 0.1, 0.1, 0.03, 0.03, 0.03]

# initial_state left out: the arm starts at rest on the path, q = q_d(0), q_m = q + K^-1 G(q).

reference:
  type: cartesian
  frame: panda_link8        # the flange
  seed: [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]   # [rad] the "ready" posture: the IK starts here
  circle:
    radius: 0.1             # [m]; the circle passes through the flange's position at the seed
    normal: [0.0, 0.0, 1.0] # horizontal, counterclockwise seen from above
    period: 3.5             # [s] per turn
    turns: 2
    ramp: 1.0               # [s] smooth start and stop: 2 x 3.5 + 1 = 8 s
  orientations: hold        # the flange keeps the seed's orientation (pointing down)
  sample_rate: 25.0         # [Hz] IK samples (201, 200 pieces); the joints keep the flange within 3 µm of the circle
                            # between them (100 Hz: the same, and a run 4x as long, its post-processing
                            # evaluating the reference table at every output sample)

controller:
  type: adaptive_dsc
  gains:
    suggest: {bandwidth: 20.0}   # [rad/s]; the rest at the defaults of fjdsc.controllers.dsc.tuning.suggest.suggest_gains
  theta_hat0:
    fraction: 0.5           # every estimate (beta, K^-1, K, J) starts at 50 % of its true value

simulation:
  duration: 8.0             # [s]; the steady metrics are over the last second
  mode: continuous
  output_rate: 500.0        # [Hz]
  max_wall_time: 300.0      # [s]: a run going unstable stops instead of crawling
