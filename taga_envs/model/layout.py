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

LANES = 8
"""Bipeds per block (one AVX-512 vector of float64)."""

# --- state -------------------------------------------------------------------------
N_Q = 6
N_NEURONS = 12
STATE_HIP_X = 0
STATE_HIP_Y = 1
STATE_THIGH_R = 2
STATE_SHANK_R = 3
STATE_THIGH_L = 4
STATE_SHANK_L = 5
STATE_VEL = 6
STATE_U = 12
STATE_V = 24
N_STATE = 36

# --- auxiliary per-lane state (persistent between calls) ---------------------------
AUX_REST_X_R = 0
AUX_REST_Y_R = 1
AUX_REST_X_L = 2
AUX_REST_Y_L = 3
AUX_CONTACT_R = 4  # contact flag at the start of the last step
AUX_CONTACT_L = 5
AUX_STEPS = 6  # steps integrated by this lane; its time is AUX_STEPS * dt (exact grid)
AUX_TD_COUNT_R = 7  # number of touchdowns so far
AUX_TD_COUNT_L = 8
AUX_TD_TIME_R = 9  # time of the last touchdown (s)
AUX_TD_TIME_L = 10
AUX_TD_X_R = 11  # ankle x at the last touchdown (m)
AUX_TD_X_L = 12
AUX_DOUBLE_SUPPORT = 13  # accumulated time with both ankles in contact (s)
AUX_WORK = 14  # accumulated sum |torque * joint speed| dt (J)
AUX_FELL = 15
AUX_FALL_TIME = 16
AUX_DIVERGED = 17
AUX_DIVERGE_TIME = 18
AUX_ACTIVE = 19  # 1 while the lane integrates; 0 once it fell (if frozen) or diverged
N_AUX = 20

# --- parameters (per lane, read-only inside the kernel) ----------------------------
P_M = 0
P_M1 = 1
P_M2 = 2
P_L1 = 3
P_L2 = 4
P_G = 5
P_MT = 6
P_KA = 7
P_KB = 8
P_JA = 9
P_JB = 10
P_KC = 11
P_B1 = 12
P_B2 = 13
P_KK = 14
P_BK = 15
P_KG = 16
P_BG = 17
# Inverse time constants (1/s): the kernel multiplies instead of dividing.
P_INV_TAU_HIP = 18
P_INV_TAUP_HIP = 19
P_INV_TAU_DISTAL = 20
P_INV_TAUP_DISTAL = 21
P_BETA = 22
P_W_FE = 23
P_W_LR = 24
P_W_HD = 25
P_PHF = 26
P_PHE = 27
P_PKF = 28
P_PKE = 29
P_PAF = 30
P_PAE = 31
P_A = 32  # a1..a8 at rows 32..39
P_U0 = 40
P_U0_HIP_R = 41
P_U0_HIP_L = 42
P_EXTRA = 43  # extra input per neuron, rows 43..54
N_PUSH = 4
P_PUSH = 55  # N_PUSH windows of (force_x, force_y, t_on, t_off), rows 55..70
P_TERRAIN_H0 = 71
P_TERRAIN_S0 = 72
N_RAMP = 4  # slope changes per terrain: a hill takes 3
P_RAMP_X = 73  # rows 73..76
P_RAMP_DS = 77  # rows 77..80
P_TABLE_OFFSET = 81
P_TABLE_N = 82
P_TABLE_X0 = 83
P_TABLE_INV_DX = 84
P_FALL_HEIGHT = 85
P_FREEZE_ON_FALL = 86
N_PARAM = 87

# --- per-lane observables written by the kernel's probe ----------------------------
OBS_TORQUE = 0  # hip R, hip L, knee R, knee L, ankle R, ankle L (N m), rows 0..5
OBS_GROUND = 6  # Fx R, Fy R, Fx L, Fy L (N), rows 6..9
OBS_GATE_R = 10  # h(Fg2): right ankle load gate (0/1)
OBS_GATE_L = 11
OBS_ANKLE = 12  # x R, y R, x L, y L (m), rows 12..15
OBS_CONTACT_R = 16  # y_ankle < terrain(x_ankle)
OBS_CONTACT_L = 17
N_OBS = 18
