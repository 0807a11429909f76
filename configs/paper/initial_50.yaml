# Figure 3 of the paper: initial estimates at 50 % of nominal.
extends: baseline.yaml      # everything else as in Figure 2
name: initial_50
description: >-
  Section 4, Figure 3: as the baseline, with every estimate theta_hat(0) at
  50 % of its nominal value.

controller:
  theta_hat0:
    fraction: 0.5           # of the nominal theta1..theta4
