"""dhlcs-tui: the Textual terminal demo of the five-LCS robot controller.

Run ``dhlcs-tui`` (``--help`` for options); the app is :class:`dhlcs_tui.app.DhlcsApp`.
"""
