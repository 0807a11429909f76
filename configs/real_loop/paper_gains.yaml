# The paper's arm and gains (Figure 2) under Controller.step with the torque held between
# samples: the loop whose slowest stable rate docs/real_loop.md reports (fjdsc min-rate).
extends: ../paper/baseline.yaml
name: paper_gains_sampled
description: Figure 2's loop, the paper's gains, sampled at 50 kHz (the torque held between samples)
simulation:
  engine: cvodes
  mode: sampled
  sample_rate: 50000.0     # [Hz]
  plant_substep: 1.0e-4    # [s], largest RK4 step of the plant between samples
