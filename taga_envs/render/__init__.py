"""Rendering of simulated walks: stick figures, stride plots (seed paper Fig. 3)."""

from .figures import (
    NEURON_NAMES,
    plot_neurons,
    plot_walk,
    stick_points,
    stick_points_from_state,
    trace_indices,
)

__all__ = ["NEURON_NAMES", "plot_neurons", "plot_walk", "stick_points", "stick_points_from_state",
           "trace_indices"]
