"""A pygame window that shows RGB frames, for ``render_mode="human"``.

``HumanViewer.show(frame, fps)`` opens the window on its first call, blits the
``(H, W, 3)`` uint8 frame, pumps the event queue and waits so that successive calls run
at ``fps`` frames per s. It also works headless under ``SDL_VIDEODRIVER=dummy``.
"""

from __future__ import annotations

import contextlib
from typing import Any

import numpy as np

from ..extras import require_pygame


def _pygame() -> Any:
    return require_pygame()


class HumanViewer:
    """Window that displays frames at a fixed rate.

    Attributes:
        title: window caption.
        closed: ``True`` after ``close()`` or once the user closed the window.
    """

    def __init__(self, title: str = "Taga biped") -> None:
        self.title = title
        self.closed = False
        self._screen: Any = None
        self._clock: Any = None

    @property
    def is_open(self) -> bool:
        """Whether the window is currently open."""
        return self._screen is not None

    def show(self, frame: np.ndarray, fps: float = 25.0) -> None:
        """Display ``frame`` ((H, W, 3) uint8 RGB) and wait to keep ``fps`` frames per s.

        Opens the window on the first call (and resizes it when the frame size changes).
        A user closing the window closes the viewer; later calls reopen it.
        """
        image = np.asarray(frame)
        if image.ndim != 3 or image.shape[2] < 3:
            raise ValueError(f"frame must be (H, W, 3), got {image.shape}")
        image = np.ascontiguousarray(image[..., :3], dtype=np.uint8)
        pg = _pygame()
        height, width = image.shape[:2]
        if self._screen is None or self._screen.get_size() != (width, height):
            if not pg.display.get_init():
                pg.display.init()
            self._screen = pg.display.set_mode((width, height))
            pg.display.set_caption(self.title)
            self._clock = pg.time.Clock()
            self.closed = False
        surface = pg.surfarray.make_surface(image.transpose(1, 0, 2))
        self._screen.blit(surface, (0, 0))
        pg.display.flip()
        for event in pg.event.get():
            if event.type == pg.QUIT:
                self.close()
                return
        if fps and fps > 0:
            self._clock.tick(float(fps))

    def close(self) -> None:
        """Close the window (safe to call several times)."""
        if self._screen is not None:
            pg = _pygame()
            if pg.display.get_init():
                pg.display.quit()
        self._screen = None
        self._clock = None
        self.closed = True

    def __del__(self) -> None:  # pragma: no cover - interpreter shutdown order varies
        with contextlib.suppress(Exception):
            self.close()
