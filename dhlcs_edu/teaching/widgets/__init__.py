"""Widget builders: functions that return an ipywidgets box whose output depends
on its controls. They only wire controls to a lesson of
:mod:`dhlcs_edu.teaching.lessons`, which computes and renders what they show.

Every builder goes through :func:`demo`, which lays out the controls above an
HTML view (and, if the render function returns a matplotlib figure, a PNG
image), calls the render function once, and again whenever a control changes.
The returned box carries ``.controls`` (name -> widget), ``.html`` and
``.image``, so a test can set a control and assert on the output without a
browser::

    box = matching_explorer()
    box.controls["condition"].value = "1#0"
    assert "matches" in box.html.value

A render function never raises for a student's input: a bad rule or value is
shown as a one-line message in the view. Renders are cheap (well under a
second); anything slower belongs in a notebook cell with a progress bar.
"""

from __future__ import annotations

from collections.abc import Callable

import ipywidgets as widgets

from dhlcs_edu.teaching.lessons import error_html, table_html
from dhlcs_edu.teaching.plots import figure_png

__all__ = ["demo", "error_html", "table_html"]  # the two helpers: re-exported from lessons


def demo(controls: dict[str, widgets.Widget], render: Callable[..., object],
         layout: str = "vertical") -> widgets.VBox:
    """Controls plus a view that ``render(**values)`` fills.

    ``render`` returns an HTML string, or a pair ``(html, figure)`` where the
    figure is a matplotlib :class:`~matplotlib.figure.Figure` (drawn to PNG).
    Any exception in ``render`` is shown as a one-line message: a demo never
    shows a traceback.
    """
    view = widgets.HTML()
    image = widgets.Image(format="png", layout=widgets.Layout(max_width="640px"))
    image.layout.display = "none"

    def refresh(*_):
        values = {name: w.value for name, w in controls.items() if hasattr(w, "value")}
        try:
            out = render(**values)
        except Exception as err:  # the widget's promise: no traceback in the notebook
            text = str(err).strip().splitlines()
            out = error_html(text[0] if text else type(err).__name__)
        fig = None
        if isinstance(out, tuple):
            out, fig = out
        view.value = out
        if fig is not None:
            image.value = figure_png(fig)
            image.layout.display = None
        else:
            image.layout.display = "none"

    for w in controls.values():
        if hasattr(w, "value"):
            w.observe(refresh, names="value")
    row = (widgets.HBox if layout == "horizontal" else widgets.VBox)(list(controls.values()))
    box = widgets.VBox([row, view, image])
    box.controls, box.html, box.image, box.refresh = controls, view, image, refresh
    refresh()
    return box

