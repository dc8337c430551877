"""The paper's distributed controller, as one import (kept for the TUI, the notebooks
and older code): the names of :mod:`~dhlcs_edu.environments.robot.wiring` (the nodes
and wirings), :mod:`~dhlcs_edu.environments.robot.plans` (how a node reads its inputs
and forms its output), :mod:`~dhlcs_edu.environments.robot.judging` (the trainer's
verdicts), :mod:`~dhlcs_edu.environments.robot.records` (step records) and
:mod:`~dhlcs_edu.environments.robot.controller` (the controller itself)."""

from dhlcs_edu.environments.robot.controller import Controller, world_seed
from dhlcs_edu.environments.robot.judging import (
    JUDGEMENTS,
    READS_INPUTS,
    Judgement,
    NodeVerdict,
    Settings,
    activity_index,
    check_grades,
    judge,
    judge_inputs,
    node_verdict,
    target_text,
)
from dhlcs_edu.environments.robot.plans import (
    NO_OUTPUT,
    InputPart,
    NodePlan,
    choose,
    move,
    node_input,
    node_output,
    node_plans,
    silent,
)
from dhlcs_edu.environments.robot.records import StepRecord, run_arrays
from dhlcs_edu.environments.robot.wiring import (
    COORDINATORS,
    FLAT,
    HIERARCHICAL,
    MONOLITHIC,
    OUTPUT_BITS,
    ROLES,
    WIRINGS,
    Node,
    Wiring,
    check_wiring,
    env_slice,
    levels,
    subtree_behaviours,
)

__all__ = [
    "COORDINATORS", "FLAT", "HIERARCHICAL", "JUDGEMENTS", "MONOLITHIC", "NO_OUTPUT",
    "OUTPUT_BITS", "READS_INPUTS", "ROLES", "WIRINGS", "Controller", "InputPart",
    "Judgement", "Node", "NodePlan", "NodeVerdict", "Settings", "StepRecord", "Wiring",
    "activity_index", "check_grades", "check_wiring", "choose", "env_slice",
    "judge", "judge_inputs", "levels", "move",
    "node_input", "node_output", "node_plans", "node_verdict", "run_arrays", "silent",
    "subtree_behaviours", "target_text", "world_seed",
]
