"""Every generated block of README.md, examples/README.md and docs/*.md, rendered from the data the
benchmarks saved under ``benchmarks/results/``.

    python tools/docs.py --check   # exit 1, naming each block that is not what its data give
    python tools/docs.py --write   # rewrite every block from its data

A block sits between ``<!-- generated:NAME (tools/docs.py) -->`` and ``<!-- generated:NAME end -->``;
its text is ``render(data)`` of one module of ``tools/blocks/``. The benchmarks measure and save
(``python benchmarks/<script>.py``, each saying which data it writes); this tool only renders, so that a
block cannot drift from its data. ``tests/docs/test_readme.py`` runs the check.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
# this checkout's fjdsc (the constants some blocks quote) and tools/blocks/, the renderers
sys.path[:0] = [str(ROOT), str(ROOT / "tools")]

from blocks import (  # noqa: E402
    arms,
    claims,
    compare,
    install,
    real_loop,
    reference_cost,
    reproduce_time,
    speed,
    studies,
    trajectories,
)

#: Where a page's blocks are looked for (a marker in another page is not checked).
PAGES = ("README.md", "examples/README.md", "docs/*.md")
_MARKER = re.compile(r"<!-- generated:(\S+) ")


@dataclass(frozen=True)
class Block:
    """A generated block: where it sits, the saved data it is rendered from and its renderer.

    Attributes:
        page: the Markdown file, relative to the checkout.
        name: the name in its markers, unique over every page.
        data: the saved JSON files, relative to ``benchmarks/results/``, passed to ``render`` in this order.
        render: the block's Markdown from the loaded data.
    """

    page: str
    name: str
    data: tuple[str, ...]
    render: Callable[..., str]

    @property
    def markers(self) -> tuple[str, str]:
        """The comment lines that open and close the block."""
        return f"<!-- generated:{self.name} (tools/docs.py) -->", f"<!-- generated:{self.name} end -->"

    def text(self) -> str:
        """The block's Markdown, rendered from its saved data."""
        return self.render(*(json.loads((ROOT / "benchmarks" / "results" / f).read_text()) for f in self.data))


def _gains(name: str) -> Callable[[dict], str]:
    return lambda data: arms.gains_blocks(data)[name]


BLOCKS = (
    Block("README.md", "reproduce-time", ("bench_reproduce.json",), reproduce_time.render),
    Block("README.md", "install-size", ("install_size.json",), install.render_readme),
    Block("README.md", "arm-tables", ("arms.json",), arms.render_readme),
    Block("README.md", "compare-tables", ("compare_paper.json", "compare_ur5.json"), compare.render),
    Block("README.md", "claims-table", ("claims.json",), claims.render),
    Block("README.md", "study-tables", ("studies.json",), studies.render),
    Block("README.md", "speed-tables", ("bench_loop.json", "bench_study.json"), speed.render_both),
    Block("README.md", "trajectory-tables", ("trajectories.json",), trajectories.render),
    Block("README.md", "reference-cost", ("bench_reference.json",), reference_cost.render),
    Block("docs/install.md", "install-table", ("install_size.json",), install.render_docs),
    *(Block("docs/gain_selection.md", f"arm-tables-{name}", ("arms.json",), _gains(name))
      for name in ("tuned", "sampled", "arms-kj", "arms", "arms-from-zero", "arms-sampled")),
    Block("docs/real_loop.md", "real-loop", ("real_loop.json",), real_loop.render),
)


class StaleBlock(Exception):
    """A page that lacks a block's markers."""


def with_block(page: str, block: Block, text: str) -> str:
    """The text of ``page`` with ``block``'s lines between its markers replaced by ``text``.

    Raises:
        StaleBlock: the page lacks either marker.
    """
    start, end = block.markers
    head, found_start, rest = page.partition(start + "\n")
    _, found_end, tail = rest.partition(end)
    if not found_start or not found_end:
        raise StaleBlock(f"{block.page}: no {start} ... {end} block")
    return f"{head}{start}\n{text}\n{end}{tail}"


def unknown_markers() -> list[str]:
    """The ``generated:`` markers of the pages that name no block of ``BLOCKS``."""
    known = {(b.page, b.name) for b in BLOCKS}
    found = []
    for pattern in PAGES:
        for path in sorted(ROOT.glob(pattern)):
            page = str(path.relative_to(ROOT))
            found += [f"{page}: {name}" for name in _MARKER.findall(path.read_text()) if (page, name) not in known]
    return found


def main(argv: list[str] | None = None) -> int:
    """Rewrite (``--write``) or check (``--check``) every block; the exit status is 1 when one is stale."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    mode = parser.add_mutually_exclusive_group(required=True)
    mode.add_argument("--check", action="store_true", help="exit 1 when a block is not what its data give")
    mode.add_argument("--write", action="store_true", help="rewrite every block from its data")
    args = parser.parse_args(argv)
    pages = {b.page: (ROOT / b.page).read_text() for b in BLOCKS}
    broken = [f"unknown block {m}" for m in unknown_markers()]  # markers to fix by hand
    stale = []  # blocks to rewrite
    for block in BLOCKS:
        try:
            wanted = with_block(pages[block.page], block, block.text())
        except StaleBlock as e:
            broken.append(str(e))
            continue
        if wanted != pages[block.page]:
            stale.append(f"{block.page}: block {block.name} differs from benchmarks/results/{', '.join(block.data)}")
            pages[block.page] = wanted
    for line in broken:
        print(line, file=sys.stderr)
    if args.write:
        for page, text in pages.items():
            if text != (ROOT / page).read_text():
                (ROOT / page).write_text(text)
                print(f"wrote {page}")
        return 1 if broken else 0
    for line in stale:
        print(f"{line}; run python tools/docs.py --write", file=sys.stderr)
    return 1 if stale or broken else 0


if __name__ == "__main__":
    sys.exit(main())
