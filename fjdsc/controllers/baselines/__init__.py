"""Baselines without adaptation, each law written once.

- ``stateless``: their common base (no internal state);
- ``sections``: their ``controller`` sections; ``build``: a baseline from its section (``for_arm``);
- ``computed_torque_rigid``: computed torque on the rigid model, blind to the springs;
- ``pd_gravity``: motor-side PD with gravity compensation and feed-forward (Tomei 1991);
- ``singular_perturbation``: Spong's composite control of stiff flexible joints (1987).
"""
