"""Which file a config argument names, and what kind of file it is.

Every command that takes a config (``run``, ``compare``, ``min-rate``, ``study``, ``gains``, ``params``)
resolves its argument here: a file that exists, else a bundled config by name (``paper/baseline``),
else one line naming the nearest bundled names. A study file given where an experiment is expected (or
the reverse) is refused naming the right command.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from fjdsc._resources import configs_dir
from fjdsc.errors import ConfigError, quoted


def bundled_config_names() -> list[str]:
    """The names of the bundled configs (``paper/baseline``, ``studies/sample_rate``, ...), sorted."""
    root = configs_dir()
    return sorted(str(p.relative_to(root).with_suffix("")) for p in root.rglob("*.yaml"))


def find_config(name_or_path: str | Path) -> Path | None:
    """The config file a command-line argument names, or None when it names none.

    A file that exists wins; else a bundled config by name, with or without ``.yaml``
    (``paper/baseline``, ``ur5_fj``). Every command that takes a config (``run``, ``compare``,
    ``min-rate``, ``study``, ``gains``, ``params``) resolves its argument through this one function.
    """
    text = str(name_or_path)
    if not text or len(text) > 4096 or "\0" in text:
        return None
    path = Path(text)
    try:
        if path.is_file():
            return path
    except (OSError, ValueError):
        return None
    stem = text if text.endswith((".yaml", ".yml")) else f"{text}.yaml"
    try:
        bundled = configs_dir() / stem
    except ConfigError:
        return None
    if ".." not in Path(stem).parts and not Path(stem).is_absolute() and bundled.is_file():
        return bundled
    return None


def resolve_config_path(name_or_path: str | Path) -> Path:
    """A config file from a path, or a bundled config by name (``paper/baseline``); see ``find_config``.

    Raises:
        ConfigError: neither a file nor a bundled config of that name exists (naming the nearest
            bundled names, in one line).
    """
    text = str(name_or_path)
    if not text or len(text) > 4096 or "\0" in text:
        raise ConfigError(f"expected a config file or bundled config name, got {quoted(text)}")
    found = find_config(text)
    if found is not None:
        return found
    if Path(text).is_dir():
        raise ConfigError("is a folder, expected a YAML file (several files: configs/paper/*.yaml)", source=text)
    raise ConfigError(f"no such config file{_nearest_names(text)}", source=text)


def _query(text: str) -> str:
    """A config argument as a bundled name would be written: no ``.yaml``, no leading ``configs/``."""
    query = text[:-5] if text.endswith(".yaml") else text[:-4] if text.endswith(".yml") else text
    return query[len("configs/"):] if query.startswith("configs/") else query


def nearest_config_names(text: str) -> list[str]:
    """Up to three bundled config names nearest ``text`` (``difflib``), whole or by their last part."""
    import difflib

    names = bundled_config_names()
    query = _query(text)
    close = difflib.get_close_matches(query, names, n=3, cutoff=0.6)
    if not close:  # a bare stem (baselin) against the names' last parts
        stems = {name.rsplit("/", 1)[-1]: name for name in names}
        close = [stems[s] for s in difflib.get_close_matches(query.rsplit("/", 1)[-1], list(stems), n=3, cutoff=0.6)]
    return close


def _nearest_names(text: str) -> str:
    """``"; did you mean paper/baseline?"`` for the bundled names nearest ``text`` (or how to list them)."""
    names = bundled_config_names()
    query = _query(text)
    close = nearest_config_names(text)
    if close:
        return f"; did you mean {' or '.join(close)}? ({len(names)} bundled configs under {configs_dir()})"
    folder = query.rsplit("/", 1)[0] + "/" if "/" in query else ""
    inside = [name for name in names if folder and name.startswith(folder)]
    if inside:
        return f"; none is near it; bundled configs in {folder}: {', '.join(n[len(folder):] for n in inside)}"
    groups = sorted({name.split("/", 1)[0] + ("/" if "/" in name else "") for name in names})
    return f"; none is near it; bundled configs: {', '.join(groups)} (under {configs_dir()})"


#: Top-level keys only a study file has, and keys only an experiment file has.
STUDY_KEYS = frozenset({"base", "grid", "draws", "repeat", "seed", "seed_key", "set", "torque_limit"})
EXPERIMENT_KEYS = frozenset({"extends", "robot", "joints", "initial_state", "reference", "disturbance", "controller",
                             "simulation", "actuator", "sensors", "delay", "friction", "mismatch", "payload",
                             "compare"})


def file_kind(data: Any) -> str | None:
    """``"study"`` or ``"experiment"``: which kind of file a parsed YAML mapping is, by its top-level keys;
    None when it has keys of neither kind only (or of both)."""
    if not isinstance(data, dict):
        return None
    keys = set(data)
    study, experiment = bool(keys & STUDY_KEYS), bool(keys & EXPERIMENT_KEYS)
    if study == experiment:
        return None
    return "study" if study else "experiment"


def check_file_kind(data: Any, expected: str, source: str) -> None:
    """Refuse a study file given where an experiment is expected (and the reverse), naming the right command.

    Args:
        data: the parsed YAML.
        expected: ``"experiment"`` or ``"study"``.
        source: the file, for the message.

    Raises:
        ConfigError: the file is of the other kind.
    """
    kind = file_kind(data)
    if kind is None or kind == expected:
        return
    if kind == "study":
        raise ConfigError(f"this is a study file (it has {', '.join(sorted(set(data) & STUDY_KEYS))}), not an "
                          f"experiment: use `fjdsc study {source}`", source=source)
    raise ConfigError(f"this is an experiment config (it has {', '.join(sorted(set(data) & EXPERIMENT_KEYS))}), "
                      f"not a study file: use `fjdsc run {source}` (or `fjdsc compare`, `fjdsc min-rate`)",
                      source=source)
