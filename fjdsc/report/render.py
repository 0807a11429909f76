"""A ``Document`` written as Markdown (figures as files beside it) or as one self-contained HTML page.

The HTML page has its style inline and its figures as base64 PNG data URIs:
it fetches nothing, so it opens offline and can be mailed as one file.
"""

from __future__ import annotations

import base64
import html
import re

from fjdsc.report.document import (
    BulletList,
    Document,
    Figure,
    Paragraph,
    Section,
    Table,
)

_CODE = re.compile(r"`([^`]+)`")
_BOLD = re.compile(r"\*\*([^*]+)\*\*")
#: A run of this many characters without a space (a hash, a path) may break anywhere; shorter words never do.
LONG_TOKEN = 24
_LONG = re.compile(rf"\S{{{LONG_TOKEN},}}")
_TAG = re.compile(r"(<[^>]*>)")

_CSS = """
body { font-family: system-ui, -apple-system, "Segoe UI", sans-serif; max-width: 1180px; margin: 2em auto;
       padding: 0 1em; color: #1d1d1f; line-height: 1.45; overflow-wrap: break-word; }
h1 { font-size: 1.7em; } h2 { border-bottom: 1px solid #ccc; padding-bottom: .2em; margin-top: 2em; }
table { border-collapse: collapse; margin: .6em 0 1.4em; font-size: .86em; max-width: 100%; }
th, td { overflow-wrap: anywhere; }  /* a long cell may wrap anywhere: wide tables (a column per run) fit the page */
th, td { border: 1px solid #c8c8c8; padding: .3em .5em; vertical-align: top; text-align: left; }
.long { overflow-wrap: anywhere; word-break: break-all; }
th { background: #f0f0f2; }
caption { caption-side: top; text-align: left; font-style: italic; padding-bottom: .3em; }
code { background: #f3f3f5; padding: 0 .25em; border-radius: 3px; font-size: .92em; }
pre { white-space: pre-wrap; overflow-wrap: anywhere; }
figure { margin: 1.2em 0 2em; } img { max-width: 100%; height: auto; } figure img { border: 1px solid #ddd; }
figcaption { font-size: .9em; color: #444; } nav ol { columns: 2; }
"""


def css_class(text: str) -> str:
    """A CSS class from a label ("does not hold" → "does-not-hold")."""
    return re.sub(r"[^a-z0-9]+", "-", text.lower()).strip("-")


# -- Markdown -------------------------------------------------------------------
def _md_cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def _md_table(t: Table) -> str:
    lines = [f"*{t.caption}*", ""] if t.caption else []
    lines.append("| " + " | ".join(_md_cell(h) for h in t.headers) + " |")
    lines.append("|" + "---|" * len(t.headers))
    lines += ["| " + " | ".join(_md_cell(c) for c in row) + " |" for row in t.rows]
    return "\n".join(lines)


def _md_block(block, figure_dir: str) -> str:
    if isinstance(block, Paragraph):
        return block.text
    if isinstance(block, BulletList):
        return "\n".join(f"- {item}" for item in block.items)
    if isinstance(block, Table):
        return _md_table(block)
    if isinstance(block, Figure):
        return f"**{block.title}**\n\n![{block.title}]({figure_dir}/{block.key}.png)\n\n*{block.caption}*"
    raise TypeError(f"unknown block {type(block).__name__}")


def render_markdown(doc: Document, figure_dir: str = "figures") -> str:
    """The document as Markdown; figures are referenced as ``<figure_dir>/<key>.png``.

    Args:
        doc: the report.
        figure_dir: folder of the PNG files, relative to the Markdown file.
    """
    parts = [f"# {doc.title}", "", "Contents: " + " · ".join(f"[{s.title}](#{s.key})" for s in doc.sections)]
    for section in doc.sections:
        parts += ["", f'<a id="{section.key}"></a>', "", f"## {section.title}", ""]
        parts += ["\n\n".join(_md_block(b, figure_dir) for b in section.blocks)]
    return "\n".join(parts) + "\n"


# -- HTML -----------------------------------------------------------------------
def inline_html(text: str) -> str:
    """Escape text and turn ```code``` and ``**bold**`` into HTML; long tokens may wrap anywhere."""
    out = html.escape(text, quote=False)
    out = _CODE.sub(r"<code>\1</code>", out)
    out = _BOLD.sub(r"<strong>\1</strong>", out)
    parts = _TAG.split(out)  # text and tags alternate; only text is wrapped
    parts[::2] = [_LONG.sub(lambda m: f'<span class="long">{m.group(0)}</span>', t) for t in parts[::2]]
    return "".join(parts)


def _html_table(t: Table) -> str:
    rows = ["<table>"]
    if t.caption:
        rows.append(f"<caption>{inline_html(t.caption)}</caption>")
    rows.append("<tr>" + "".join(f"<th>{inline_html(h)}</th>" for h in t.headers) + "</tr>")
    for i, row in enumerate(t.rows):
        classes = t.classes[i] if i < len(t.classes) else ("",) * len(row)
        cells = "".join(
            f'<td class="{cls}">{inline_html(c)}</td>' if cls else f"<td>{inline_html(c)}</td>"
            for c, cls in zip(row, classes)
        )
        rows.append(f"<tr>{cells}</tr>")
    rows.append("</table>")
    return "\n".join(rows)


def _html_block(block) -> str:
    if isinstance(block, Paragraph):
        return f"<p>{inline_html(block.text)}</p>"
    if isinstance(block, BulletList):
        return "<ul>" + "".join(f"<li>{inline_html(i)}</li>" for i in block.items) + "</ul>"
    if isinstance(block, Table):
        return _html_table(block)
    if isinstance(block, Figure):
        data = base64.b64encode(block.png).decode("ascii")
        return (
            f'<figure id="{block.key}"><img alt="{html.escape(block.title)}" src="data:image/png;base64,{data}">'
            f"<figcaption><strong>{inline_html(block.title)}.</strong> {inline_html(block.caption)}</figcaption>"
            "</figure>"
        )
    raise TypeError(f"unknown block {type(block).__name__}")


def _html_section(section: Section) -> str:
    body = "\n".join(_html_block(b) for b in section.blocks)
    return f'<section id="{section.key}">\n<h2>{inline_html(section.title)}</h2>\n{body}\n</section>'


def render_html(doc: Document, css: str = "") -> str:
    """The document as one self-contained HTML page (inline style, figures as data URIs).

    Args:
        doc: the document.
        css: style rules of the document's own (the classes its table cells name), after the base style.
    """
    toc = "".join(f'<li><a href="#{s.key}">{inline_html(s.title)}</a></li>' for s in doc.sections)
    sections = "\n".join(_html_section(s) for s in doc.sections)
    return (
        '<!DOCTYPE html>\n<html lang="en">\n<head>\n<meta charset="utf-8">\n'
        f"<title>{html.escape(doc.title)}</title>\n<style>{_CSS}{css}</style>\n</head>\n<body>\n"
        f"<h1>{inline_html(doc.title)}</h1>\n<nav><ol>{toc}</ol></nav>\n{sections}\n</body>\n</html>\n"
    )
