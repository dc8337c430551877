"""How long each widget takes to answer one change of a control (a benchmark: it
prints numbers and asserts nothing; the promise is "well under a second").

    uv run python -m dhlcs_edu.teaching.bench
"""

from __future__ import annotations

import time


def _changes():
    from dhlcs_edu.teaching.widgets.approaches import approach_explorer
    from dhlcs_edu.teaching.widgets.auction import auction_explorer
    from dhlcs_edu.teaching.widgets.bucket_brigade import bucket_brigade_explorer
    from dhlcs_edu.teaching.widgets.cycle import cycle_stepper
    from dhlcs_edu.teaching.widgets.default_hierarchy import hierarchy_explorer
    from dhlcs_edu.teaching.widgets.ga import ga_step_explorer, roulette_explorer
    from dhlcs_edu.teaching.widgets.matching import matching_explorer, rule_set_explorer
    from dhlcs_edu.teaching.widgets.taxes import tax_explorer

    return [
        ("matching_explorer: condition", matching_explorer, "condition", "1##"),
        ("rule_set_explorer: message 2", rule_set_explorer, "message2", "11"),
        ("auction_explorer: b2", auction_explorer, "b2", 0.75),
        ("auction_explorer: noise", auction_explorer, "noise", 5.0),
        ("tax_explorer: 3000 cycles", tax_explorer, "cycles", 3000),
        ("cycle_stepper: bucket brigade", cycle_stepper, "bucket_brigade", True),
        ("bucket_brigade_explorer: 200 episodes", bucket_brigade_explorer, "episodes", 200),
        ("roulette_explorer: 2000 spins", roulette_explorer, "draws", 2000),
        ("ga_step_explorer: seed", ga_step_explorer, "seed", 7),
        ("hierarchy_explorer: plain bids", hierarchy_explorer, "specificity_bids", False),
        ("hierarchy_explorer: 16 seeds", hierarchy_explorer, "seeds", 16),
        ("approach_explorer: approach C", approach_explorer, "approach", "C"),
        ("approach_explorer: 400 rules", approach_explorer, "n_rules", 400),
        *_robot_changes(),
    ]


def _robot_changes():
    """The robot notebooks' widgets (08-10)."""
    import numpy as np

    from dhlcs_edu.teaching.widgets.controller import controller_stepper
    from dhlcs_edu.teaching.widgets.experiment import comparison_explorer
    from dhlcs_edu.teaching.widgets.robot_world import world_explorer

    rng = np.random.default_rng(0)
    runs = {v: {"final": rng.random((10, 20000)) < 0.9} for v in ("baseline", "C")}
    return [
        ("world_explorer: robot x", world_explorer, "robot_x", 60.0),
        ("controller_stepper: one step", controller_stepper, "steps", 1),
        ("controller_stepper: jump 500 steps", controller_stepper, "steps", 500),
        ("comparison_explorer: 10 x 20,000 steps", lambda: comparison_explorer(runs, range(10)),
         "how", "final"),
    ]


def main() -> None:
    print(f"{'widget change':42} {'build s':>8} {'change s':>9}")
    for name, build, control, value in _changes():
        t0 = time.perf_counter()
        box = build()
        t1 = time.perf_counter()
        box.controls[control].value = value
        t2 = time.perf_counter()
        print(f"{name:42} {t1 - t0:8.3f} {t2 - t1:9.3f}")


if __name__ == "__main__":
    main()
