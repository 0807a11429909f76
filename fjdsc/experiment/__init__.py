"""From a checked experiment file to its objects and its run.

- ``build``: the arm, the base parameters, the plant, the reference, the controller (its type's ``TYPE.build``;
  ``Setup``), and ``run``;
- ``sizing``: per-joint values and the public ``build_gains`` sized against the loaded arm;
- ``loop_effects``: the loop-effect sections turned into the true plant and the run's ``LoopEffects``;
- ``feasibility``: the reference against the URDF's position, velocity and effort limits (``check_reference``,
  ``Feasibility``), warned at build and printed by ``fjdsc check``.
"""
