"""Controllers side by side on one experiment (``fjdsc compare``).

- ``run``: the same arm, reference, disturbance and initial state for each controller, one row each;
- ``cost``: what each law costs, measured the same way in one process;
- ``figures``: the tracking error and motor torque of every controller, per joint.
"""
