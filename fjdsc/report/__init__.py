"""A small document model, written as Markdown or as one self-contained HTML page.

Build a ``document.Document`` of sections holding paragraphs, bullet lists, tables and figures (PNG
bytes), then write it with ``render.render_markdown`` or ``render.render_html``; ``provenance``
gives what a reader needs to make a report again (package versions, the git state, file digests,
paths shown relative to a folder). Nothing here knows what the document is about: fjdsc's
reproduction of the paper (``fjdsc.paper``) is one user of it.

Modules:

- ``document``: the blocks and sections of a document, as data.
- ``render``: Markdown, and one self-contained HTML page (inline style, figures as data URIs).
- ``provenance``: versions, digests of files and metrics, the git state, paths shown portably.
"""
