"""The ``fjdsc`` command: ``main`` parses and dispatches; one module per subcommand.

``gains``, ``compare``, ``reproduce``, ``view``, ``min_rate`` and ``study`` each register their subcommand;
``arguments`` (argparse types), ``progress`` (a terminal progress bar) and ``summary`` (the one line per run)
serve them. Errors are one line on stderr with exit codes 2 (bad input), 3 (a run diverged) and 130.
"""
