"""Per-notebook interactions: operate a control as a person would, expect the output to follow.

Each function gets the page and the notebook panel after Run All Cells, operates one or more
widgets (key presses or drags on a slider, clicks, Play) and asserts on what is visible. It
returns the element to centre in the notebook's screenshot.
"""

from __future__ import annotations

import re
from collections.abc import Callable

from playwright.sync_api import Locator, Page, expect

from . import lab


def _controller_record(step: int):
    """The StepRecord of notebook 09's stepper (seed 0, the shipped defaults) at ``step``."""
    from dhlcs_edu.experiments.robot import RobotExperiment

    c = RobotExperiment().controller("baseline", 0)
    for _ in range(step - 1):
        c.step(record=False)
    return c.step()


def _notebook10_runs():
    """Notebook 10's runs at its test sizes (2 seeds x 200 steps), final-move flags."""
    from dhlcs_edu.experiments.paired import run_variants
    from dhlcs_edu.experiments.robot import RobotExperiment

    runs = run_variants(["baseline", "A", "C"], [0, 1], 200, RobotExperiment())
    return {v: r["final"] for v, r in runs.items()}


def _diff(runs, variant: str, last: int | None) -> str:
    """The mean paired difference as the explorer prints it (its first number)."""
    from dhlcs_edu.experiments.paired import measure, paired_difference

    how = "last" if last else "final"
    d = paired_difference(measure(runs[variant], how, last or 1),
                          measure(runs["baseline"], how, last or 1))
    return str(d).split(",")[0]

Interaction = Callable[[Page, Locator], Locator | None]

INTERACTIONS: dict[str, Interaction] = {}


def interaction(name: str) -> Callable[[Interaction], Interaction]:
    def register(function: Interaction) -> Interaction:
        INTERACTIONS[name] = function
        return function

    return register


@interaction("00_start_here")
def start_here(page: Page, panel: Locator) -> Locator:
    # The matching explorer: toggling a message bit flips the verdict.
    view = lab.output_of(panel, 'matching_explorer(condition="1#0", message="100")')
    expect(view).to_contain_text("condition 1#0 matches message 100")
    view.get_by_role("button", name="bit 0: 1").click()
    expect(view.get_by_role("button", name="bit 0: 0")).to_be_visible(timeout=lab.CHANGE_TIMEOUT_MS)
    expect(view).to_contain_text("condition 1#0 does not match message 000")
    expect(view.locator("tr", has_text="DIFFERENT")).to_have_count(1)
    return view


@interaction("01_matching")
def matching(page: Page, panel: Locator) -> Locator:
    # Typing a new condition redraws the position table, the verdict and σ.
    view = lab.output_of(panel, 'matching_explorer(condition="1#0", message="100")')
    lab.type_into(view.get_by_label("condition"), "##1")
    expect(view).to_contain_text("condition ##1 does not match message 100",
                                 timeout=lab.CHANGE_TIMEOUT_MS)
    expect(view).to_contain_text("σ = 1/3 = 0.333; it matches 4 of the 8 possible messages")

    # Fig. 2's default hierarchy: the exception wins on 00;00, the default elsewhere.
    rules = lab.output_of(panel, 'rule_set_explorer(FIG2_QUASI, "00", "00")')
    winner = lab.highlighted_row(rules)
    expect(winner).to_contain_text("00;00:00")
    rules.get_by_role("combobox", name="message 1").select_option("01")
    rules.get_by_role("combobox", name="message 2").select_option("10")
    expect(rules).to_contain_text("message list: 01;10", timeout=lab.CHANGE_TIMEOUT_MS)
    expect(winner).to_contain_text("##;##:11")
    expect(rules).to_contain_text("winner: rule 1")

    # Without specificity-weighted bids the default bids as much as the exception.
    rules.get_by_role("combobox", name="message 1").select_option("00")
    rules.get_by_role("combobox", name="message 2").select_option("00")
    default_row = rules.locator("tr", has_text="##;##:11").first
    expect(default_row).to_contain_text("5.62", timeout=lab.CHANGE_TIMEOUT_MS)
    rules.get_by_role("checkbox", name="specificity-weighted bids").uncheck()
    expect(default_row).to_contain_text("22.50", timeout=lab.CHANGE_TIMEOUT_MS)
    expect(rules).to_contain_text("a tie")  # shown as a tie, not as a seed's winner
    return rules


