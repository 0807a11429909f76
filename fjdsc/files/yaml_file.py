"""Reading a YAML file that may be hostile: size, encoding, aliases and nesting bounded.

``yaml.SafeLoader`` only (no tags run), with a key given twice refused. A file over ``MAX_BYTES``, text that is
not UTF-8, nesting deeper than ``MAX_DEPTH`` or more than ``MAX_NODES`` values
once aliases are expanded (a "billion laughs" file) is refused with one line,
quickly, and its content is never echoed whole.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from fjdsc.errors import ConfigError

MAX_BYTES = 1 << 20
MAX_DEPTH = 32
MAX_NODES = 200_000


def read_yaml(path: Path, source: str) -> Any:
    """The document in ``path``, checked for size, encoding, nesting and alias expansion.

    Raises:
        ConfigError: naming ``source`` and what is wrong with the file.
    """
    try:
        if not path.is_file():
            raise ConfigError("not a file", source=source)
        size = path.stat().st_size
        if size > MAX_BYTES:
            raise ConfigError(f"file is {size} bytes, expected at most {MAX_BYTES} (1 MiB) for a config", source=source)
        raw = path.read_bytes()
    except OSError as e:
        raise ConfigError(f"cannot read: {e.strerror or e}", source=source) from e
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        raise ConfigError(f"not UTF-8 text (byte {e.start} is 0x{raw[e.start]:02x}); a config is a YAML text file",
                          source=source) from e
    return parse_yaml(text, source)


def parse_yaml(text: str, source: str) -> Any:
    """``yaml.safe_load`` of ``text`` with the bounds of ``read_yaml``.

    Raises:
        ConfigError: the text is not YAML, too deep, or too large once aliases are expanded.
    """
    try:
        data = _safe_load_unique(text)
    except yaml.YAMLError as e:
        first = str(e).replace("\n", " ").strip()
        raise ConfigError(f"not valid YAML: {first[:200]}", source=source) from e
    except RecursionError as e:
        raise ConfigError(f"nested too deeply (at most {MAX_DEPTH} levels)", source=source) from e
    except (ValueError, OverflowError) as e:  # e.g. an integer of more than 4300 digits
        raise ConfigError(f"a value cannot be read ({type(e).__name__}: {str(e).split(';')[0][:100]})",
                          source=source) from e
    check_bounds(data, source)
    return data


class _UniqueKeySafeLoader(yaml.SafeLoader):
    """PyYAML's SafeLoader (no tags run), refusing a key given twice in one mapping (PyYAML keeps the last)."""

    def construct_mapping(self, node, deep=False):
        seen = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=deep)
            try:
                repeated = key in seen
                seen.add(key)
            except TypeError:  # an unhashable key: the base class says so
                break
            if repeated:
                raise yaml.constructor.ConstructorError(
                    None, None, f"key {key!r} is given twice in one mapping (line {key_node.start_mark.line + 1})",
                    key_node.start_mark)
        return super().construct_mapping(node, deep=deep)


def _safe_load_unique(text: str) -> Any:
    """``yaml.safe_load`` with duplicate keys refused (the same loader class, one check more)."""
    loader = _UniqueKeySafeLoader(text)
    try:
        return loader.get_single_data()
    finally:
        loader.dispose()


def check_bounds(data: Any, source: str) -> None:
    """Refuse a document nested deeper than MAX_DEPTH or with more than MAX_NODES values (aliases
    expanded); stops counting at the limit, so a 9⁹-leaf alias bomb costs MAX_NODES steps.

    Raises:
        ConfigError: naming the limit that was passed.
    """
    stack = [(data, 0)]
    count = 0
    while stack:
        value, depth = stack.pop()
        count += 1
        if count > MAX_NODES:
            raise ConfigError(f"more than {MAX_NODES} values once YAML aliases are expanded; "
                              "a config is a few hundred", source=source)
        if depth > MAX_DEPTH:
            raise ConfigError(f"nested deeper than {MAX_DEPTH} levels", source=source)
        if isinstance(value, dict):
            for key, item in value.items():
                if not isinstance(key, str):
                    raise ConfigError(f"keys must be strings, got a key of type {type(key).__name__}", source=source)
                stack.append((item, depth + 1))
        elif isinstance(value, list):
            stack.extend((item, depth + 1) for item in value)
