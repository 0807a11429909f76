"""Analyses of finished runs: the closed loop linearised along a run (``linearised``)."""
