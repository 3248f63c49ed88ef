"""Per-episode mismatches of the pair env: biped_1's character and the start phase drawn
at every reset (domain randomization for training a coordinator over a family of pairs).

``character_ranges`` is a list of *boxes*, each a dict ``key -> (low, high)`` over the
``character_params`` keys (``u0_offset``, ``leg_scale``, ``mass_scale``): a reset picks one
box uniformly, then draws each of its keys uniformly in its range (keys it lacks stay
neutral). So ``[{"u0_offset": (-0.4, 0.4)}, {"leg_scale": (0.94, 1.06)}]`` gives pairs
that differ in one thing at a time, and a box of two keys gives combinations.
``phase_offset_range`` ``(low, high)`` (cycles) draws the start phase uniformly.

``character_text`` and ``parse_character`` write a character as ``key=value,...`` and
read it back (benchmark rows, script arguments).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from ..model.group import CHARACTER_RANGES
from ..validation import InputTypeError, real, show

__all__ = ["PHASE_OFFSET_LIMITS", "CharacterBoxes", "character_boxes", "character_text", "draw_character",
           "draw_phase_offset", "parse_character", "phase_range"]

CharacterBoxes = tuple[tuple[tuple[str, float, float], ...], ...]
"""Validated boxes: per box, ``(key, low, high)`` in ``CHARACTER_RANGES`` order."""

PHASE_OFFSET_LIMITS = (-1.0, 1.0)
"""The pair env's ``phase_offset`` range (cycles)."""


def _interval(name: str, value: Any, low: float, high: float) -> tuple[float, float]:
    if not isinstance(value, Sequence) or isinstance(value, str) or len(value) != 2:
        raise InputTypeError(f"{name} must be a pair [low, high], got {show(value)}")
    lo = real(f"{name}[0]", value[0], low, high)
    hi = real(f"{name}[1]", value[1], low, high)
    if lo > hi:
        raise ValueError(f"{name} must have low <= high, got {show(value)}")
    return lo, hi


def character_boxes(value: Any) -> CharacterBoxes | None:
    """``value`` (None, one box or a list of boxes) validated; each key within
    ``CHARACTER_RANGES``, low <= high, at least one key per box."""
    if value is None:
        return None
    boxes = [value] if isinstance(value, Mapping) else value
    if not isinstance(boxes, Sequence) or isinstance(boxes, str) or not boxes:
        raise InputTypeError(f"character_ranges must be a dict key -> [low, high] or a non-empty "
                             f"list of them, got {show(value)}")
    out = []
    for i, box in enumerate(boxes):
        name = f"character_ranges[{i}]"
        if not isinstance(box, Mapping) or not box:
            raise InputTypeError(f"{name} must be a non-empty dict key -> [low, high], got {show(box)}")
        unknown = [show(k) for k in box if not (isinstance(k, str) and k in CHARACTER_RANGES)]
        if unknown:
            raise ValueError(f"{name} has unknown key(s) {', '.join(unknown)}; "
                             f"allowed: {sorted(CHARACTER_RANGES)}")
        out.append(tuple((key, *_interval(f"{name}[{key!r}]", box[key], *CHARACTER_RANGES[key]))
                         for key in CHARACTER_RANGES if key in box))
    return tuple(out)


def phase_range(value: Any) -> tuple[float, float] | None:
    """``phase_offset_range`` validated: None or ``(low, high)`` within [-1, 1] cycles."""
    return None if value is None else _interval("phase_offset_range", value, *PHASE_OFFSET_LIMITS)


def draw_character(rng: np.random.Generator, boxes: CharacterBoxes) -> dict[str, float]:
    """One character from ``boxes``: a box by ``rng.integers``, then its keys in order by
    ``rng.uniform`` (the draw order is part of the seeded episode)."""
    box = boxes[int(rng.integers(len(boxes)))]
    return {key: float(rng.uniform(low, high)) for key, low, high in box}


def draw_phase_offset(rng: np.random.Generator, interval: tuple[float, float]) -> float:
    """One start phase (cycles) uniform in ``interval``."""
    return float(rng.uniform(*interval))


def character_text(character: Mapping[str, float]) -> str:
    """``{"leg_scale": 0.975, "mass_scale": 1.05}`` -> ``"leg_scale=0.975,mass_scale=1.05"``
    (``""`` for no mismatch); ``parse_character`` reads it back."""
    return ",".join(f"{k}={v:g}" for k, v in character.items())


def parse_character(text: str) -> dict[str, float]:
    """A character from ``character_text``'s form (``""``: none), or a ``ValueError`` naming
    the item that is not ``key=number``. The keys are checked where the character is used
    (``character_params``)."""
    out = {}
    for item in text.split(","):
        if not item.strip():
            continue
        key, sep, value = item.partition("=")
        try:
            if not sep or not key.strip():
                raise ValueError
            out[key.strip()] = float(value)
        except ValueError:
            raise ValueError(f"character item {item!r}: expected key=number, e.g. leg_scale=1.05") from None
    return out
