"""Every widget builder, headless: build it, set a control, assert the view changed the
way the engine says it should; bad input shows one line, never raises."""

from __future__ import annotations

import ipywidgets as widgets
import numpy as np
import pytest

from dhlcs_edu.engine.classifier_system import ClassifierSystem
from dhlcs_edu.engine.params import Params
from dhlcs_edu.teaching.lessons.auction import two_rule_win_probability, win_probabilities
from dhlcs_edu.teaching.lessons.matching import (
    FIG2_HOMOMORPHIC,
    FIG2_QUASI,
    condition_matches,
    coverage,
)
from dhlcs_edu.teaching.lessons.taxes import steady_state, strength_history
from dhlcs_edu.teaching.widgets import demo
from dhlcs_edu.teaching.widgets.auction import auction_explorer
from dhlcs_edu.teaching.widgets.controller import controller_stepper
from dhlcs_edu.teaching.widgets.experiment import comparison_explorer
from dhlcs_edu.teaching.widgets.matching import matching_explorer, rule_set_explorer
from dhlcs_edu.teaching.widgets.robot_world import world_explorer
from dhlcs_edu.teaching.widgets.taxes import tax_explorer


def test_demo_renders_once_and_on_every_change_and_hides_errors():
    calls = []

    def render(x):
        calls.append(x)
        if x == 3:
            raise ValueError("x = 3: not allowed\nsecond line")
        return f"<b>{x * 2}</b>"

    box = demo({"x": widgets.IntSlider(value=1)}, render)
    assert box.html.value == "<b>2</b>" and calls == [1]
    box.controls["x"].value = 5
    assert box.html.value == "<b>10</b>"
    box.controls["x"].value = 3
    assert "x = 3: not allowed" in box.html.value and "second line" not in box.html.value


def test_matching_explorer_follows_the_condition_and_the_bits():
    box = matching_explorer("1#0", "100")
    assert ">matches</b>" in box.html.value and "σ = 2/3" in box.html.value
    box.controls["bit2"].value = True                      # message 101
    assert "does not match" in box.html.value
    assert box.controls["bit2"].description == "bit 2: 1"
    box.controls["condition"].value = "1##"
    assert ">matches</b>" in box.html.value and "σ = 1/3" in box.html.value
    assert "4 of the 8" in box.html.value
    box.controls["condition"].value = "1#"
    assert "same length" in box.html.value
    box.controls["condition"].value = "1x1"
    assert "invalid condition symbol" in box.html.value


def test_condition_matches_is_the_engine():
    assert condition_matches("1#0", "110") and not condition_matches("1#0", "111")
    with pytest.raises(ValueError, match="has 2 bits"):
        condition_matches("1#0", "11")


def test_rule_set_explorer_shows_winner_and_coverage():
    box = rule_set_explorer(FIG2_QUASI, "00", "00")
    assert "action <b>00</b>" in box.html.value           # the exception wins on 00;00
    box.controls["message2"].value = "01"
    assert "action <b>11</b>" in box.html.value           # only the default matches
    box.controls["rules_text"].value = "\n".join(FIG2_HOMOMORPHIC)
    assert "no rule matches" in box.html.value            # 00;01 is not covered
    box.controls["rules_text"].value = "00;00:00\n0?;00:11"
    assert "invalid condition symbol" in box.html.value
    box.controls["rules_text"].value = "000:1"
    assert "two 2-bit conditions" in box.html.value


def test_coverage_of_fig2_sets():
    quasi = coverage(FIG2_QUASI)
    homo = coverage(FIG2_HOMOMORPHIC)
    assert quasi[0][0] == "00" and sum(row.count("11") for row in quasi) == 15
    assert sum(cell != "-" for row in homo for cell in row) == 4
    assert all(homo[i][i] == quasi[i][i] for i in range(4))


