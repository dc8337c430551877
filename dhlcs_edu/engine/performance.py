"""The performance measure, the paper's eq. (1).

    Performance = number of correct moves / total number of moves  (≤ 1)

counted "from the beginning of the simulation", i.e. a running all-time
proportion (Goldberg's ``proportionreward``). Because a running proportion
reacts ever more slowly, we also report the proportion over a moving window
of the last ``window`` moves (Goldberg prints the last 50).
"""

from __future__ import annotations

import numpy as np

WINDOW = 50
"""Default moving-window length; Goldberg's SCS reports the last 50 moves."""


def proportion_correct(correct: np.ndarray) -> np.ndarray:
    """Eq. (1) after every move: cumulative correct / moves so far."""
    correct = np.asarray(correct, dtype=np.float64)
    return np.cumsum(correct) / np.arange(1, len(correct) + 1)


def moving_window(correct: np.ndarray, window: int = WINDOW) -> np.ndarray:
    """Proportion correct over the last ``window`` moves (fewer at the start)."""
    if not isinstance(window, int) or window < 1:
        raise ValueError(f"window = {window!r}: must be an integer >= 1")
    c = np.concatenate([[0.0], np.cumsum(np.asarray(correct, dtype=np.float64))])
    t = np.arange(1, len(c))
    lo = np.maximum(0, t - window)
    return (c[t] - c[lo]) / (t - lo)


class Performance:
    """Running counters of eq. (1) plus the moving window, updated per move."""

    def __init__(self, window: int = WINDOW):
        self.window = window
        self.moves = 0
        self.correct = 0
        self._recent = np.zeros(window, dtype=bool)

    def record(self, correct: bool) -> None:
        moves = self.moves
        self._recent[moves % self.window] = correct
        self.moves = moves + 1
        if correct:
            self.correct += 1

    def record_many(self, flags) -> None:
        """:meth:`record` of every flag in order, at once (a batch's write-back)."""
        flags = np.asarray(flags, dtype=bool)
        w, n = self.window, len(flags)
        tail = flags[-w:]  # only the last ``window`` flags stay in the ring
        start = self.moves + n - len(tail)
        self._recent[(start + np.arange(len(tail))) % w] = tail
        self.moves += n
        self.correct += int(flags.sum())

    def state(self) -> dict:
        """JSON-able counters (for save and load)."""
        return {"moves": self.moves, "correct": self.correct, "recent": self._recent.tolist()}

    def set_state(self, state: dict) -> None:
        """Restore :meth:`state` (validated by the caller)."""
        self.moves, self.correct = state["moves"], state["correct"]
        self._recent[:] = state["recent"]

    @property
    def proportion(self) -> float:
        """Eq. (1): correct moves / total moves since the start (0 before any move)."""
        return self.correct / self.moves if self.moves else 0.0

    @property
    def recent(self) -> float:
        """Proportion correct over the last ``window`` moves."""
        n = min(self.moves, self.window)
        return float(self._recent[:n].sum()) / n if n else 0.0
