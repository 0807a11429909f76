"""Checks of the numbers a user's own loop hands to fjdsc at run time (``Controller.step``, ``fjdsc.loop_effects``).

A real number is an ``int`` (not a ``bool``), a ``float``, a numpy integer or
floating scalar, or any other ``numbers.Real``; an array of them has an integer
or floating dtype. Text (even ``"1.5"``), bytes, bools, complex numbers, objects,
``None``, ragged or nested lists and masked entries are refused, never coerced:
a measurement that arrives as the wrong kind of value is a bug in the caller's
loop, and silently reading it as a number would drive the arm with it.

The checks raise ``Refused`` with the reason in words; the caller turns it into
its own error (``MeasurementError``, ``ConfigError``) naming the argument.
"""

from __future__ import annotations

import numbers
from typing import Any

import numpy as np

from fjdsc.errors import ConfigError, MeasurementError, quoted

#: Most joints (or entries of a per-joint vector) fjdsc takes: more than any arm has; a count beyond it is a typo.
MAX_JOINTS = 10_000
#: Largest seed or sample index [-]: a count beyond it cannot come from a run (2^62 samples at 1 MHz is 146,000 years).
MAX_INDEX = 2**62
#: dtype kinds read as real numbers: floating, signed and unsigned integer.
REAL_KINDS = "fiu"
#: What the other dtype kinds are, for a message.
_KIND_NAMES = {"b": "bools", "c": "complex numbers", "U": "text", "S": "bytes", "O": "Python objects",
               "M": "dates", "m": "time spans", "V": "raw records"}


class Refused(Exception):
    """A value that is not what a check asked for; ``reason`` says what it is instead."""

    def __init__(self, reason: str) -> None:
        super().__init__(reason)
        self.reason = reason


def _what(item: Any) -> str:
    """A short description of a value that is not a real number."""
    if isinstance(item, (bool, np.bool_)):
        return f"the bool {item!r}"
    if isinstance(item, (str, bytes, bytearray)):
        return f"the text {quoted(item)}"
    if isinstance(item, (complex, np.complexfloating)):
        return f"the complex number {quoted(item)}"
    if item is None:
        return "None"
    if isinstance(item, np.ndarray):
        return f"an array of shape {item.shape}"
    return f"a value of type {type(item).__name__}"


def real_number(value: Any) -> float:
    """``value`` as a float: a real number, or a 0-d array of one (``np.float64(0.1)``, ``np.array(2)``).

    Raises:
        Refused: not a real number, or beyond float's range (an ``int`` of 400 digits).
    """
    if isinstance(value, np.ndarray) and value.ndim == 0 and value.dtype.kind in REAL_KINDS:
        value = value[()]
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise Refused(_what(value))
    try:
        with np.errstate(over="ignore"):
            return float(value)
    except OverflowError:
        raise Refused(f"{quoted(value)}, too large for a float") from None


def real_array(value: Any, shape: tuple[int, ...] | None = None, *, finite: bool = True) -> np.ndarray:
    """``value`` as a new float64 array: a numpy array of integer or floating dtype, or a (nested) list of real numbers.

    Args:
        value: the value to check.
        shape: the shape it must have, or None for any.
        finite: refuse NaN and ±inf entries (a longdouble beyond float64's range becomes inf).

    Raises:
        Refused: text, bytes, bools, complex, objects, masked entries, a ragged list, another shape,
            or (with ``finite``) a non-finite entry.
    """
    if isinstance(value, (str, bytes, bytearray)):
        raise Refused(_what(value))
    if isinstance(value, np.ma.MaskedArray) and np.ma.is_masked(value):
        raise Refused("a masked array with masked entries")
    if isinstance(value, (list, tuple)):
        if shape is not None and len(shape) == 1 and len(value) != shape[0]:
            raise Refused(f"a list of {len(value)} entries")  # before reading a long list item by item
        _check_items(value)
        try:
            arr = np.array(value, dtype=float)
        except OverflowError:
            raise Refused("an entry too large for a float") from None
        except (TypeError, ValueError):
            raise Refused(f"a ragged list ({quoted(value)})") from None
    else:
        try:
            arr = np.asarray(value)
        except Exception as e:  # noqa: BLE001 (any failure of a foreign object's own conversion)
            raise Refused(f"{quoted(value)}, which numpy cannot read ({type(e).__name__})") from None
    if arr.dtype.kind not in REAL_KINDS:
        got = _KIND_NAMES.get(arr.dtype.kind, f"dtype {arr.dtype}")
        raise Refused(f"{_what(value)}" if arr.ndim == 0 else f"an array of {got} (dtype {arr.dtype})")
    if shape is not None and arr.shape != shape:
        raise Refused(f"shape {arr.shape}")
    with np.errstate(over="ignore"):
        out = arr.astype(np.float64)  # a copy: the caller's array is never kept
    if finite and not np.isfinite(out).all():
        bad = np.flatnonzero(~np.isfinite(out.ravel()))
        raise Refused(f"a non-finite entry (NaN, inf or beyond float64's range) at index {int(bad[0])}")
    return out