def test_auction_explorer_probabilities_follow_the_sliders():
    box = auction_explorer(("00;00:00", "##;##:11"), (50, 50), b1=1.0, b2=0.0)
    assert "0.5" in box.html.value                        # a tie: about half each
    png = box.image.value
    box.controls["b1"].value = 0.25
    box.controls["b2"].value = 0.75
    assert "<td style=\"padding:2px 8px; text-align:right\">1.000</td>" in box.html.value
    assert box.image.value != png                          # the chart was redrawn
    box.controls["strengths_text"].value = "50"
    assert "one strength per rule" in box.html.value
    box.controls["strengths_text"].value = "50 abc"
    assert "numbers separated by spaces" in box.html.value
    box.controls["strengths_text"].value = "50 50"
    box.controls["c_bid"].value = 0.9
    box.controls["b1"].value = 0.5
    assert "engine refuses" in box.html.value


def test_win_probabilities_match_the_formula_and_the_engine_tie_break():
    p = win_probabilities([22.5, 18.0], noise=3.0, draws=20000, seed=1)
    assert abs(p[0] - two_rule_win_probability(22.5, 18.0, 3.0)) < 0.01
    assert win_probabilities([22.5, 18.0], noise=0.0).tolist() == [1.0, 0.0]
    tie = win_probabilities([10.0, 10.0, 5.0], noise=0.0, draws=4000)
    assert tie[2] == 0 and abs(tie[0] - 0.5) < 0.05
    assert two_rule_win_probability(1, 1, 0) == 0.5


def test_tax_explorer_follows_scheme_and_rates():
    box = tax_explorer(cycles=200)
    assert "S* = 50.000" in box.html.value
    box.controls["scheme"].value = "goldberg"
    assert "S* = 48.807" in box.html.value
    png = box.image.value
    box.controls["tax_life"].value = 0.01
    assert box.image.value != png
    assert "S* = 47.872" in box.html.value   # 22.5 / (0.45 + 0.01 + 0.01)


def test_strength_history_is_the_engine_cycle():
    h = strength_history("paper", 0.01, 0.001, 50)
    params = Params(tax_bid=0.01, tax_life=0.001, bucket_brigade=False, ga_period=0)
    cs = ClassifierSystem(params, rules=["1:1", "#:0", "0:0"], seed=0)
    cs.store.strength[:] = [50, 40, 50]
    for _ in range(50):
        cs.step("1", judge=lambda a: a == 1)
    assert np.allclose([h[r][-1] for r in h], cs.store.strength)
    assert np.isclose(h["never matches"][-1], 50 * 0.999 ** 50)
    assert np.isclose(steady_state("goldberg", 0.01, 0.001), 22.5 / 0.461)
    with pytest.raises(ValueError, match="cycles = 0"):
        strength_history(cycles=0)


def test_cycle_stepper_shows_each_step_record_and_play_drives_it():
    from dhlcs_edu.teaching.lessons.cycle import STEPS, cycle_records
    from dhlcs_edu.teaching.widgets.cycle import cycle_stepper

    box = cycle_stepper()
    assert "step 1 of 9: detectors()" in box.html.value and "Detectors" in box.html.value
    box.play.value = STEPS.index("clearinghouse")          # Python sets Play: link follows
    assert box.controls["phase"].value == STEPS.index("clearinghouse")
    assert "Clearinghouse" in box.html.value and "-22.5" in box.html.value
    box.controls["bucket_brigade"].value = True            # the bid now goes to rule 1
    assert "+22.5" in box.html.value
    box.controls["scheme"].value = "goldberg"
    box.controls["phase"].value = STEPS.index("taxation")
    assert "0.11" in box.html.value                        # Tax_bid + Tax_life on matches
    phases = cycle_records()
    assert [p.step for p in phases] == list(STEPS)
    assert phases[-1].strength.tolist() == [50.0, 36.0, 49.5]   # course note 1.3
    assert cycle_records(correct_action=0)[-1].strength[0] == 27.5


