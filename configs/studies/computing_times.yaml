# Section 4 of the paper says of its runs from initial estimates at 0, 50 and 80 % of the nominal
# parameters that "their simulation computing times are equal almost". Twenty runs of each.
name: computing_times
description: >-
  The paper's claim that the runs from initial estimates at 0, 50 and 80 % of the nominal
  parameters take almost equal computing times, measured over 20 repeats of each 5 s run
  (cost_s: the whole run in its worker; wall_time_s: the integration alone).
base: paper/baseline
grid:
  controller.theta_hat0.fraction: [0.0, 0.5, 0.8]
repeat: 20
