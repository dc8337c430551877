"""Exercises of notebooks/04_clearinghouse_bucket_brigade.ipynb: the clearinghouse, the
reward, the bucket brigade along a chain, and the self-payment oddity."""

from __future__ import annotations

from dhlcs_edu.teaching.exercises.core import (
    ChoiceExercise,
    ExplainExercise,
    ValueExercise,
    explain_source,
    explain_starter,
)
from dhlcs_edu.teaching.lessons.bucket_brigade import chain_history
from dhlcs_edu.teaching.lessons.cycle import cycle_records

EXERCISES = [
    ChoiceExercise(
        id="04.1", title="predict: where the winner first loses strength", var="step",
        starter='step = ...  # "auction", "taxation", "clearinghouse" or "reinforcement"',
        options=("auction", "taxation", "clearinghouse", "reinforcement"),
        answer="clearinghouse",
        feedback={"auction": "the auction computes bids and picks the winner: does it "
                             "change any strength?",
                  "taxation": "under the paper's scheme, which tax does the winner pay?",
                  "reinforcement": "reinforcement adds the reward; the strength fell before "
                                   "that"},
        hints=["The paper: the clearinghouse is used \"to decrease the strength of current "
               "winner by amount of its bid value\".",
               "The paper's Tax_bid spares the winner, and a winner matched, so no Tax_life."],
        solution_code='step = "clearinghouse"',
        wrong_answers=['step = "auction"', 'step = "taxation"', 'step = "bid"'],
        explanation="The auction only decides; the paper's taxes spare the winner; the "
                    "clearinghouse takes its bid; reinforcement pays the reward."),
    ValueExercise(
        id="04.2", title="the winner after a wrong move", var="after_wrong",
        starter="after_wrong = ...  # the winner's strength at the end if its move was wrong",
        expected=lambda: float(cycle_records(correct_action=0)[-1].strength[0]),
        mistakes=[(lambda e: 50.0, "the winner pays its bid whether or not its move is "
                   "right"),
                  (lambda e: 27.5 + 22.5, "no reward for a wrong move (the kit's punishment "
                   "is 0, so nothing else is taken either)"),
                  (lambda e: 27.5 - 5.0, "the paper exempts the winner from Tax_bid")],
        hints=["Go through the steps: taxation (none for the winner), clearinghouse (its "
               "bid), reinforcement (nothing for a wrong move).", "50 − 0.45 · 50."],
        solution_code="after_wrong = 50 - 0.45 * 50",
        wrong_answers=["after_wrong = 50", "after_wrong = 50 - 0.45 * 50 - 0.1 * 50",
                       "after_wrong = 'lower'"],
        explanation="It pays its bid 22.5 in the clearinghouse and gets no reward: 27.5."),
    ValueExercise(
        id="04.3", title="one episode of the chain", var="after_one",
        starter="after_one = [..., ..., ...]  # strengths of A, B, C after episode 1",
        expected=lambda: chain_history(1)[1].tolist(),
        hints=["All three start at 10 and bid 0.45 · 10 = 4.5 when they win; no taxes.",
               "00: nobody wins. 01: A pays nobody. 10: B pays A. 11: C pays B, and C's move "
               "is rewarded with 22.5."],
        solution_code="after_one = [10 - 4.5 + 4.5, 10 - 4.5 + 4.5, 10 - 4.5 + 22.5]",
        wrong_answers=["after_one = [5.5, 5.5, 28]", "after_one = [10, 10, 32.5]",
                       "after_one = [10, 28]", "after_one = 28"],
        explanation="A and B each pay 4.5 and get 4.5 back from their successor; C pays 4.5 "
                    "to B and gets the reward: [10, 10, 28]."),
    ValueExercise(
        id="04.4", title="the chain's steady state", var="a_star",
        starter="a_star = ...  # where A's strength settles after many episodes",
        expected=lambda: float(chain_history(300)[-1][0]),
        mistakes=[(lambda e: 10.0, "that is the start; the reward flows back to A"),
                  (lambda e: 22.5, "that is the reward; at the steady state C's bid equals "
                   "it"),
                  (lambda e: 0.0, "A is never rewarded itself, but B pays it every episode")],
        hints=["At the steady state no strength changes over an episode.",
               "C: C_bid·S_C = R. B: what B receives from C equals what it pays to A. A: "
               "what A receives from B equals what it pays."],
        solution_code="a_star = 22.5 / 0.45",
        wrong_answers=["a_star = 22.5", "a_star = 10", "a_star = 22.5 * 0.45"],
        explanation="C settles where its bid equals the reward, S_C = R / C_bid = 50; B "
                    "where what it pays equals what C pays it, S_B = S_C; and A likewise: "
                    "S_A = S_B = S_C = 50. The reward reached the first rule of the chain."),
    ChoiceExercise(
        id="04.5", title="predict: the second of two wins in a row", var="paid_to",
        starter='paid_to = ...  # "another rule", "itself" or "out of the system"',
        options=("another rule", "itself", "out of the system"), answer="itself",
        feedback={"another rule": "which rule won the cycle before?",
                  "out of the system": "that happens only when there was no previous "
                                       "winner"},
        hints=["Under the bucket brigade the winner pays the previous cycle's winner.",
               "Who won the previous cycle?"],
        solution_code='paid_to = "itself"',
        wrong_answers=['paid_to = "another rule"', 'paid_to = "out of the system"',
                       'paid_to = 2'],
        explanation="The previous winner is the same rule, so the payment goes from it to "
                    "itself: the net change is zero."),
    ExplainExercise(
        id="04.6", title="why an always-wrong rule can live forever", var="why_immortal",
        starter=explain_starter("why_immortal"),
        statements=[
            ("Goldberg's scheme wears it down because there it cannot pay its bid to "
             "itself.", False,
             "The bucket brigade works the same under both schemes; what differs is that "
             "Goldberg's taxes charge the winner too, every cycle."),
            ("A rule that wins every cycle was also the previous winner, so under the "
             "bucket brigade it pays its bid to itself.", True,
             "It pays and receives the same amount: net 0."),
            ("It keeps its strength because the highest bidder pays nothing.", False,
             "The winner does pay its bid; the payment goes to the previous winner, which "
             "is itself when it wins cycle after cycle."),
            ("Under the paper's taxes the winner pays no Tax_bid and, since it matches, no "
             "Tax_life; with the kit's punishment of 0 nothing else takes strength from it.",
             True, "So its strength stays exactly where it is."),
            ("It survives because it is right often enough to earn its keep.", False,
             "It is always wrong and earns nothing; it survives because nothing takes "
             "strength from it."),
        ],
        rubric=["winning every cycle it is its own previous winner: it pays its bid to "
                "itself (net 0)",
                "the paper's taxes exempt the winner (no Tax_bid; matching, so no "
                "Tax_life), and the punishment is 0",
                "Goldberg's taxes also charge the winner, so they wear it down"],
        points=[(("itself", "self", "own", "same rule"),
                 "to whom does a rule that keeps winning pay its bid?"),
                (("tax", "exempt", "goldberg"),
                 "what does a repeated winner pay under the paper's taxes, and under "
                 "Goldberg's?")],
        hints=["Look at the run above: after the first cycle the wrong rule's strength is "
               "flat.", "Count what it pays per cycle: its bid (to whom?) and its taxes "
               "(which?)."],
        solution_code=explain_source("why_immortal", ["B", "D"], (
            "When the same rule wins every cycle, the bucket brigade makes it pay its bid to "
            "itself, so the bid costs nothing. The paper's taxes exempt the winner from "
            "Tax_bid and it matches, so no Tax_life: with no punishment it never loses "
            "strength. Goldberg's taxes charge the winner and wear it down.")),
        wrong_answers=[
            explain_source("why_immortal", ["C", "D"], "My own cat sat on the keyboard, "
                           "syntax error"),
            explain_source("why_immortal", ["A", "B", "D"], "Goldberg stops self-payment."),
            'why_immortal = "because it is strong"'],
        explanation="A rule that wins cycle after cycle is its own previous winner, so under "
                    "the bucket brigade it pays its bid to itself (net 0). Under the paper's "
                    "taxes the winner pays no Tax_bid and, matching, no Tax_life; with the "
                    "kit's punishment of 0 nothing else takes strength away, so an always-"
                    "wrong winner keeps its strength for ever. Goldberg's scheme taxes the "
                    "winner too and wears it down. This is why the kit turns the bucket "
                    "brigade off for the robot, whose messages repeat from tick to tick."),
]
