"""Memory layout of the batched kernel: row indices into the per-block arrays.

The kernel stores N bipeds in blocks of ``LANES`` lanes. Every per-biped quantity is a
*row* of ``LANES`` contiguous float64 values inside a block, so that the lane loop in
the kernel reads and writes unit-stride memory at compile-time-constant offsets, which
is what lets LLVM vectorize it. Padding lanes of the last block are inactive copies.

State rows (``STATE_*``), the paper's names in brackets:

=====  ============================  ===========================================
row    name                          meaning (unit)
=====  ============================  ===========================================
0, 1   hip_x, hip_y  [x1, x2]        hip / head point mass position (m)
2      thigh_angle_right  [x5]       right thigh angle (rad), pi/2 = hanging down
3      shank_angle_right  [x11]      right shank angle (rad)
4      thigh_angle_left   [x8]       left thigh angle (rad)
5      shank_angle_left   [x14]      left shank angle (rad)
6-11   time derivatives of rows 0-5  (m/s, rad/s)
12-23  u_1 .. u_12                   neuron inner states
24-35  v_1 .. v_12                   neuron adaptation states
=====  ============================  ===========================================
"""

from __future__ import annotations

# The constants live in ``kernel`` (numba caches a compiled function keyed on its own
# source file, so they must be defined there); this module names them for readers.
from .kernel import (  # noqa: F401
    AUX_ACTIVE,
    AUX_CONTACT_L,
    AUX_CONTACT_R,
    AUX_DIVERGE_TIME,
    AUX_DIVERGED,
    AUX_DOUBLE_SUPPORT,
    AUX_FALL_TIME,
    AUX_FELL,
    AUX_REST_X_L,
    AUX_REST_X_R,
    AUX_REST_Y_L,
    AUX_REST_Y_R,
    AUX_STEPS,
    AUX_TD_COUNT_L,
    AUX_TD_COUNT_R,
    AUX_TD_TIME_L,
    AUX_TD_TIME_R,
    AUX_TD_X_L,
    AUX_TD_X_R,
    AUX_WORK,
    LANES,
    N_AUX,
    N_NEURONS,
    N_OBS,
    N_PARAM,
    N_PUSH,
    N_Q,
    N_RAMP,
    N_STATE,
    OBS_ANKLE,
    OBS_CONTACT_L,
    OBS_CONTACT_R,
    OBS_GATE_L,
    OBS_GATE_R,
    OBS_GROUND,
    OBS_TORQUE,
    P_A,
    P_B1,
    P_B2,
    P_BETA,
    P_BG,
    P_BK,
    P_EXTRA,
    P_FALL_HEIGHT,
    P_FREEZE_ON_FALL,
    P_G,
    P_INV_TAU_DISTAL,
    P_INV_TAU_HIP,
    P_INV_TAUP_DISTAL,
    P_INV_TAUP_HIP,
    P_JA,
    P_JB,
    P_KA,
    P_KB,
    P_KC,
    P_KG,
    P_KK,
    P_L1,
    P_L2,
    P_M,
    P_M1,
    P_M2,
    P_MT,
    P_PAE,
    P_PAF,
    P_PHE,
    P_PHF,
    P_PKE,
    P_PKF,
    P_PUSH,
    P_RAMP_DS,
    P_RAMP_X,
    P_TABLE_INV_DX,
    P_TABLE_N,
    P_TABLE_OFFSET,
    P_TABLE_X0,
    P_TERRAIN_H0,
    P_TERRAIN_S0,
    P_U0,
    P_U0_HIP_L,
    P_U0_HIP_R,
    P_W_FE,
    P_W_HD,
    P_W_LR,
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
