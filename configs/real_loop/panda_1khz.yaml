# The panda of configs/sampled/panda_1khz.yaml (K, J, posture, reference starting at rest) with the
# gains fjdsc's procedure suggests for a 1 kHz loop (bandwidth 20 rad/s, ratio 2), sampled at 1 kHz.
extends: ../sampled/panda_1khz.yaml
name: panda_1khz_suggested
description: panda, gains suggested for 1 kHz, sampled at 1 kHz
simulation:
  engine: cvodes
  mode: sampled
  sample_rate: 1000.0     # [Hz]
