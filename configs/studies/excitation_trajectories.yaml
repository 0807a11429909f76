# 1,000 excitation trajectories on the paper's arm (configs/trajectories/paper_arm_excitation.yaml): each run
# draws its own Fourier coefficients (reference.draw.seed = the run's seed), scaled into the joint limits.
# The coefficients are inputs of the compiled loop, so the whole study builds one loop.
name: excitation_trajectories
description: >-
  The paper's arm and gains over 1,000 identification excitation trajectories (5 harmonics of 0.1 Hz, each
  drawn from its own seed and scaled into the URDF's limits), 5 s each: how well the DSC tracks trajectories
  it was not tuned on, relative to each trajectory's own amplitude.
base: ../trajectories/paper_arm_excitation.yaml
seed_key: reference.draw.seed
repeat: 1000
seed: 2026
