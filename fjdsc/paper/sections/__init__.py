"""The report's sections, one module each, in the report's order.

- ``summary``: the paper cited, how many claims hold, each run in one line.
- ``tracking``: tracking errors, effort and cost per run (section ``runs``).
- ``paper_figures``: the paper's Figures 2-5 remade (section ``figures``).
- ``signals``: torques, estimates and V(t), which the paper leaves out.
- ``comparison``: the other controllers on the baseline experiment (section ``controllers``).
- ``claims``: the paper's claims against the measurements.
- ``bursts``: the motor-torque bursts and bounded adaptation.
- ``parameters``: the paper's θ1..θ4, fjdsc's values and the estimates.
- ``reproducibility``: command, versions, digests and the tolerance check.

Each takes the finished runs (or the evidence it shows) and returns a ``fjdsc.report.document.Section``.
"""
