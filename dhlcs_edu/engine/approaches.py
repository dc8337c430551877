"""The paper's five enhanced approaches (section VI) for the matching pool.

Each approach changes steps 2 and 4 of the execution cycle: step 2 computes
a statistic of the specificities σ, step 4 admits to the matching pool only
the matching classifiers whose σ passes a condition. Every approach is a pure
function ``(specificity, has_hash, matched) -> admitted`` over boolean arrays
of the whole store, registered by name in :data:`APPROACHES`.

Each is implemented **exactly as printed** (with X = 1.25). Some printed
conditions behave oddly; we say how in each docstring, and offer our reading
under its own name ("A-intended", "B-intended", "E-intended"). Nothing here
"fixes" the paper silently.

σ changes only when the GA changes the rules, so the engine computes the
threshold once per GA event (:meth:`Approach.eligible`) rather than every
cycle; the result is identical to recomputing it in every cycle.
"""

from __future__ import annotations

import math
import statistics
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from dhlcs_edu.engine.rules import match

X = 1.25
"""X, the parameter of approaches C and D; paper: "in the experiment its value is 1.25"."""


def mean_over(spec: np.ndarray, mask: np.ndarray | None = None) -> float:
    """Mean(σ) over the classifiers in ``mask`` (default: all); NaN if there are none.

    Computed with a correctly rounded sum (:func:`statistics.fmean`), so a store
    whose rules all have the same σ has exactly that σ as its mean.
    """
    values = spec if mask is None else spec[mask]
    return statistics.fmean(values.tolist()) if len(values) else math.nan


def stdev(spec: np.ndarray) -> float:
    """STDEV(σ) over the whole store.

    The paper writes VAR and STDEV in capitals, as spreadsheet functions; the
    spreadsheet STDEV is the *sample* standard deviation (n - 1), so we use
    the sample formula (:func:`statistics.stdev`, computed exactly and rounded
    once). For a single classifier it is 0.
    """
    return statistics.stdev(spec.tolist()) if len(spec) > 1 else 0.0


@dataclass(frozen=True)
class Approach:
    """One matching-pool rule: ``σ < threshold`` (or ``σ ≤`` when ``inclusive``).

    ``threshold(specificity, has_hash, x)`` is step 2 (its docstring quotes the
    paper); ``inclusive`` tells which comparison step 4 uses. ``printed`` quotes the
    paper's condition and ``summary`` says what it does when read literally.

    A student's approach may instead give ``admission(specificity, has_hash,
    matched, strength) -> bool array``, which decides the matching pool from the
    store's arrays in every cycle (it may use the strengths, which change every
    cycle); then ``threshold`` is unused (NaN) and every rule counts as eligible.
    """

    name: str
    printed: str
    threshold: Callable[[np.ndarray, np.ndarray, float], float]
    inclusive: bool
    summary: str
    admission: Callable[[np.ndarray, np.ndarray, np.ndarray, np.ndarray], np.ndarray] | None \
        = None
    decides_as: str | None = None

    def admit(self, specificity: np.ndarray, has_hash: np.ndarray, matched: np.ndarray,
              strength: np.ndarray) -> np.ndarray:
        """A dynamic approach's pool (``matched`` and ``admission``), checked: a bool
        array of the store's length; anything else is a ValueError naming the approach."""
        got = self.admission(specificity, has_hash, matched, strength)
        return matched & _checked_mask(self.name, got, len(matched))

    def eligible(self, specificity: np.ndarray, has_hash: np.ndarray, x: float = X
                 ) -> np.ndarray:
        """Which classifiers would be admitted if they matched (steps 2 and 4); every
        one for a dynamic approach (its ``admission`` decides cycle by cycle)."""
        if self.admission is not None:
            return np.ones(len(specificity), dtype=bool)
        t = self.threshold(specificity, has_hash, x)
        return specificity <= t if self.inclusive else specificity < t

    def __call__(self, specificity: np.ndarray, has_hash: np.ndarray, matched: np.ndarray,
                 x: float = X) -> np.ndarray:
        """The admitted classifiers: matched and passing the approach's condition."""
        return matched & self.eligible(specificity, has_hash, x)

    @property
    def comparison(self) -> str:
        """Step 4's comparison: "≤" or "<"."""
        return "≤" if self.inclusive else "<"

    def threshold_over(self, store, x: float = X) -> float:
        """Step 2 over a classifier store (anything with ``specificity`` and
        ``has_hash`` arrays): the threshold t of step 4's ``σ < t`` (or ``σ ≤ t``)."""
        return float(self.threshold(store.specificity, store.has_hash, x))

    def eligible_over(self, store, x: float = X) -> np.ndarray:
        """Which rules of ``store`` would enter the matching pool if they matched."""
        return self.eligible(store.specificity, store.has_hash, x)

    def pool(self, store, message: int, x: float = X) -> np.ndarray:
        """Steps 3 and 4 for one (integer) message: the indices of the rules of
        ``store`` that match it *and* pass the approach, i.e. the matching pool."""
        matched = match(store.care, store.value, int(message))
        return np.flatnonzero(self(store.specificity, store.has_hash, matched, x))


