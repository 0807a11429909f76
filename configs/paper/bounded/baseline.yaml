# The paper's baseline run with the estimates projected onto intervals around nominal.
extends: ../baseline.yaml         # everything else as in the paper's run
name: bounded_baseline
description: >-
  As configs/paper/baseline.yaml, with the standard parameter projection of the
  adaptation laws (eq. 38): K^-1 estimate in [0.5, 2] x K^-1, K estimate in
  [0.5, 2] x K, J estimate in [0.75, 2] x J; theta1 and the leakage eta as in
  the paper. Estimates that start outside (theta_hat(0) = 0) start clipped
  into the intervals. Kept bounded over 20 s (fjdsc reproduce, bursts section).

controller:
  projection:               # fractions of the nominal K^-1, K, J (intervals per joint)
    theta2: {lower_fraction: 0.5, upper_fraction: 2.0}
    theta3: {lower_fraction: 0.5, upper_fraction: 2.0}
    theta4: {lower_fraction: 0.75, upper_fraction: 2.0}
