"""A self-contained HTML report: inline CSS, figures as PNG data URIs, no external resources."""

from __future__ import annotations

import base64
import html
from collections.abc import Sequence
from typing import Any

_CSS = """
body { font-family: system-ui, -apple-system, 'Segoe UI', sans-serif; margin: 0 auto; max-width: 1100px;
       padding: 1.5rem; color: #1d1d1f; line-height: 1.45; }
h1 { margin-bottom: 0.2rem; } h2 { border-bottom: 2px solid #e5e5ea; padding-bottom: 0.2rem; margin-top: 2rem; }
.subtitle { color: #6e6e73; margin-top: 0; }
figure { margin: 1.2rem 0; } figure img { max-width: 100%; border: 1px solid #e5e5ea; border-radius: 4px; }
figcaption { color: #444; font-size: 0.92rem; }
table { border-collapse: collapse; width: 100%; font-size: 0.86rem; margin: 0.8rem 0; }
th, td { border-bottom: 1px solid #e5e5ea; padding: 0.3rem 0.5rem; text-align: left; vertical-align: top; }
th { background: #f5f5f7; position: sticky; top: 0; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
.ok { color: #1a7f37; } .warn { color: #b35900; } .bad { color: #c62828; }
ul.notes li { margin-bottom: 0.4rem; }
"""


def _number(value: Any) -> str:
    if value is None:
        return "&ndash;"
    if isinstance(value, float):
        return f"{value:.6g}"
    return html.escape(str(value))


def _difference_cell(relative: float | None) -> str:
    if relative is None:
        return '<td class="num">&ndash;</td>'
    percent = 100.0 * relative
    css = "ok" if abs(percent) < 1.0 else ("warn" if abs(percent) < 5.0 else "bad")
    return f'<td class="num {css}">{percent:+.3g} %</td>'


def comparison_table(rows: Sequence[dict[str, Any]]) -> str:
    """HTML table of ``thesis_comparison`` rows."""
    body = "\n".join(
        "<tr>"
        f"<td>{html.escape(row['quantity'])}</td>"
        f'<td class="num">{_number(row["thesis"])}</td>'
        f'<td class="num">{_number(row["fusevib"])}</td>'
        f"{_difference_cell(row['relative_difference'])}"
        f"<td>{html.escape(row['unit'])}</td>"
        f"<td>{html.escape(row['note'])}</td>"
        "</tr>"
        for row in rows
    )
    return (
        "<table><thead><tr><th>quantity</th><th>thesis</th><th>fusevib</th><th>difference</th>"
        f"<th>unit</th><th>note</th></tr></thead><tbody>{body}</tbody></table>"
    )


def simple_table(caption: str, header: Sequence[str], rows: Sequence[Sequence[Any]]) -> str:
    """Render an HTML table with a caption; numbers right-aligned."""

    def cell(value: Any) -> str:
        if isinstance(value, int | float) and not isinstance(value, bool):
            return f'<td class="num">{_number(value)}</td>'
        return f"<td>{html.escape(str(value))}</td>"

    head = "".join(f"<th>{html.escape(h)}</th>" for h in header)
    body = "\n".join("<tr>" + "".join(cell(v) for v in row) + "</tr>" for row in rows)
    return (
        f"<table><caption>{html.escape(caption)}</caption><thead><tr>{head}</tr></thead>"
        f"<tbody>{body}</tbody></table>"
    )


def escape(text: str) -> str:
    """HTML-escape ``text`` (quotes included)."""
    return html.escape(text)


def figure_block(png: bytes, caption: str, alt: str) -> str:
    """Render a figure with its PNG embedded as a data URI."""
    data = base64.b64encode(png).decode("ascii")
    return (
        f'<figure><img alt="{html.escape(alt)}" src="data:image/png;base64,{data}">'
        f"<figcaption>{html.escape(caption)}</figcaption></figure>"
    )


def page(title: str, subtitle: str, sections: Sequence[tuple[str, str]]) -> str:
    """Render the whole document; ``sections`` are ``(heading, inner_html)``."""
    parts = "\n".join(
        f"<section><h2>{html.escape(h)}</h2>\n{body}</section>" for h, body in sections
    )
    return (
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
        '<meta name="viewport" content="width=device-width, initial-scale=1">'
        f"<title>{html.escape(title)}</title><style>{_CSS}</style></head><body>"
        f'<h1>{html.escape(title)}</h1><p class="subtitle">{html.escape(subtitle)}</p>\n{parts}\n'
        "</body></html>\n"
    )