def test_bucket_brigade_explorer_and_chain():
    from dhlcs_edu.teaching.lessons.bucket_brigade import chain_history, self_payment_run
    from dhlcs_edu.teaching.widgets.bucket_brigade import bucket_brigade_explorer

    assert chain_history(1)[1].tolist() == [10.0, 10.0, 28.0]
    assert np.allclose(chain_history(300)[-1], 50.0)
    box = bucket_brigade_explorer(episodes=20)
    on = box.html.value
    box.play.value = 1
    assert box.controls["episode"].value == 1 and "after episode 1 of 20" in box.html.value
    assert "28.000" in box.html.value
    box.controls["bucket_brigade"].value = False
    assert box.html.value != on and "5.500" in box.html.value   # A pays out, gets nothing
    box.controls["episodes"].value = 40
    assert box.play.max == 40 and box.controls["episode"].max == 40
    run = self_payment_run(100, "paper")
    wrong = run["#:1 (always wrong)"]
    assert wrong[1] == 27.5 and np.all(wrong[1:] == 27.5)
    assert self_payment_run(100, "goldberg")["#:1 (always wrong)"][-1] < 27.5


from hypothesis import given  # noqa: E402
from hypothesis import strategies as st  # noqa: E402


@given(st.integers(1, 10).flatmap(lambda n: st.tuples(
    st.text("01#", min_size=n, max_size=n), st.text("01", min_size=n, max_size=n))))
def test_condition_matches_agrees_with_a_plain_reference(case):
    condition, message = case
    expected = all(c == "#" or c == m for c, m in zip(condition, message, strict=True))
    assert condition_matches(condition, message) == expected


@given(st.floats(0, 60), st.floats(0, 60), st.floats(0.5, 10))
def test_two_rule_formula_is_symmetric_and_monotone(a, b, noise):
    p = two_rule_win_probability(a, b, noise)
    assert abs(p + two_rule_win_probability(b, a, noise) - 1) < 1e-12
    assert p >= 0.5 if a > b else p <= 0.5 if a < b else p == 0.5


# -- notebook 05: the GA ------------------------------------------------------------------
def test_roulette_explorer_follows_the_strengths_and_the_spins():
    from dhlcs_edu.teaching.lessons.ga import roulette_counts
    from dhlcs_edu.teaching.widgets.ga import roulette_explorer

    box = roulette_explorer(strengths=(10, 5, 3, 1, 1), draws=100, seed=0)
    assert "ΣS = 20" in box.html.value and "0.500" in box.html.value
    assert box.image.layout.display is None
    box.controls["strengths_text"].value = "1 3"
    assert "ΣS = 4" in box.html.value and "0.750" in box.html.value
    box.controls["draws"].value = 2000
    assert roulette_counts([1, 3], 2000, 0).sum() == 2000
    drawn = roulette_counts([1, 3], 2000, 0)[1]
    assert f'<td style="padding:2px 8px; text-align:right">{drawn}</td></tr></table>' \
        in box.html.value
    box.controls["strengths_text"].value = "1 x"
    assert "give numbers" in box.html.value and "Traceback" not in box.html.value


def test_ga_step_explorer_shows_the_engines_pairs():
    from dhlcs_edu.teaching.lessons.ga import GA_RULES, GA_STRENGTHS, ga_event
    from dhlcs_edu.teaching.widgets.ga import ga_step_explorer

    box = ga_step_explorer(seed=0)
    _, _, matings = ga_event(GA_RULES, GA_STRENGTHS, 0, 0.4, 1.0, 0.05)
    assert "Pair <b>1</b> of 2" in box.html.value
    assert f"replaces <b>rule {matings[0].replaced[0]}</b>" in box.html.value
    box.controls["next"].click()
    assert box.controls["pair"].value == 2 and "Pair <b>2</b> of 2" in box.html.value
    assert f"replaces <b>rule {matings[1].replaced[1]}</b>" in box.html.value
    box.controls["next"].click()                               # wraps around
    assert box.controls["pair"].value == 1
    box.controls["p_crossover"].value = 0.0
    assert "no crossover this time" in box.html.value
    box.controls["replacement"].value = "weakest"
    assert "the weakest rule" in box.html.value and "replaces <b>rule 5</b>" in box.html.value
    box.controls["p_select"].value = 1.0
    assert box.controls["pair"].max == 5 and "of 5" in box.html.value
    box.controls["rules_text"].value = "###000:0 1#2:1"
    assert "invalid condition symbol" in box.html.value