def _check_items(value: list | tuple, depth: int = 0) -> None:
    """Every leaf of a (nested) list is a real number (bools, text, complex and objects refused)."""
    for i, item in enumerate(value):
        if isinstance(item, (list, tuple)) and depth < 8:
            _check_items(item, depth + 1)
        elif isinstance(item, np.ndarray):
            if item.dtype.kind not in REAL_KINDS:
                raise Refused(f"entry {i} is an array of {_KIND_NAMES.get(item.dtype.kind, str(item.dtype))}")
        elif isinstance(item, (bool, np.bool_)) or not isinstance(item, numbers.Real):
            raise Refused(f"entry {i} is {_what(item)}")


def whole_number(value: Any, least: int, most: int) -> int:
    """``value`` as an int in [least, most]: an ``int`` or numpy integer (a float with an integer value too).

    Raises:
        Refused: a bool, a non-integer, or outside the range.
    """
    if isinstance(value, (bool, np.bool_)):
        raise Refused(_what(value))
    if isinstance(value, (int, np.integer)):
        k = int(value)
    elif isinstance(value, (float, np.floating)) and np.isfinite(value) and float(value).is_integer():
        k = int(value)
    else:
        raise Refused(_what(value) if not isinstance(value, numbers.Real) else f"{quoted(value)}, not a whole number")
    if not least <= k <= most:
        raise Refused(f"{quoted(k)}, outside [{least}, {most:,}]")
    return k


def positive_number(value: Any, *, allow_inf: bool = False) -> float:
    """``real_number`` that is > 0 and finite (or +inf when ``allow_inf``).

    Raises:
        Refused: not a real number, NaN, <= 0, or inf when not allowed.
    """
    x = real_number(value)
    if not (x > 0 and (allow_inf or np.isfinite(x))):
        raise Refused(quoted(x))
    return x


def checked(check, value: Any, *args, owner: str, name: str, expected: str, sample: bool = False, **kwargs):
    """``check(value, *args, **kwargs)``, its ``Refused`` raised as fjdsc's error naming ``owner`` and ``name``.

    Args:
        check: one of the checks above.
        value: the value given for argument ``name``.
        owner: the function or class taking it (``DelayLine``, ``Sensors.measure``).
        name: the argument's name.
        expected: what it must be, in words (``"an integer in [1, 100000]"``).
        sample: a per-sample signal (MeasurementError) rather than a setting (ConfigError).

    Raises:
        MeasurementError: (``sample``) ``value`` refused; ``name`` is the argument.
        ConfigError: (otherwise) ``value`` refused; ``expected`` and ``got`` say what was expected and what came.
    """
    try:
        return check(value, *args, **kwargs)
    except Refused as e:
        message = f"{owner}: {name} must be {expected}, got {e.reason}"
        if sample:
            raise MeasurementError(message, name=name) from None
        raise ConfigError(message, expected=expected, got=e.reason) from None
