"""The reproduction report of the paper's section 4 (``fjdsc reproduce``).

Modules, in the order the data flows:

- ``records``: one finished run (setup, result, metrics) and window measurements on it.
- ``criteria``: the thresholds and windows every verdict depends on, fixed before the runs.
- ``checks``: one measurement per claim, evidence in, verdict and numbers out.
- ``claims``: the paper's claims as data (words, criterion, check, likely cause).
- ``parameters``: the paper's θ1..θ4 beside fjdsc's true values and final estimates.
- ``figures``: the paper's Figures 2-5 remade, and the signals the paper leaves out.
- ``signals``, ``content``: the report's sections, as a ``document.Document``.
- ``provenance``: versions, digests of configs and metrics, the git state.
- ``render``: Markdown, and one self-contained HTML page.
- ``reproduce``: runs every paper experiment and writes runs and report.
- ``commands``: the ``fjdsc reproduce`` subcommand.
"""