class SpecificityStatistics(NamedTuple):
    """Step 2's statistics of a store's σ, as the paper names them."""

    n: int                 # nclassifier
    n_with_hash: int       # "default hierarchies (those rules with '#')"
    n_all_hash: int        # fully general rules, σ = 0
    mean_with_hash: float  # Mean(σ) over the rules with '#' (A, C); NaN if none
    mean: float            # Mean(σ) over all classifiers (B, D, E)
    var: float             # VAR(σ), sample variance (E's step 2; never used by E)
    stdev: float           # STDEV(σ), sample standard deviation (E)


def specificity_statistics(store) -> SpecificityStatistics:
    """The statistics every approach's step 2 draws on, over ``store``."""
    spec, has_hash = store.specificity, store.has_hash
    s = stdev(spec)
    return SpecificityStatistics(len(spec), int(has_hash.sum()), int((spec == 0).sum()),
                                 mean_over(spec, has_hash), mean_over(spec), s * s, s)


def threshold_table(store, names: Sequence[str] | None = None, x: float = X) -> list[dict]:
    """One plain record per approach over ``store``: name, printed condition,
    comparison, threshold and how many rules would be admitted if they matched."""
    rows = []
    for name in names or list(APPROACHES):
        a = APPROACHES[name]
        rows.append({"name": name, "printed": a.printed, "comparison": a.comparison,
                     "threshold": a.threshold_over(store, x),
                     "eligible": int(a.eligible_over(store, x).sum()), "n": store.n})
    return rows


def _all(spec, has_hash, x):
    """Baseline, the paper's basic cycle: no condition, so the threshold is +inf."""
    return math.inf


def _a_literal(spec, has_hash, x):
    """A, as printed: "Step 2: Compute the mean of specificity for all default
    hierarchies (those rules with '#')"; "Step 4: ... If mclassifier &
    (σ < (Mean(σ) / nclassifier)", nclassifier = "number of all classifiers"."""
    return mean_over(spec, has_hash) / len(spec)


def _a_intended(spec, has_hash, x):
    """Our reading of A: σ < Mean(σ) over the rules with '#'."""
    return mean_over(spec, has_hash)


def _b_literal(spec, has_hash, x):
    """B, as printed: A with "Step 2: Compute the mean of specificity for all
    classifiers in the classifier store (those rules with or without '#')"."""
    return mean_over(spec) / len(spec)


def _b_intended(spec, has_hash, x):
    """Our reading of B: σ < Mean(σ) over all classifiers."""
    return mean_over(spec)


def _c(spec, has_hash, x):
    """C, as printed: A's mean (rules with '#') and "If mclassifier &
    (σ < (Mean(σ)* X))", "X: is parameter, in the experiment its value is 1.25"."""
    return mean_over(spec, has_hash) * x


def _d(spec, has_hash, x):
    """D, as printed: the mean over all classifiers and "If mclassifier &
    (σ ≤ (Mean(σ)* X)"."""
    return mean_over(spec) * x


def _e_literal(spec, has_hash, x):
    """E, as printed: "Step 2: For all classifiers ... compute VAR(σ), STDEV(σ)";
    "Step 4: ... if mclassifier & (σ ≤ ((Mean(σ) + STDEV(σ)) / (Mean(σ) + STDEV(σ))))"."""
    m, s = mean_over(spec), stdev(spec)
    return (m + s) / (m + s) if m + s != 0 else math.nan


def _e_intended(spec, has_hash, x):
    """Our reading of E: σ ≤ Mean(σ) + STDEV(σ) over all classifiers."""
    return mean_over(spec) + stdev(spec)


BASELINE = Approach(
    "baseline", "(none: every matching classifier enters the matching pool)", _all, True,
    "The basic execution cycle: the matching pool is all matching classifiers.")

