"""The DSC's gain procedure: gains from an arm's D(q), K, J and its reference.

- ``suggest``: ``suggest_gains``, the procedure (docs/gain_selection.md);
- ``joint_model``: the one-joint closed loop it sizes against, linearised at theta_hat = theta;
- ``defaults``: its defaults, importable without loading the procedure (for ``fjdsc gains --help``).
"""
