"""``fjdsc.report.render``: a document as Markdown and as one HTML page."""

from __future__ import annotations

from fjdsc.report.document import Document, Paragraph, Section
from fjdsc.report.render import render_html


def test_html_escapes_text():
    """Report text is escaped in HTML; only the inline `code` and **bold** markup become tags."""
    doc = Document("t", [Section("s", "S", [Paragraph("<script>x</script> `a<b` **c**")])])
    page = render_html(doc)
    assert "<script>" not in page and "&lt;script&gt;" in page
    assert "<code>a&lt;b</code>" in page and "<strong>c</strong>" in page