@interaction("02_auction")
def auction(page: Page, panel: Locator) -> Locator:
    # Two rules with equal strength and plain bids (b1 = 1, b2 = 0): a tie.
    view = lab.output_of(panel, "auction_explorer(")
    row = {rule: view.locator("tr", has_text=rule).first for rule in ("00;00:00", "##;##:11")}
    expect(row["00;00:00"]).to_contain_text("22.500")
    expect(row["##;##:11"]).to_contain_text("22.500")
    plot = lab.plot_source(view)

    # One key press on b2 (0 → 0.05) makes the bid specificity-weighted: the specific
    # rule now bids 0.45·(1 + 0.05)·50 = 23.625 and always wins; the bar chart is redrawn.
    b2 = lab.slider(view, "b2")
    lab.press_slider(b2, "ArrowRight")
    expect(lab.slider_readout(b2)).to_have_text("0.050")
    expect(view).to_contain_text("0.45·(1 + 0.05·σ)·S", timeout=lab.CHANGE_TIMEOUT_MS)
    expect(row["00;00:00"]).to_contain_text("23.625")
    expect(row["00;00:00"]).to_contain_text("1.000")
    expect(lab.highlighted_row(view)).to_contain_text("00;00:00")
    lab.expect_redrawn(view, plot)

    # Bid noise (dragged to the middle of 0..10) gives the general rule a chance again.
    plot = lab.plot_source(view)
    noise = lab.slider(view, "bid noise σ_noise")
    lab.drag_slider(noise, 0.5)  # the middle of its 0..40 range
    expect(lab.slider_readout(noise)).to_have_text(re.compile(r"^(1[6-9]|2[0-4])\.\d+$"))
    expect(view).to_contain_text("noise on the effective bid: N(0, ", timeout=lab.CHANGE_TIMEOUT_MS)
    expect(row["##;##:11"]).not_to_contain_text("0.000", timeout=lab.CHANGE_TIMEOUT_MS)
    lab.expect_redrawn(view, plot)
    return view


@interaction("03_taxes")
def taxes(page: Page, panel: Locator) -> Locator:
    # The paper's scheme spares the winner: its steady state is R / C_bid = 50.
    view = lab.output_of(panel, "tax_explorer(")
    expect(view).to_contain_text("steady state of the winner S* = 50.000")
    plot = lab.plot_source(view)

    # Goldberg's scheme taxes the winner too: R / (C_bid + Tax_bid + Tax_life).
    view.get_by_role("button", name="goldberg", exact=True).click()
    expect(view).to_contain_text("steady state of the winner S* = 48.807",
                                 timeout=lab.CHANGE_TIMEOUT_MS)
    lab.expect_redrawn(view, plot)

    # Two key presses raise Tax_bid from 0.010 to 0.020 and lower the steady state.
    plot = lab.plot_source(view)
    tax_bid = lab.slider(view, "Tax_bid")
    lab.press_slider(tax_bid, "ArrowRight", times=2)
    expect(lab.slider_readout(tax_bid)).to_have_text("0.020")
    expect(view).to_contain_text("steady state of the winner S* = 47.771",
                                 timeout=lab.CHANGE_TIMEOUT_MS)
    lab.expect_redrawn(view, plot)
    return view


