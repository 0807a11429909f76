"""Types for the command line's numeric arguments (argparse ``type=``): one line naming the bad value."""

from __future__ import annotations

import argparse

#: Largest magnitude of a number on the command line, as in a config file (``fjdsc.schema_types.values.MAX_MAGNITUDE``,
#: a test holds them equal): beyond it products in the law and the gain procedure overflow.
MAX_MAGNITUDE = 1e100


def finite_float(text: str) -> float:
    """An argparse type: a finite number of magnitude at most ``MAX_MAGNITUDE``."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got '{text[:40]}'") from None
    if value != value or value in (float("inf"), float("-inf")):
        raise argparse.ArgumentTypeError(f"expected a finite number, got '{text[:40]}'")
    if abs(value) > MAX_MAGNITUDE:
        raise argparse.ArgumentTypeError(f"expected a number of magnitude at most {MAX_MAGNITUDE:g}, got '{text[:40]}'")
    return value


def positive_float(text: str) -> float:
    """An argparse type: a finite positive number."""
    value = finite_float(text)
    if not value > 0:
        raise argparse.ArgumentTypeError(f"expected a positive number, got '{text[:40]}'")
    return value


def above_one(text: str) -> float:
    """An argparse type: a finite number > 1 (a ratio of nested loop bandwidths)."""
    value = finite_float(text)
    if not value > 1:
        raise argparse.ArgumentTypeError(f"expected a number > 1, got '{text[:40]}'")
    return value


def fraction(text: str) -> float:
    """An argparse type: a number in (0, 1]."""
    value = finite_float(text)
    if not 0 < value <= 1:
        raise argparse.ArgumentTypeError(f"expected a number in (0, 1], got '{text[:40]}'")
    return value


def port(text: str) -> int:
    """An argparse type: a TCP port, 1..65535."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a port number, got '{text}'") from None
    if not 0 < value < 65536:
        raise argparse.ArgumentTypeError(f"expected a port in 1..65535, got {value}")
    return value


def add_config_overrides(parser: argparse.ArgumentParser) -> None:
    """Add ``--duration`` and ``--set KEY=VALUE`` (repeatable), read back by ``fjdsc.config.command_overrides``."""
    parser.add_argument("--duration", type=positive_float, help="override simulation.duration [s]")
    parser.add_argument("--set", action="append", metavar="KEY=VALUE",
                        help="override one config value, e.g. --set controller.theta_hat0.fraction=0 (repeatable)")


def positive_int(text: str) -> int:
    """An argparse type: a whole number >= 1."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got '{text[:40]}'") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a whole number >= 1, got {value}")
    return value
