"""From a checked experiment file to its objects and its run.

- ``build``: the arm, the base parameters, the plant, the reference, the controller (``Setup``), and ``run``;
- ``sizing``: the gain and projection sections sized against the loaded arm (n joints, p base parameters);
- ``loop_effects``: the loop-effect sections turned into the true plant and the run's ``LoopEffects``.
"""