@interaction("04_clearinghouse_bucket_brigade")
def bucket_brigade(page: Page, panel: Locator) -> Locator:
    # The cycle stepper: Play walks through the nine steps of one cycle.
    stepper = lab.output_of(panel, "cycle_stepper()")
    expect(stepper).to_contain_text("step 1 of 9: detectors()")
    play = lab.play_button(stepper)
    play.click()
    expect(stepper).to_contain_text("step 2 of 9: match()", timeout=lab.CHANGE_TIMEOUT_MS)
    expect(stepper).to_contain_text("step 3 of 9", timeout=lab.CHANGE_TIMEOUT_MS)
    play.click()  # pause

    # The chain A → B → C: drag the episode slider back to 0, then step with the keys.
    chain = lab.output_of(panel, "bucket_brigade_explorer(")
    expect(chain).to_contain_text(re.compile(r"after episode (\d+) of \1\b"))  # the last one
    plot = lab.plot_source(chain)
    episode = lab.slider(chain, "episode")
    lab.drag_slider(episode, 0.0)
    expect(chain).to_contain_text(re.compile(r"after episode 0 of \d+"), timeout=lab.CHANGE_TIMEOUT_MS)
    lab.expect_redrawn(chain, plot)
    lab.press_slider(episode, "ArrowRight", times=3)
    expect(chain).to_contain_text(re.compile(r"after episode 3 of \d+"), timeout=lab.CHANGE_TIMEOUT_MS)
    return chain


@interaction("07_five_approaches")
def five_approaches(page: Page, panel: Locator) -> Locator:
    # Approach A as printed: its threshold Mean_#(σ)/n is tiny, one rule can enter the pool.
    view = lab.output_of(panel, "approach_explorer(")
    expect(view).to_contain_text(re.compile(r"\b1 of 164 rules can enter the pool"))
    # Approach C (X = 1.25) admits matching rules up to 25% more specific than the mean.
    view.get_by_role("combobox", name="approach").select_option("C")
    expect(view).to_contain_text(re.compile(r"\b137 of 164 rules can enter the pool"),
                                 timeout=lab.CHANGE_TIMEOUT_MS)
    expect(view).to_contain_text(re.compile(r"\b20 enter the matching pool"))
    # One key press on the seed draws another random store.
    seed = lab.slider(view, "seed")
    lab.press_slider(seed, "ArrowRight")
    expect(lab.slider_readout(seed)).to_have_text("1")
    expect(view).to_contain_text(re.compile(r"\b111 of 164 rules can enter the pool"),
                                 timeout=lab.CHANGE_TIMEOUT_MS)
    expect(view).to_contain_text(re.compile(r"\b19 enter the matching pool"))
    return view


@interaction("05_genetic_algorithm")
def genetic_algorithm(page: Page, panel: Locator) -> Locator:
    # The roulette: typing two strengths 3 and 1 gives rule 0 three quarters of the wheel.
    wheel = lab.output_of(panel, "roulette_explorer(")
    expect(wheel).to_contain_text("ΣS = 20.")
    plot = lab.plot_source(wheel)
    lab.type_into(wheel.get_by_label("strengths S"), "3 1")
    expect(wheel).to_contain_text("ΣS = 4.", timeout=lab.CHANGE_TIMEOUT_MS)
    expect(wheel.locator("tr")).to_have_count(3)  # the header and one row per rule
    # rule, S, P(drawn), expected, drawn (seed 0's 100 spins)
    expect(lab.table_row(wheel, "0").locator("td")).to_have_text(["0", "3", "0.750", "75.0", "69"])
    expect(lab.table_row(wheel, "1").locator("td")).to_have_text(["1", "1", "0.250", "25.0", "31"])
    lab.expect_redrawn(wheel, plot)

    # One GA event (seed 0, p_select 0.4 on 10 rules: 2 pairs); "next pair" shows the
    # second, whose first child replaces rule 0.
    event = lab.output_of(panel, "ga_step_explorer(")
    expect(event).to_contain_text("Pair 1 of 2: crossover at site 1")
    rule0 = lab.table_row(event, "0").locator("td")  # rule, before, S, now
    expect(rule0).to_have_text(["0", "###000:0", "13.8", ""])
    event.get_by_role("button", name="next pair").click()
    expect(event).to_contain_text("Pair 2 of 2: crossover at site 5",
                                  timeout=lab.CHANGE_TIMEOUT_MS)
    expect(lab.slider_readout(lab.slider(event, "pair"))).to_have_text("2")
    expect(rule0).to_have_text(["0", "###000:0", "13.8", "#####0:0 (S = 18.3)"])
    return event


