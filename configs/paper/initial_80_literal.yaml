# Figure 3 of the paper, case (3), read literally: the initial estimates as the paper prints them.
extends: baseline.yaml      # everything else as in Figure 2
name: initial_80_literal
description: >-
  Section 4, Figure 3, case (3): as the baseline, with the initial estimates
  the paper prints for "80 % of nominal". theta_hat1(0) is 0.8 x the paper's
  printed theta1 = (2.84, 0, 0.766, 0.9331, 0, 0.2197), whose first entry its
  own link data give as 2.754 (initial_80.yaml takes 0.8 x the computed beta).

controller:
  theta_hat0:               # the paper's vectors, section 4, item 1, case (3)
    fraction: null          # the baseline's fraction replaced by the vectors below
    theta1: [2.27, 0.0, 0.61, 0.75, 0.0, 0.18]   # base parameters (kg.m, kg.m, kg.m^2, kg.m, kg.m, kg.m^2)
    theta2: [0.008, 0.008]  # K^-1 [rad/(N.m)]
    theta3: [80.0, 80.0]    # K [N.m/rad]
    theta4: [0.016, 0.016]  # J [kg.m^2]
