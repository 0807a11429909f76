# Figure 3 of the paper, case (2), read literally: the initial estimates as the paper prints them.
extends: baseline.yaml      # everything else as in Figure 2
name: initial_50_literal
description: >-
  Section 4, Figure 3, case (2): as the baseline, with the initial estimates
  the paper prints for "50 % of nominal". theta_hat1(0) is 0.5 x the paper's
  printed theta1 = (2.84, 0, 0.766, 0.9331, 0, 0.2197), whose first entry its
  own link data give as 2.754 (initial_50.yaml takes 0.5 x the computed beta).

controller:
  theta_hat0:               # the paper's vectors, section 4, item 1, case (2)
    fraction: null          # the baseline's fraction replaced by the vectors below
    theta1: [1.42, 0.0, 0.38, 0.47, 0.0, 0.11]   # base parameters (kg.m, kg.m, kg.m^2, kg.m, kg.m, kg.m^2)
    theta2: [0.005, 0.005]  # K^-1 [rad/(N.m)]
    theta3: [50.0, 50.0]    # K [N.m/rad]
    theta4: [0.01, 0.01]    # J [kg.m^2]
