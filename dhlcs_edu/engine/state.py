"""Save and load: a classifier system's whole state as JSON-able data, validated on load.

The state holds the rules, strengths, parameters, the cycle counter, the
previous winner (for the bucket brigade), eq. (1)'s counters and every random
stream, so a loaded system continues exactly as the saved one would have.
"""

from __future__ import annotations

import numpy as np

from dhlcs_edu.engine.params import PARAM_NAMES
from dhlcs_edu.engine.performance import Performance
from dhlcs_edu.engine.randomness import BLOCK
from dhlcs_edu.errors import ParameterError, is_int

STATE_FORMAT = "dhlcs-edu/classifier-system"
STATE_VERSION = 1
STATE_KEYS = ("format", "version", "seed", "params", "condition_lengths", "rules",
              "strength", "cycle", "previous_winner", "performance", "rng")
STREAM_KEYS = ("block_state", "position", "drawn")
NEWER_PARAMS = ("covering", "p_cover_hash")
"""Parameters added after version 1 files were first written; a file without them
loads with their defaults (which leave the cycle as it was)."""
GENERATORS = ("init", "ga", "cover")
"""Generators saved whole; "noise" and "tie" are block streams (see randomness)."""


def state_dict(cs) -> dict:
    """The full state of classifier system ``cs`` as JSON-able data."""
    return {
        "format": STATE_FORMAT, "version": STATE_VERSION, "seed": cs.seed,
        "params": cs.params.to_dict(), "condition_lengths": list(cs.store.split),
        "rules": cs.store.texts(), "strength": cs.store.strength.tolist(),
        "cycle": cs.cycle, "previous_winner": cs.previous_winner,
        "performance": cs.performance.state(),
        "rng": {"init": cs.rngs["init"].bit_generator.state,
                "ga": cs.rngs["ga"].bit_generator.state,
                "noise": cs.noise.state(), "tie": cs.tie.state(),
                "cover": cs.rngs["cover"].bit_generator.state},
    }


def restore(cs, state: dict) -> None:
    """Put a validated ``state`` into ``cs``, freshly built from its params, rules and seed."""
    if list(cs.store.split) != list(state["condition_lengths"]):
        raise ParameterError("condition_lengths", state["condition_lengths"],
                             f"do not fit the rules {cs.store.split}")
    cs.store.strength[:] = state["strength"]
    cs.cycle, cs.previous_winner = state["cycle"], state["previous_winner"]
    cs.performance.set_state(state["performance"])
    rng = state["rng"]
    for name in GENERATORS:
        if name in rng:  # files written before covering existed have no "cover"
            restore_generator(cs.rngs[name], rng[name], name)
    restore_generator(cs.noise.rng, rng["noise"]["block_state"], "noise")
    restore_generator(cs.tie.rng, rng["tie"]["block_state"], "tie")
    cs.noise.set_state(rng["noise"])
    cs.tie.set_state(rng["tie"])


def _need(ok: bool, name: str, value, allowed: str) -> None:
    if not ok:
        raise ParameterError(f"state.{name}", value, allowed)


def validate_state(state: dict) -> None:
    """Check the structure and ranges of a saved state; raise ParameterError."""
    if not isinstance(state, dict):
        raise ParameterError("state", type(state).__name__, "must be a JSON object")
    missing = [k for k in STATE_KEYS if k not in state]
    if missing:
        raise ParameterError("state", sorted(state), f"missing keys: {', '.join(missing)}")
    if state["format"] != STATE_FORMAT or state["version"] != STATE_VERSION:
        raise ParameterError("state.format", f"{state['format']} v{state['version']}",
                             f"expected {STATE_FORMAT} v{STATE_VERSION}")
    _need(is_int(state["seed"], 0), "seed", state["seed"], "must be an integer >= 0")
    params = state["params"]
    _need(isinstance(params, dict) and set(params) <= set(PARAM_NAMES)
          and set(PARAM_NAMES) - set(params) <= set(NEWER_PARAMS), "params",
          sorted(params) if isinstance(params, dict) else params,
          f"must hold exactly the parameters {', '.join(PARAM_NAMES)}")
    rules = state["rules"]
    _need(isinstance(rules, list) and rules and all(isinstance(r, str) for r in rules),
          "rules", rules, "must be a non-empty list of rule strings")
    n = len(rules)
    strength = state["strength"]
    _need(isinstance(strength, list) and len(strength) == n and all(
        isinstance(x, int | float) and not isinstance(x, bool) and np.isfinite(x) and x >= 0
        for x in strength), "strength", f"{type(strength).__name__} of "
        f"{len(strength) if isinstance(strength, list) else '?'} values",
        f"need {n} finite numbers >= 0, one per rule")
    _need(is_int(state["cycle"], 0), "cycle", state["cycle"], "must be an integer >= 0")
    _need(is_int(state["previous_winner"], -1, n - 1), "previous_winner",
          state["previous_winner"], f"must be -1 or a rule index below {n}")
    perf = state["performance"]
    _need(isinstance(perf, dict) and set(perf) == {"moves", "correct", "recent"},
          "performance", perf, "must hold moves, correct and recent")
    _need(is_int(perf["moves"], 0) and is_int(perf["correct"], 0, perf["moves"]),
          "performance", perf, "needs 0 <= correct <= moves")
    window = Performance().window
    _need(isinstance(perf["recent"], list) and len(perf["recent"]) == window
          and all(isinstance(x, bool) for x in perf["recent"]), "performance.recent",
          perf["recent"], f"must be {window} true/false values")
    rng = state["rng"]
    _need(isinstance(rng, dict) and set(rng) - {"cover"} == {"init", "ga", "noise", "tie"},
          "rng", sorted(rng) if isinstance(rng, dict) else rng,
          "must hold init, ga, noise, tie (and cover)")
    for name in ("noise", "tie"):
        stream = rng[name]
        _need(isinstance(stream, dict) and set(stream) == set(STREAM_KEYS)
              and is_int(stream["position"], 0, BLOCK) and isinstance(stream["drawn"], bool),
              f"rng.{name}", stream, f"needs block_state, position in 0..{BLOCK} and drawn")


def restore_generator(generator: np.random.Generator, state, name: str) -> None:
    """Set a generator's state; ParameterError naming ``state.rng.<name>`` if it does not fit."""
    try:
        generator.bit_generator.state = state
    except (TypeError, ValueError, KeyError) as err:
        raise ParameterError(f"state.rng.{name}", type(state).__name__,
                             f"is not a {type(generator.bit_generator).__name__} state "
                             f"({err})") from None
