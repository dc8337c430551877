"""dhlcs-tui: the Textual terminal demo (arrives with its own issue)."""
