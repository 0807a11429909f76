# Franka Emika Panda (example-robot-data, fingers locked) with flexible joints
# under the adaptive DSC: all seven joints move about the "ready" posture; the
# estimates start at half their true values.
name: panda_fj
description: >-
  Panda with joint flexibility (K, J below), a seven-joint sinusoidal reference
  about q0 = (0, -pi/4, 0, -3pi/4, 0, pi/2, pi/4) rad, estimates from 50 % of
  nominal, gains from `fjdsc gains` (docs/gain_selection.md).

robot:
  name: panda               # example-robot-data's panda.urdf
  locked_joints: [panda_finger_joint1, panda_finger_joint2]   # the gripper is held shut: 7 joints remain
  gravity: [0.0, 0.0, -9.81]  # [m/s^2], base z up

joints:
  # K [N.m/rad]. Franka publishes no joint stiffness; the drives are strain-wave
  # gears (ratio ~100) in series with a strain-gauge joint-torque sensor, which
  # makes a joint softer than its gear. Joints 1-4 (87 N.m) are of the size-20/25
  # class, catalogue K1..K3 ~ 1.3e4..4.4e4 N.m/rad; with the sensor in series we
  # take 1.0e4. Joints 5-7 (12 N.m), size 11-14, K1 ~ 1e3..3e3: we take 2.0e3.
  # Known to a factor ~2.
  stiffness: [10000.0, 10000.0, 10000.0, 10000.0, 2000.0, 2000.0, 2000.0]
  # J [kg.m^2] = N^2 J_rotor with N ~ 100 and J_rotor ~ 1e-5 kg.m^2 (joints 1-4),
  # ~ 3e-6 kg.m^2 (joints 5-7): 0.10 and 0.03. MuJoCo Menagerie's Panda model
  # uses an armature of 0.1 kg.m^2 on every joint, the same order.
  motor_inertia: [0.10, 0.10, 0.10, 0.10, 0.03, 0.03, 0.03]

initial_state:
  # q = q_d(0) = offset - amplitude (the reference starts at rest, phase -pi/2);
  # q_m = q + K^-1 G(q): static equilibrium.
  q: [-0.4, -1.085, -0.4, -2.656, -0.4, 1.271, 0.285]                          # [rad]
  dq: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]                                       # [rad/s]
  q_m: [-0.4, -1.084509, -0.399308, -2.653979, -0.399733, 1.271804, 0.285005]   # [rad]
  dq_m: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]                                     # [rad/s]

reference:
  # About the "ready" posture, inside every joint limit (joint 4 stays in
  # [-3.07, -0.07], joint 6 in [-0.02, 3.75]); the smallest singular value of the
  # hand Jacobian along the path is 0.19. Peak speed 2.2 rad/s < 2.61 (joint 7).
  type: sinusoid
  amplitude: [0.4, 0.3, 0.4, 0.3, 0.4, 0.3, 0.5]            # [rad]
  frequency: [0.5, 0.4, 0.5, 0.4, 0.6, 0.6, 0.7]            # [Hz]
  phase: -1.5707963267948966                                # [rad]: q_d'(0) = 0
  offset: [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]     # [rad]

controller:
  type: adaptive_dsc
  # Printed by (docs/gain_selection.md explains each step):
  #   fjdsc gains configs/panda_fj.yaml --bandwidth 20
  # see configs/ur5_fj.yaml for the ladder in one line.
  gains:
    Lambda1: [37.23, 27.31, 35.04, 28.5, 56.46, 48.82, 102.7]  # [1/s]
    Lambda2: [55.95, 83.22, 63.18, 76.42, 5.84, 7.81, 2.059]  # [N.m.s/rad]
    Lambda3: [335.1, 245.8, 315.3, 256.5, 508.2, 439.4, 924.3]  # [1/s]
    Lambda4: [100.5, 73.73, 94.6, 76.94, 45.74, 39.55, 83.18]  # [N.m.s/rad]
    tau1: [0.0003316, 0.0004521, 0.0003523, 0.0004332, 0.0002186, 0.0002529, 0.0001202]  # [s]
    tau2: [0.0003316, 0.0004521, 0.0003523, 0.0004332, 0.0002186, 0.0002529, 0.0001202]  # [s]
    Gamma1: [0.01704, 0.01368, 0.2283, 2.811, 0.001525, 0.001525, 0.001525, 6.114, 0.2058, 0.01368, 0.001644, 0.001525, 0.001525, 0.001525, 0.1197, 1.151, 0.05313, 0.208, 0.09205, 0.001525, 0.001525, 2.329, 0.01368, 0.007967, 0.01109, 0.001525, 0.001525, 0.001525, 0.01333, 0.009496, 0.04882, 0.001525, 0.002659, 0.001525, 0.001525, 0.01683, 0.003066, 0.002884, 0.001525, 0.001525, 0.0007579, 0.0009848, 0.000915]  # one per base parameter
    Gamma2: [0.0002839, 0.0001037, 6.85e-05, 1.709e-05, 0.0006298, 0.0008522, 0.0002259]
    Gamma3: [9.078e+08, 9.908e+07, 1.147e+08, 1.741e+07, 4.14e+07, 3.58e+07, 7.53e+07]
    Gamma4: [1.008, 0.64, 0.3649, 0.2766, 0.1645, 0.1896, 0.1744]
    eta1: 0.0004693
    eta2: 11.73
    eta3: 1.102e-11
    eta4: 0.0002277
  theta_hat0:
    fraction: 0.5           # every estimate (beta, K^-1, K, J) starts at 50 % of its true value

simulation:
  duration: 4.0             # [s]; the steady metrics are over the last second
  mode: continuous
  method: BDF
  rtol: 1.0e-6
  atol: 1.0e-8
  output_rate: 500.0        # [Hz]
