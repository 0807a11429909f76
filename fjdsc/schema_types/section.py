"""The base of every config section: a frozen pydantic model that refuses unknown keys, naming the ones that exist."""

from __future__ import annotations

import difflib
from typing import Any

from pydantic import BaseModel, ConfigDict, model_validator
from pydantic_core import PydanticCustomError

from fjdsc.errors import quoted


class Section(BaseModel):
    """A mapping whose keys are all known: an unknown key is named with the keys that exist."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    @model_validator(mode="before")
    @classmethod
    def _known_keys(cls, data: Any) -> Any:
        if not isinstance(data, dict):
            raise PydanticCustomError("fjdsc", "expected a mapping of keys ({keys}), got {got}",
                                      {"keys": ", ".join(cls.model_fields), "got": quoted(data)})
        for key in data:
            if not isinstance(key, str) or key not in cls.model_fields:
                close = difflib.get_close_matches(str(key), list(cls.model_fields), n=1) if isinstance(key, str) else []
                hint = f" (did you mean '{close[0]}'?)" if close else ""
                raise PydanticCustomError(
                    "unknown_key", "unknown key{hint}; expected one of {keys}",
                    {"key": key[:80] if isinstance(key, str) and key.isprintable() else quoted(key), "hint": hint,
                     "keys": ", ".join(cls.model_fields)},
                )
        return data