A = Approach(
    "A", "If mclassifier & (σ < (Mean(σ) / nclassifier)), Mean over rules with '#'",
    _a_literal, False,
    "As printed: the threshold Mean_#(σ)/n is tiny (about 0.003 for n = 164), so only "
    "fully general rules (σ = 0) can ever enter the pool; with none, nothing is admitted. "
    "A store without any '#' rule has no Mean_#: the threshold is NaN and nothing is "
    "admitted.")

A_INTENDED = Approach(
    "A-intended", "our reading of A: σ < Mean(σ), Mean over rules with '#'", _a_intended, False,
    "We read '/ nclassifier' as the definition of the mean (Σσ / n) printed into the "
    "condition: admit matching rules more general than the average '#'-rule. With no "
    "'#' rule at all the mean is undefined (NaN) and nothing is admitted.")

B = Approach(
    "B", "If mclassifier & (σ < (Mean(σ) / nclassifier)), Mean over all classifiers",
    _b_literal, False,
    "As printed: like A, degenerate; the threshold Mean(σ)/n admits only σ = 0 rules.",
    decides_as="A")

B_INTENDED = Approach(
    "B-intended", "our reading of B: σ < Mean(σ), Mean over all classifiers", _b_intended, False,
    "Like A-intended with the mean taken over the whole store.")

C = Approach(
    "C", "If mclassifier & (σ < (Mean(σ) * X)), X = 1.25, Mean over rules with '#'", _c, False,
    "As printed; behaves sensibly: admits matching rules up to 25% more specific than the "
    "average '#'-rule. Fully specific rules (σ = 1) pass only if Mean_# > 0.8; with no "
    "'#' rule at all the mean is undefined (NaN) and nothing is admitted.")

D = Approach(
    "D", "If mclassifier & (σ ≤ (Mean(σ) * X)), X = 1.25, Mean over all classifiers", _d, True,
    "As printed; like C with '≤' and the mean over the whole store.")

E = Approach(
    "E", "if mclassifier & (σ ≤ ((Mean(σ) + STDEV(σ)) / (Mean(σ) + STDEV(σ))))", _e_literal, True,
    "As printed the threshold is (M + S)/(M + S) = 1 and σ ≤ 1 always holds: E admits every "
    "matching classifier, exactly the baseline (VAR(σ) is computed and never used). "
    "Edge case: if every rule is all-'#', M + S = 0, the threshold is 0/0 = NaN and nothing "
    "is admitted.", decides_as="baseline")

E_INTENDED = Approach(
    "E-intended", "our reading of E: σ ≤ Mean(σ) + STDEV(σ), over all classifiers",
    _e_intended, True,
    "We read the printed fraction as a typesetting slip for Mean + STDEV: admit matching "
    "rules up to one standard deviation more specific than the mean.")

APPROACHES: dict[str, Approach] = {a.name: a for a in (
    BASELINE, A, B, C, D, E, A_INTENDED, B_INTENDED, E_INTENDED)}
"""All approaches by name: "baseline", "A"–"E" as printed, and our "-intended" readings."""

PRINTED = ("baseline", "A", "B", "C", "D", "E")
INTENDED = ("A-intended", "B-intended", "E-intended")

BUILT_IN = tuple(APPROACHES)
"""The names shipped with the kit; :func:`register` never replaces them."""


def _checked_mask(name: str, got, n: int) -> np.ndarray:
    """The admission function's answer as a bool array of length ``n``, or ValueError."""
    if isinstance(got, list | tuple):
        got = np.array(got)
    if not isinstance(got, np.ndarray) or got.dtype != bool:
        kind = type(got).__name__ if not isinstance(got, np.ndarray) else f"{got.dtype} array"
        raise ValueError(f"approach {name!r}: admission(specificity, has_hash, matched, "
                         f"strength) must return a bool array (True = admit), got a {kind}")
    if got.shape != (n,):
        raise ValueError(f"approach {name!r}: admission(...) must return one bool per rule "
                         f"(shape ({n},)), got shape {got.shape}")
    return got


def _probe_admission(name: str, admission: Callable) -> None:
    """Call a student's admission function on small stores; ValueError if it misbehaves."""
    rng = np.random.default_rng(0)
    for n in (1, 5, 12):
        spec = rng.integers(0, 5, n) / 4
        has_hash = spec < 1
        for matched in (np.ones(n, dtype=bool), np.zeros(n, dtype=bool),
                        rng.random(n) < 0.5):
            strength = rng.uniform(0, 60, n)
            args = (spec.copy(), has_hash.copy(), matched.copy(), strength.copy())
            try:
                got = admission(*args)
            except Exception as err:  # a student's function: report it in one line
                text = str(err).strip().splitlines()
                raise ValueError(f"approach {name!r}: admission(specificity, has_hash, "
                                 f"matched, strength) raised {type(err).__name__}"
                                 + (f": {text[0]}" if text else "")) from None
            _checked_mask(name, got, n)
            if not all(np.array_equal(a, b) for a, b in zip(args, (spec, has_hash, matched,
                                                                  strength), strict=True)):
                raise ValueError(f"approach {name!r}: admission(...) changed its arguments; "
                                 "it must only read them")