@interaction("06_default_hierarchies")
def default_hierarchies(page: Page, panel: Locator) -> Locator:
    # Weighted bids: the default ######:1 is the strongest rule, eq. (1) near 1.
    view = lab.output_of(panel, "hierarchy_explorer(")
    expect(view).to_contain_text("default hierarchy, weighted bids")
    expect(view).to_contain_text("eq. (1) at the end: 0.9962")
    strongest = view.locator("tr").nth(1).locator("td").first  # below the header
    expect(strongest).to_have_text("######:1")
    plot = lab.plot_source(view)

    # Plain bids: the default no longer outbids its exceptions; the hierarchy errs.
    view.get_by_role("checkbox", name="specificity-weighted bids").uncheck()
    expect(view).to_contain_text("default hierarchy, plain bids", timeout=lab.CHANGE_TIMEOUT_MS)
    expect(view).to_contain_text("b1 = 1, b2 = 0")
    expect(view).to_contain_text("eq. (1) at the end: 0.9420")
    expect(strongest).to_have_text("0###11:0")
    lab.expect_redrawn(view, plot)

    # The perfect rules need no weighted bids.
    plot = lab.plot_source(view)
    view.get_by_role("button", name="perfect rules", exact=True).click()
    expect(view).to_contain_text("perfect rules, plain bids", timeout=lab.CHANGE_TIMEOUT_MS)
    expect(view).to_contain_text("eq. (1) at the end: 0.9985")
    lab.expect_redrawn(view, plot)
    return view


@interaction("08_robot_world")
def robot_world(page: Page, panel: Locator) -> Locator:
    # The "escaping" situation: the emergency is heard and the correct move is the lair's.
    view = lab.output_of(panel, "world_explorer()")
    expect(view).to_contain_text("Behaviour in control: chasing")
    plot = lab.plot_source(view)
    view.get_by_role("combobox", name="situation").select_option("escaping")
    expect(view).to_contain_text("Behaviour in control: escaping", timeout=lab.CHANGE_TIMEOUT_MS)
    expect(lab.slider_readout(lab.slider(view, "object x"))).to_have_text("82.00")
    expect(view).to_contain_text("the emergency is heard: yes")
    expect(view).to_contain_text("A move toward 0 (east) would be wrong: 3 octants off")
    lab.expect_redrawn(view, plot)

    # Following the trainer sets your move to its heading and drives one tick north-west.
    plot = lab.plot_source(view)
    view.get_by_role("button", name="follow the trainer").click()
    expect(view.get_by_role("combobox", name="your move")).to_have_value(
        "3 north-west", timeout=lab.CHANGE_TIMEOUT_MS)
    expect(lab.slider_readout(lab.slider(view, "robot x"))).to_have_text("49.50")
    expect(lab.slider_readout(lab.slider(view, "robot y"))).to_have_text("30.50")
    expect(view).to_contain_text("A move toward 3 (north-west) would be right (exact)")
    expect(view).to_contain_text("distances: object 33.0, goal 42.5, lair 46.7")
    lab.expect_redrawn(view, plot)
    return view


