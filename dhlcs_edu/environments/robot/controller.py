"""The paper's distributed controller: five classifier systems in three levels.

Every LCS holds 164 rules (paper, section V). Which LCSs there are and what each
reads is the wiring (:mod:`~dhlcs_edu.environments.robot.wiring`); how a node forms
its input and output is :mod:`~dhlcs_edu.environments.robot.plans`; how the trainer's
verdicts are looked up is :mod:`~dhlcs_edu.environments.robot.judging`.

One :meth:`Controller.step`: sense → the LCS cycles, bottom-up → act →
trainer (:mod:`~dhlcs_edu.environments.robot.trainer`, the one judge) → rewards.
It returns a :class:`~dhlcs_edu.environments.robot.records.StepRecord`: the world
snapshot, every LCS's trace, and what the trainer said. An LCS whose matching pool
is empty proposes nothing; its output then reads ``0000`` downstream (heading 0, not
active) — the paper does not say; we use "silence" because it is what an inactive
behaviour sends.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from dhlcs_edu.engine.classifier_system import ClassifierSystem
from dhlcs_edu.engine.params import Params
from dhlcs_edu.engine.performance import Performance
from dhlcs_edu.engine.rules import bits_to_str
from dhlcs_edu.environments.robot import trainer
from dhlcs_edu.environments.robot.judging import (
    Judgement,
    Settings,
    activity_index,
    check_grades,
    judgement,
    node_verdict,
    target_text,
    verdict_tables,
)
from dhlcs_edu.environments.robot.plans import (
    NO_OUTPUT,
    NodePlan,
    move,
    node_input,
    node_output,
    node_plans,
)
from dhlcs_edu.environments.robot.records import StepRecord, run_arrays
from dhlcs_edu.environments.robot.sensors import (
    DEFAULT_ENCODING,
    check_encoding,
    encode,
    slice_lengths,
)
from dhlcs_edu.environments.robot.wiring import (
    COORDINATORS,
    OUTPUT_BITS,
    WIRINGS,
    Wiring,
    check_wiring,
)
from dhlcs_edu.environments.robot.world import Layout, Percept, World
from dhlcs_edu.errors import ParameterError, check_choice


def world_seed(seed: int) -> int:
    """The world's seed within a controller's ``seed``: the same for every wiring and
    for the references, so runs with one seed share the object starts."""
    return int(np.random.SeedSequence(seed).generate_state(1)[0])


class Controller:
    """The world plus the classifier systems of a :class:`Wiring`.

    ``params`` apply to every LCS (paper: 164 rules, strength 50, C_bid 0.45,
    GA 0.5/0.5/0.008; all run the same approach). ``seed`` drives everything:
    the world's object starts and every LCS's own generators. ``coordinators``
    says how a coordinator forms its output (see :mod:`~dhlcs_edu.environments.robot.plans`);
    ``tolerance``, ``coordinator_target`` and ``reward_grades`` say how the trainer
    judges and pays (see :mod:`dhlcs_edu.environments.robot.trainer`).
    """

    def __init__(self, params: Params | None = None, wiring: Wiring | str = "hierarchical",
                 seed: int = 0, layout: Layout | None = None,
                 encoding=DEFAULT_ENCODING, tolerance: int = trainer.HEADING_TOLERANCE,
                 coordinator_target: str = "choice", coordinators: str = "selector",
                 reward_grades: Sequence[float] = (1.0,)):
        if isinstance(wiring, str):
            check_choice("wiring", wiring, list(WIRINGS))
            wiring = WIRINGS[wiring]
        check_encoding(encoding)
        self.params = params or Params()
        self.wiring, self.encoding, self.seed = wiring, encoding, seed
        check_choice("coordinators", coordinators, COORDINATORS)
        self.coordinators = coordinators
        self.tolerance = tolerance  # the three trainer settings are validated properties
        self.coordinator_target = coordinator_target
        self.reward_grades = reward_grades
        self.message_bits = sum(slice_lengths(encoding))
        check_wiring(wiring, self.message_bits)
        seeds = np.random.SeedSequence(seed).generate_state(len(wiring.nodes) + 1)
        self.world = World(layout, seed=np.random.default_rng(int(seeds[0])))
        self.systems: dict[str, ClassifierSystem] = {}
        plans = node_plans(wiring, coordinators, self.message_bits)
        for plan, node_seed in zip(plans, seeds[1:], strict=True):
            self.systems[plan.name] = ClassifierSystem(
                self.params, seed=int(node_seed), condition_lengths=plan.widths,
                action_length=OUTPUT_BITS)
        self._plans = plans
        self._nodes = [(plan, plan.name, self.systems[plan.name]) for plan in plans]
        self.performance = Performance()
        self._bind_verdicts()
        self.cycle = 0
        self.last_correct = False
        self.last_heading_error = trainer.NO_MOVE
        self.last_activity = 0

    # -- the trainer's settings: setting one takes the verdicts that match it ------------
    @property
    def tolerance(self) -> int:
        """Octants a heading may be off and still count as right: 0 (the trainer's own
        heading) or 1 (45°, "toward"). 2 is refused: a robot always 90° off (the "wrong"
        reference) would then score 1.0, a measure a wrong policy passes."""
        return self._tolerance

    @tolerance.setter
    def tolerance(self, value: int) -> None:
        if not isinstance(value, int) or isinstance(value, bool) or value not in (0, 1):
            raise ParameterError("tolerance", value, "octants: 0 (exact) or 1 (45° off "
                                 "still counts); at 2 a robot always 90° off would score 1")
        self._tolerance = value
        self._bind_verdicts()

    @property
    def coordinator_target(self) -> str:
        """How the trainer judges a coordinator (:data:`trainer.COORDINATOR_TARGETS`)."""
        return self._coordinator_target

    @coordinator_target.setter
    def coordinator_target(self, value: str) -> None:
        check_choice("coordinator_target", value, trainer.COORDINATOR_TARGETS)
        if value == "choice" and self.coordinators != "selector":
            raise ParameterError("coordinator_target", value,
                                 "'choice' needs coordinators = 'selector' (a pass-through "
                                 "coordinator makes no choice); use 'input', 'exact' or 'truth'")
        self._coordinator_target = value
        self._bind_verdicts()

    @property
    def reward_grades(self) -> tuple[float, ...]:
        """The reward's share for a right heading 0, 1, ... octants off."""
        return self._reward_grades

    @reward_grades.setter
    def reward_grades(self, value: Sequence[float]) -> None:
        self._reward_grades = check_grades(value)
        self._bind_verdicts()

    def _bind_verdicts(self) -> None:
        """Take the verdict tables of these settings (before the systems exist, there is
        nothing to bind)."""
        if "_plans" not in self.__dict__:
            return
        self._settings = Settings(self.wiring, self.coordinators, self._coordinator_target,
                                  self._tolerance, self._reward_grades, self.params.reward)
        self._tables = verdict_tables(self._settings)

    # -- what the lockstep run (and a viewer) reads -------------------------------------
    @property
    def plans(self) -> tuple[NodePlan, ...]:
        """Every node's :class:`~dhlcs_edu.environments.robot.plans.NodePlan`, bottom-up."""
        return self._plans

    @property
    def settings(self) -> Settings:
        """What the trainer's verdicts depend on (:class:`~dhlcs_edu.environments.robot.judging.Settings`)."""
        return self._settings

    def judgement(self, percept: Percept) -> Judgement:
        """The trainer's verdicts for this situation, tabulated
        (:func:`~dhlcs_edu.environments.robot.judging.judgement`): the trainer stays the
        one judge and a step only looks its answers up."""
        return judgement(self._tables, self._plans, self._settings, percept)

    # -- one step ---------------------------------------------------------------------
    def step(self, record: bool = True) -> StepRecord | None:
        """Sense, run every LCS bottom-up, act, judge and reward."""
        percept = self.world.percept()
        message = encode(percept, self.encoding)
        outputs: dict[str, int] = {}
        inputs: dict[str, list[int]] = {}
        choices: dict[str, int] = {}
        for plan, name, cs in self._nodes:
            values, joined = node_input(plan, message, outputs)
            inputs[name] = values
            cs.record = record
            action = cs.decide(joined)
            outputs[name], choices[name] = node_output(
                plan, NO_OUTPUT if action is None else action, values)
        final = outputs[self.wiring.top.name]
        action = move(final)
        if action is None:
            self.world.step(None, False)
        else:
            self.world.step(*action)
        settings = self._settings
        judged = judgement(self._tables, self._plans, settings, percept)  # self.judgement
        correct, self.last_heading_error = judged.of_final(final)
        self.performance.record(correct)
        self.last_correct = correct
        self.last_activity = activity_index(percept)
        node_correct, traces, targets = {}, {}, {}
        for (plan, name, cs), verdict in zip(self._nodes, judged.nodes, strict=True):
            ok, reward, targets[name] = node_verdict(verdict, plan, settings, percept,
                                                     inputs[name], outputs[name],
                                                     choices[name])
            node_correct[name] = ok
            traces[name] = cs.finish(ok, reward)
        self.cycle += 1
        if not record:
            return None
        return self._record(percept, message, inputs, outputs, choices, action,
                            judged.move, judged.behaviour, correct, node_correct, targets,
                            traces)

    def _record(self, percept, message, inputs, outputs, choices, action, move, behaviour,
                correct, node_correct, targets, traces) -> StepRecord:
        chosen, right = {}, {}
        for plan in self._plans:
            if plan.selector:
                c = choices[plan.name]
                chosen[plan.name] = None if c < 0 else plan.node.inputs[c]
                right[plan.name] = plan.node.inputs[trainer.right_choice(plan.below, percept)]
        snapshot = self.world.snapshot()
        return StepRecord(
            cycle=self.cycle, percept=percept,
            message=bits_to_str(message, self.message_bits),
            inputs={plan.name: tuple(bits_to_str(v, n) for v, n in zip(
                inputs[plan.name], plan.widths, strict=True)) for plan in self._plans},
            outputs={k: None if v < 0 else bits_to_str(v, OUTPUT_BITS)
                     for k, v in outputs.items()},
            action=action, correct_move=move, behaviour=behaviour, correct=correct,
            node_correct=node_correct, traces=traces, snapshot=snapshot,
            performance=self.performance.proportion,
            node_performance={k: cs.performance.proportion for k, cs in self.systems.items()},
            chosen=chosen, right_choice=right, in_control=self._driver(chosen),
            activity=trainer.activity(percept), reason=trainer.reason(percept),
            correct_heading=move >> 1, heading_error=self.last_heading_error,
            event=snapshot.last_event,
            targets={k: target_text(t, right.get(k)) for k, t in targets.items()},
            rewards={k: t.reward for k, t in traces.items()})

    def _driver(self, chosen: dict[str, str | None]) -> str | None:
        """The basic behaviour whose output reached the robot through the choices."""
        name = self.wiring.top.name
        roles = {node.name: node.role for node in self.wiring.nodes}
        while roles[name] == "coordinator":
            name = chosen.get(name)
            if name is None:
                return None
        return roles[name] if roles[name] in trainer.PRIORITY else None

    # -- whole runs -------------------------------------------------------------------
    def run(self, steps: int) -> dict[str, np.ndarray]:
        """``steps`` steps without records. Returns the per-step arrays of
        :func:`~dhlcs_edu.environments.robot.records.run_arrays`."""
        final, error, activity, caught = [], [], [], []
        per_node = {name: [] for name in self.systems}
        flags = [(per_node[name], cs) for name, cs in self.systems.items()]
        world = self.world
        for _ in range(steps):  # plain lists: cheaper per step than numpy item stores
            before = world.catches
            self.step(record=False)
            activity.append(self.last_activity)
            final.append(self.last_correct)
            error.append(self.last_heading_error)
            caught.append(world.catches != before)
            for out, cs in flags:
                out.append(cs.correct)
        return run_arrays(final, per_node, error, activity, caught)

    def count_steps(self, final: np.ndarray, heading_error: np.ndarray,
                    activity: np.ndarray) -> None:
        """Account for ``len(final)`` steps this controller's systems and world took in a
        lockstep run (:mod:`~dhlcs_edu.environments.robot.batch`), given their per-step
        results: the cycle counter, eq. (1)'s counters and the last step's flags, as
        :meth:`step` leaves them."""
        if not len(final):
            return
        self.cycle += len(final)
        self.performance.record_many(final)
        self.last_correct = bool(final[-1])
        self.last_heading_error = int(heading_error[-1])
        self.last_activity = int(activity[-1])
