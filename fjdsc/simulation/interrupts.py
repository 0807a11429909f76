"""Ctrl-C and SIGTERM kept as interrupts through CasADi.

CasADi checks for signals inside its calls (CVODES's right-hand side, its virtual
machine): Python's handler raises ``KeyboardInterrupt`` there, and CasADi turns it
into its own failure (``CV_RHSFUNC_FAIL``, a ``RuntimeError``) after printing
``rhs failed: KeyboardInterrupt``. An engine reading that as an integrator failure
would retrace the piece and carry on, with other numbers.

Inside :func:`kept` the handlers of SIGINT and SIGTERM take note of the signal
before they run; :func:`check` then raises ``KeyboardInterrupt`` wherever a CasADi
failure is read, and the block itself ends with ``KeyboardInterrupt`` when a signal
came during it, whatever became of the exception. What is written on stderr
between the signal and the block's end (CasADi's report of the interrupt) is dropped.
"""

from __future__ import annotations

import signal
import sys
import threading
from collections.abc import Iterator
from contextlib import contextmanager

SIGNALS = (signal.SIGINT, signal.SIGTERM)
_seen: list[int] = []  # signals noted by the handlers of the outermost `kept` block
_depth = 0


class _Quiet:
    """sys.stderr once interrupted: what CasADi writes there (``rhs failed: KeyboardInterrupt``, in pieces)
    is dropped until the block ends; the command then says it was interrupted."""

    def __init__(self, stream) -> None:
        self._stream = stream

    def write(self, text: str) -> int:
        return len(text)

    def __getattr__(self, name):
        return getattr(self._stream, name)


def _noting(previous):
    """A handler that notes the signal, then runs ``previous`` (which raises, e.g. ``KeyboardInterrupt``)."""

    def handler(signum, frame):
        if not _seen and not isinstance(sys.stderr, _Quiet):
            sys.stderr = _Quiet(sys.stderr)
        _seen.append(signum)
        previous(signum, frame)

    return handler


def pending() -> bool:
    """Whether SIGINT or SIGTERM came during the current :func:`kept` block."""
    return bool(_seen)


def check() -> None:
    """Raise ``KeyboardInterrupt`` if a signal came during the current :func:`kept` block (call it where a
    CasADi failure is read: the failure may be the interrupt)."""
    if _seen:
        raise KeyboardInterrupt


@contextmanager
def kept() -> Iterator[None]:
    """A block whose interrupts stay interrupts: any exception (or none) becomes ``KeyboardInterrupt`` when
    SIGINT or SIGTERM came during it.

    Only Python-level handlers are wrapped (an ignored or default signal stays as it was), and only in the
    main thread, where Python runs its handlers.
    """
    global _depth
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {s: signal.getsignal(s) for s in SIGNALS}
    wrapped = {s: h for s, h in previous.items() if callable(h)}
    if _depth == 0:
        _seen.clear()
    _depth += 1
    stderr = sys.stderr
    for s, h in wrapped.items():
        signal.signal(s, _noting(h))
    try:
        yield
    except KeyboardInterrupt:
        raise
    except BaseException as e:
        if _seen:
            raise KeyboardInterrupt from e
        raise
    else:
        if _seen:
            raise KeyboardInterrupt
    finally:
        _depth -= 1
        if _depth == 0:
            _seen.clear()
        for s, h in wrapped.items():
            signal.signal(s, h)
        if isinstance(sys.stderr, _Quiet) and not isinstance(stderr, _Quiet):
            sys.stderr = stderr
