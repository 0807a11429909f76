"""The thresholds and windows the claims are judged by, fixed before any run was looked at.

Every number a verdict depends on is here, with the reading of the paper's
words it encodes. Relative errors are |e_j| / A_j, A_j the reference
amplitude of joint j [rad].
"""

from __future__ import annotations

#: The paper's "about 5 %" error level of Figure 2 [fraction of A_j].
PAPER_LEVEL = 0.05
#: Tolerance on the paper's "about": ±50 %.
ABOUT_TOLERANCE = 0.5
#: "Small", "slight", "weak": the paper's own 5 % with the tolerance, 7.5 % of A_j.
SMALL = PAPER_LEVEL * (1.0 + ABOUT_TOLERANCE)
#: Lower end of "about 5 %" read as a level, 2.5 % of A_j.
LEVEL_LOW = PAPER_LEVEL * (1.0 - ABOUT_TOLERANCE)
#: The "beginning phase": the first period of q_d = sin(2πt), 0 ≤ t ≤ 1 s.
BEGINNING_PHASE_S = 1.0
#: The paper's bound on errors in the beginning phase [fraction of A_j].
BEGINNING_BOUND = 0.15
#: The final window of "steady" errors [s] (the metrics' ``steady_*``: t ≥ T − 1 s).
STEADY_WINDOW_S = 1.0
#: A run must be this long [s] for its final window to lie after the beginning phase.
STEADY_MIN_DURATION_S = BEGINNING_PHASE_S + STEADY_WINDOW_S
#: The paper's "weak quickly in 0.1 sec" [s].
WEAK_WITHIN_S = 0.1
#: "Equal almost": each wall time within ±20 % of the mean of the compared runs.
EQUAL_TIME_TOLERANCE = 0.2
#: "Not growing": max over the last 1 s ≤ 1.5 × max over the second before.
GROWTH_LIMIT = 1.5
#: The bursts' cause is read from the growth before each burst only when it exceeds the burst-free runs' largest
#: growth by this fraction: a thinner margin is within what a longer run or another integrator can move.
BURST_MARGIN = 0.25
#: The burst-free runs' largest growth counts as their ceiling only if it is not still rising: the largest over
#: the last ``CEILING_TAIL`` of the run exceeds the largest before it by no more than ``CEILING_RISE``.
CEILING_TAIL, CEILING_RISE = 0.25, 0.01

#: The experiments of configs/paper/, by the figure they remake.
BASELINE = "baseline"
INITIAL_RUNS = ("baseline", "initial_50", "initial_80")
VARYING_GAINS = "varying_gains"
DISTURBANCE = "disturbance"

#: "More than 20 % of input amplitude": the NN method's error the paper reports [fraction of A_j].
NN_ERROR_LEVEL = 0.20
#: "At least twice": the NN method's time over the DSC's.
NN_TIME_FACTOR = 2.0
