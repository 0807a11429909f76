# UR5 of configs/ur5_fj.yaml, sampled at 5 kHz
# Controller.step at 5 kHz with the torque held between samples; gains from the
# procedure of docs/gain_selection.md sized for that rate (tau >= 2 sample periods, ratio 2).
name: ur5_5khz
description: UR5 of configs/ur5_fj.yaml, sampled at 5 kHz
robot:
  name: ur5
  gravity:
  - 0.0
  - 0.0
  - -9.81
joints:
  stiffness:
  - 20000.0
  - 20000.0
  - 20000.0
  - 3000.0
  - 3000.0
  - 3000.0
  motor_inertia:
  - 0.2
  - 0.2
  - 0.2
  - 0.05
  - 0.05
  - 0.05
initial_state:
  q:
  - -0.4
  - -1.5
  - 1.2
  - -2.3
  - -1.97
  - -0.5
  dq:
  - 0.0
  - 0.0
  - 0.0
  - 0.0
  - 0.0
  - 0.0
  q_m:
  - -0.4
  - -1.500907
  - 1.199246
  - -2.30003
  - -1.97
  - -0.5
  dq_m:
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
  - 0.3
  - 0.4
  - 0.4
  - 0.5
  frequency:
  - 0.5
  - 0.4
  - 0.5
  - 0.6
  - 0.6
  - 0.7
  phase: -1.5707963267948966
  offset:
  - 0.0
  - -1.2
  - 1.5
  - -1.9
  - -1.57
  - 0.0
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
