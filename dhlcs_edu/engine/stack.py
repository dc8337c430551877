"""The batch core: a stack of R classifier systems advanced as one.

Both batch modes are built on it: the multiplexer's batch (:mod:`dhlcs_edu.engine.batch`,
R = B runs) and the robot's lockstep (:mod:`dhlcs_edu.environments.robot.batch`,
R = 5·B: the five classifier systems of B robots, level by level). A :class:`Stack`
holds, one row per system, what the batch calls the step functions of
:mod:`~dhlcs_edu.engine.cycle` with:

* the strengths, an (R, N) array. While the stack runs, each store's ``strength`` is
  a view of its row, so the single-run functions of the rare events (covering, the GA)
  change the stack in place, and nothing is copied back and forth;
* the data derived from the rules: the bid coefficients and action codes (R, N) and,
  per :class:`Group` of systems reading messages of one length, the table of step 2
  for every message and each system's step-2 statistics (a memo of the pure steps,
  refreshed for a row after its rules change: after a cover, in the new rule's
  column only), from which step 3 and step 5's rates follow for a cycle's messages;
* each row's blocks of tie-breaks and bid noise, drawn from its own system's streams
  (by a second thread, a block ahead, when the stack is told its ``steps``);
* the previous winners (R,).

The rare events go through the single-run step functions, row by row:
:meth:`Stack.cover` (step 3b, :func:`~dhlcs_edu.engine.cycle.cover`) and
:meth:`Stack.advance` (step 9's GA, :func:`~dhlcs_edu.engine.cycle.advance`).
:meth:`Stack.release` gives each store its own strength array again and leaves every
system as ``steps`` single cycles would, so row r of a stack is exactly a single run.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from dhlcs_edu.engine import covering, cycle
from dhlcs_edu.engine.approaches import Approach
from dhlcs_edu.engine.classifier_system import ClassifierSystem
from dhlcs_edu.engine.randomness import BLOCK
from dhlcs_edu.engine.rules import match
from dhlcs_edu.errors import ParameterError


def draw_blocks(systems: Sequence[ClassifierSystem], ties: np.ndarray,
                noise: np.ndarray | None) -> None:
    """At a block boundary each system draws its next block of tie-breaks (and of bid
    noise, if ``noise`` is given) into its row: the numbers it draws alone."""
    for k, cs in enumerate(systems):
        cs.tie.refill(out=ties[k])
        if noise is not None:
            cs.noise.refill(out=noise[k])


def prefetched_blocks(systems: Sequence[ClassifierSystem], steps: int, noisy: bool
                      ) -> Iterator[tuple[np.ndarray, np.ndarray | None]]:
    """Every block of tie-breaks and bid noise that ``steps`` cycles need, laid out
    cycle by cycle: ``ties[i]`` (R,) and ``noise[i]`` (R, N) are every system's draws
    for cycle i of the block. Each block is drawn by :func:`draw_blocks` (each system
    from its own streams, in order); the next one is drawn in a second thread while the
    batch runs on the current one (numpy draws without holding the GIL), into a second
    set of arrays. No block beyond the last one needed is drawn, so every stream ends
    where a single run leaves it."""
    b, n = len(systems), systems[0].store.n
    sets = [(np.empty((b, BLOCK)), np.empty((b, BLOCK, n)) if noisy else None)
            for _ in range(2)]

    def draw(j: int) -> tuple[np.ndarray, np.ndarray | None]:
        ties, noise = sets[j % 2]
        draw_blocks(systems, ties, noise)
        by_cycle = None if noise is None else np.ascontiguousarray(noise.transpose(1, 0, 2))
        return ties.T.copy(), by_cycle

    count = -(-steps // BLOCK)
    if count == 0:
        return
    with ThreadPoolExecutor(1, thread_name_prefix="dhlcs-draw") as pool:
        pending = pool.submit(draw, 0)
        for j in range(count):
            block = pending.result()
            if j + 1 < count:
                pending = pool.submit(draw, j + 1)
            yield block


def leave_as_single(cs: ClassifierSystem, steps: int, previous_winner: int,
                    correct: np.ndarray) -> None:
    """Leave system ``cs`` of a batch as ``steps`` single cycles would: its counter, the
    previous winner, its block streams' positions and eq. (1)'s counters."""
    cs.cycle, cs.previous_winner = steps, int(previous_winner)
    position = steps % BLOCK or BLOCK
    for stream in (cs.tie, cs.noise):
        if stream.block is not None:
            stream.position = position
    cs.performance.record_many(correct)


STOPPED = -1
"""The cycle of a system (or robot controller) whose batch stopped part-way (an error or
an interrupt): its state is that of no single run, and a batch refuses it."""


def check_fresh(name: str, items: Sequence, alike, what: str) -> None:
    """Refuse a batch of ``items`` (systems or controllers, each with ``seed`` and
    ``cycle``) unless each is given once, is fresh (cycle 0, not :data:`STOPPED`) and
    ``alike(item)``; ``what`` says what alike means. Both batch modes check here."""
    if len({id(x) for x in items}) != len(items):
        raise ParameterError(name, [x.seed for x in items], "each at most once in a batch")
    for x in items:
        if x.cycle == STOPPED:
            raise ParameterError(name, x.seed, "this one was in a batch that stopped "
                                 "part-way; make a new one")
        if x.cycle != 0:
            raise ParameterError(name, x.seed, f"a batch starts from fresh ones (cycle 0), "
                                 f"not cycle {x.cycle}")
        if not alike(x):
            raise ParameterError(name, x.seed, what)


class Group:
    """Systems of a stack that read messages of one length, in consecutive ``rows``:
    their table of step 2 for every message (``matched``: (b, M, N)), their thresholds
    (b,) and eligible masks (b, N). Step 3 and step 5's rates follow from these by the
    step functions, for the b messages of a cycle at once (:meth:`take`)."""

    def __init__(self, systems: Sequence[ClassifierSystem], rows: slice):
        self.systems, self.rows = list(systems), rows
        b, n = len(self.systems), self.systems[0].store.n
        self.params = self.systems[0].params  # all but the approach are shared
        self.every_message = np.arange(1 << self.systems[0].store.condition_length)
        m = len(self.every_message)
        self.matched = np.zeros((b, m, n), dtype=bool)
        self.threshold = np.zeros(b)
        self.eligible = np.zeros((b, n), dtype=bool)
        self.members = np.arange(b)  # row k of a per-group array is member k
        self.matched_rows = self.matched.reshape(b * m, n)  # a view: row k·M + message
        self.row_start = self.members * m                   # is member k's message
        self.is_dynamic = np.array([cs.approach.admission is not None for cs in self.systems])
        """The members whose approach has an admission function (a student's, which
        reads the strengths): their pools are taken every cycle through it."""
        self.dynamic = np.flatnonzero(self.is_dynamic).tolist()

    def tabulate(self, k: int, stats: cycle.Statistics) -> None:
        """Member k's rules changed: take its table again, whole, and its statistics
        ``stats``."""
        cs = self.systems[k]
        self.threshold[k] = stats.threshold
        self.matched[k] = match(cs.store.care, cs.store.value, self.every_message)
        self.eligible[k] = stats.eligible

    def tabulate_covered(self, covered: Sequence[tuple[int, int, cycle.Statistics]]
                         ) -> None:
        """Members whose one rule covering replaced (``covered``: (k, rule, statistics
        now)): their statistics, and their tables in that rule's column only (a rule's
        matches are its own), all in one go."""
        care, value = [], []
        for k, rule, _ in covered:
            store = self.systems[k].store
            care.append(store.care[rule])
            value.append(store.value[rule])
        columns = match(np.array(care), np.array(value), self.every_message).T
        for (k, rule, stats), column in zip(covered, columns, strict=True):
            self.threshold[k] = stats.threshold
            self.eligible[k] = stats.eligible
            self.matched[k, :, rule] = column

    def table(self, k: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Member k's ``matched``, ``admitted`` and ``rates`` for every message (M, N),
        from the group's table, by the step functions a single run calls per message."""
        matched = self.matched[k]
        stats = self.systems[k].compute_statistics()
        admitted = cycle.admission_table(matched, stats, self.params.empty_pool)
        return matched, admitted, cycle.tax_rates(matched, admitted, self.params)

    def take(self, messages: np.ndarray, admitted: np.ndarray, rates: np.ndarray | None = None,
             matched: np.ndarray | None = None, members: np.ndarray | None = None) -> None:
        """Each member's matches, pool and pre-winner tax rates for its message
        (``messages``: (b,), or one per given ``members``), into ``matched``, ``admitted``
        and ``rates`` (b, N; ``matched`` and ``rates`` if given): one table look-up for
        all; step 3 for all at once (:func:`~dhlcs_edu.engine.cycle.admission` row by
        row: matched and eligible, or with ``empty_pool = "all_matched"`` every match if
        none is; a member whose approach has an admission function through its
        :meth:`~dhlcs_edu.engine.approaches.Approach.admit` on the strengths now, as a
        single run takes it), and step 5's rates."""
        if members is None:  # every member, in order
            members, start, eligible, dynamic = (self.members, self.row_start,
                                                 self.eligible, self.dynamic)
        else:
            start, eligible = self.row_start[members], self.eligible[members]
            dynamic = np.flatnonzero(self.is_dynamic[members]).tolist()
        matches = self.matched_rows.take(start + messages, axis=0, out=matched)
        np.logical_and(matches, eligible, out=admitted)
        if self.params.empty_pool == "all_matched":
            empty = ~admitted.any(axis=1)
            admitted[empty] = matches[empty]
        for i in dynamic:
            admitted[i] = self.systems[int(members[i])].pool_of(matches[i]).admitted
        if rates is not None:
            cycle.tax_rates(matches, admitted, self.params, rates)


