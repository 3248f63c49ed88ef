"""The canvas of the paper's figures: sizes, a new Agg figure, panel letters, PNG files.

Every figure is an explicit ``matplotlib.figure.Figure`` on the Agg canvas (no pyplot
state), written to a temporary file and renamed, so an interrupted write leaves no
truncated PNG.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

from .files import atomic_path

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

DPI = 100.0
FIGURE_SIZES: dict[str, tuple[float, float]] = {
    "fig3": (12.0, 10.0),
    "fig4": (16.0, 5.5),
    "fig5": (14.0, 20.0),
    "fig7": (14.0, 10.0),
    "fig7map": (16.0, 10.0),
    "fig8": (14.0, 11.0),
    "walkrun": (15.0, 5.0),
}
"""Figure sizes (in); the PNG of ``name`` is ``round(w * DPI) x round(h * DPI)`` px."""
PTC_GREY = "0.55"
"""The second curve of a two-curve phase plot (the first is black)."""


def pixel_size(figure: str) -> tuple[int, int]:
    """``(width, height)`` in px of the PNG written for ``figure``."""
    w, h = FIGURE_SIZES[figure]
    return int(round(w * DPI)), int(round(h * DPI))


def colormap(name: str) -> Any:
    """A matplotlib colormap by name."""
    from matplotlib import colormaps

    return colormaps[name]


def new_figure(name: str) -> Figure:
    """An empty figure of ``FIGURE_SIZES[name]`` on the Agg canvas."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=FIGURE_SIZES[name], dpi=DPI)
    FigureCanvasAgg(fig)
    return fig


def save_png(fig: Figure, path: Path) -> Path:
    """Write ``fig`` to ``path`` as a PNG (folders created; whole or not at all)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(path) as partial:  # Ctrl-C mid-write leaves no truncated PNG
        fig.savefig(partial, dpi=DPI, format="png")
    return path


def panel_label(ax: Axes, letter: str) -> None:
    """The bold panel letter (A, B, ...) above the top left corner of ``ax``."""
    ax.text(-0.04, 1.02, letter, transform=ax.transAxes, fontsize=13, fontweight="bold", ha="right",
            va="bottom")


def shade_double_support(ax: Axes, intervals: Any) -> None:
    """Shade each ``(start, end)`` phase interval (cycles) of double support on ``ax``."""
    for k, (a, b) in enumerate(intervals):
        ax.axvspan(a, b, color="#9ecae1", alpha=0.35, lw=0, label="double support" if k == 0 else None)
