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
    lab.drag_slider(noise, 0.5)
    expect(lab.slider_readout(noise)).to_have_text(re.compile(r"^(4|5|6)\.\d+$"))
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
    expect(stepper).to_contain_text("step 1 of 9: read_detectors()")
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
