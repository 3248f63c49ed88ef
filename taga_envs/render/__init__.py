"""Rendering of simulated walks: stick figures, stride plots (seed paper Fig. 3)."""

from .figures import (
    NEURON_NAMES,
    plot_neurons,
    plot_walk,
    stick_points,
    stick_points_from_state,
    trace_indices,
)
from .frames import FRAME_SIZE, render_frame, write_gif
from .viewer import HumanViewer

__all__ = [
    "FRAME_SIZE",
    "NEURON_NAMES",
    "HumanViewer",
    "plot_neurons",
    "plot_walk",
    "render_frame",
    "stick_points",
    "stick_points_from_state",
    "trace_indices",
    "write_gif",
]
