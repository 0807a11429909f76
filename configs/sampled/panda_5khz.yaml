# Panda of configs/panda_fj.yaml, sampled at 5 kHz
# Controller.step at 5 kHz with the torque held between samples; gains from the
# procedure of docs/gain_selection.md sized for that rate (tau >= 2 sample periods, ratio 2).
name: panda_5khz
description: Panda of configs/panda_fj.yaml, sampled at 5 kHz
robot:
  name: panda
  locked_joints:
  - panda_finger_joint1
  - panda_finger_joint2
  gravity:
  - 0.0
  - 0.0
  - -9.81
joints:
  stiffness:
  - 10000.0
  - 10000.0
  - 10000.0
  - 10000.0
  - 2000.0
  - 2000.0
  - 2000.0
  motor_inertia:
  - 0.1
  - 0.1
  - 0.1
  - 0.1
  - 0.03
  - 0.03
  - 0.03
initial_state:
  q:
  - -0.4
  - -1.085
  - -0.4
  - -2.656
  - -0.4
  - 1.271
  - 0.285
  dq:
  - 0.0
  - 0.0
  - 0.0
  - 0.0
  - 0.0
  - 0.0
  - 0.0
  q_m:
  - -0.4
  - -1.084509
  - -0.399308
  - -2.653979
  - -0.399733
  - 1.271804
  - 0.285005
  dq_m:
  - 0.0
  - 0.0
  - 0.0
  - 0.0
  - 0.0
  - 0.0
  - 0.0
reference:
  type: sinusoid
  amplitude:
  - 0.4
  - 0.3
  - 0.4
  - 0.3
  - 0.4
  - 0.3
  - 0.5
  frequency:
  - 0.5
  - 0.4
  - 0.5
  - 0.4
  - 0.6
  - 0.6
  - 0.7
  phase: -1.5707963267948966
  offset:
  - 0.0
  - -0.785
  - 0.0
  - -2.356
  - 0.0
  - 1.571
  - 0.785
controller:
  type: adaptive_dsc
  gains:
    suggest:
      bandwidth: 20.0
      ratio: 2.0
  theta_hat0:
    fraction: 0.5
simulation:
  duration: 4.0
  mode: sampled
  sample_rate: 5000.0
  plant_substep: 0.0001
  output_rate: 1000.0
