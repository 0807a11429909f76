# The paper's disturbance run with the estimates projected onto intervals around nominal.
extends: ../disturbance.yaml         # everything else as in the paper's run
name: bounded_disturbance
description: >-
  As configs/paper/disturbance.yaml, with the standard parameter projection of the
  adaptation laws (eq. 38): K^-1 estimate in [0.5, 1.5] x K^-1, K estimate in
  [0.5, 2] x K, J estimate in [0.75, 2] x J; theta1 and the leakage eta as in
  the paper. Estimates that start outside (theta_hat(0) = 0) start clipped
  into the intervals. Judged over 20 s by fjdsc reproduce (bursts section).

# Why these intervals (measured with the paper's disturbance run, CVODES rtol 1e-6): each one alone, or any
# two, still let the torque burst or the run diverge within 20 s (J only: diverged at 15.1 s; J and K^-1:
# 19.0 s; K only: 16.1 s; K and J: 16.6 s; K and K^-1: bursts to 3e3 N.m); all three with K^-1 <= 2 K^-1
# held 20 s but diverged at 21.5 s; with K^-1 <= 1.5 K^-1 the disturbance and baseline runs stay bounded
# over 60 s. A larger leakage (eta = 5e-3) changed nothing: it pulls the estimates towards 0, not back.
controller:
  projection:               # fractions of the nominal K^-1, K, J (intervals per joint)
    theta2: {lower_fraction: 0.5, upper_fraction: 1.5}
    theta3: {lower_fraction: 0.5, upper_fraction: 2.0}
    theta4: {lower_fraction: 0.75, upper_fraction: 2.0}
