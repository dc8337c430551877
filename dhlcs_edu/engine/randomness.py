"""One seed drives all randomness.

A seed becomes a :class:`numpy.random.SeedSequence`, which spawns one
independent generator per purpose (the initial rules, the environment, the
bid noise, the tie-breaks, the GA, covering). Per-cycle draws come in fixed blocks of
``BLOCK`` cycles at fixed cycle boundaries; that makes a batched run of many
seeds draw exactly the numbers a single run draws, and makes the state easy
to save: the generator state at the start of the block plus the position.
"""

from __future__ import annotations

import numpy as np

BLOCK = 256
PURPOSES = ("init", "environment", "noise", "tie", "ga", "cover")
"""New purposes go at the end: ``SeedSequence.spawn`` then leaves every earlier
stream as it was."""


def generators(seed: int) -> dict[str, np.random.Generator]:
    """One PCG64 generator per purpose, all derived from ``seed``."""
    children = np.random.SeedSequence(seed).spawn(len(PURPOSES))
    return {name: np.random.Generator(np.random.PCG64(s)) for name, s in zip(PURPOSES, children, strict=True)}


def coin_flips(rng: np.random.Generator, n: int) -> list[int]:
    """``rng.integers(0, 2, size=n, dtype=np.int8).tolist()``: the same n fair bits, and
    ``rng`` left in the same state, without the call's fixed cost (about 10 µs; a cover
    draws its action bits here).

    numpy draws each int8 in [0, 2) from one byte of a 32-bit draw, low byte first, four
    bytes per draw, the last draw's unused bytes thrown away; Lemire's method with a
    range of 2 keeps the byte's top bit and never rejects. The 32-bit draws are the bit
    generator's own ``next_uint32`` (for PCG64: half of a 64-bit output, the other half
    kept for the next 32-bit draw of any call), called here through numpy's ctypes
    interface, under the bit generator's lock as numpy's own calls are. Tested against
    numpy's call, bits and generator state."""
    bits: list[int] = []
    if n <= 0:
        rng.integers(0, 2, size=n, dtype=np.int8)  # numpy's own answer to n = 0 (or error)
        return bits
    bit_generator = rng.bit_generator
    raw = bit_generator.ctypes
    with bit_generator.lock:
        for _ in range(-(-n // 4)):
            word = raw.next_uint32(raw.state)
            bits += (word >> 7 & 1, word >> 15 & 1, word >> 23 & 1, word >> 31 & 1)
    del bits[n:]
    return bits


def permutation_list(rng: np.random.Generator, n: int) -> list[int]:
    """``rng.permutation(n).tolist()``: the same order, ``rng`` left in the same state.
    ``Generator.permutation(n)`` shuffles ``arange(n)``; ``Generator.shuffle`` of a list
    takes the same draws (one bounded draw per position, from the last down) and swaps
    the same items, without the array's cost. Tested against numpy's call."""
    order = list(range(n))
    rng.shuffle(order)
    return order


class BlockStream:
    """Per-cycle random draws taken ``BLOCK`` cycles at a time.

    ``kind`` is "normal" (standard normal), "uniform" ([0, 1)) or "integers"
    (in [0, ``high``)); each cycle gets ``width`` values (or a scalar when
    width is 0).
    """

    def __init__(self, rng: np.random.Generator, kind: str, width: int = 0, high: int = 2):
        self.rng, self.kind, self.width, self.high = rng, kind, width, high
        self.position = BLOCK
        self.block_state = rng.bit_generator.state
        self.block: np.ndarray | None = None
        self._rows: list | np.ndarray | None = None  # what next() reads: see _read
        self._scaled: tuple[float, np.ndarray] | None = None  # (factor, factor · block)

    def _draw(self, out: np.ndarray | None) -> np.ndarray:
        shape = (BLOCK, self.width) if self.width else (BLOCK,)
        if self.kind == "normal":
            return self.rng.standard_normal(shape, out=out)
        if self.kind == "uniform":
            return self.rng.random(shape, out=out)
        block = self.rng.integers(0, self.high, size=shape, dtype=np.int64)
        if out is not None:
            out[...] = block
            return out
        return block

    def refill(self, out: np.ndarray | None = None) -> np.ndarray:
        """Draw the next block (called at a block boundary); into ``out`` if given (a
        batch keeps every run's block in one array; the numbers are the same)."""
        self.block_state = self.rng.bit_generator.state
        self.block = self._draw(out)
        self.position = 0
        self._rows = self._scaled = None
        return self.block

    def _read(self) -> list | np.ndarray:
        """The block as ``next`` reads it, made on the first read of a block: plain
        numbers (``tolist``, the same values) for one draw per cycle, the array's rows
        otherwise. A batch that draws its rows' blocks (``refill(out=...)``) and reads
        them itself never makes it."""
        self._rows = self.block.tolist() if not self.width else self.block
        return self._rows

    def next(self):
        """This cycle's draw (a Python number when ``width`` is 0, else a row)."""
        position = self.position
        if position == BLOCK:
            self.refill()
            position = 0
        self.position = position + 1
        rows = self._rows
        return (self._read() if rows is None else rows)[position]

    def next_scaled(self, factor: float) -> np.ndarray:
        """This cycle's draws (a row) times ``factor``. The block is multiplied once, the
        first time a block is read: elementwise, the same products as row by row."""
        position = self.position
        if position == BLOCK:
            self.refill()
            position = 0
        scaled = self._scaled
        if scaled is None or scaled[0] != factor:
            scaled = self._scaled = (factor, self.block * factor)
        self.position = position + 1
        return scaled[1][position]

    def state(self) -> dict:
        """JSON-able state: the generator state at the block start and the position."""
        return {"block_state": self.block_state, "position": self.position,
                "drawn": self.block is not None}

    def set_state(self, state: dict) -> None:
        """Restore :meth:`state`: redraw the current block and seek to the position."""
        self.rng.bit_generator.state = state["block_state"]
        self.block_state = state["block_state"]
        self.block, self.position = None, BLOCK
        if state["drawn"]:
            self.refill()
            self.position = state["position"]
