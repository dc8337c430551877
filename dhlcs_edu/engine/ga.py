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


def crowding_candidates(genomes: np.ndarray, strength: np.ndarray, child: np.ndarray,
                        crowding_factor: int, crowding_subpop: int,
                        rng: np.random.Generator) -> list[tuple[int, int]]:
    """De Jong crowding's candidates: for each of ``crowding_factor`` trials, the
    weakest of ``crowding_subpop`` random members, with its similarity to the child
    (the number of equal positions). Returns ``[(index, similarity), ...]``."""
    found = []
    for _ in range(crowding_factor):
        sub = rng.integers(0, len(strength), size=crowding_subpop)
        worst = int(sub[np.argmin(strength[sub])])
        found.append((worst, int((genomes[worst] == child).sum())))
    return found


def crowding_victim(genomes: np.ndarray, strength: np.ndarray, child: np.ndarray,
                    crowding_factor: int, crowding_subpop: int,
                    rng: np.random.Generator) -> int:
    """De Jong crowding: of ``crowding_factor`` worst-of-``crowding_subpop``
    candidates, the one most similar (most equal positions) to the child; the
    first such candidate on a tie."""
    return most_similar(crowding_candidates(genomes, strength, child, crowding_factor,
                                            crowding_subpop, rng))


def most_similar(candidates: list[tuple[int, int]]) -> int:
    """The candidate index with the highest similarity (the first one on a tie)."""
    best, best_similarity = -1, -1
    for index, similarity in candidates:
        if similarity > best_similarity:
            best, best_similarity = index, similarity
    return best


@dataclass(frozen=True)
class Mating:
    """Everything one mate pair did, for notebooks: the parents (indices and genomes
    before the pair), the crossover site (0 = none), the two children after crossover
    and after mutation, the crowding candidates of each child ``[(index,
    similarity), ...]`` (empty under "weakest"), whom each child replaced, and the
    children's strength (the mean of the parents'). Genomes are condition+action
    code arrays (0, 1, 2 = '#')."""

    parents: tuple[int, int]
    parent_genomes: tuple[np.ndarray, np.ndarray]
    site: int
    crossed: tuple[np.ndarray, np.ndarray]
    children: tuple[np.ndarray, np.ndarray]
    candidates: tuple[tuple[tuple[int, int], ...], tuple[tuple[int, int], ...]]
    replaced: tuple[int, int]
    strength: float


def mate(genomes: np.ndarray, strength: np.ndarray, n_condition: int,
         rng: np.random.Generator, p_crossover: float, p_mutation: float,
         replacement: str = "crowding", crowding_factor: int = 3, crowding_subpop: int = 3
         ) -> Mating:
    """One mate pair, in place on ``genomes`` (N, L + A) and ``strength`` (N,):
    roulette selection, crossover, mutation, replacement (steps 1–5 above)."""
    mates = roulette(strength, 2, rng)
    a, b = int(mates[0]), int(mates[1])
    parent_genomes = (genomes[a].copy(), genomes[b].copy())
    site = int(rng.integers(1, genomes.shape[1])) if rng.random() < p_crossover else 0
    crossed = crossover(genomes[a], genomes[b], site)
    child_strength = float((strength[a] + strength[b]) / 2)
    children, candidates, replaced = [], [], []
    for child in crossed:
        child = mutate(child, n_condition, p_mutation, rng)
        if replacement == "crowding":
            found = crowding_candidates(genomes, strength, child, crowding_factor,
                                        crowding_subpop, rng)
            victim = most_similar(found)
        else:
            found = []
            victim = int(np.argmin(strength))
        genomes[victim] = child
        strength[victim] = child_strength
        children.append(child)
        candidates.append(tuple(found))
        replaced.append(victim)
    return Mating((a, b), parent_genomes, site, crossed, tuple(children), tuple(candidates),
                  tuple(replaced), child_strength)


def run_ga(store: ClassifierStore, rng: np.random.Generator, p_select: float,
           p_crossover: float, p_mutation: float, replacement: str = "crowding",
           crowding_factor: int = 3, crowding_subpop: int = 3,
           matings: list[Mating] | None = None) -> list[Birth]:
    """One GA event on ``store`` in place; returns the births. Pass a list as
    ``matings`` to receive the full :class:`Mating` record of every pair."""
    genomes = np.concatenate([store.symbols, store.actions], axis=1)
    births: list[Birth] = []
    for _ in range(int(round(p_select * store.n)) // 2):
        m = mate(genomes, store.strength, store.condition_length, rng, p_crossover,
                 p_mutation, replacement, crowding_factor, crowding_subpop)
        if matings is not None:
            matings.append(m)
        births.extend(Birth(m.parents, m.site, victim, m.strength) for victim in m.replaced)
    store.symbols[:] = genomes[:, :store.condition_length]
    store.actions[:] = genomes[:, store.condition_length:]
    store.refresh()
    return births


def genome_text(genome: np.ndarray, n_condition: int) -> str:
    """A condition+action genome as rule text ``condition:action`` (one condition)."""
    symbols = "01#"
    return ("".join(symbols[int(c)] for c in genome[:n_condition]) + ":"
            + "".join(str(int(c)) for c in genome[n_condition:]))