class Stack:
    """R classifier systems as one batch, in ``groups`` (lists of systems, each
    reading messages of one length; rows are numbered group after group). The systems
    must be fresh and share their parameters but for the approach, and their rule
    count; see the module docstring for what the stack holds."""

    def __init__(self, groups: Sequence[Sequence[ClassifierSystem]], steps: int = 0,
                 prefetch: bool = False):
        self.groups: list[Group] = []
        self.systems: list[ClassifierSystem] = []
        self.place: list[tuple[Group, int]] = []  # row r is member k of its group
        for members in groups:
            group = Group(members, slice(len(self.systems), len(self.systems) + len(members)))
            self.groups.append(group)
            self.place += [(group, k) for k in range(len(members))]
            self.systems += members
        rows, n = len(self.systems), self.systems[0].store.n
        self.params = p = self.systems[0].params
        self.strength = np.stack([cs.store.strength for cs in self.systems])
        for r, cs in enumerate(self.systems):
            cs.store.strength = self.strength[r]  # a view: single-run steps change the stack
        self.coefficient = np.empty((rows, n))
        self.action_code = np.empty((rows, n), dtype=np.int64)
        self.twins: list[list[Approach]] = [[] for _ in range(rows)]
        """Per row, the approaches it stands in for (:meth:`stand_in`)."""
        for r in range(rows):
            self.refresh(r)
        self.previous = np.array([cs.previous_winner for cs in self.systems])
        self.noisy = p.bid_noise > 0
        self.blocks = prefetched_blocks(self.systems, steps, self.noisy) if prefetch else None
        self.ties = np.empty((BLOCK, rows))
        self.noise = np.empty((BLOCK, rows, n)) if self.noisy else None
        self._by_row = (np.empty((rows, BLOCK)), np.empty((rows, BLOCK, n)) if self.noisy
                        else None)

    def stand_in(self, r: int, approaches: Sequence[Approach]) -> None:
        """Let row r stand in for systems that differ from it only in their (built-in or
        threshold) ``approaches``, as long as each would decide as row r's does: such a
        system, with the same rules, strengths and streams, takes exactly row r's steps
        while every test that reads the approach answers alike, and the approach is read
        only by the eligible mask after each change of rules (step 3's threshold test)
        and by covering's admission tests. Both are checked at every such moment
        (:meth:`refresh`, :meth:`refresh_covered`, :meth:`cover`); an approach that
        would once decide otherwise leaves :attr:`twins` ``[r]`` for good, so a twin
        still listed at the end would have run exactly as row r ran. Row r's eligible
        mask must be that approach's now (the caller checks it before the first step)."""
        self.twins[r] = list(approaches)

    def _twins_agree(self, r: int, eligible: np.ndarray) -> None:
        """Keep the twins of row r whose eligible mask over its store now is ``eligible``."""
        cs = self.systems[r]
        self.twins[r] = [a for a in self.twins[r] if np.array_equal(
            cycle.compute_statistics(cs.store, a, cs.params).eligible, eligible)]

    def refresh(self, r: int) -> None:
        """Row r's rules changed (or are new): take its derived data again."""
        group, k = self.place[r]
        cs = self.systems[r]
        stats = cs.compute_statistics()
        if self.twins[r]:
            self._twins_agree(r, stats.eligible)
        group.tabulate(k, stats)
        self.coefficient[r] = stats.coefficient
        self.action_code[r] = cs.store.action_code

    def refresh_covered(self, covered: Sequence[tuple[int, int, float]]) -> None:
        """Rows whose one rule covering replaced (``covered``: (row, rule, the threshold
        covering found)): take their derived data again
        (:func:`~dhlcs_edu.engine.cycle.compute_statistics`, given that threshold), each
        group's tables in one go (:meth:`Group.tabulate_covered`). A cover changes no
        other rule, so only the rule's own bid coefficient and action code change."""
        by_group: dict[Group, list[tuple[int, int, cycle.Statistics]]] = {}
        for r, rule, found in covered:
            group, k = self.place[r]
            cs = self.systems[r]
            stats = cycle.compute_statistics(cs.store, cs.approach, cs.params, found)
            if self.twins[r]:
                self._twins_agree(r, stats.eligible)
            by_group.setdefault(group, []).append((k, rule, stats))
            self.coefficient[r, rule] = stats.coefficient[rule]
            self.action_code[r, rule] = cs.store.action_code[rule]
        for group, members in by_group.items():
            group.tabulate_covered(members)

    def draw(self, t: int) -> tuple[np.ndarray, np.ndarray | None]:
        """Cycle ``t``'s tie-breaks (R,) and bid noise (R, N; None without noise), each
        row its own system's draws. At a block boundary every row first draws its next
        block: here, or (``prefetch``, for a batch of known ``steps``) the block a second
        thread drew while the batch ran on the last one (:func:`prefetched_blocks`)."""
        i = t % BLOCK
        if i == 0:
            if self.blocks is not None:
                self.ties, self.noise = next(self.blocks)
            else:
                ties, noise = self._by_row
                draw_blocks(self.systems, ties, noise)
                self.ties[:] = ties.T
                if noise is not None:
                    self.noise[:] = noise.transpose(1, 0, 2)
        return self.ties[i], None if self.noise is None else self.noise[i]

    def cover(self, rows: slice, messages: np.ndarray, admitted: np.ndarray,
              rates: np.ndarray | None = None, matched: np.ndarray | None = None) -> bool:
        """Step 3b for the systems of ``rows``, given their ``messages`` and pools
        ``admitted`` (and, if given, their pre-winner tax ``rates`` and ``matched``
        masks; all changed in place): :func:`covering.may_need` marks the rows that may
        need a cover, and those ask :func:`covering.needed` itself, as a single run does;
        the rows covered take their tables again (:meth:`refresh_covered`, all at once:
        each row's tables are its own) and then steps 2-3 over the changed store
        (:meth:`Group.take`). Returns whether any rule changed."""
        p = self.params
        covered = []
        ask = covering.may_need(admitted, self.strength[rows], p.cover_below)
        for i in np.flatnonzero(ask).tolist():
            r = rows.start + i
            if not covering.needed(admitted[i].nonzero()[0], self.strength[r], p.cover_below):
                continue
            cs, message = self.systems[r], int(messages[i])
            record, self.previous[r] = cycle.cover(cs.store, message, cs.approach, p,
                                                   cs.rngs["cover"], int(self.previous[r]))
            if self.twins[r]:
                self.twins[r] = [a for a in self.twins[r]
                                 if covering.decides_alike(record, cs.store, a, p.x)]
            if record.replaced >= 0:
                cs.rules_changed()
                covered.append((i, r, record.replaced, record.threshold))
        if not covered:
            return False
        self.refresh_covered([(r, rule, found) for _, r, rule, found in covered])
        by_group: dict[Group, list[tuple[int, int]]] = {}
        for i, r, _, _ in covered:
            group, k = self.place[r]
            by_group.setdefault(group, []).append((i, k))
        n = admitted.shape[1]
        for group, pairs in by_group.items():
            at, members = (np.array(column) for column in zip(*pairs, strict=True))
            taken = [None if array is None else np.empty((len(at), n), dtype=array.dtype)
                     for array in (admitted, rates, matched)]  # only what the caller reads
            group.take(messages[at], *taken, members=members)
            for array, new in zip((admitted, rates, matched), taken, strict=True):
                if array is not None:
                    array[at] = new
        return True

    def advance(self, t: int, winner: np.ndarray) -> None:
        """Step 9 for every row: this cycle's ``winner`` (R,) becomes the previous
        winner; when cycle ``t + 1`` ends a GA period, each row's GA runs
        (:func:`cycle.advance`, which forgets a replaced winner) and its tables are
        taken again."""
        self.previous = winner.copy()
        if not cycle.ga_due(t + 1, self.params.ga_period):
            return
        for r, cs in enumerate(self.systems):
            advanced = cycle.advance(t, int(self.previous[r]), cs.store, cs.rngs["ga"],
                                     cs.params)
            self.previous[r] = advanced.previous_winner
            cs.rules_changed()
            self.refresh(r)

    def release(self) -> None:
        """Give each store its own strength array again (a batch ends, or stops), and end
        the drawing thread."""
        if self.blocks is not None:
            self.blocks.close()
        for r, cs in enumerate(self.systems):
            cs.store.strength = self.strength[r].copy()

    def leave_as_single(self, steps: int, correct: np.ndarray) -> None:
        """Leave every row's system as ``steps`` single cycles would (``correct``:
        (R, steps), each row's verdicts, for eq. (1)'s counters)."""
        for r, cs in enumerate(self.systems):
            leave_as_single(cs, steps, self.previous[r], correct[r])
