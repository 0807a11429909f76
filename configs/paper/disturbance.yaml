# Figure 5 of the paper: external joint disturbances.
extends: baseline.yaml      # everything else as in Figure 2
name: disturbance
description: >-
  Section 4, Figure 5: as the baseline, with link-side joint disturbances
  50 sin(2 pi t) N.m on link 1 and 35 sin(4 pi t) N.m on link 2.

disturbance:               # link-side torque tau_ext = amplitude sin(2 pi frequency t + phase)
  type: sinusoid
  amplitude: [50.0, 35.0]   # [N.m]
  frequency: [1.0, 2.0]     # [Hz]: 50 sin(2 pi t), 35 sin(4 pi t)
