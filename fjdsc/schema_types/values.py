"""The value types of experiment files: numbers, per-joint vectors, names, each checked once.

Every checker raises ``PydanticCustomError`` with a message that says what was
expected and quotes (briefly) what was given; the schema's error location
supplies the dotted key. YAML 1.1 reads ``1e-3`` and ``2.0e4`` (no dot, or no
exponent sign) as strings: ``number`` is the one place that reads them as the
numbers they spell.
"""

from __future__ import annotations

import math
import re
from typing import Annotated, Any, overload

from pydantic import BeforeValidator
from pydantic_core import PydanticCustomError

from fjdsc.errors import ConfigError, quoted

#: A decimal number as YAML 1.1 may leave it a string (``1e-3``, ``2.0e4``); nothing else.
_NUMBER_TEXT = re.compile(r"[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?")  # ASCII digits only
#: Most entries of a vector: more joints or base parameters than any arm has.
MAX_ENTRIES = 10_000
#: Largest magnitude of a config number: no gain, stiffness, inertia or time in SI units comes near it,
#: and beyond it products in the law overflow to inf (a run that "diverges" at t = 0).
MAX_MAGNITUDE = 1e100
#: Longest string value (a path, a name).
MAX_TEXT = 4096


def _fail(expected: str, value: Any) -> PydanticCustomError:
    return PydanticCustomError("fjdsc", "expected {expected}, got {got}", {"expected": expected, "got": quoted(value)})


def number(value: Any, *, allow_inf: bool = False, expected: str = "a finite number") -> float:
    """A float from an int, a float or a YAML-1.1 number string; bools, NaN and (unless allowed) inf refused."""
    if isinstance(value, str) and len(value) < 64 and _NUMBER_TEXT.fullmatch(value.strip()):
        value = float(value)
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise _fail(expected, value)
    if isinstance(value, int):
        if abs(value) > MAX_MAGNITUDE:
            raise _fail(expected, value)
        value = float(value)
    if math.isnan(value) or (math.isinf(value) and not allow_inf):
        raise _fail(expected, value)
    if math.isfinite(value) and abs(value) > MAX_MAGNITUDE:
        raise _fail(f"{expected} of magnitude at most {MAX_MAGNITUDE:g}", value)
    return value


@overload
def vector(value: list | tuple, *, positive: bool = False, nonnegative: bool = False) -> tuple[float, ...]: ...
@overload
def vector(value: Any, *, positive: bool = False, nonnegative: bool = False) -> float | tuple[float, ...]: ...
def vector(value: Any, *, positive: bool = False, nonnegative: bool = False) -> float | tuple[float, ...]:
    """A number (one value for every joint) or a non-empty list of numbers."""
    what = "a positive number" if positive else "a number >= 0" if nonnegative else "a finite number"
    if isinstance(value, (list, tuple)):
        if not value or len(value) > MAX_ENTRIES:
            raise _fail(f"{what} or a non-empty list of them", value)
        out = []
        for i, item in enumerate(value, start=1):
            try:
                out.append(_checked(number(item, expected=what), positive, nonnegative, what))
            except PydanticCustomError as e:  # the entry's own expectation (a magnitude bound, say)
                raise PydanticCustomError(
                    "fjdsc", "entry {index} of {count}: expected {expected}, got {got}",
                    {"index": i, "count": len(value), "expected": (e.context or {}).get("expected", what),
                     "got": quoted(item)},
                ) from None
        return tuple(out)
    return _checked(number(value, expected=f"{what} or a list of them"), positive, nonnegative, what)


def _list_only(value: Any) -> tuple[float, ...]:
    if not isinstance(value, (list, tuple)):
        raise _fail("a list of numbers", value)
    return tuple(vector(list(value))) if value else ()


def _checked(x: float, positive: bool, nonnegative: bool, what: str) -> float:
    if (positive and not x > 0) or (nonnegative and not x >= 0):
        raise _fail(what, x)
    return x


def gravity(value: Any) -> tuple[float, float, float]:
    """Three finite numbers [m/s^2]."""
    if not isinstance(value, (list, tuple)) or len(value) != 3:
        raise _fail("3 numbers (gx, gy, gz) [m/s^2]", value)
    g = tuple(vector(list(value)))
    if math.hypot(*g) > 981.0:  # fjdsc.model.spec.MAX_GRAVITY
        raise _fail("a gravity of at most 981 m/s^2 (100 g; Earth's is 9.81)", value)
    return g


def text(value: Any) -> str:
    """A non-empty string of printable characters (a path, a name)."""
    if not isinstance(value, str) or not value or len(value) > MAX_TEXT or not value.isprintable():
        raise _fail("a non-empty string of printable characters", value)
    return value


def robot_name(value: Any) -> str:
    """A robot name (``ur5``, ``two_link_fj``, a URDF file stem): short, no path separators."""
    if (not isinstance(value, str) or not value or len(value) > 128 or not value.isprintable()
            or any(c in value for c in "/\\")):
        raise _fail("a robot name such as ur5 or two_link_fj (a file goes in 'urdf')", value)
    return value


def name_list(value: Any) -> tuple[str, ...]:
    """A list of joint names (strings), duplicates refused."""
    if not isinstance(value, (list, tuple)) or len(value) > MAX_ENTRIES:
        raise _fail("a list of joint names", value)
    names = []
    for i, item in enumerate(value, start=1):
        if not isinstance(item, str) or not item or len(item) > 256 or not item.isprintable():
            raise PydanticCustomError("fjdsc", "entry {index}: expected a joint name, got {got}",
                                      {"index": i, "got": quoted(item)})
        names.append(item)
    repeated = sorted({n for n in names if names.count(n) > 1})
    if repeated:
        raise PydanticCustomError("fjdsc", "joints named twice: {names}", {"names": ", ".join(repeated)})
    return tuple(names)


def run_name(value: Any) -> str:
    """An experiment name that is a plain folder name (``fjdsc.files.paths.check_run_name``): it becomes
    ``--out/<name>``, so it may not lead out of ``--out``."""
    from fjdsc.files.paths import check_run_name

    try:
        return check_run_name(value)
    except ConfigError as e:
        raise PydanticCustomError("fjdsc", "{message}", {"message": str(e).split(": ", 1)[-1]}) from None


Number = Annotated[float, BeforeValidator(number)]
PositiveNumber = Annotated[float, BeforeValidator(
    lambda v: _checked(number(v, expected="a positive number"), True, False, "a positive number"))]
NonNegativeNumber = Annotated[float, BeforeValidator(
    lambda v: _checked(number(v, expected="a number >= 0"), False, True, "a number >= 0"))]
#: A positive number or ``.inf`` (no limit).
PositiveOrInf = Annotated[float, BeforeValidator(
    lambda v: _checked(number(v, allow_inf=True, expected="a positive number or .inf"), True, False,
                       "a positive number or .inf"))]
Vector = Annotated[Any, BeforeValidator(vector)]
PositiveVector = Annotated[Any, BeforeValidator(lambda v: vector(v, positive=True))]
Text = Annotated[str, BeforeValidator(text)]
Gravity = Annotated[tuple[float, float, float], BeforeValidator(gravity)]
#: A list of numbers (one per locked joint, say).
NumberList = Annotated[tuple[float, ...], BeforeValidator(_list_only)]
RobotName = Annotated[str, BeforeValidator(robot_name)]
RunName = Annotated[str, BeforeValidator(run_name)]
NameList = Annotated[tuple[str, ...], BeforeValidator(name_list)]
