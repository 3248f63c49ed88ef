"""Named fields of the kernel arrays: what each row of a biped's state, bookkeeping,
drives and probe holds, by name.

Code outside ``taga_envs.model`` reads and writes bipeds through ``BipedBatch``'s named
views (``hip_x``, ``touchdown_counts``, ``u0_hip``, ...) and ``Recording``; where a
numba helper needs flat offsets (``envs.fastpath``) it asks ``BipedBatch.flat_index``
for the fields by these names. The row numbers themselves stay in ``kernel`` (see
``layout``), so a layout change touches the model only.
"""

from __future__ import annotations

from types import MappingProxyType

import numpy as np

from .layout import (
    AUX_ACTIVE,
    AUX_CONTACT_L,
    AUX_CONTACT_R,
    AUX_DIVERGE_TIME,
    AUX_DIVERGED,
    AUX_DOUBLE_SUPPORT,
    AUX_FALL_TIME,
    AUX_FELL,
    AUX_STEPS,
    AUX_TD_COUNT_L,
    AUX_TD_COUNT_R,
    AUX_TD_TIME_L,
    AUX_TD_TIME_R,
    AUX_TD_X_L,
    AUX_TD_X_R,
    AUX_WORK,
    N_NEURONS,
    N_PUSH,
    N_Q,
    N_RAMP,
    OBS_ANKLE,
    OBS_CONTACT_L,
    OBS_CONTACT_R,
    OBS_GATE_L,
    OBS_GATE_R,
    OBS_GROUND,
    OBS_TORQUE,
    P_A,
    P_EXTRA,
    P_U0,
    P_U0_HIP_L,
    P_U0_HIP_R,
    STATE_HIP_X,
    STATE_HIP_Y,
    STATE_SHANK_L,
    STATE_SHANK_R,
    STATE_THIGH_L,
    STATE_THIGH_R,
    STATE_U,
    STATE_V,
    STATE_VEL,
)

MAX_PUSHES = N_PUSH
"""Most external-force windows (``Push``) one biped holds at a time (per episode)."""
MAX_SLOPE_CHANGES = N_RAMP
"""Most slope changes one terrain may have (a hill takes 3)."""
NEURONS = N_NEURONS
"""Neurons of the rhythm generator (docs/model.md); ``extra`` inputs are ``(N, NEURONS)``."""
N_FEEDBACK_GAINS = 8
"""Sensory feedback gains a1..a8."""

LINKS = ("thigh_right", "shank_right", "thigh_left", "shank_left")
"""The four link angles in state order (paper x5, x11, x8, x14; rad, pi/2 = hanging down)."""

_LINK_ROWS = np.array([STATE_THIGH_R, STATE_SHANK_R, STATE_THIGH_L, STATE_SHANK_L])

_STATE = {"hip_x": STATE_HIP_X, "hip_y": STATE_HIP_Y, "thigh_right": STATE_THIGH_R,
          "shank_right": STATE_SHANK_R, "thigh_left": STATE_THIGH_L, "shank_left": STATE_SHANK_L,
          "hip_vx": STATE_VEL + STATE_HIP_X, "hip_vy": STATE_VEL + STATE_HIP_Y}
_STATE.update({f"{link}_rate": STATE_VEL + _STATE[link] for link in LINKS})
_STATE.update({f"u_{k + 1}": STATE_U + k for k in range(N_NEURONS)})
_STATE.update({f"v_{k + 1}": STATE_V + k for k in range(N_NEURONS)})
STATE_FIELDS = MappingProxyType(dict(sorted(_STATE.items(), key=lambda item: item[1])))
"""State row of each field: ``hip_x``, ``hip_y`` (m), the ``LINKS`` angles (rad),
``hip_vx``, ``hip_vy`` (m/s), ``<link>_rate`` (rad/s), neuron inner states ``u_1..u_12``
and adaptation states ``v_1..v_12``; in row order (the 36 columns of ``state_matrix``)."""
assert len(STATE_FIELDS) == 2 * N_Q + 2 * N_NEURONS

AUX_FIELDS = MappingProxyType({
    "contact_right": AUX_CONTACT_R, "contact_left": AUX_CONTACT_L, "steps": AUX_STEPS,
    "td_count_right": AUX_TD_COUNT_R, "td_count_left": AUX_TD_COUNT_L,
    "td_time_right": AUX_TD_TIME_R, "td_time_left": AUX_TD_TIME_L,
    "td_x_right": AUX_TD_X_R, "td_x_left": AUX_TD_X_L, "double_support": AUX_DOUBLE_SUPPORT,
    "work": AUX_WORK, "fell": AUX_FELL, "fall_time": AUX_FALL_TIME, "diverged": AUX_DIVERGED,
    "diverge_time": AUX_DIVERGE_TIME, "active": AUX_ACTIVE})
"""Kernel bookkeeping row of each field: contact flags at the last step start (0/1),
RK4 steps integrated (the lane's clock is ``steps * dt``), touchdown counts, the time (s)
and ankle x (m) of the last touchdown per side, double-support time (s), work
sum |torque x joint speed| dt (J), fell / diverged flags (0/1) and their times (s),
active (1 while the biped integrates)."""

_PARAMS = {"u0": P_U0, "u0_hip_right": P_U0_HIP_R, "u0_hip_left": P_U0_HIP_L}
_PARAMS.update({f"gain_{k + 1}": P_A + k for k in range(N_FEEDBACK_GAINS)})
_PARAMS.update({f"extra_{k + 1}": P_EXTRA + k for k in range(N_NEURONS)})
DRIVE_FIELDS = MappingProxyType(_PARAMS)
"""Parameter row of each input the higher center sets: tonic drive ``u0``, hip-only drives
``u0_hip_right`` / ``u0_hip_left`` (neurons 1-2 / 3-4), feedback gains ``gain_1..gain_8``
(a1..a8), extra neuron inputs ``extra_1..extra_12``."""

_PROBE = {f"torque_{j}": OBS_TORQUE + k for k, j in enumerate(
    ("hip_right", "hip_left", "knee_right", "knee_left", "ankle_right", "ankle_left"))}
_PROBE.update({f"ground_{j}": OBS_GROUND + k
               for k, j in enumerate(("fx_right", "fy_right", "fx_left", "fy_left"))})
_PROBE.update({"gate_right": OBS_GATE_R, "gate_left": OBS_GATE_L, "ankle_x_right": OBS_ANKLE,
               "ankle_y_right": OBS_ANKLE + 1, "ankle_x_left": OBS_ANKLE + 2, "ankle_y_left": OBS_ANKLE + 3,
               "contact_right": OBS_CONTACT_R, "contact_left": OBS_CONTACT_L})
PROBE_FIELDS = MappingProxyType(_PROBE)
"""Row of each observable of ``BipedBatch.probe`` / a recording's ``obs``: joint torques
(N m), ground forces (N), ankle load gates (0/1), ankle positions (m), contacts (0/1)."""


def perturb_link_angles(states: np.ndarray, delta: np.ndarray) -> None:
    """Add ``delta (..., 4)`` (rad, ``LINKS`` order) to the link angles of state vectors
    ``states (..., 36)`` in place (the envs' ``init_noise``)."""
    states[..., _LINK_ROWS] += delta
