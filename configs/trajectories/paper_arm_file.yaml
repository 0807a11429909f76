# The paper's two-link arm and gains (Figure 2) tracking a recorded joint trajectory instead of the sinusoid:
# configs/trajectories/data/paper_arm_recorded.csv, 100 Hz over 6 s, written by
# examples/make_recorded_trajectory.py (a smooth random motion from rest at q = 0).
extends: ../paper/baseline.yaml   # everything else as in Figure 2
name: paper_arm_file
description: >-
  The paper's arm and adaptive DSC tracking recorded samples (t, joint1, joint2 at 100 Hz,
  positions only) through a C2 cubic spline, q(0) = q_m(0) = 0, all estimates theta_hat(0) = 0.

reference:
  type: file                          # q_d from the samples of a CSV, NPZ or Parquet file
  path: data/paper_arm_recorded.csv   # relative to this file; columns t [s] and one per joint by name [rad]

simulation:
  duration: 5.0                       # [s]: the file must cover it (it spans 0 .. 6 s)
