"""A tiny HTML writer: escaped text, tables, figures; one file with inline CSS.

Images are PNG files beside report.html, referenced by bare file name, so the folder can be
zipped or served as it is. Every string passes through ``html.escape``.
"""

from __future__ import annotations

from collections.abc import Sequence
from html import escape
from pathlib import Path

CSS = """body{font-family:sans-serif;max-width:60em;margin:2em auto;line-height:1.4}
table{border-collapse:collapse;margin:0.5em 0}td,th{border:1px solid #bbb;padding:2px 6px;
text-align:right}td:first-child,th:first-child{text-align:left}.missing{color:#a40}
.pareto{font-weight:bold}figure{margin:1em 0}figcaption{font-size:90%;color:#444}
.steady{color:#060;background:#e8f5e8;padding:4px}
.unsteady{color:#a00;background:#fbe9e9;padding:4px}"""


class Page:
    """Accumulates body HTML; ``write`` produces the whole document."""

    def __init__(self, title: str):
        self.title = title
        self.parts: list[str] = []
        self.images: list[str] = []

    def h(self, level: int, text: str) -> None:
        self.parts.append(f"<h{level}>{escape(text)}</h{level}>")

    def p(self, text: str) -> None:
        self.parts.append(f"<p>{escape(text)}</p>")

    def missing(self, text: str) -> None:
        """A section that cannot be drawn says why and how to fix it."""
        self.parts.append(f'<p class="missing">{escape(text)}</p>')

    def items(self, lines: Sequence[str]) -> None:
        if lines:
            self.parts.append("<ul>" + "".join(f"<li>{escape(x)}</li>" for x in lines) + "</ul>")

    def table(self, header: Sequence[str], rows: Sequence[Sequence[str]],
              row_class: Sequence[str] | None = None) -> None:
        head = "".join(f"<th>{escape(h)}</th>" for h in header)
        body = []
        for i, row in enumerate(rows):
            cls = row_class[i] if row_class else ""
            attr = f' class="{escape(cls)}"' if cls else ""
            body.append(f"<tr{attr}>" + "".join(f"<td>{escape(c)}</td>" for c in row) + "</tr>")
        self.parts.append(f"<table><thead><tr>{head}</tr></thead><tbody>{''.join(body)}"
                          "</tbody></table>")

    def folded_table(self, summary: str, header: Sequence[str],
                     rows: Sequence[Sequence[str]]) -> None:
        """A long table folded under one line that says what it holds (click to open)."""
        self.parts.append(f"<details><summary>{escape(summary)}</summary>")
        self.table(header, rows)
        self.parts.append("</details>")

    def figure(self, png: Path, caption: str) -> None:
        """Reference a PNG that lies beside the report (by bare name)."""
        self.images.append(png.name)
        self.parts.append(f'<figure><img src="{escape(png.name)}" alt="{escape(caption)}">'
                          f"<figcaption>{escape(caption)}</figcaption></figure>")

    def render(self) -> str:
        return ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
                f"<title>{escape(self.title)}</title><style>{CSS}</style></head><body>"
                f"<h1>{escape(self.title)}</h1>" + "\n".join(self.parts) + "</body></html>\n")
