"""Goldberg's 6-multiplexer, the classic check for a classifier system.

The signal is s0..s5 (s0 leftmost). The address is s4s5 read as a binary
number, and the correct output is ``s[3 - address]`` (Goldberg 1989, ch. 6).
In general, with k address bits the signal has ``2**k + k`` bits, the last k
are the address and the output is ``s[2**k - 1 - address]``.

Signals are drawn uniformly from the environment's own seeded stream.
"""

from __future__ import annotations

import numpy as np

from dhlcs_edu.engine import batch
from dhlcs_edu.engine.classifier_system import ClassifierSystem
from dhlcs_edu.engine.params import Params
from dhlcs_edu.engine.randomness import BLOCK, BlockStream
from dhlcs_edu.errors import ParameterError


def correct_output(signal, address_bits: int = 2):
    """The multiplexer's answer for integer signal(s) (leftmost bit = s0).

    Works on Python ints and on numpy arrays.
    """
    address = signal & ((1 << address_bits) - 1)
    return (signal >> (address_bits + address)) & 1


TABULATED_BITS = 11
"""Signals of at most this many bits (address_bits <= 3) have their answers tabulated
once (2,048 at most); longer ones are answered by :func:`correct_output` each time."""


class Multiplexer:
    """The 2**k + k multiplexer environment (k = 2: the 6-multiplexer)."""

    def __init__(self, rng: np.random.Generator, address_bits: int = 2):
        if not isinstance(address_bits, int) or not 1 <= address_bits <= 4:
            raise ParameterError("address_bits", address_bits, "must be an integer in 1..4")
        self.address_bits = address_bits
        self.length = 2 ** address_bits + address_bits
        self.stream = BlockStream(rng, "integers", high=2 ** self.length)
        self.signal = 0
        self._answers = (correct_output(np.arange(2 ** self.length), address_bits).tolist()
                         if self.length <= TABULATED_BITS else None)

    def message(self) -> int:
        """Step 1's detector message: a new random signal."""
        self.signal = signal = self.stream.next()  # a Python int
        return signal

    def correct_action(self) -> int:
        answers = self._answers
        if answers is None:
            return correct_output(self.signal, self.address_bits)
        return answers[self.signal]

    def judge(self, action: int | None) -> bool:
        """A move is correct when the output bit equals the multiplexer's answer (looked
        up without a call where it is tabulated: the benchmark's one call per cycle)."""
        answers = self._answers
        if answers is None:
            return action is not None and action == self.correct_action()
        return action is not None and action == answers[self.signal]

    def state(self) -> dict:
        return {"stream": self.stream.state(), "signal": self.signal,
                "address_bits": self.address_bits}

    def set_state(self, state: dict) -> None:
        self.stream.set_state(state["stream"])
        self.signal = state["signal"]

    @classmethod
    def batched(cls, environments: list[Multiplexer]) -> MultiplexerBatch:
        """A vectorised view of several multiplexers for batched mode."""
        return MultiplexerBatch(environments)


class MultiplexerBatch:
    """B multiplexers at once: signals drawn a block at a time from each one's own
    stream, exactly the numbers each would draw alone."""

    def __init__(self, environments: list[Multiplexer]):
        self.environments = environments
        self.address_bits = environments[0].address_bits
        if any(env.address_bits != self.address_bits for env in environments):
            raise ParameterError("address_bits", [env.address_bits for env in environments],
                                 "every multiplexer of a batch needs the same address_bits")
        self.signals = np.zeros(len(environments), dtype=np.int64)
        self.answers = np.zeros(len(environments), dtype=np.int64)

    def messages(self, t: int) -> np.ndarray:
        """The signals of cycle ``t`` (counted from 0), one per run. At a block boundary
        every run draws its next block, and the answers to the whole block are taken."""
        i = t % BLOCK
        if i == 0:  # cycle by cycle: row i holds every run's signal of cycle i
            self.block = np.stack([env.stream.refill() for env in self.environments],
                                  axis=1)
            self.block_answers = correct_output(self.block, self.address_bits)
        self.signals, self.answers = self.block[i], self.block_answers[i]
        return self.signals

    def judge(self, actions: np.ndarray) -> np.ndarray:
        """Correct where the action (-1: none, never an answer) is the multiplexer's."""
        return actions == self.answers

    def finish(self, steps: int) -> None:
        """Leave each multiplexer as it would be after ``steps`` single-run cycles."""
        pos = steps % BLOCK or BLOCK
        for env in self.environments:
            if env.stream.block is not None:
                env.stream.position = pos
                env.signal = int(env.stream.block[pos - 1])


def make_run(params: Params, seed: int, rules=None, address_bits: int = 2
             ) -> tuple[ClassifierSystem, Multiplexer]:
    """One classifier system and its multiplexer, both seeded from ``seed``."""
    length = 2 ** address_bits + address_bits
    cs = ClassifierSystem(params, rules=rules, seed=seed, condition_lengths=[length],
                          action_length=1)
    return cs, Multiplexer(cs.rngs["environment"], address_bits)


def run_batch(params: Params, seeds, steps: int, rules=None, address_bits: int = 2
              ) -> batch.BatchResult:
    """The multiplexer with every seed in ``seeds`` at once (batched mode): run k equals
    the single run ``make_run(params, k, rules, address_bits)``."""
    return batch.run_batch(params, seeds, steps,
                           lambda p, seed: make_run(p, seed, rules, address_bits))
