"""The reproduction of the paper's section 4 (``fjdsc reproduce``): its runs, its claims judged, its report.

Modules, in the order the data flows:

- ``criteria``: the thresholds and windows every verdict depends on, fixed before the runs.
- ``runs``: one finished paper run (setup, result, metrics) and window measurements on it.
- ``comparison``: every controller on the baseline experiment (``fjdsc compare``).
- ``law_count``: the calls into the rigid model one law evaluation makes, on a counting model.
- ``convergence``: the start of the baseline again with tighter integrator tolerances.
- ``bursts``: the long runs of the motor-torque bursts, linearised along the run.
- ``parallel``: where the pieces of work run (worker processes, or this process).
- ``evidence``: what the claims are judged on, the verdicts, and ``NotCheckable``.
- ``text``: numbers as the report's text writes them.
- ``checks``, ``comparison_checks``: one measurement per claim, evidence in, verdict and numbers out.
- ``claims``: the paper's claims as data (words, criterion, check, likely cause).
- ``citation``: the paper's title and authors.
- ``parameters``: the paper's θ1..θ4 beside fjdsc's true values and final estimates.
- ``figures``: the paper's Figures 2-5 remade, and the signals the paper leaves out.
- ``sections``: one module per section of the report.
- ``builder``: the report as a ``fjdsc.report.document.Document``, its sections in order.
- ``reproduce``: runs every paper experiment and writes the run folders and the report.

The command line is ``fjdsc.cli.reproduce``; the document model and its renderers are ``fjdsc.report``.
"""
