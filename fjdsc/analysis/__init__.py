"""Analyses of a loop beyond one run's metrics.

- ``linearised``: the closed loop linearised along a run;
- ``min_rate``: the slowest sampled control rate at which a loop stays stable (``fjdsc min-rate``), found by
  ``bisect``, a geometric bisection of a monotone pass/fail predicate;
- ``torque``: peak motor torque against the arm's effort limits, and what its reference needs;
- ``typical_effects``: each loop effect at a typical value for an arm, as the config sections that switch it on.
"""
