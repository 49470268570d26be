"""The report's document model: Markdown that links its figures, HTML that carries them."""

from __future__ import annotations

import base64
import re

from zonetraj.study.document import Bullets, Heading, Image, Paragraph, Table, html_document, markdown

PNG = b"\x89PNG\r\n\x1a\n" + bytes(range(40))
BLOCKS = [Heading("Study <1>", 1), Paragraph("the `metrics.csv` file & more"), Bullets(["a", "b | c"]),
          Table(["mode", "energy"], [["inside", "1.5 (1.0–2.0)"], ["a|b", "—"]]),
          Image("figures/paths.png", PNG, "paths"), Image("figures/video.gif", b"GIF89a", "video")]


def test_markdown_links_figures_and_escapes_table_cells():
    text = markdown(BLOCKS)
    assert text.startswith("# Study <1>\n")
    assert "| mode | energy |\n|---|---|\n| inside | 1.5 (1.0–2.0) |\n| a\\|b | — |" in text
    assert "![paths](figures/paths.png)" in text and "- b | c" in text


def test_html_is_one_self_contained_page():
    page = html_document(BLOCKS, "t")
    assert page.startswith("<!DOCTYPE html>") and "<h1>Study &lt;1&gt;</h1>" in page
    assert "<code>metrics.csv</code> file &amp; more" in page
    assert not re.search(r"(src|href)=\"(?!data:)", page)  # nothing loaded from elsewhere
    images = re.findall(r'src="data:(image/\w+);base64,([^"]+)"', page)
    assert [(mime, base64.b64decode(data)) for mime, data in images] == [("image/png", PNG), ("image/gif", b"GIF89a")]
