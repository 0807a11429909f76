"""The vocabulary of experiment files, below every package that declares a config section.

- ``section``: ``Section``, the frozen pydantic base that refuses unknown keys, naming the nearest one;
- ``values``: numbers, per-joint vectors and names, each checked once.

The experiment schema (``fjdsc.config``) and each controller's own section are written with it.
"""
