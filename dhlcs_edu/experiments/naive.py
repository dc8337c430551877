"""A deliberately naive classifier system: strings, lists and loops.

This is the benchmark's reference point ("a naive pure-Python Holland
classifier system") and a readable oracle for tests: every step is a plain
loop over rules, exactly what the vectorised engine avoids. It runs the same
cycle as :class:`~dhlcs_edu.engine.classifier_system.ClassifierSystem` on the
multiplexer (auction with specificity-weighted noisy bids, taxes,
clearinghouse, reward, GA with crowding), with Python's ``random``.
"""

from __future__ import annotations

import random


def matches(condition: str, message: str) -> bool:
    """A condition matches when every non-'#' symbol equals the message bit."""
    for c, m in zip(condition, message, strict=True):
        if c != "#" and c != m:
            return False
    return True


def specificity(condition: str) -> float:
    return sum(1 for c in condition if c != "#") / len(condition)


def multiplexer_answer(signal: str, address_bits: int = 2) -> str:
    address = int(signal[-address_bits:], 2)
    return signal[2 ** address_bits - 1 - address]


class NaiveClassifierSystem:
    """Rules as ``[condition, action, strength]`` lists."""

    def __init__(self, n_rules=100, length=6, p_hash=0.5, c_bid=0.1, b1=0.25, b2=0.75,
                 bid_noise=0.075, tax_bid=0.01, tax_life=0.0, initial_strength=10.0,
                 reward=1.0, ga_period=5000, p_select=0.2, p_crossover=1.0,
                 p_mutation=0.02, crowding=3, seed=0):
        self.r = random.Random(seed)
        self.rules = []
        for _ in range(n_rules):
            cond = "".join("#" if self.r.random() < p_hash else self.r.choice("01")
                           for _ in range(length))
            self.rules.append([cond, self.r.choice("01"), initial_strength])
        self.length, self.c_bid, self.b1, self.b2 = length, c_bid, b1, b2
        self.bid_noise, self.tax_bid, self.tax_life = bid_noise, tax_bid, tax_life
        self.reward, self.ga_period, self.p_select = reward, ga_period, p_select
        self.p_crossover, self.p_mutation, self.crowding = p_crossover, p_mutation, crowding
        self.cycle = 0

    def step(self) -> bool:
        message = "".join(self.r.choice("01") for _ in range(self.length))
        matched = [i for i, rule in enumerate(self.rules) if matches(rule[0], message)]
        best, winner, bids = -1e300, -1, {}
        for i in matched:
            cond, _, strength = self.rules[i]
            bids[i] = self.c_bid * (self.b1 + self.b2 * specificity(cond)) * strength
            ebid = bids[i] + self.r.gauss(0.0, self.bid_noise)
            if ebid > best:
                best, winner = ebid, i
        matched_set = set(matched)
        for i, rule in enumerate(self.rules):
            rate = self.tax_life + (self.tax_bid if i in matched_set else 0.0)
            rule[2] -= rate * rule[2]
        correct = False
        if winner >= 0:
            self.rules[winner][2] -= bids[winner]
            correct = self.rules[winner][1] == multiplexer_answer(message)
            if correct:
                self.rules[winner][2] += self.reward
        self.cycle += 1
        if self.ga_period and self.cycle % self.ga_period == 0:
            self.ga()
        return correct

    def ga(self) -> None:
        for _ in range(int(round(self.p_select * len(self.rules))) // 2):
            weights = [rule[2] for rule in self.rules]
            a, b = self.r.choices(range(len(self.rules)), weights=weights, k=2)
            ga_, gb = self.rules[a][0] + self.rules[a][1], self.rules[b][0] + self.rules[b][1]
            if self.r.random() < self.p_crossover:
                site = self.r.randrange(1, len(ga_))
                ga_, gb = ga_[:site] + gb[site:], gb[:site] + ga_[site:]
            strength = (self.rules[a][2] + self.rules[b][2]) / 2
            for child in (ga_, gb):
                child = "".join(self._mutate(c, k) for k, c in enumerate(child))
                victim = self._crowding_victim(child)
                self.rules[victim] = [child[:-1], child[-1], strength]

    def _mutate(self, symbol: str, position: int) -> str:
        if self.r.random() >= self.p_mutation:
            return symbol
        if position == self.length:
            return "1" if symbol == "0" else "0"
        return self.r.choice([s for s in "01#" if s != symbol])

    def _crowding_victim(self, child: str) -> int:
        best, best_sim = 0, -1
        for _ in range(self.crowding):
            sub = [self.r.randrange(len(self.rules)) for _ in range(self.crowding)]
            worst = min(sub, key=lambda i: self.rules[i][2])
            genome = self.rules[worst][0] + self.rules[worst][1]
            sim = sum(1 for x, y in zip(genome, child, strict=True) if x == y)
            if sim > best_sim:
                best, best_sim = worst, sim
        return best
