# Tracking error and peak motor torque against the control rate, for each controller, on the
# paper's arm in sampled mode (torque held between samples; plant by RK4 at 0.1 ms or finer).
name: sample_rate
description: >-
  The paper's arm under each controller at control rates from 500 Hz to 10 kHz (sampled mode,
  zero-order hold). The DSC's gains are suggested for each rate (gains: suggest, bandwidth
  10 rad/s); the baselines use their own default rules. Reference 0.5 sin(pi t - pi/2) about
  (0.3, 0.6) rad, 4 s per run, estimates from 50 % of the truth.
base: sampled/paper_arm_1khz
grid:
  controller.type: [adaptive_dsc, dsc_known, pd_gravity, singular_perturbation, computed_torque_rigid, rbf_nn_backstepping]
  simulation.sample_rate: [500, 1000, 2000, 5000, 10000]   # [Hz]
