"""Optional dependencies: import them, or say which ``pip install`` extra brings them."""

from __future__ import annotations

import os
from types import ModuleType

RENDER_EXTRA_HINT = 'rendering needs pygame-ce: pip install "taga_envs[render]"'


def require_pygame() -> ModuleType:
    """Import pygame (the pygame-ce distribution), or raise ``ModuleNotFoundError``
    naming the ``render`` extra."""
    os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
    try:
        import pygame
    except ImportError as err:
        raise ModuleNotFoundError(f"{RENDER_EXTRA_HINT} ({err})", name="pygame") from None
    return pygame
