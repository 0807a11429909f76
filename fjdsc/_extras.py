"""The optional dependencies, by extra, and the one-line error when one is missing.

The core (``pip install fjdsc``) is what ``Controller.step`` and ``fjdsc run --no-plots`` need. The rest
comes with an extra, imported only where it is used:

- ``fjdsc[plots]``: matplotlib (the figures of ``fjdsc run``, ``compare``, ``study`` and ``reproduce``);
- ``fjdsc[study]``: dask[distributed], pyarrow, tqdm (``fjdsc study``: its tables, progress bar and
  Dask executors);
- ``fjdsc[viewer]``: meshcat (``fjdsc view`` and the HTML animation);
- ``fjdsc[trajectories]``: ruckig (``reference.type: move``), pin-pink and daqp (``reference.type: cartesian``);
- ``fjdsc[all]``: every one of them.
"""

from __future__ import annotations

import importlib
from types import ModuleType

from fjdsc.errors import FjdscError

#: The distributions of each extra, as pyproject.toml declares them (tests/test_extras.py holds the two equal).
EXTRAS: dict[str, tuple[str, ...]] = {
    "plots": ("matplotlib",),
    "study": ("dask[distributed]", "pyarrow", "tqdm"),
    "viewer": ("meshcat",),
    "trajectories": ("ruckig", "pin-pink", "daqp"),
}


class MissingExtra(FjdscError, ImportError):
    """An optional dependency that is not installed.

    Attributes:
        what: what needs it, e.g. ``"fjdsc study's tables"``.
        module: the top-level module that could not be imported, e.g. ``"pyarrow"``.
        extra: the extra that installs it, e.g. ``"study"``.
    """

    def __init__(self, what: str, module: str, extra: str) -> None:
        self.what, self.module, self.extra = what, module, extra
        super().__init__(f"{what} needs {module}: pip install 'fjdsc[{extra}]'")


def require(extra: str, module: str, what: str) -> ModuleType:
    """Import ``module`` of the extra ``extra``, or say in one line how to install it.

    Args:
        extra: a key of ``EXTRAS``.
        module: the module to import (``"matplotlib"``, ``"distributed"``, ``"meshcat.geometry"``).
        what: what needs it, for the message.

    Returns:
        The imported module.

    Raises:
        MissingExtra: the module (or one it imports) is not installed.
    """
    if extra not in EXTRAS:
        raise ValueError(f"no extra {extra!r}: one of {sorted(EXTRAS)}")
    try:
        return importlib.import_module(module)
    except ImportError as e:
        missing = (e.name or module).split(".")[0]
        raise MissingExtra(what, missing, extra) from e