# -- notebook 06: default hierarchies ---------------------------------------------------------
def test_hierarchy_explorer_follows_the_bids_and_the_rule_set():
    from dhlcs_edu.teaching.lessons.default_hierarchy import hierarchy_sweep
    from dhlcs_edu.teaching.widgets.default_hierarchy import hierarchy_explorer

    box = hierarchy_explorer(seeds=3, steps=300)
    weighted = hierarchy_sweep("default hierarchy", True, 0.075, 3, 300)
    assert f"<b>{weighted.mean:.4f}</b>" in box.html.value and "weighted bids" in box.html.value
    box.controls["specificity_bids"].value = False
    plain = hierarchy_sweep("default hierarchy", False, 0.075, 3, 300)
    assert plain.mean < weighted.mean
    assert f"<b>{plain.mean:.4f}</b>" in box.html.value and "b1 = 1, b2 = 0" in box.html.value
    box.controls["rule_set"].value = "perfect rules"
    assert "perfect rules, plain bids" in box.html.value and "###100:1" in box.html.value
    box.controls["seeds"].value = 16                 # 16 x 300 is within the cap
    assert "16 seeds × 300 cycles" in box.html.value
    assert box.image.layout.display is None


# -- notebook 07: the five approaches -------------------------------------------------------
def test_approach_explorer_follows_the_approach_and_the_store():
    from dhlcs_edu.engine.approaches import APPROACHES
    from dhlcs_edu.teaching.lessons.approaches import robot_store
    from dhlcs_edu.teaching.widgets.approaches import approach_explorer

    box = approach_explorer(approach="A", condition_length=8, seed=0, message="00000000")
    store = robot_store(8, seed=0)
    t = APPROACHES["A"].threshold_over(store)
    assert f"<b>{t:.4f}</b>" in box.html.value
    pool = APPROACHES["A"].pool(store, 0)
    assert f"<b>{len(pool)}</b> enter the matching pool" in box.html.value
    box.controls["approach"].value = "E"
    assert "<b>1.0000</b>" in box.html.value and "164 of 164 rules" in box.html.value
    box.controls["condition_length"].value = 4         # the message follows the length
    assert box.controls["message"].value == "0000"
    baseline = APPROACHES["baseline"].pool(robot_store(4, seed=0), 0)
    assert f"{len(baseline)} rules match, <b>{len(baseline)}</b> enter" in box.html.value
    box.controls["message"].value = "01x1"
    assert "give 4 bits" in box.html.value
    box.controls["p_hash"].value = 0.0                  # no '#': A and C have no mean
    box.controls["approach"].value = "C"
    assert "<b>NaN</b>" in box.html.value


# -- the robot notebooks (08-10) -------------------------------------------------------
def test_world_explorer_shows_the_message_and_the_trainer():
    box = world_explorer("chasing")
    assert "chasing" in box.html.value and box.image.value
    box.situation.value = "escaping"
    assert "escaping" in box.html.value
    assert "emergency is heard: yes" in box.html.value


def test_world_explorer_moving_the_robot_changes_the_message():
    box = world_explorer("approaching")
    before = box.html.value
    box.controls["robot_x"].value = 27.0   # beside the block obstacle (x 30..38, y 8..26)
    box.controls["robot_y"].value = 18.0
    assert box.html.value != before
    assert "an obstacle is too close: yes" in box.html.value
    assert "avoiding" in box.html.value


def test_world_explorer_buttons_drive_the_robot():
    box = world_explorer("approaching")
    x = box.controls["robot_x"].value
    box.controls["drive"].value = 0          # east
    box.move.click()
    assert box.controls["robot_x"].value > x
    box.follow.click()                       # the trainer's move
    assert "would be right (exact)" in box.html.value


def test_world_explorer_bad_position_is_one_line():
    box = world_explorer("approaching")
    box.controls["robot_x"].value = 34.0     # inside the block obstacle
    box.controls["robot_y"].value = 15.0
    assert "would overlap an obstacle" in box.html.value
    assert "Traceback" not in box.html.value
    box.move.click()                          # a click on a bad position does nothing
    assert box.controls["robot_x"].value == 34.0


