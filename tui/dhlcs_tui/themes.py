"""The two themes: Textual's dark default and a high-contrast light one for projectors.

A projector washes out dark blue on near-black; the light theme is black text
on white with saturated, dark accents, so borders, titles and marks stay
readable from the back of a room.
"""

from __future__ import annotations

from textual.theme import Theme

DARK_THEME = "textual-dark"
LIGHT_THEME = "dhlcs-projector"

PROJECTOR = Theme(
    name=LIGHT_THEME,
    primary="#0033aa",
    secondary="#6a1b9a",
    accent="#a04000",
    warning="#8a5a00",
    error="#b00020",
    success="#1b5e20",
    foreground="#000000",
    background="#ffffff",
    surface="#f0f0f0",
    panel="#dcdcdc",
    boost="#e8e8e8",
    dark=False,
)


def register_themes(app) -> None:
    """Make the projector theme available to ``app`` (``app.theme = LIGHT_THEME``)."""
    app.register_theme(PROJECTOR)
