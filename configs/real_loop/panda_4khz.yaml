# The panda of configs/sampled/panda_1khz.yaml (K, J, posture, reference starting at rest) with the
# gains fjdsc's procedure suggests for a 4 kHz loop (bandwidth 20 rad/s, ratio 2), sampled at 4 kHz.
extends: ../sampled/panda_1khz.yaml
name: panda_4khz_suggested
description: panda, gains suggested for 4 kHz, sampled at 4 kHz
simulation:
  engine: cvodes
  mode: sampled
  sample_rate: 4000.0     # [Hz]
