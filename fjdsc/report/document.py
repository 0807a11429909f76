"""The report as data: sections of paragraphs, lists, tables and figures, rendered by ``render``.

Text uses a small inline markup that both renderers understand: ```code```
and ``**bold**``. Everything else is plain text (escaped in HTML).
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class Paragraph:
    """A paragraph of text."""

    text: str


@dataclass(frozen=True)
class BulletList:
    """A list of short items."""

    items: tuple[str, ...]


@dataclass(frozen=True)
class Table:
    """A table; ``classes`` gives an optional CSS class per cell (HTML only), same shape as ``rows``.

    Attributes:
        headers: column titles.
        rows: cell texts.
        caption: shown above the table.
        classes: CSS classes per cell, or empty.
    """

    headers: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]
    caption: str = ""
    classes: tuple[tuple[str, ...], ...] = ()

    def __post_init__(self) -> None:
        for row in self.rows:
            if len(row) != len(self.headers):
                raise ValueError(f"table row has {len(row)} cells for {len(self.headers)} headers: {row!r}")


@dataclass(frozen=True)
class Figure:
    """A figure as PNG bytes.

    Attributes:
        key: file stem (``fig2`` → ``figures/fig2.png``) and HTML id.
        title: what it shows, one line.
        caption: how to read it.
        png: the image.
    """

    key: str
    title: str
    caption: str
    png: bytes = field(repr=False)


Block = Paragraph | BulletList | Table | Figure


@dataclass
class Section:
    """A titled section; ``key`` is its anchor (``results`` → ``#results``)."""

    key: str
    title: str
    blocks: list[Block] = field(default_factory=list)

    def add(self, *blocks: Block) -> Section:
        """Append blocks; returns self."""
        self.blocks.extend(blocks)
        return self

    def figures(self) -> list[Figure]:
        """The section's figures."""
        return [b for b in self.blocks if isinstance(b, Figure)]


@dataclass
class Document:
    """The whole report."""

    title: str
    sections: list[Section] = field(default_factory=list)

    def figures(self) -> list[Figure]:
        """Every figure, in order."""
        return [f for s in self.sections for f in s.figures()]
