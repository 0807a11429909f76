"""Checks of the values handed to fjdsc from Python, one helper each.

- ``arguments``: values handed to fjdsc's objects when they are built (plant, gains, tuning);
- ``sizes``: config values sized against the arm (one number for all entries, or one per entry);
- ``runtime``: the numbers a user's own loop hands over at run time (``Controller.step``, loop effects).

Experiment files are checked by the config schema (``fjdsc.config``) before any object is built.
"""
