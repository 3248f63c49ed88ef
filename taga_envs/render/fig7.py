"""Drawing of the seed paper's Fig. 7 (two mutually pulsing bipeds) and of its map over
pulse amplitude x duration, from the phase responses and pair runs already made."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from .canvas import PTC_GREY, colormap, new_figure, shade_double_support
from .figures import FALL_COLOR
from .results import PhaseCurve, PhaseMap

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

FIG7MAP_COLORS = {"in-phase only": "#1a9850", "in- and anti-phase": "#fee08b", "other": "#fc8d59",
                  "unsettled": "#bdbdbd", "fall": "#d73027"}
"""Cell colour of each pulse class of the Fig. 7 map."""


def draw_fig7(right: PhaseCurve, both: PhaseCurve, maps: Mapping[str, PhaseMap], pulse: tuple[float, float],
              pair_traces: Sequence[tuple[np.ndarray, np.ndarray]], starts: Sequence[float],
              pair_fell: Sequence[bool], measured: Sequence[Mapping[str, Any]]) -> Figure:
    """Fig. 7 from the phase responses to ``pulse`` (amplitude, duration s) into the right
    hip flexor (``right``) and into the same-side flexors (``both``), their pair maps
    (keys ``"both"`` / ``"right"``, either may be missing), and the pair runs: per start
    difference ``(times (s), dphi (cycles))``, whether a biped fell, and the measured
    equilibria (dicts with ``phase_difference`` and ``stable``)."""
    fig = new_figure("fig7")
    gs = fig.add_gridspec(2, 2, left=0.06, right=0.98, top=0.88, bottom=0.06, wspace=0.2, hspace=0.28)
    ax_a, ax_b, ax_c, ax_d = (fig.add_subplot(gs[i // 2, i % 2]) for i in range(4))
    _fig7_responses(ax_a, right, both, pulse)
    shown = maps.get("both", maps.get("right"))
    _fig7_graphic_solution(ax_b, shown)
    _fig7_change_per_cycle(ax_c, maps, shown)
    _fig7_pair_runs(ax_d, pair_traces, starts, pair_fell, measured)
    for ax in (ax_a, ax_b, ax_c, ax_d):
        ax.grid(True, lw=0.3, alpha=0.5)
        ax.tick_params(labelsize=7)
    amp, dur = pulse
    stable = ", ".join(f"{e['phase_difference']:+.2f}" for e in measured if e["stable"]) or "none"
    fig.suptitle("Fig. 7: two identical bipeds, each pulsing the other's hip flexor at its own touchdown "
                 f"(pulse {amp:+g} for {dur * 1000:.0f} ms, T = {right.period:.3f} s).\n"
                 "Equilibria d* of the PRC map, same-side pulses (B, C black): "
                 f"{_describe(maps.get('both'))}; "
                 f"right touchdown -> right hip flexor only (C grey): {_describe(maps.get('right'))}\n"
                 f"Pair engine (D): stable relation(s) {stable}", fontsize=10)
    return fig


def _describe(m: PhaseMap | None) -> str:
    """The equilibria of a pair map in words: ``"0.00 stable, 0.50 unstable"``."""
    if m is None:
        return "n/a"
    kinds = ("neutral" if e.neutral else "stable" if e.stable else "unstable" for e in m.equilibria)
    return ", ".join(f"{e.phase_difference:.2f} {k}" for e, k in zip(m.equilibria, kinds, strict=True))


def _fig7_responses(ax: Axes, right: PhaseCurve, both: PhaseCurve, pulse: tuple[float, float]) -> None:
    """Panel A: phase advance against the pulse onset phase, both targets."""
    amp, dur = pulse
    shade_double_support(ax, right.double_support)
    ax.axhline(0.0, color="0.3", lw=0.7, ls=":")
    for r, color, label in ((right, PTC_GREY, "right hip flexor at $\\phi$"),
                            (both, "k", "right at $\\phi$ + left at $\\phi$ + 1/2 (same side)")):
        ax.plot(r.old_phase, r.shift, "o-", color=color, ms=4, lw=1.3, label=label)
        if r.fell.any():
            ax.plot(r.old_phase[r.fell], np.zeros(int(r.fell.sum())), "x", color=FALL_COLOR, ms=8)
    ax.set_xlim(0, 1)
    ax.set_xlabel("old phase $\\phi$ (pulse onset)", fontsize=9)
    ax.set_ylabel("phase advance $\\sigma = \\phi' - \\phi$ (cycles)", fontsize=9)
    ax.set_title(f"A  response to a pulse {amp:+g} for {dur * 1000:.0f} ms into the hip flexor",
                 fontsize=9, loc="left")
    ax.legend(fontsize=7, frameon=False, loc="best")


def _fig7_graphic_solution(ax: Axes, pm: PhaseMap | None) -> None:
    """Panel B: P(d) and P(1 - d), equilibria where they cross (filled: stable)."""
    from matplotlib.lines import Line2D

    if pm is None:
        ax.text(0.5, 0.5, "too few recovered phases for a PRC", transform=ax.transAxes, ha="center")
    else:
        ax.plot(pm.d, pm.p_d, color="k", lw=1.5, label="P(d): advance of biped 1")
        ax.plot(pm.d, pm.p_1md, color=PTC_GREY, lw=1.5, label="P(1 - d): advance of biped 2")
        ax.plot(pm.sample_phase, pm.sample_shift, "o", color="k", ms=3)
        for eq in pm.equilibria:
            y = float(np.interp(eq.phase_difference, pm.d, pm.p_d))
            face = "k" if eq.stable and not eq.neutral else ("0.7" if eq.neutral else "white")
            ax.plot(eq.phase_difference, y, "o", ms=9, mfc=face, mec="k", mew=1.3, zorder=5)
            ax.annotate(f"{eq.phase_difference:.2f}", (eq.phase_difference, y), xytext=(0, 8),
                        textcoords="offset points", ha="center", fontsize=7)
    ax.set_xlim(0, 1)
    ax.set_xlabel("phase difference d = $\\phi_1 - \\phi_2$ (cycles)", fontsize=9)
    ax.set_ylabel("phase advance per cycle (cycles)", fontsize=9)
    ax.set_title("B  graphic solution: equilibria where the curves cross", fontsize=9, loc="left")
    marks = [Line2D([], [], marker="o", ls="", mfc="k", mec="k", label="stable"),
             Line2D([], [], marker="o", ls="", mfc="0.7", mec="k", label="neutral (|F'| ~ 1)"),
             Line2D([], [], marker="o", ls="", mfc="white", mec="k", label="unstable")]
    ax.legend(handles=[*ax.get_legend_handles_labels()[0], *marks], fontsize=7, frameon=False, loc="best")


def _fig7_change_per_cycle(ax: Axes, maps: Mapping[str, PhaseMap], shown: PhaseMap | None) -> None:
    """Panel C: G(d) = P(d) - P(1 - d), the change of d per cycle; stable where G falls
    through 0. The noise floor is that of the map of panel B."""
    for key, color, label in (("both", "k", "same-side pulses"), ("right", PTC_GREY, "right touchdown only")):
        m = maps.get(key)
        if m is None:
            continue
        ax.plot(m.d, m.change, color=color, lw=1.5, label=f"G(d) = P(d) - P(1 - d), {label}")
        for eq in m.equilibria:
            face = color if eq.stable and not eq.neutral else ("0.85" if eq.neutral else "white")
            ax.plot(eq.phase_difference, 0.0, "o", ms=8, mfc=face, mec=color, mew=1.3, zorder=5)
    if shown is None:
        ax.text(0.5, 0.5, "too few recovered phases for a PRC", transform=ax.transAxes, ha="center")
    tol = shown.tol if shown is not None else 0.0
    ax.axhspan(-tol, tol, color="#fdd0a2", alpha=0.6, lw=0, label="noise floor")
    ax.axhline(0.0, color="0.3", lw=0.7)
    ax.set_xlim(0, 1)
    ax.set_xlabel("phase difference d (cycles)", fontsize=9)
    ax.set_ylabel("$d_{n+1} - d_n$ (cycles per cycle)", fontsize=9)
    ax.set_title("C  $d_{n+1} - d_n = G(d_n)$: stable where G falls through 0", fontsize=9, loc="left")
    ax.legend(fontsize=7, frameon=False, loc="best")


def _fig7_pair_runs(ax: Axes, traces: Sequence[tuple[np.ndarray, np.ndarray]], starts: Sequence[float],
                    fell: Sequence[bool], measured: Sequence[Mapping[str, Any]]) -> None:
    """Panel D: the phase difference of pair runs from several start differences, the
    measured equilibria dashed (black: stable)."""
    cmap = colormap("viridis")
    for k, (t, d) in enumerate(traces):
        color = cmap(k / max(1, len(starts) - 1))
        ax.plot(t, d, ".-", color=color, ms=3, lw=0.8, label=f"start {starts[k]:.2f}"
                + (" (fell)" if fell[k] else ""))
    for eq in measured:
        ax.axhline(eq["phase_difference"], color="k" if eq["stable"] else "0.6", lw=0.6, ls="--")
    ax.set_ylim(-0.5, 0.5)
    ax.set_xlabel("time (s)", fontsize=9)
    ax.set_ylabel("phase difference (cycles, biped 2 behind)", fontsize=9)
    ax.set_title("D  pair env engine, pulses from 3 s after the later start (dashed: measured "
                 "equilibria, black stable)", fontsize=9, loc="left")
    ax.legend(fontsize=7, frameon=False, loc="lower right", ncol=4)


def draw_fig7map(maps: Mapping[str, Mapping[str, Any]], classes: Sequence[str], *,
                 amplitudes: Sequence[float], durations: Sequence[float], targets: Sequence[str],
                 starts: Sequence[float], coupled: float, default_pulse: tuple[float, float]) -> Figure:
    """The Fig. 7 map: per parameter set (``maps`` key, one row) and target (one column)
    the class of every (amplitude, duration) cell, its stable phase differences written
    in, the ``default_pulse`` (amplitude, duration s) boxed. ``maps[name]["cells"]``:
    dicts with ``amplitude``, ``duration``, ``target``, ``class`` (one of ``classes``)
    and ``equilibria``."""
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch

    fig = new_figure("fig7map")
    gs = fig.add_gridspec(len(maps), len(targets), left=0.07, right=0.98, top=0.86, bottom=0.1,
                          wspace=0.15, hspace=0.35)
    classes = list(classes)
    cmap = ListedColormap([FIG7MAP_COLORS[c] for c in classes])
    for row, (name, m) in enumerate(maps.items()):
        for col, target in enumerate(targets):
            ax = fig.add_subplot(gs[row, col])
            _fig7map_cells(ax, m["cells"], classes, cmap, amplitudes, durations, target, default_pulse)
            where = "right and left touchdowns -> same-side hip flexor" if target == "both" else \
                "right touchdowns -> right hip flexor only"
            ax.set_title(f"{name}: {where}", fontsize=9, loc="left")
    fig.legend(handles=[Patch(color=FIG7MAP_COLORS[c], label=c) for c in classes], loc="lower center",
               ncol=len(classes), fontsize=8, frameon=False)
    amp, dur = default_pulse
    fig.suptitle("Fig. 7 map: stable phase relations of two identical bipeds pulsing each other (pair env "
                 f"engine, starts {', '.join(f'{s:g}' for s in starts)} cycles apart, "
                 f"{coupled:g} s coupled).\n"
                 "Cell text: the stable phase differences reached (cycles); black box: the pair env's "
                 f"default pulse ({amp:+g} for {dur * 1000:.0f} ms)", fontsize=10)
    return fig


def _fig7map_cells(ax: Axes, cells: Sequence[Mapping[str, Any]], classes: list[str], cmap: Any,
                   amplitudes: Sequence[float], durations: Sequence[float], target: str,
                   default_pulse: tuple[float, float]) -> None:
    """One panel of the map: the cells of ``target`` as a class image with text."""
    from matplotlib.patches import Rectangle

    grid = np.zeros((len(amplitudes), len(durations)))
    for cell in cells:
        if cell["target"] != target:
            continue
        i, j = list(amplitudes).index(cell["amplitude"]), list(durations).index(cell["duration"])
        grid[i, j] = classes.index(cell["class"])
        stable = [e["phase_difference"] for e in cell["equilibria"] if e["stable"]]
        text = " / ".join(f"{abs(d):.2f}" for d in stable) or "-"
        ax.text(j, i, text, ha="center", va="center", fontsize=6.5)
    ax.imshow(grid, cmap=cmap, vmin=-0.5, vmax=len(classes) - 0.5, aspect="auto", origin="upper")
    amp, dur = default_pulse
    if amp in amplitudes and dur in durations and target == "both":
        corner = (list(durations).index(dur) - 0.5, list(amplitudes).index(amp) - 0.5)
        ax.add_patch(Rectangle(corner, 1, 1, fill=False, lw=2.5, ec="k"))
    ax.set_xticks(range(len(durations)), [f"{d * 1000:.0f}" for d in durations], fontsize=7)
    ax.set_yticks(range(len(amplitudes)), [f"{a:+g}" for a in amplitudes], fontsize=7)
    ax.set_xlabel("pulse duration (ms)", fontsize=9)
    ax.set_ylabel("pulse amplitude", fontsize=9)


__all__ = ["FIG7MAP_COLORS", "draw_fig7", "draw_fig7map"]
