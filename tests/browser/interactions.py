"""Per-notebook interactions: operate a control as a person would, expect the output to follow.

Each function gets the page and the notebook panel after Run All Cells, operates one or more
widgets (key presses or drags on a slider, clicks, Play) and asserts on what is visible. It
returns the element to centre in the notebook's screenshot.
"""

from __future__ import annotations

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
