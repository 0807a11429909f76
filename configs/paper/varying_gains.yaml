# Figure 4 of the paper: adaptation gains modulated by sin(t).
extends: baseline.yaml      # everything else as in Figure 2
name: varying_gains
description: >-
  Section 4, Figure 4: as the baseline, with Gamma_i = diag(5e-5) sin(t) and
  eta_i = 5e-4 sin(t). sin(t) < 0 for t in (pi, 2 pi): from t = 3.14 s the
  adaptation gains are negative, as the paper's formula gives.

controller:
  gains:                    # the other gains (Lambda, tau) as in the baseline
    Gamma1: {schedule: sin, amplitude: 5.0e-5, omega: 1.0}
    Gamma2: {schedule: sin, amplitude: 5.0e-5, omega: 1.0}
    Gamma3: {schedule: sin, amplitude: 5.0e-5, omega: 1.0}
    Gamma4: {schedule: sin, amplitude: 5.0e-5, omega: 1.0}
    eta1: {schedule: sin, amplitude: 5.0e-4, omega: 1.0}
    eta2: {schedule: sin, amplitude: 5.0e-4, omega: 1.0}
    eta3: {schedule: sin, amplitude: 5.0e-4, omega: 1.0}
    eta4: {schedule: sin, amplitude: 5.0e-4, omega: 1.0}