def register(name: str, threshold: Callable[[np.ndarray, np.ndarray, float], float]
             | None = None, inclusive: bool = False, printed: str = "", summary: str = "",
             *, admission: Callable | None = None) -> Approach:
    """Add your own approach to :data:`APPROACHES` under ``name``, so that
    ``Params(approach=name)`` and every experiment can use it. Give one of:

    - ``threshold(specificity, has_hash, x) -> float``, step 2: it receives the σ of
      every rule in the store (a float array), which rules hold a '#' (a bool array)
      and X, and returns the threshold; step 4 admits a matching rule when
      ``σ < threshold`` (``σ ≤`` with ``inclusive``);
    - ``admission(specificity, has_hash, matched, strength) -> bool array``: any rule
      for the matching pool over the store's arrays (σ, has-'#', matched, strength),
      called in every cycle; True admits a rule (only matching rules can enter). For
      example, keep the specific exceptions: ``lambda s, h, m, S: m & (s >= 0.75)``.

    The function is tried on small stores first and refused with a one-line
    ValueError if it raises, returns anything but one bool per rule, or changes its
    arguments. Registering a name again replaces your earlier version; if the new
    one is refused, the earlier one is **removed** too, so no old numbers can be
    reported under the name. The built-in names (:data:`BUILT_IN`) are refused. The
    registry lives in this process only: run experiments with your approach in the
    same process (``dhlcs_edu.experiments.paired`` does); batched and lockstep runs
    call a dynamic approach run by run, in every cycle, as a single run does.
    """
    if not isinstance(name, str) or not name.strip():
        raise ValueError(f"approach name = {name!r}: give a non-empty string")
    if name in BUILT_IN:
        raise ValueError(f"approach name = {name!r} is built in; choose another name "
                         f"(built in: {', '.join(BUILT_IN)})")
    try:
        approach = _new_approach(name, threshold, inclusive, printed, summary, admission)
    except ValueError as err:
        if name in APPROACHES:
            del APPROACHES[name]
            raise ValueError(f"{err} (the earlier {name!r} was removed, so that no old "
                             "results are reported under its name)") from None
        raise
    APPROACHES[name] = approach
    return approach


def _new_approach(name: str, threshold, inclusive: bool, printed: str, summary: str,
                  admission) -> Approach:
    if (threshold is None) == (admission is None):
        raise ValueError(f"approach {name!r}: give either threshold(specificity, has_hash, "
                         "x) or admission=(specificity, has_hash, matched, strength), "
                         "not both and not neither")
    if admission is not None:
        if not callable(admission):
            raise ValueError(f"admission = {admission!r}: give a function admission("
                             "specificity, has_hash, matched, strength) -> bool array")
        _probe_admission(name, admission)
        return Approach(name, printed or f"your approach {name!r}", _nan, True,
                        summary or "registered in this session (an admission function)",
                        admission)
    if not callable(threshold):
        raise ValueError(f"threshold = {threshold!r}: give a function "
                         "threshold(specificity, has_hash, x) -> float")
    probe = np.array([0.0, 0.5, 1.0])
    try:
        value = float(threshold(probe, np.array([True, True, False]), X))
    except Exception as err:  # a student's function: report it in one line
        raise ValueError(f"threshold(specificity, has_hash, x) raised "
                         f"{type(err).__name__}: {err}") from None
    if math.isinf(value) and value < 0:
        raise ValueError("threshold returned -inf: no rule could ever be admitted")
    return Approach(name, printed or f"your approach {name!r}", threshold,
                    bool(inclusive), summary or "registered in this session")


def _nan(spec, has_hash, x):
    """The threshold of a dynamic approach: none (its admission function decides)."""
    return math.nan


def unregister(name: str) -> None:
    """Remove an approach added with :func:`register` (the built-in ones stay)."""
    if name in BUILT_IN:
        raise ValueError(f"approach name = {name!r} is built in and cannot be removed")
    if name not in APPROACHES:
        raise ValueError(f"approach name = {name!r} is not registered (registered: "
                         f"{', '.join(n for n in APPROACHES if n not in BUILT_IN) or 'none'})")
    del APPROACHES[name]
