"""The ``controller`` and ``compare`` sections of an experiment file, built from the controller types' records.

Each type's section lives next to its controller (``fjdsc.controllers.plugin``); here they become the union
chosen by ``controller.type`` (default: the type whose section gives ``type`` a default) and ``compare``'s
per-type sections. Both are functions of the records, so a type added to ``MODULES`` is in the schema.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal, Union

from pydantic import AfterValidator, ConfigDict, Discriminator, Field, Tag, create_model
from pydantic_core import PydanticCustomError

from fjdsc.controllers.plugin import ControllerType
from fjdsc.schema_types.section import Section


def controller_union(types: dict[str, ControllerType], default: str) -> Any:
    """``controller``: one section per type, chosen by ``type`` (``default`` when it names none); an unknown
    type's error lists the known ones."""
    return tagged_union({name: t.section for name, t in types.items()}, default, "Controller")


def tagged_union(sections: dict[str, type[Section]], default: str, label: str) -> Any:
    """A section chosen by its ``type`` among ``sections`` (``default`` when it names none); an unknown type's
    error lists the known ones. ``label`` names the union's models (``Controller``, ``Reference``)."""
    unknown = create_model(f"Unknown{label}", __config__=ConfigDict(extra="ignore", frozen=True),
                           __doc__=f"A section whose type is none of the known {label.lower()} types (its error "
                                   "lists them).",
                           type=(Literal[tuple(sections)], ...))

    def form(value: Any) -> str:
        kind = value.get("type", default) if isinstance(value, dict) else default
        return f"*{kind}" if isinstance(kind, str) and kind in sections else "*unknown"

    members = tuple(Annotated[section, Tag(f"*{name}")] for name, section in sections.items())
    union = Union[members + (Annotated[unknown, Tag("*unknown")],)]  # type: ignore[valid-type]  # noqa: UP007
    return Annotated[union, Discriminator(form)]


def _compare_entry(kind: str, section: type[Section]) -> type[Section]:
    """``compare.<kind>``: the section of controller ``kind`` with ``type`` implied."""
    return create_model(f"Compare_{kind}", __base__=section, __doc__=f"``compare.{kind}``: {section.__doc__}",
                        type=(Literal[kind], kind))


def _once_each(kinds: list[str]) -> list[str]:
    """``compare.controllers`` names each type once (two runs of one type would share a run folder)."""
    repeated = sorted({k for k in kinds if kinds.count(k) > 1})
    if repeated:
        raise PydanticCustomError("fjdsc", "names {names} twice: expected each controller type once",
                                  {"names": ", ".join(repeated)})
    return kinds


def compare_section(types: dict[str, ControllerType]) -> type[Section]:
    """``compare``: which controllers ``fjdsc compare`` runs (each known type at most once), and each one's section."""
    kinds = Annotated[list[Literal[tuple(types)]], Field(min_length=1), AfterValidator(_once_each)]  # type: ignore[valid-type,misc]
    return create_model(  # type: ignore[call-overload]
        "CompareSection",
        __base__=Section,
        __doc__="``compare``: ``controllers`` (default: every type) and, per type, its ``controller`` section "
                "without ``type`` (e.g. ``pd_gravity: {gains: {bandwidth: 5}}``); a type left out takes its "
                "documented default.",
        controllers=(kinds | None, None),
        **{kind: (_compare_entry(kind, t.section) | None, None) for kind, t in types.items()},
    )