def test_controller_stepper_steps_plays_and_replays():
    box = controller_stepper(seed=1)
    assert "Step 0" in box.html.value
    box.step_button.click()
    assert box.state["controller"].cycle == 1
    assert "coordinator3" in box.html.value
    box.play.value = 4                       # widgets.link moves the slider, the view follows
    assert box.controls["steps"].value == 4
    assert box.state["controller"].cycle == 4
    at_four = box.html.value
    box.jump.click()
    assert box.state["controller"].cycle == 504
    box.controls["steps"].value = 4          # back: replayed from the start, same seed
    assert box.state["controller"].cycle == 4
    assert box.html.value == at_four


def test_controller_stepper_jump_equals_single_steps():
    """A jump (steps without records) lands where single steps do."""
    a, b = controller_stepper(seed=2), controller_stepper(seed=2)
    for _ in range(12):
        a.step_button.click()
    b.controls["steps"].value = 12
    assert a.html.value == b.html.value


@pytest.mark.parametrize("wiring", ["flat", "monolithic"])
def test_controller_stepper_other_wirings(wiring):
    box = controller_stepper(wiring=wiring)
    box.step_button.click()
    top, level = ("coordinator", 2) if wiring == "flat" else ("monolithic", 1)
    cell = 'white-space:nowrap">'
    assert f"{cell}{top}</td>" in box.html.value
    assert f"{cell}{level}</td>" in box.html.value
    assert "coordinator3" not in box.html.value


def test_comparison_explorer_switches_variant_and_measure():
    rng = np.random.default_rng(0)
    base = rng.random((3, 200)) < 0.5
    runs = {"baseline": {"final": base}, "E": {"final": base.copy()},
            "good": {"final": np.ones((3, 200), dtype=bool)}}
    box = comparison_explorer(runs, seeds=[0, 1, 2], window=50)
    assert "identical to the baseline" in box.html.value
    box.controls["variant"].value = "good"
    assert "better than the baseline" in box.html.value
    box.controls["how"].value = "final"
    assert "eq. (1) at the end" in box.html.value
    box.controls["last"].value = 10
    assert box.image.value


def test_comparison_explorer_without_its_baseline_is_one_line():
    with pytest.raises(ValueError, match="baseline"):
        comparison_explorer({"C": np.zeros((2, 10), dtype=bool)}, seeds=[0, 1])


def test_controller_stepper_bad_approach_is_one_line():
    box = controller_stepper(approach="Z")
    box.step_button.click()
    assert "approach" in box.html.value and "Traceback" not in box.html.value


@pytest.mark.slow
def test_world_explorer_never_gets_stuck_against_an_obstacle():
    """Drive one tick toward an obstacle again and again: the explorer keeps a valid
    position (no "would overlap" for ever) and a move away still works."""
    for name, toward in (("chasing", 2), ("chasing", 1), ("escaping", 2)):  # found stuck
        box = world_explorer(name)
        box.controls["drive"].value = toward
        for _ in range(10):
            box.move.click()
            assert "would overlap" not in box.html.value, (name, toward, box.html.value)
        before = (box.controls["robot_x"].value, box.controls["robot_y"].value)
        box.controls["drive"].value = (toward + 4) % 8
        box.move.click()
        assert (box.controls["robot_x"].value, box.controls["robot_y"].value) != before


def test_an_object_inside_an_obstacle_is_refused_with_a_message():
    from dhlcs_edu.environments.robot.world.layout import load_layout
    from dhlcs_edu.environments.robot.world.situations import situation

    xs, ys = zip(*load_layout().obstacles[0], strict=True)
    inside = (sum(xs) / len(xs), sum(ys) / len(ys))
    with pytest.raises(ValueError, match="inside an obstacle"):
        situation((10.0, 10.0), inside)
    box = world_explorer("chasing")
    box.controls["object_x"].value, box.controls["object_y"].value = inside
    assert "inside an obstacle" in box.html.value


def test_cycle_stepper_shows_bids_only_for_the_matching_pool():
    from dhlcs_edu.teaching.lessons.cycle import WORKED_RULES, cycle_records, render_phase

    phases = cycle_records()
    auction = [p.step for p in phases].index("auction")
    view = render_phase(phases, auction, WORKED_RULES)
    assert "[22.5 18 ·]" in view and "not in the matching pool" in view
