"""Optional dependencies: import them, or say which ``pip install`` extra brings them."""

from __future__ import annotations

import os
from types import ModuleType

RENDER_EXTRA_HINT = 'rendering needs pygame-ce: pip install "taga_envs[render]"'
RAY_EXTRA_HINT = ('this needs Ray (RLlib, Tune): pip install "taga_envs[ray]", in a virtualenv of its '
                  'own (Ray pins gymnasium; see the README, "Scaling out")')


class MissingExtraError(ModuleNotFoundError):
    """An optional dependency is not installed; the message names the extra."""


def require_pygame() -> ModuleType:
    """Import pygame (the pygame-ce distribution), or raise ``ModuleNotFoundError``
    naming the ``render`` extra."""
    os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
    try:
        import pygame
    except ImportError as err:
        raise MissingExtraError(f"{RENDER_EXTRA_HINT} ({err})", name="pygame") from None
    return pygame


def require_ray() -> ModuleType:
    """Import ray, or raise ``MissingExtraError`` naming the ``ray`` extra."""
    try:
        import ray
    except ImportError as err:
        raise MissingExtraError(f"{RAY_EXTRA_HINT} ({err})", name="ray") from None
    return ray
