"""The input checks shared by the model, the envs and the CLI (argument-style errors over
the one validator, ``taga_envs.config``).

Every check returns the value in its canonical type (``float``, ``int``, ``bool``, a
float64 array, a list of ``Push``) or raises with a message that starts with the
field's name:

* ``ValueError`` when the value has the right type but not an allowed value (out of
  range, not finite, wrong shape);
* ``InputTypeError`` when the type is wrong (a bool or a string where a number belongs,
  a dict as an action). It is a ``TypeError`` *and* a ``ValueError``, so code written
  against either (the envs raised ``ValueError`` for everything before) still catches it.

Bools are not numbers here (``target_speed=True`` is refused); numpy scalars are
(``np.float32(0.02)``, ``np.int64(500)``); integers beyond the float range give a
``ValueError``, never an ``OverflowError``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from .config import (
    REAL_TYPES,
    ConfigError,
    InputTypeError,
    check_choice,
    check_flag,
    check_integer,
    check_number,
    is_bool,
    show,
)

__all__ = ["InputTypeError", "action_array", "choice", "flag", "integer", "real", "show"]


def real(name: str, value: Any, low: float = -math.inf, high: float = math.inf, *,
         low_open: bool = False, high_open: bool = False) -> float:
    """``value`` as a finite float within ``[low, high]`` (ends open when told).

    Raises ``InputTypeError`` for non-numbers (bools included) and ``ValueError`` for
    non-finite or out-of-range values, both naming ``name``."""
    try:
        return check_number(value, low, high, low_open=low_open, high_open=high_open)
    except ConfigError as err:
        raise err.for_argument(name) from None


def integer(name: str, value: Any, low: int | None = None, high: int | None = None) -> int:
    """``value`` as an int within ``[low, high]``; floats and bools are refused."""
    try:
        return check_integer(value, low, high)
    except ConfigError as err:
        raise err.for_argument(name) from None


def flag(name: str, value: Any) -> bool:
    """``value`` as a bool; only ``True``/``False`` (and numpy bools) are flags."""
    try:
        return check_flag(value)
    except ConfigError as err:
        raise err.for_argument(name) from None


def choice(name: str, value: Any, choices: Sequence[Any]) -> Any:
    """``value`` if it is one of ``choices`` (compared by type and equality)."""
    try:
        return check_choice(value, choices)
    except ConfigError as err:
        raise err.for_argument(name) from None


def _only_reals(value: Any) -> bool:
    """Whether a nested list/tuple holds real numbers only (no bools, strings, ...)."""
    if isinstance(value, (list, tuple)):
        return all(_only_reals(v) for v in value)
    if isinstance(value, np.ndarray):
        return value.dtype.kind in "iuf"
    return isinstance(value, REAL_TYPES) and not is_bool(value)


def action_array(name: str, value: Any, shape: tuple[int, ...], hint: str = "") -> np.ndarray:
    """An action as a float64 array of ``shape``, never a view the caller could see
    modified (callers that write into it must copy).

    Accepts numpy arrays of ints or floats and (nested) lists/tuples of real numbers;
    refuses strings, bools, complex numbers, dicts and other objects
    (``InputTypeError``) and wrong shapes (``ValueError``; ``hint`` is appended).
    Finiteness is the caller's check (the vector env ignores some rows)."""
    if isinstance(value, np.ndarray) and value.dtype.kind in "iuf":
        arr = value
    elif isinstance(value, REAL_TYPES) and not is_bool(value):
        arr = np.asarray(value)
    elif isinstance(value, (list, tuple)) and _only_reals(value):
        try:
            arr = np.asarray(value, dtype=np.float64)
        except (ValueError, OverflowError):  # ragged nesting, ints beyond float
            raise ValueError(f"{name} must be a rectangular array of finite reals, "
                             f"got {show(value)}") from None
    else:
        kind = f"dtype {value.dtype}" if isinstance(value, np.ndarray) else type(value).__name__
        raise InputTypeError(f"{name} must be an array of real numbers, got {kind}: {show(value)}")
    if arr.shape != tuple(shape):
        raise ValueError(f"{name} must have shape {tuple(shape)}{hint}, got {arr.shape}")
    # One dtype and layout for the numba helpers (another would compile them again).
    return np.ascontiguousarray(arr, dtype=np.float64)