@interaction("09_distributed_controller")
def distributed_controller(page: Page, panel: Locator) -> Locator:
    view = lab.output_of(panel, "controller_stepper(")
    expect(view).to_contain_text("Step 0: nothing has happened yet")
    steps = lab.slider(view, "steps done")
    first_step = re.compile(r"step 1: approaching .*Robot did: heading 2, move; trainer's move "
                            r"0001 \(heading 0\) → wrong\. In control: avoid\.")
    chase_winner = lab.table_row(view, "chase").locator("td").nth(4)

    # Step: one move of seed 0's run, every LCS's row filled.
    lab.button(view, "Step").click()  # its icon glyph is part of its accessible name
    expect(view).to_contain_text(first_step, timeout=lab.CHANGE_TIMEOUT_MS)
    expect(lab.slider_readout(steps)).to_have_text("1")
    expect(chase_winner).to_have_text("0#0#:0011")

    # +500 steps jumps ahead: what the engine's own controller says at step 501.
    at_501 = _controller_record(501)
    view.get_by_role("button", name="+500 steps").click()
    expect(view).to_contain_text(f"step 501: {at_501.activity}", timeout=lab.CHANGE_TIMEOUT_MS)
    expect(view).to_contain_text(f"eq. (1) so far: {at_501.performance:.3f}")
    expect(lab.slider_readout(steps)).to_have_text("501")

    # Dragging the slider back past its left end (0) and stepping replays the same first move.
    lab.drag_slider(steps, -0.1)
    expect(view).to_contain_text("Step 0: nothing has happened yet", timeout=lab.CHANGE_TIMEOUT_MS)
    lab.button(view, "Step").click()  # its icon glyph is part of its accessible name
    expect(view).to_contain_text(first_step, timeout=lab.CHANGE_TIMEOUT_MS)
    expect(chase_winner).to_have_text("0#0#:0011")
    return view


@interaction("10_paper_experiment")
def paper_experiment(page: Page, panel: Locator) -> Locator:
    # Nothing re-runs: the widget reads the runs above (2 seeds × 200 steps in the tests).
    view = lab.output_of(panel, "comparison_explorer(")
    runs = _notebook10_runs()
    expect(view).to_contain_text(f"A − baseline, the last 200 steps: {_diff(runs, 'A', 200)}")
    plot = lab.plot_source(view)
    variant = view.get_by_role("combobox", name="variant")

    # The printed E admits the same pools as the baseline: identical runs.
    variant.select_option("E")
    expect(view).to_contain_text("E's runs are identical to the baseline's, move for move",
                                 timeout=lab.CHANGE_TIMEOUT_MS)
    lab.expect_redrawn(view, plot)

    # C differs on each seed; the window of last steps follows the slider.
    variant.select_option("C")
    expect(view).to_contain_text(f"C − baseline, the last 200 steps: {_diff(runs, 'C', 200)}",
                                 timeout=lab.CHANGE_TIMEOUT_MS)
    # seed, C, baseline, difference
    c0, b0 = runs["C"][0, -200:].mean(), runs["baseline"][0, -200:].mean()
    expect(lab.table_row(view, "0").locator("td")).to_have_text(
        ["0", f"{c0:.3f}", f"{b0:.3f}", f"{c0 - b0:+.3f}"])
    last = lab.slider(view, "last steps")
    lab.drag_slider(last, 0.25)
    readout = lab.slider_readout(last)
    expect(readout).not_to_have_text("200", timeout=lab.CHANGE_TIMEOUT_MS)
    shown = readout.inner_text()
    expect(view).to_contain_text(f"C − baseline, the last {shown} steps:",
                                 timeout=lab.CHANGE_TIMEOUT_MS)

    # eq. (1) at the end ignores the slider: back to the whole run's difference.
    view.get_by_role("button", name="eq. (1)", exact=True).click()
    expect(view).to_contain_text(f"C − baseline, eq. (1) at the end: {_diff(runs, 'C', None)}",
                                 timeout=lab.CHANGE_TIMEOUT_MS)
    return view
