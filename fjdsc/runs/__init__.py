"""One run's figures and files.

- ``metrics``: ``Metrics`` and ``compute_metrics``, the figures of a ``Result``;
- ``loop_metrics``: the figures of a run's loop effects (saturation, noise, delay);
- ``files``: a run on disk (``metrics.json``, ``timeseries.csv``, ``config.yaml``, plots), written atomically;
- ``plots``: the PNG plots of a run.
"""
