"""The rule discovery system: a Michigan-style genetic algorithm (section II).

"In Michigan approach each classifier in the population represents a single
individual." Every ``ga_period`` cycles the GA:

1. selects ``round(p_select · N)`` parents (paper: p_select = 0.5), in mate
   pairs, by roulette wheel on strength;
2. crosses each pair at a single point with probability ``p_crossover``
   (paper: 0.5), the string being the condition followed by the action;
3. mutates each position with probability ``p_mutation`` (paper: 0.008): a
   condition symbol becomes one of the two others, an action bit flips;
4. gives each offspring the mean strength of its parents;
5. replaces members by De Jong crowding (Goldberg's SCS) or the weakest.

Pairs are processed one after another, as in SCS, so a later pair can select
or replace an earlier offspring.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from dhlcs_edu.engine.store import ClassifierStore

REPLACEMENTS = ("crowding", "weakest")


@dataclass(frozen=True)
class Birth:
    """One offspring: its parents, crossover site (0 = none), and whom it replaced."""

    parents: tuple[int, int]
    site: int
    replaced: int
    strength: float


def roulette(strength: np.ndarray, k: int, rng: np.random.Generator) -> np.ndarray:
    """``k`` indices drawn with probability proportional to strength.

    If every strength is 0, every classifier is equally likely.
    """
    total = strength.sum()
    p = strength / total if total > 0 else None
    return rng.choice(len(strength), size=k, p=p)


def crossover(a: np.ndarray, b: np.ndarray, site: int) -> tuple[np.ndarray, np.ndarray]:
    """Single-point crossover: swap everything from ``site`` on (0 = copy)."""
    if site == 0:
        return a.copy(), b.copy()
    return np.concatenate([a[:site], b[site:]]), np.concatenate([b[:site], a[site:]])


def mutate(genome: np.ndarray, n_condition: int, p_mutation: float,
           rng: np.random.Generator) -> np.ndarray:
    """Per-position mutation of a condition+action genome (codes 0, 1, 2='#').

    A mutated condition symbol moves to one of the other two symbols, chosen
    with equal probability; a mutated action bit flips.
    """
    hit = rng.random(len(genome)) < p_mutation
    shift = rng.integers(1, 3, size=len(genome))
    out = genome.copy()
    cond = hit.copy()
    cond[n_condition:] = False
    act = hit.copy()
    act[:n_condition] = False
    out[cond] = (out[cond] + shift[cond]) % 3
    out[act] = 1 - out[act]
    return out


def crowding_victim(genomes: np.ndarray, strength: np.ndarray, child: np.ndarray,
                    crowding_factor: int, crowding_subpop: int,
                    rng: np.random.Generator) -> int:
    """De Jong crowding: of ``crowding_factor`` worst-of-``crowding_subpop``
    candidates, the one most similar (most equal positions) to the child."""
    best, best_similarity = -1, -1
    for _ in range(crowding_factor):
        sub = rng.integers(0, len(strength), size=crowding_subpop)
        worst = int(sub[np.argmin(strength[sub])])
        similarity = int((genomes[worst] == child).sum())
        if similarity > best_similarity:
            best, best_similarity = worst, similarity
    return best


def run_ga(store: ClassifierStore, rng: np.random.Generator, p_select: float,
           p_crossover: float, p_mutation: float, replacement: str = "crowding",
           crowding_factor: int = 3, crowding_subpop: int = 3) -> list[Birth]:
    """One GA event on ``store`` in place; returns the births."""
    genomes = np.concatenate([store.symbols, store.actions], axis=1)
    n_cond = store.condition_length
    births: list[Birth] = []
    for _ in range(int(round(p_select * store.n)) // 2):
        mates = roulette(store.strength, 2, rng)
        site = int(rng.integers(1, genomes.shape[1])) if rng.random() < p_crossover else 0
        children = crossover(genomes[mates[0]], genomes[mates[1]], site)
        child_strength = float((store.strength[mates[0]] + store.strength[mates[1]]) / 2)
        for child in children:
            child = mutate(child, n_cond, p_mutation, rng)
            if replacement == "crowding":
                victim = crowding_victim(genomes, store.strength, child, crowding_factor,
                                         crowding_subpop, rng)
            else:
                victim = int(np.argmin(store.strength))
            genomes[victim] = child
            store.strength[victim] = child_strength
            births.append(Birth((int(mates[0]), int(mates[1])), site, victim, child_strength))
    store.symbols[:] = genomes[:, :n_cond]
    store.actions[:] = genomes[:, n_cond:]
    store.refresh()
    return births
