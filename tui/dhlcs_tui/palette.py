"""Colours for the dark themes and for the light (projector) theme.

Every panel asks :func:`palette` for its styles, so a theme switch recolours
the Rich styles the panels draw with, not only the Textual CSS. Colour always
repeats a mark or a word that is there anyway, so nothing depends on it.
"""

from __future__ import annotations

from rich.style import Style

DARK: dict[str, Style] = {
    "fired": Style(color="black", bgcolor="yellow", bold=True),
    "admitted": Style(color="bright_green"),
    "matched": Style(color="yellow"),
    "born": Style(color="bright_magenta", italic=True),
    "other": Style(dim=True),
    "payee": Style(color="bright_magenta", bold=True),
    "good": Style(color="green", bold=True),
    "bad": Style(color="red", bold=True),
    "flow": Style(color="cyan", bold=True),
    "eq1": Style(color="bright_cyan"),
    "window": Style(color="bright_green"),
    "floor": Style(color="bright_red", bold=True),
    "muted": Style(dim=True),
    "event": Style(color="black", bgcolor="bright_cyan", bold=True),
    "caught": Style(color="black", bgcolor="bright_green", bold=True),
    "lost": Style(color="bright_white", bgcolor="red", bold=True),
    "ga": Style(color="black", bgcolor="bright_magenta", bold=True),
    "#": Style(color="grey50"),
    "%": Style(color="yellow"),
    "G": Style(color="bright_green", bold=True),
    "L": Style(color="magenta", bold=True),
    "o": Style(color="bright_cyan", bold=True),
    "@": Style(color="bright_white", bgcolor="blue", bold=True),
    ".": Style(color="bright_red", bold=True),
    "banner": Style(color="bright_white", bgcolor="red", bold=True),
}
LIGHT: dict[str, Style] = {
    **DARK,
    "admitted": Style(color="green4", bold=True),
    "matched": Style(color="dark_orange3", bold=True),
    "born": Style(color="magenta", italic=True, bold=True),
    "other": Style(color="grey35"),
    "payee": Style(color="magenta", bold=True),
    "good": Style(color="green4", bold=True),
    "bad": Style(color="red3", bold=True),
    "flow": Style(color="blue", bold=True),
    "eq1": Style(color="blue"),
    "window": Style(color="green4"),
    "floor": Style(color="red3", bold=True),
    "muted": Style(color="grey35"),
    "event": Style(color="white", bgcolor="blue", bold=True),
    "caught": Style(color="white", bgcolor="green4", bold=True),
    "ga": Style(color="white", bgcolor="magenta", bold=True),
    "#": Style(color="grey35"),
    "%": Style(color="dark_orange3", bold=True),
    "G": Style(color="green4", bold=True),
    "L": Style(color="magenta", bold=True),
    "o": Style(color="blue", bold=True),
    ".": Style(color="red3", bold=True),
}


def palette(widget) -> dict[str, Style]:
    """The styles for the app's current theme (light themes get :data:`LIGHT`)."""
    try:
        dark = widget.app.current_theme.dark
    except Exception:  # no app yet (a widget built outside one)
        dark = True
    return DARK if dark else LIGHT
