# The paper's arm under Controller.step at 1 kHz, gains sized for that rate (docs/gain_selection.md).
name: paper_arm_1khz
description: The paper's two-link arm (K = 100 N.m/rad, J = 0.0197 kg.m^2), sampled
  at 1 kHz
robot:
  name: two_link_fj
  gravity:
  - 0.0
  - -9.8
  - 0.0
joints:
  stiffness: 100.0
  motor_inertia: 0.0197
reference:
  amplitude: 0.5
  frequency: 0.5
  phase: -1.5707963267948966
  offset:
  - 0.3
  - 0.6
controller:
  gains:
    suggest:
      bandwidth: 10.0
      ratio: 2.0
  theta_hat0:
    fraction: 0.5
simulation:
  duration: 4.0
  mode: sampled
  sample_rate: 1000.0
  plant_substep: 0.0001
  output_rate: 1000.0
