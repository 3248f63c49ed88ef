"""RGB frames of one or several bipeds on their terrain, for ``render_mode="rgb_array"``.

``render_frame`` draws the stick figure(s) with pygame on an offscreen
``pygame.Surface`` (no display is needed: ``SDL_VIDEODRIVER`` defaults to ``dummy``)
and returns an ``(H, W, 3)`` uint8 RGB array. ``write_gif`` renders a recorded
``Trajectory`` at a fixed frame rate and writes an animated GIF with imageio.

The scene is drawn at ``SUPERSAMPLE`` times the requested size and smooth-scaled down,
which anti-aliases the thick lines. Units: positions in m, forces in N, time in s,
screen sizes in pixels (px) of the returned frame.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..extras import require_pygame
from .figures import stick_points_from_state
from .files import atomic_path

if TYPE_CHECKING:  # pragma: no cover
    import pygame

    from taga_envs.model import Trajectory
    from taga_envs.model.terrain import Terrain

FRAME_SIZE: tuple[int, int] = (400, 600)
"""Default frame size ``(height, width)`` in px."""

SUPERSAMPLE = 2
"""The scene is drawn this many times larger, then smooth-scaled down (anti-aliasing)."""

PALETTE: tuple[tuple[int, int, int], ...] = (
    (38, 84, 196),   # blue
    (204, 58, 48),   # red
    (36, 150, 78),   # green
    (142, 68, 173),  # purple
    (230, 140, 20),  # orange
    (20, 150, 160),  # teal
)
"""Default biped colours (RGB), biped ``i`` gets ``PALETTE[i % len(PALETTE)]``."""

SKY_TOP = (150, 196, 236)
SKY_HORIZON = (226, 240, 250)
GROUND_FILL = (176, 146, 104)
GROUND_LINE = (74, 128, 52)
TICK_COLOR = (70, 52, 32)
LABEL_COLOR = (250, 244, 226)
TEXT_COLOR = (20, 28, 40)
CONTACT_COLOR = (255, 206, 0)
OUTLINE_COLOR = (25, 25, 30)
FORCE_COLOR = (200, 20, 110)

CAMERA_ANCHOR = 0.4
"""Horizontal screen position of ``camera_x`` (fraction of the width from the left)."""
GROUND_ANCHOR = 0.8
"""Vertical screen position of the terrain height under ``camera_x`` (fraction from the top)."""

_COORD_LIMIT = 30000.0  # px; pygame wants C ints, clip far-off points before drawing
_fonts: dict[int, Any] = {}
_sky_cache: dict[tuple[int, int], Any] = {}


def _pygame() -> Any:
    """Import pygame with the dummy video driver (no display needed)."""
    os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
    return require_pygame()


def _font(size_px: int) -> Any:
    """Default pygame font of ``size_px`` px, initialised lazily and cached."""
    pg = _pygame()
    if not pg.font.get_init():
        pg.font.init()
        _fonts.clear()
    font = _fonts.get(size_px)
    if font is None:
        font = pg.font.Font(None, size_px)
        _fonts[size_px] = font
    return font


def _sky(pg: Any, width: int, height: int) -> pygame.Surface:
    """Cached vertical sky gradient surface of ``width`` x ``height`` px."""
    surf = _sky_cache.get((width, height))
    if surf is None:
        surf = pg.Surface((width, height))
        top, bottom = np.array(SKY_TOP, float), np.array(SKY_HORIZON, float)
        for row in range(height):
            f = row / max(height - 1, 1)
            pg.draw.line(surf, tuple(int(c) for c in top + f * (bottom - top)), (0, row), (width, row))
        _sky_cache[(width, height)] = surf
    return surf


def _shade(color: Sequence[int], factor: float) -> tuple[int, int, int]:
    """Darker (``factor`` < 1) or lighter (mix with white, ``factor`` > 1) colour."""
    c = np.asarray(color[:3], dtype=float)
    c = c * factor if factor <= 1.0 else c + (factor - 1.0) * (255.0 - c)
    return tuple(int(v) for v in np.clip(np.round(c), 0, 255))  # type: ignore[return-value]


def _per_biped(values: np.ndarray | None, k: int, width: int, name: str) -> np.ndarray | None:
    """``values`` as a ``(k, width)`` array (a single row is accepted for ``k == 1``)."""
    if values is None:
        return None
    arr = np.asarray(values, dtype=np.float64).reshape(-1, width)
    if arr.shape[0] != k:
        raise ValueError(f"{name} has {arr.shape[0]} rows of {width} for {k} biped(s)")
    return arr


def _arrow(pg: Any, surf: pygame.Surface, color: tuple[int, int, int], start: tuple[float, float],
           end: tuple[float, float], width: int) -> None:
    """Line from ``start`` to ``end`` (px) with a filled triangular head at ``end``."""
    dx, dy = end[0] - start[0], end[1] - start[1]
    length = math.hypot(dx, dy)
    if length < 1.0:
        return
    ux, uy = dx / length, dy / length
    head = min(4.0 * width, 0.5 * length)
    base = (end[0] - ux * head, end[1] - uy * head)
    pg.draw.line(surf, color, start, base, width)
    half = 0.55 * head
    pg.draw.polygon(surf, color, [end, (base[0] - uy * half, base[1] + ux * half),
                                  (base[0] + uy * half, base[1] - ux * half)])


def render_frame(
    states: np.ndarray,
    terrain: Terrain | None,
    l1: float | Sequence[float],
    l2: float | Sequence[float],
    *,
    contacts: np.ndarray | None = None,
    ground_forces: np.ndarray | None = None,
    colors: Sequence[Sequence[int]] | None = None,
    size: tuple[int, int] = FRAME_SIZE,
    camera_x: float | None = None,
    pixels_per_meter: float = 150.0,
    show_forces: bool = False,
    text: str | None = None,
    force_scale: float = 0.1,
) -> np.ndarray:
    """Draw one or several bipeds on the terrain and return the RGB frame.

    Args:
        states: one state row ``(36,)`` or ``k`` rows ``(k, 36)`` (kernel layout; only
            cols 0..5 are used: hip x, y in m and the four segment angles in rad).
        terrain: a ``taga_envs.model.terrain`` object (``.height(x)`` in m, vectorized);
            ``None`` draws level ground at 0 m.
        l1: thigh length (m), or one per biped.
        l2: shank length (m), or one per biped.
        contacts: ``(2,)`` or ``(k, 2)`` booleans (right, left ankle in contact); a
            yellow marker is drawn at each ankle in contact. ``None``: no markers.
        ground_forces: ``(4,)`` or ``(k, 4)`` ground reaction forces (Fx R, Fy R, Fx L,
            Fy L in N), drawn as arrows from the ankles when ``show_forces``.
        colors: one RGB colour per biped (default ``PALETTE``). The right leg is drawn
            in a darker and the left leg in a lighter shade of it.
        size: frame ``(height, width)`` in px.
        camera_x: world x (m) placed at 40 % of the width; default: the first biped's
            hip x. The terrain height under it sits at 80 % of the height.
        pixels_per_meter: zoom (px of the returned frame per m).
        show_forces: draw the ground force arrows (needs ``ground_forces``).
        text: optional caption drawn at the top left (``"\\n"`` separates lines).
        force_scale: arrow length in px per N (default 0.1, i.e. 1 px per 10 N).

    Returns:
        ``(H, W, 3)`` uint8 RGB array.
    """
    pg = _pygame()
    rows = np.atleast_2d(np.asarray(states, dtype=np.float64))
    if rows.ndim != 2 or rows.shape[1] < 6:
        raise ValueError(f"states must be (36,) or (k, 36), got {np.shape(states)}")
    k = rows.shape[0]
    contact_rows = _per_biped(contacts, k, 2, "contacts")
    force_rows = _per_biped(ground_forces, k, 4, "ground_forces")
    palette = [tuple(int(c) for c in col[:3]) for col in colors] if colors is not None else list(PALETTE)
    if not palette:
        raise ValueError("colors must not be empty")
    out_h, out_w = int(size[0]), int(size[1])
    if out_h < 8 or out_w < 8:
        raise ValueError(f"frame size {size} too small")

    cam = _Camera.centred(terrain, rows, camera_x, out_w * SUPERSAMPLE, out_h * SUPERSAMPLE,
                          float(pixels_per_meter) * SUPERSAMPLE)
    surf = pg.Surface((cam.width, cam.height))
    surf.blit(_sky(pg, cam.width, cam.height), (0, 0))
    _draw_terrain(pg, surf, cam, pixels_per_meter)
    thighs, shanks = np.broadcast_to(l1, (k,)), np.broadcast_to(l2, (k,))
    for i in reversed(range(k)):  # the first biped drawn last (on top)
        if np.all(np.isfinite(rows[i, :6])):
            _draw_biped(pg, surf, cam, rows[i], float(thighs[i]), float(shanks[i]), palette[i % len(palette)],
                        None if contact_rows is None else contact_rows[i],
                        force_rows[i] if show_forces and force_rows is not None else None, force_scale)
    if text:
        _draw_caption(surf, str(text))
    small = pg.transform.smoothscale(surf, (out_w, out_h)) if SUPERSAMPLE != 1 else surf
    return np.ascontiguousarray(pg.surfarray.array3d(small).transpose(1, 0, 2), dtype=np.uint8)


@dataclass(frozen=True)
class _Camera:
    """World (m) to supersampled screen (px) coordinates: ``camera_x`` at ``(x0, y0)``,
    ``ppm`` px per m, the terrain height under ``camera_x`` (``y_ref``) on ``y0``."""

    terrain: Terrain | None
    camera_x: float
    y_ref: float
    x0: float
    y0: float
    ppm: float
    width: int
    height: int

    @classmethod
    def centred(cls, terrain: Terrain | None, rows: np.ndarray, camera_x: float | None, width: int,
                height: int, ppm: float) -> _Camera:
        """The camera on ``camera_x`` (default: the first biped's hip x; 0 if not finite)."""
        cam_x = float(rows[0, 0]) if camera_x is None else float(camera_x)
        if not math.isfinite(cam_x):
            cam_x = 0.0
        y_ref = float(_ground(terrain, cam_x))
        return cls(terrain, cam_x, y_ref, CAMERA_ANCHOR * width, GROUND_ANCHOR * height, ppm, width, height)

    def ground(self, x: np.ndarray | float) -> np.ndarray:
        """Terrain height (m) at ``x`` (m)."""
        return _ground(self.terrain, x)

    def to_px(self, x: np.ndarray | float, y: np.ndarray | float) -> np.ndarray:
        """Screen px of world ``(x, y)`` (m), clipped to what pygame can draw."""
        px = np.stack([self.x0 + (np.asarray(x) - self.camera_x) * self.ppm,
                       self.y0 - (np.asarray(y) - self.y_ref) * self.ppm], axis=-1)
        return np.clip(np.nan_to_num(px, nan=-_COORD_LIMIT), -_COORD_LIMIT, _COORD_LIMIT)


def _ground(terrain: Terrain | None, x: np.ndarray | float) -> np.ndarray:
    """Terrain height (m) at ``x`` (m); level ground at 0 m for ``terrain=None``."""
    if terrain is None:
        return np.zeros_like(np.asarray(x, dtype=np.float64))
    return np.asarray(terrain.height(x), dtype=np.float64)


def _draw_terrain(pg: Any, surf: pygame.Surface, cam: _Camera, pixels_per_meter: float) -> None:
    """The filled terrain profile, its ground line and distance ticks every 1 m (minor
    every 0.5 m), labelled in m."""
    ss, W, H, ppm = SUPERSAMPLE, cam.width, cam.height, cam.ppm
    step = 3 * ss
    sx = np.arange(-step, W + 2 * step, step, dtype=np.float64)
    wx = cam.camera_x + (sx - cam.x0) / ppm
    profile = cam.to_px(wx, cam.ground(wx))
    poly = [tuple(p) for p in profile] + [(profile[-1, 0], H + 10.0), (profile[0, 0], H + 10.0)]
    pg.draw.polygon(surf, GROUND_FILL, poly)
    pg.draw.lines(surf, GROUND_LINE, False, [tuple(p) for p in profile], max(2, int(0.025 * ppm)))
    label_font = _font(max(10, int(round(15 * ss * min(1.0, pixels_per_meter / 150.0) ** 0.5))))
    x_lo, x_hi = float(wx[0]), float(wx[-1])
    for half_m in range(math.floor(2 * x_lo), math.ceil(2 * x_hi) + 1):
        xm = 0.5 * half_m
        px, py = cam.to_px(xm, cam.ground(xm))
        major = half_m % 2 == 0
        length = (0.09 if major else 0.045) * ppm
        pg.draw.line(surf, TICK_COLOR, (px, py), (px, py + length), max(1, int((2 if major else 1) * ss)))
        if major:
            label = label_font.render(f"{xm:.0f} m", True, LABEL_COLOR)
            surf.blit(label, (px - label.get_width() / 2, py + length + 2 * ss))


def _draw_biped(pg: Any, surf: pygame.Surface, cam: _Camera, row: np.ndarray, thigh: float, shank: float,
                base: tuple[int, ...], contacts: np.ndarray | None, forces: np.ndarray | None,
                force_scale: float) -> None:
    """One stick figure (right leg darker, left lighter than ``base``), its ankles in
    contact marked, and its ground ``forces`` (N: Fx R, Fy R, Fx L, Fy L) as arrows of
    ``force_scale`` px per N when given."""
    ss, ppm = SUPERSAMPLE, cam.ppm
    leg_w = max(2, int(round(0.045 * ppm)))
    joint_r = max(2, int(round(0.028 * ppm)))
    hip_r = max(3, int(round(0.075 * ppm)))
    outline = max(1, ss)
    right, left = _shade(base, 0.6), _shade(base, 1.3)
    pts = cam.to_px(*stick_points_from_state(row, thigh, shank).T)
    ankle_r, knee_r, hip, knee_l, ankle_l = (tuple(p) for p in pts)
    for color, chain in ((left, (hip, knee_l, ankle_l)), (right, (hip, knee_r, ankle_r))):
        pg.draw.lines(surf, color, False, chain, leg_w)
        for p in chain[1:]:
            pg.draw.circle(surf, color, p, joint_r + leg_w // 4)
    if contacts is not None:
        for ankle, flag in ((ankle_r, contacts[0]), (ankle_l, contacts[1])):
            if flag:
                pg.draw.circle(surf, CONTACT_COLOR, ankle, joint_r + 2 * ss)
                pg.draw.circle(surf, OUTLINE_COLOR, ankle, joint_r + 2 * ss, outline)
    if forces is not None:
        _draw_ground_forces(pg, surf, ((ankle_r, forces[0:2]), (ankle_l, forces[2:4])), force_scale)
    pg.draw.circle(surf, base, hip, hip_r)
    pg.draw.circle(surf, OUTLINE_COLOR, hip, hip_r, outline)


def _draw_ground_forces(pg: Any, surf: pygame.Surface, arrows: Any, force_scale: float) -> None:
    """An arrow from each ankle (px) along its force (N, ``force_scale`` px per N of the
    returned frame), if the force exceeds 1 N."""
    force_w = max(2, int(round(1.5 * SUPERSAMPLE)))
    scale = force_scale * SUPERSAMPLE
    for ankle, (fx, fy) in arrows:
        if math.isfinite(fx) and math.isfinite(fy) and math.hypot(fx, fy) > 1.0:
            end = (ankle[0] + fx * scale, ankle[1] - fy * scale)
            end = tuple(float(np.clip(v, -_COORD_LIMIT, _COORD_LIMIT)) for v in end)
            _arrow(pg, surf, FORCE_COLOR, ankle, end, force_w)


def _draw_caption(surf: pygame.Surface, text: str) -> None:
    """``text`` at the top left, one line per ``"\\n"``."""
    font = _font(20 * SUPERSAMPLE)
    y = 8 * SUPERSAMPLE
    for line in text.splitlines():
        img = font.render(line, True, TEXT_COLOR)
        surf.blit(img, (10 * SUPERSAMPLE, y))
        y += img.get_height() + 2 * SUPERSAMPLE


def trajectory_caption(trajectory: Trajectory, index: int) -> str:
    """Caption of sample ``index``: time (s), hip x (m), hip x velocity (m/s), fall flag."""
    t = float(trajectory.time[index])
    row = trajectory.state[index]
    caption = f"t = {t:.2f} s   x = {row[0]:.2f} m   v = {row[6]:.2f} m/s"
    if trajectory.fell and trajectory.fall_time is not None and t >= trajectory.fall_time:
        caption += "   FELL"
    return caption


def frame_indices(time: np.ndarray, every: float) -> np.ndarray:
    """Indices of the samples nearest to ``time[0]``, ``time[0] + every``, ... (s), unique."""
    time = np.asarray(time, dtype=np.float64)
    if time.size == 0:
        return np.zeros(0, dtype=np.int64)
    if not every > 0:
        raise ValueError(f"every must be > 0 s, got {every}")
    targets = np.arange(time[0], time[-1] + 1e-9, every)
    idx = np.clip(np.searchsorted(time, targets), 1, max(time.size - 1, 1))
    idx = np.where(np.abs(time[idx - 1] - targets) <= np.abs(time[np.minimum(idx, time.size - 1)] - targets),
                   idx - 1, idx)
    return np.unique(np.clip(idx, 0, time.size - 1))


def write_gif(
    trajectory: Trajectory,
    path: str | os.PathLike[str],
    *,
    fps: float = 25,
    every: float | None = None,
    size: tuple[int, int] = FRAME_SIZE,
    show_forces: bool = False,
) -> Path:
    """Render a recorded walk and write it as an animated GIF (loops forever).

    Args:
        trajectory: a ``Trajectory`` from ``taga_envs.model.simulate``.
        path: output file (``.gif``); parent folders are created.
        fps: playback frame rate (frames per s of GIF time).
        every: simulated time between frames (s); default ``1 / fps`` (real-time
            playback). A larger value plays faster than real time.
        size: frame ``(height, width)`` in px.
        show_forces: draw the ground force arrows.

    Returns:
        The path written.
    """
    if not fps > 0:
        raise ValueError(f"fps must be > 0, got {fps}")
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    body = trajectory.params.body
    indices = frame_indices(trajectory.time, 1.0 / fps if every is None else float(every))
    frames = [
        render_frame(trajectory.state[i], trajectory.terrain, body.thigh_length, body.shank_length,
                     contacts=trajectory.contacts[i], ground_forces=trajectory.ground_forces[i],
                     size=size, show_forces=show_forces, text=trajectory_caption(trajectory, int(i)))
        for i in indices
    ]
    if not frames:
        raise ValueError("trajectory has no samples")
    with atomic_path(path) as partial:  # Ctrl-C mid-write leaves no truncated GIF
        _save_gif(partial, frames, fps)
    return path


def _save_gif(path: Path, frames: list[np.ndarray], fps: float) -> None:
    """Write ``frames`` as a looping GIF at ``fps`` with imageio (v3 API, else v2)."""
    duration_ms = 1000.0 / fps
    try:
        import imageio.v3 as iio
    except ImportError:  # pragma: no cover - imageio < 2.16
        iio = None
    if iio is not None:
        try:
            iio.imwrite(path, np.stack(frames), extension=".gif", duration=duration_ms, loop=0)
            return
        except (TypeError, ValueError, RuntimeError):  # pragma: no cover - plugin without pillow
            pass
    import imageio  # pragma: no cover

    imageio.mimsave(path, frames, format="GIF", duration=duration_ms / 1000.0, loop=0)  # pragma: no cover
