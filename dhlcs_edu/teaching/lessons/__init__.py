"""What each lesson shows, without a widget library: one module per mechanism.

A lesson module holds the pure functions that compute what a notebook's lesson
shows (the engine runs them; e.g. :func:`~dhlcs_edu.teaching.lessons.taxes.strength_history`)
and the ``render_*`` functions that lay a result out as HTML, or as a pair
``(html, figure)`` with a matplotlib figure (imported on first draw, never at
import). The exercises and ``dhlcs check`` use these functions, so they never
import ipywidgets; the widget builders of :mod:`dhlcs_edu.teaching.widgets`
only wire controls to them::

    lessons/matching.py   ->  widgets/matching.py   (matching_explorer, rule_set_explorer)

This module holds the HTML helpers every lesson uses.
"""

from __future__ import annotations

import html

__all__ = ["error_html", "table_html", "text_table_html"]


def error_html(message: str) -> str:
    """A one-line message for bad input in a lesson's view."""
    return f'<div style="color:#b35900"><b>&#10008;</b> {html.escape(message)}</div>'


def table_html(header: list[str], rows: list[list[object]], highlight: int | None = None) -> str:
    """A small HTML table; ``highlight`` marks one row (e.g. the auction's winner)."""
    def cell(tag: str, v: object) -> str:
        return f'<{tag} style="padding:2px 8px; text-align:right">{html.escape(str(v))}</{tag}>'
    head = "".join(cell("th", h) for h in header)
    body = []
    for i, row in enumerate(rows):
        style = ' style="background:#dafbe1; font-weight:600"' if i == highlight else ""
        body.append(f"<tr{style}>" + "".join(cell("td", v) for v in row) + "</tr>")
    return (f'<table style="border-collapse:collapse; font-family:monospace">'
            f"<tr>{head}</tr>{''.join(body)}</table>")


def text_table_html(header: list[str], rows: list[list[object]],
                    highlight: int | None = None) -> str:
    """A left-aligned table whose cells never wrap (rules, bit strings and sentences)."""
    def cell(tag: str, v: object) -> str:
        return (f'<{tag} style="padding:2px 6px; text-align:left; white-space:nowrap">'
                f"{html.escape(str(v))}</{tag}>")
    body = []
    for i, row in enumerate(rows):
        style = ' style="background:#dafbe1; font-weight:600"' if i == highlight else ""
        body.append(f"<tr{style}>" + "".join(cell("td", v) for v in row) + "</tr>")
    head = "".join(cell("th", h) for h in header)
    return (f'<div style="overflow-x:auto"><table style="border-collapse:collapse; '
            f'font-family:monospace"><tr>{head}</tr>{"".join(body)}</table></div>')
