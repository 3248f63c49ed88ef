"""The batched Taga biped kernel: derivative, RK4 and semi-implicit steps, ground and
events (numba).

This is the only hot code of the project. It integrates N independent bipeds in the
6-generalized-coordinate form of docs/model.md (hip x, hip y, four link angles:
joints hold by construction), plus the 12-neuron rhythm generator, at a fixed step:
classic RK4 (the reference), or semi-implicit Euler with the stiff knee-stop and ground
dampers implicit (``_semi_implicit_block``), whose step is bounded by accuracy instead
of RK4's stability edge near 3e-4 s.

Inside this module the paper's names are used; the table maps them:

==========  =========================  ==========================================
kernel      paper                      meaning
==========  =========================  ==========================================
X, Y        x1, x2                     hip position (m)
aR, aL      x5, x8                     thigh angles right / left (rad)
bR, bL      x11, x14                   shank angles right / left (rad)
y0..y11     y1..y12                    neuron outputs (0-based here)
FxR, FyR    Fg1, Fg2                   right ground force (N)
FxL, FyL    Fg3, Fg4                   left ground force (N)
sR, sL      h(Fg2), h(Fg4)             ankle load gates
==========  =========================  ==========================================

Why the code looks the way it does:

* Bipeds are stored in blocks of ``LANES`` lanes (see ``layout``); each block is copied
  into a workspace so every lane loop touches one array at constant offsets. LLVM can
  then prove the loads and stores do not alias and vectorizes the loop. The workspace
  is the caller's (one per thread, kept with the batch), so a call allocates nothing.
* No branches in the lane loop: contact, knee stop and the gates are selects, and
  sin/cos are a range-reduced polynomial (fdlibm's kernels) that vectorizes, accurate
  to about 1e-16 over the angles that occur.
* No fast-math in RK4: the vectorized lanes and the scalar remainder perform the same
  IEEE operations, so a biped gives bit-identical results alone or in any batch, and
  the pure-Python path (NUMBA_DISABLE_JIT=1) gives the same numbers. The semi-implicit
  step keeps that rule too: fusing its multiplies and adds (``fastmath={"contract"}``)
  measured 17 % faster, but which operations LLVM fuses depends on the
  CPU it compiles for, and its golden digests must hold on every machine.
* The physics compiled once. numba links a callee's optimized LLVM module into every
  caller and optimizes and code-generates it again there, and its ``inline="always"``
  copies and re-types the callee's IR at every call site, so code inlined into several
  entry points is compiled several times. ``_derivative_block`` (the lane loop over the
  derivative) is therefore a function of its own, specialized on the constant
  ``first`` (two compilations: a step's first evaluation with its bookkeeping, and the
  other three), called from every RK4 stage and probe of the single entry point
  ``run_blocks``; the semi-implicit lane loop, ``_semi_implicit_block``, is the third
  compilation of the physics. Threads for large batches call the same entry point on
  disjoint blocks (``nogil``) instead of a second, ``parallel=True`` compilation.
"""

from __future__ import annotations

import math

import numpy as np
from numba import literally, njit

from ._noalias import NoAliasCompiler

# ---- memory layout (documented in ``layout``; defined here so that editing it
# invalidates numba's on-disk cache of this file, which keys on this file alone) ----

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

L = LANES
HALF_PI = 0.5 * math.pi
DIVERGENCE_BOUND = 1.0e6
"""A position, angle or neural state beyond this magnitude counts as diverged."""
VELOCITY_BOUND = 1.0e3
"""A velocity beyond this (m/s or rad/s) counts as diverged: a walking biped stays
below about 30; an integration that blew up passes it within a few steps."""

# Workspace rows (units of LANES values): state at step start, stage input, stage
# derivative, RK4 accumulator, external force, parameters, auxiliaries, observables of
# the last derivative evaluation, and where a probe saves the force and auxiliary rows
# it must leave as they were.
W_S = 0
W_Y = W_S + N_STATE
W_K = W_Y + N_STATE
W_ACC = W_K + N_STATE
W_F = W_ACC + N_STATE
W_P = W_F + 2
W_A = W_P + N_PARAM
W_O = W_A + N_AUX
W_SAVE = W_O + N_OBS
W_ROWS = W_SAVE + 2 + N_AUX
WORKSPACE_SIZE = W_ROWS * L
"""Floats in one workspace: each thread that runs ``run_blocks`` needs its own."""

# The ramp and push sums below are written out for these counts.
assert N_RAMP == 4 and N_PUSH == 4

_JIT = dict(cache=True, nogil=True, error_model="numpy", boundscheck=False, fastmath=False)
# ``fastmath=False`` stated, not defaulted: numba compiles a callee with its first caller's
# fast-math flags unless the callee sets its own, and that one compilation then serves
# every caller, so a caller that asked for fast math would change RK4's sin/cos bits.

# fdlibm __kernel_sin / __kernel_cos coefficients on [-pi/4, pi/4].
_S1 = -1.66666666666666324348e-01
_S2 = 8.33333333332248946124e-03
_S3 = -1.98412698298579493134e-04
_S4 = 2.75573137070700676789e-06
_S5 = -2.50507602534068634195e-08
_S6 = 1.58969099521155010221e-10
_C1 = 4.16666666666666019037e-02
_C2 = -1.38888888888741095749e-03
_C3 = 2.48015872894767294178e-05
_C4 = -2.75573143513906633035e-07
_C5 = 2.08757232129817482790e-09
_C6 = -1.13596475577881948265e-11
_TWO_OVER_PI = 6.36619772367581382433e-01
_PIO2_HI = 1.57079632673412561417e00  # first 33 bits of pi/2
_PIO2_LO = 6.07710050650619224932e-11  # pi/2 - _PIO2_HI


@njit(**_JIT)
def sincos(x: float) -> tuple[float, float]:
    """sin(x), cos(x) without a libm call, so that loops over it vectorize.

    Cody-Waite reduction by pi/2 then fdlibm's polynomials; error about 1 ulp for
    |x| < 1e5 rad (the kernel flags divergence long before angles grow that far).
    """
    k = math.floor(x * _TWO_OVER_PI + 0.5)
    r = (x - k * _PIO2_HI) - k * _PIO2_LO
    z = r * r
    s = r + z * r * (_S1 + z * (_S2 + z * (_S3 + z * (_S4 + z * (_S5 + z * _S6)))))
    c = 1.0 - 0.5 * z + z * z * (_C1 + z * (_C2 + z * (_C3 + z * (_C4 + z * (_C5 + z * _C6)))))
    q = np.int64(k) & 3
    swap = (q & 1) == 1
    sv = c if swap else s
    cv = s if swap else c
    sin_neg = (q & 2) == 2
    cos_neg = ((q + 1) & 2) == 2
    return (-sv if sin_neg else sv), (-cv if cos_neg else cv)


@njit(**_JIT)
def _relu(x: float) -> float:
    return x if x > 0.0 else 0.0


@njit(**_JIT)
def _step(x: float) -> float:
    return 1.0 if x > 0.0 else 0.0


@njit(**_JIT)
def _ramp(ws: np.ndarray, p: int, k: int, x: float) -> tuple[float, float]:
    ds = ws[p + (P_RAMP_DS + k) * L]
    d = x - ws[p + (P_RAMP_X + k) * L]
    return ds * _relu(d), ds * _step(d)


@njit(inline="always", **_JIT)
def terrain_lane(ws: np.ndarray, l: int, x: float, tables: np.ndarray) -> tuple[float, float]:
    """Terrain height (m) and slope (dy/dx) at ``x`` for lane ``l`` of a workspace.

    Height = h0 + s0 x + sum_k ds_k max(0, x - x_k) + table(x): a continuous
    piecewise-linear profile (flat, slopes, hills, composites) plus a linearly
    interpolated sampled profile (sinusoid, irregular), clamped at the table's ends.
    """
    p = W_P * L + l
    height = ws[p + P_TERRAIN_H0 * L] + ws[p + P_TERRAIN_S0 * L] * x
    slope = ws[p + P_TERRAIN_S0 * L]
    # Written out: an inner loop here would stop LLVM vectorizing the lane loop.
    h0, s0 = _ramp(ws, p, 0, x)
    h1, s1 = _ramp(ws, p, 1, x)
    h2, s2 = _ramp(ws, p, 2, x)
    h3, s3 = _ramp(ws, p, 3, x)
    height += (h0 + h1) + (h2 + h3)
    slope += (s0 + s1) + (s2 + s3)
    n = ws[p + P_TABLE_N * L]
    raw = (x - ws[p + P_TABLE_X0 * L]) * ws[p + P_TABLE_INV_DX * L]
    top = n - 1.0
    inside = 1.0 if (raw > 0.0) & (raw < top) else 0.0
    s = raw if raw > 0.0 else 0.0
    s = s if s < top else top
    i = math.floor(s)
    i = i if i < top - 1.0 else top - 1.0
    f = s - i
    j = np.int64(ws[p + P_TABLE_OFFSET * L]) + np.int64(i)
    h0 = tables[j]
    h1 = tables[j + 1]
    height += h0 + f * (h1 - h0)
    slope += (h1 - h0) * ws[p + P_TABLE_INV_DX * L] * inside
    return height, slope


# ---- the derivative, in the order the physics is computed ----------------------------
# Each helper is inlined into the one lane loop of ``_derivative_block``, so the lane
# loop stays a single straight-line body that LLVM vectorizes; the expressions are the
# model's (docs/model.md), written in the operation order that fixes every result bit.


@njit(inline="always", **_JIT)
def _link_trig(ws: np.ndarray, y: int):
    """sin and cos of the four link angles of the state at flat offset ``y``."""
    saR, caR = sincos(ws[y + 2 * L])
    sbR, cbR = sincos(ws[y + 3 * L])
    saL, caL = sincos(ws[y + 4 * L])
    sbL, cbL = sincos(ws[y + 5 * L])
    return saR, caR, sbR, cbR, saL, caL, sbL, cbL


@njit(inline="always", **_JIT)
def _ankle_positions(X, Y, l1, l2, saR, caR, sbR, cbR, saL, caL, sbL, cbL):
    """Ankle positions (m) from the hip and the link angles."""
    xR = X + l1 * caR + l2 * cbR
    yR = Y - l1 * saR - l2 * sbR
    xL = X + l1 * caL + l2 * cbL
    yL = Y - l1 * saL - l2 * sbL
    return xR, yR, xL, yL


@njit(inline="always", **_JIT)
def _contacts(ws, l, tables, xR, yR, xL, yL):
    """Contact flags (1.0 / 0.0): an ankle below the terrain touches it."""
    gR, _ = terrain_lane(ws, l, xR, tables)
    gL, _ = terrain_lane(ws, l, xL, tables)
    cR = 1.0 if yR < gR else 0.0
    cL = 1.0 if yL < gL else 0.0
    return cR, cL


@njit(inline="always", **_JIT)
def _ground_forces(ws, a, kg, bg, cR, cL, xR, yR, xL, yL, xRd, yRd, xLd, yLd):
    """Ground reaction (N): spring-damper to the rest point while in contact."""
    FxR = cR * (-kg * (xR - ws[a + AUX_REST_X_R * L]) - bg * xRd)
    FyR = cR * (-kg * (yR - ws[a + AUX_REST_Y_R * L]) + bg * _relu(-yRd))
    FxL = cL * (-kg * (xL - ws[a + AUX_REST_X_L * L]) - bg * xLd)
    FyL = cL * (-kg * (yL - ws[a + AUX_REST_Y_L * L]) + bg * _relu(-yLd))
    return FxR, FyR, FxL, FyL


@njit(inline="always", **_JIT)
def _neural_outputs(ws, n):
    """Outputs y = max(0, u) of the 12 neurons whose inner states start at offset ``n``."""
    return (_relu(ws[n]), _relu(ws[n + 1 * L]), _relu(ws[n + 2 * L]), _relu(ws[n + 3 * L]),
            _relu(ws[n + 4 * L]), _relu(ws[n + 5 * L]), _relu(ws[n + 6 * L]), _relu(ws[n + 7 * L]),
            _relu(ws[n + 8 * L]), _relu(ws[n + 9 * L]), _relu(ws[n + 10 * L]), _relu(ws[n + 11 * L]))


@njit(inline="always", **_JIT)
def _neural_derivative(ws, p, n, v, k, ys, aR, bR, aL, bL, bRd, bLd, sR, sL):
    """du/dt, dv/dt of the rhythm generator (docs/model.md) into the rows at ``k``:
    mutual inhibition, tonic drive, sensory feedback a1-a8, adaptation."""
    y0, y1, y2, y3, y4, y5, y6, y7, y8, y9, y10, y11 = ys
    a1 = ws[p + (P_A + 0) * L]
    a2 = ws[p + (P_A + 1) * L]
    a3 = ws[p + (P_A + 2) * L]
    a4 = ws[p + (P_A + 3) * L]
    a5 = ws[p + (P_A + 4) * L]
    a6 = ws[p + (P_A + 5) * L]
    a7 = ws[p + (P_A + 6) * L]
    a8 = ws[p + (P_A + 7) * L]
    feed_hip_r = a1 * (aR - HALF_PI) - a2 * (aL - HALF_PI) + a3 * (bR - HALF_PI) * sR + a4 * sL
    feed_hip_l = a1 * (aL - HALF_PI) - a2 * (aR - HALF_PI) + a3 * (bL - HALF_PI) * sL + a4 * sR
    feed_knee_r = a5 * (HALF_PI - bL) * sL
    feed_knee_l = a5 * (HALF_PI - bR) * sR
    feed_ankle_r = a6 * (HALF_PI - bR) * sR + a7 * (HALF_PI - bL) * sL - a8 * bRd * sR
    feed_ankle_l = a6 * (HALF_PI - bL) * sL + a7 * (HALF_PI - bR) * sR - a8 * bLd * sL

    w_fe = ws[p + P_W_FE * L]
    w_lr = ws[p + P_W_LR * L]
    w_hd = ws[p + P_W_HD * L]
    beta = ws[p + P_BETA * L]
    u0 = ws[p + P_U0 * L]
    hip_r = u0 + ws[p + P_U0_HIP_R * L]
    hip_l = u0 + ws[p + P_U0_HIP_L * L]
    e = p + P_EXTRA * L
    syn0 = w_fe * y1 + w_lr * y2 + hip_r + feed_hip_r
    syn1 = w_fe * y0 + w_lr * y3 + hip_r - feed_hip_r
    syn2 = w_fe * y3 + w_lr * y0 + hip_l + feed_hip_l
    syn3 = w_fe * y2 + w_lr * y1 + hip_l - feed_hip_l
    syn4 = w_fe * y5 + u0 + feed_knee_r
    syn5 = w_fe * y4 + w_hd * (y0 + y1) + u0 - feed_knee_r
    syn6 = w_fe * y7 + u0 + feed_knee_l
    syn7 = w_fe * y6 + w_hd * (y2 + y3) + u0 - feed_knee_l
    syn8 = w_fe * y9 + u0 + feed_ankle_r
    syn9 = w_fe * y8 + w_hd * (y0 + y1) + u0 - feed_ankle_r
    syn10 = w_fe * y11 + u0 + feed_ankle_l
    syn11 = w_fe * y10 + w_hd * (y2 + y3) + u0 - feed_ankle_l

    inv_tau_h = ws[p + P_INV_TAU_HIP * L]
    inv_taup_h = ws[p + P_INV_TAUP_HIP * L]
    inv_tau_d = ws[p + P_INV_TAU_DISTAL * L]
    inv_taup_d = ws[p + P_INV_TAUP_DISTAL * L]
    ku = k + 12 * L
    kv = k + 24 * L
    ws[ku] = (-ws[n] + syn0 - beta * ws[v] + ws[e]) * inv_tau_h
    ws[ku + 1 * L] = (-ws[n + 1 * L] + syn1 - beta * ws[v + 1 * L] + ws[e + 1 * L]) * inv_tau_h
    ws[ku + 2 * L] = (-ws[n + 2 * L] + syn2 - beta * ws[v + 2 * L] + ws[e + 2 * L]) * inv_tau_h
    ws[ku + 3 * L] = (-ws[n + 3 * L] + syn3 - beta * ws[v + 3 * L] + ws[e + 3 * L]) * inv_tau_h
    ws[ku + 4 * L] = (-ws[n + 4 * L] + syn4 - beta * ws[v + 4 * L] + ws[e + 4 * L]) * inv_tau_d
    ws[ku + 5 * L] = (-ws[n + 5 * L] + syn5 - beta * ws[v + 5 * L] + ws[e + 5 * L]) * inv_tau_d
    ws[ku + 6 * L] = (-ws[n + 6 * L] + syn6 - beta * ws[v + 6 * L] + ws[e + 6 * L]) * inv_tau_d
    ws[ku + 7 * L] = (-ws[n + 7 * L] + syn7 - beta * ws[v + 7 * L] + ws[e + 7 * L]) * inv_tau_d
    ws[ku + 8 * L] = (-ws[n + 8 * L] + syn8 - beta * ws[v + 8 * L] + ws[e + 8 * L]) * inv_tau_d
    ws[ku + 9 * L] = (-ws[n + 9 * L] + syn9 - beta * ws[v + 9 * L] + ws[e + 9 * L]) * inv_tau_d
    ws[ku + 10 * L] = (-ws[n + 10 * L] + syn10 - beta * ws[v + 10 * L] + ws[e + 10 * L]) * inv_tau_d
    ws[ku + 11 * L] = (-ws[n + 11 * L] + syn11 - beta * ws[v + 11 * L] + ws[e + 11 * L]) * inv_tau_d
    ws[kv] = (y0 - ws[v]) * inv_taup_h
    ws[kv + 1 * L] = (y1 - ws[v + 1 * L]) * inv_taup_h
    ws[kv + 2 * L] = (y2 - ws[v + 2 * L]) * inv_taup_h
    ws[kv + 3 * L] = (y3 - ws[v + 3 * L]) * inv_taup_h
    ws[kv + 4 * L] = (y4 - ws[v + 4 * L]) * inv_taup_d
    ws[kv + 5 * L] = (y5 - ws[v + 5 * L]) * inv_taup_d
    ws[kv + 6 * L] = (y6 - ws[v + 6 * L]) * inv_taup_d
    ws[kv + 7 * L] = (y7 - ws[v + 7 * L]) * inv_taup_d
    ws[kv + 8 * L] = (y8 - ws[v + 8 * L]) * inv_taup_d
    ws[kv + 9 * L] = (y9 - ws[v + 9 * L]) * inv_taup_d
    ws[kv + 10 * L] = (y10 - ws[v + 10 * L]) * inv_taup_d
    ws[kv + 11 * L] = (y11 - ws[v + 11 * L]) * inv_taup_d


@njit(inline="always", **_JIT)
def _active_torques(ws, p, ys, sR, sL):
    """Joint torques (N m) of the rhythm generator: hips, knees, ankles (gated by load)."""
    y0, y1, y2, y3, y4, y5, y6, y7, y8, y9, y10, y11 = ys
    phf = ws[p + P_PHF * L]
    phe = ws[p + P_PHE * L]
    pkf = ws[p + P_PKF * L]
    pke = ws[p + P_PKE * L]
    paf = ws[p + P_PAF * L]
    pae = ws[p + P_PAE * L]
    TrhR = phe * y1 - phf * y0
    TrhL = phe * y3 - phf * y2
    TrkR = pke * y5 - pkf * y4
    TrkL = pke * y7 - pkf * y6
    TraR = (pae * y9 - paf * y8) * sR
    TraL = (pae * y11 - paf * y10) * sL
    return TrhR, TrhL, TrkR, TrkL, TraR, TraL


@njit(inline="always", **_JIT)
def _passive_torques(b1, b2, kk, bk, aR, bR, aL, bL, aRd, bRd, aLd, bLd):
    """Hip friction and knee damping with the knee stop (a one-sided spring-damper)."""
    ThR = b1 * abs(aR - HALF_PI) * aRd
    ThL = b1 * abs(aL - HALF_PI) * aLd
    kneeR = aR - bR
    kneeL = aL - bL
    TkR = b2 * (aRd - bRd) + _step(kneeR) * (kk * kneeR + bk * (aRd - bRd))
    TkL = b2 * (aLd - bLd) + _step(kneeL) * (kk * kneeL + bk * (aLd - bLd))
    return ThR, ThL, TkR, TkL


@njit(inline="always", **_JIT)
def _schur_solve(MT, KA, KB, JA, JB, KC, rVx, rVy, raR, rbR, raL, rbL, trig):
    """Accelerations from the appendix's mass matrix: eliminate each leg's 2x2 block
    (D^-1, coupling G = [KA u'(a), KB u'(b)]) and solve the 2x2 hip Schur complement.

    Returns hip (x, y) and link (thigh R, shank R, thigh L, shank L) accelerations."""
    saR, caR, sbR, cbR, saL, caL, sbL, cbL = trig
    cdR = caR * cbR + saR * sbR
    cdL = caL * cbL + saL * sbL
    cR_ = KC * cdR
    cL_ = KC * cdL
    idR = 1.0 / (JA * JB - cR_ * cR_)
    idL = 1.0 / (JA * JB - cL_ * cL_)
    d00R = JB * idR
    d11R = JA * idR
    d01R = -cR_ * idR
    d00L = JB * idL
    d11L = JA * idL
    d01L = -cL_ * idL
    gaxR = -KA * saR
    gayR = -KA * caR
    gbxR = -KB * sbR
    gbyR = -KB * cbR
    gaxL = -KA * saL
    gayL = -KA * caL
    gbxL = -KB * sbL
    gbyL = -KB * cbL
    waR = d00R * raR + d01R * rbR
    wbR = d01R * raR + d11R * rbR
    waL = d00L * raL + d01L * rbL
    wbL = d01L * raL + d11L * rbL
    Sxx = MT - (d00R * gaxR * gaxR + 2.0 * d01R * gaxR * gbxR + d11R * gbxR * gbxR)
    Sxx -= d00L * gaxL * gaxL + 2.0 * d01L * gaxL * gbxL + d11L * gbxL * gbxL
    Syy = MT - (d00R * gayR * gayR + 2.0 * d01R * gayR * gbyR + d11R * gbyR * gbyR)
    Syy -= d00L * gayL * gayL + 2.0 * d01L * gayL * gbyL + d11L * gbyL * gbyL
    Sxy = -(d00R * gaxR * gayR + d01R * (gaxR * gbyR + gbxR * gayR) + d11R * gbxR * gbyR)
    Sxy -= d00L * gaxL * gayL + d01L * (gaxL * gbyL + gbxL * gayL) + d11L * gbxL * gbyL
    bx = rVx - (gaxR * waR + gbxR * wbR) - (gaxL * waL + gbxL * wbL)
    by = rVy - (gayR * waR + gbyR * wbR) - (gayL * waL + gbyL * wbL)
    idS = 1.0 / (Sxx * Syy - Sxy * Sxy)
    Ax = (Syy * bx - Sxy * by) * idS
    Ay = (Sxx * by - Sxy * bx) * idS
    taR = raR - (gaxR * Ax + gayR * Ay)
    tbR = rbR - (gbxR * Ax + gbyR * Ay)
    taL = raL - (gaxL * Ax + gayL * Ay)
    tbL = rbL - (gbxL * Ax + gbyL * Ay)
    return (Ax, Ay, d00R * taR + d01R * tbR, d01R * taR + d11R * tbR,
            d00L * taL + d01L * tbL, d01L * taL + d11L * tbL)


@njit(inline="always", **_JIT)
def _leg_implicit(KA, KB, JA, JB, KC, l1, l2, dt, cx, cy, ck, sa, ca, sb, cb):
    """One leg's blocks of ``M + dt C`` (semi-implicit step): its hip coupling G' (rows
    x, y; columns thigh, shank) and the inverse of its 2x2 link block D'.

    C is the damping of the ankle's ground contact, ``cx`` and ``cy`` (N s/m, on the
    ankle velocity V + l1 u'(a) a' + l2 u'(b) b') and of the knee, ``ck`` (N m s/rad, on
    a' - b'): ``C = P^T diag(cx, cy) P + ck e e^T`` with P the ankle's velocity Jacobian
    and e = (0, 0, 1, -1); it keeps the legs coupled through the hip only."""
    gxa = -(KA + dt * cx * l1) * sa
    gxb = -(KB + dt * cx * l2) * sb
    gya = -(KA + dt * cy * l1) * ca
    gyb = -(KB + dt * cy * l2) * cb
    d00 = JA + dt * (l1 * l1 * (cx * sa * sa + cy * ca * ca) + ck)
    d01 = KC * (ca * cb + sa * sb) + dt * (l1 * l2 * (cx * sa * sb + cy * ca * cb) - ck)
    d11 = JB + dt * (l2 * l2 * (cx * sb * sb + cy * cb * cb) + ck)
    inv = 1.0 / (d00 * d11 - d01 * d01)
    return gxa, gxb, gya, gyb, d11 * inv, -d01 * inv, d00 * inv


@njit(inline="always", **_JIT)
def _implicit_solve(MT, KA, KB, JA, JB, KC, l1, l2, dt, cxR, cyR, ckR, cxL, cyL, ckL,
                    rVx, rVy, raR, rbR, raL, rbL, trig):
    """Accelerations ``(M + dt C)^-1 r`` of the semi-implicit step: the Schur complement of
    ``_schur_solve`` with each block augmented by the damping matrix C (``_leg_implicit``),
    ``r`` the generalized forces at the step start. With C = 0 it is ``_schur_solve``.

    Returns hip (x, y) and link (thigh R, shank R, thigh L, shank L) accelerations."""
    saR, caR, sbR, cbR, saL, caL, sbL, cbL = trig
    gxaR, gxbR, gyaR, gybR, i00R, i01R, i11R = _leg_implicit(KA, KB, JA, JB, KC, l1, l2, dt, cxR, cyR, ckR,
                                                             saR, caR, sbR, cbR)
    gxaL, gxbL, gyaL, gybL, i00L, i01L, i11L = _leg_implicit(KA, KB, JA, JB, KC, l1, l2, dt, cxL, cyL, ckL,
                                                             saL, caL, sbL, cbL)
    # W = G' D'^-1 per leg (rows x, y).
    wxaR = gxaR * i00R + gxbR * i01R
    wxbR = gxaR * i01R + gxbR * i11R
    wyaR = gyaR * i00R + gybR * i01R
    wybR = gyaR * i01R + gybR * i11R
    wxaL = gxaL * i00L + gxbL * i01L
    wxbL = gxaL * i01L + gxbL * i11L
    wyaL = gyaL * i00L + gybL * i01L
    wybL = gyaL * i01L + gybL * i11L
    Sxx = MT + dt * (cxR + cxL) - (wxaR * gxaR + wxbR * gxbR) - (wxaL * gxaL + wxbL * gxbL)
    Syy = MT + dt * (cyR + cyL) - (wyaR * gyaR + wybR * gybR) - (wyaL * gyaL + wybL * gybL)
    Sxy = -(wxaR * gyaR + wxbR * gybR) - (wxaL * gyaL + wxbL * gybL)
    bx = rVx - (wxaR * raR + wxbR * rbR) - (wxaL * raL + wxbL * rbL)
    by = rVy - (wyaR * raR + wybR * rbR) - (wyaL * raL + wybL * rbL)
    idS = 1.0 / (Sxx * Syy - Sxy * Sxy)
    Ax = (Syy * bx - Sxy * by) * idS
    Ay = (Sxx * by - Sxy * bx) * idS
    taR = raR - (gxaR * Ax + gyaR * Ay)
    tbR = rbR - (gxbR * Ax + gybR * Ay)
    taL = raL - (gxaL * Ax + gyaL * Ay)
    tbL = rbL - (gxbL * Ax + gybL * Ay)
    return (Ax, Ay, i00R * taR + i01R * tbR, i01R * taR + i11R * tbR,
            i00L * taL + i01L * tbL, i01L * taL + i11L * tbL)


@njit(inline="always", **_JIT)
def _lane_forces(ws, l, y, tables, first, observe, dt, accumulate):
    """Everything of lane ``l``'s dynamics but the mass-matrix solve, for the state at
    flat offset ``y``: the neural derivatives into rows ``W_K`` (12-35), with ``first``
    the once-per-step bookkeeping of ``_begin_step`` (with the ankles computed anyway)
    and the step's metabolic work (weighted by ``accumulate``: 1, or 0 for a probe),
    with ``observe`` the observables (torques, ground forces, gates, ankles, contacts)
    into rows ``W_O``.

    Returns the six velocities, the link sin/cos, the six generalized forces (appendix,
    velocity-product terms and every damper at the current velocities included) and
    what the semi-implicit step needs to treat the stiff dampers implicitly: the contact
    flags and the ankles' vertical velocities."""
    p = W_P * L + l
    a = W_A * L + l
    X = ws[y]
    Y = ws[y + 1 * L]
    aR = ws[y + 2 * L]
    bR = ws[y + 3 * L]
    aL = ws[y + 4 * L]
    bL = ws[y + 5 * L]
    Xd = ws[y + 6 * L]
    Yd = ws[y + 7 * L]
    aRd = ws[y + 8 * L]
    bRd = ws[y + 9 * L]
    aLd = ws[y + 10 * L]
    bLd = ws[y + 11 * L]

    l1 = ws[p + P_L1 * L]
    l2 = ws[p + P_L2 * L]
    g = ws[p + P_G * L]
    MT = ws[p + P_MT * L]
    KA = ws[p + P_KA * L]
    KB = ws[p + P_KB * L]
    KC = ws[p + P_KC * L]

    trig = _link_trig(ws, y)
    saR, caR, sbR, cbR, saL, caL, sbL, cbL = trig
    xR, yR, xL, yL = _ankle_positions(X, Y, l1, l2, saR, caR, sbR, cbR, saL, caL, sbL, cbL)
    xRd = Xd - l1 * saR * aRd - l2 * sbR * bRd
    yRd = Yd - l1 * caR * aRd - l2 * cbR * bRd
    xLd = Xd - l1 * saL * aLd - l2 * sbL * bLd
    yLd = Yd - l1 * caL * aLd - l2 * cbL * bLd
    cR, cL = _contacts(ws, l, tables, xR, yR, xL, yL)
    if first:  # a constant at each call site: the branch folds away
        _begin_step(ws, l, tables, dt, accumulate, X, Y, xR, yR, xL, yL, cR, cL)
    FxR, FyR, FxL, FyL = _ground_forces(ws, a, ws[p + P_KG * L], ws[p + P_BG * L], cR, cL,
                                        xR, yR, xL, yL, xRd, yRd, xLd, yLd)
    sR = _step(FyR)
    sL = _step(FyL)

    k = W_K * L + l
    n = y + 12 * L
    ys = _neural_outputs(ws, n)
    _neural_derivative(ws, p, n, y + 24 * L, k, ys, aR, bR, aL, bL, bRd, bLd, sR, sL)
    TrhR, TrhL, TrkR, TrkL, TraR, TraL = _active_torques(ws, p, ys, sR, sL)
    ThR, ThL, TkR, TkL = _passive_torques(ws[p + P_B1 * L], ws[p + P_B2 * L], ws[p + P_KK * L],
                                          ws[p + P_BK * L], aR, bR, aL, bL, aRd, bRd, aLd, bLd)

    # Generalized forces (appendix), velocity-product terms included.
    fo = W_F * L + l
    rVx = ws[fo] + FxR + FxL + KA * (caR * aRd * aRd + caL * aLd * aLd)
    rVx += KB * (cbR * bRd * bRd + cbL * bLd * bLd)
    rVy = ws[fo + L] + FyR + FyL - MT * g - KA * (saR * aRd * aRd + saL * aLd * aLd)
    rVy -= KB * (sbR * bRd * bRd + sbL * bLd * bLd)
    # sin(a - b) from the angle-difference identity (no extra trig).
    sdR = saR * cbR - caR * sbR
    sdL = saL * cbL - caL * sbL
    raR = TrhR + TrkR - ThR - TkR + g * KA * caR + l1 * (-saR * FxR - caR * FyR) - KC * sdR * bRd * bRd
    rbR = -TrkR - TraR + TkR + g * KB * cbR + l2 * (-sbR * FxR - cbR * FyR) + KC * sdR * aRd * aRd
    raL = TrhL + TrkL - ThL - TkL + g * KA * caL + l1 * (-saL * FxL - caL * FyL) - KC * sdL * bLd * bLd
    rbL = -TrkL - TraL + TkL + g * KB * cbL + l2 * (-sbL * FxL - cbL * FyL) + KC * sdL * aLd * aLd
    if observe:  # observables for probes and records
        o = W_O * L + l
        ws[o + (OBS_TORQUE + 0) * L] = TrhR
        ws[o + (OBS_TORQUE + 1) * L] = TrhL
        ws[o + (OBS_TORQUE + 2) * L] = TrkR
        ws[o + (OBS_TORQUE + 3) * L] = TrkL
        ws[o + (OBS_TORQUE + 4) * L] = TraR
        ws[o + (OBS_TORQUE + 5) * L] = TraL
        ws[o + (OBS_GROUND + 0) * L] = FxR
        ws[o + (OBS_GROUND + 1) * L] = FyR
        ws[o + (OBS_GROUND + 2) * L] = FxL
        ws[o + (OBS_GROUND + 3) * L] = FyL
        ws[o + OBS_GATE_R * L] = sR
        ws[o + OBS_GATE_L * L] = sL
        ws[o + (OBS_ANKLE + 0) * L] = xR
        ws[o + (OBS_ANKLE + 1) * L] = yR
        ws[o + (OBS_ANKLE + 2) * L] = xL
        ws[o + (OBS_ANKLE + 3) * L] = yL
        ws[o + OBS_CONTACT_R * L] = cR
        ws[o + OBS_CONTACT_L * L] = cL
    if first:
        # Metabolic work: sum |torque x joint speed| at the step start (h = dt; 0: probe).
        power = (abs(TrhR * aRd) + abs(TrhL * aLd) + abs(TrkR * (aRd - bRd)) + abs(TrkL * (aLd - bLd))
                 + abs(TraR * bRd) + abs(TraL * bLd))
        ws[a + AUX_WORK * L] += accumulate * dt * power * ws[a + AUX_ACTIVE * L]
    return ((Xd, Yd, aRd, bRd, aLd, bLd), trig, (rVx, rVy, raR, rbR, raL, rbL), (cR, cL, yRd, yLd))


@njit(pipeline_class=NoAliasCompiler, **_JIT)
def _derivative_block(ws: np.ndarray, nl: int, tables: np.ndarray, first: bool, dt: float,
                      accumulate: float) -> None:
    """Derivative of the ``nl`` live lanes' state into rows ``W_K``: at rows ``W_Y`` (RK4
    stages 2-4), or with ``first`` at rows ``W_S``, a step's first evaluation, which also
    does the once-per-step bookkeeping, writes the observables into rows ``W_O`` and adds
    the step's work (``_lane_forces``).

    The physics, written once. ``first`` is compiled as a constant (``literally``): two
    specializations, each compiled once and called from every RK4 stage and probe of
    the entry point. Its lane loop is the loop LLVM vectorizes (the ``noalias`` pipeline
    lets it prove ``ws`` and ``tables`` apart)."""
    literally(first)
    yo = W_S if first else W_Y
    for l in range(nl):
        p = W_P * L + l
        velocities, trig, forces, _ = _lane_forces(ws, l, yo * L + l, tables, first, first, dt, accumulate)
        Xd, Yd, aRd, bRd, aLd, bLd = velocities
        rVx, rVy, raR, rbR, raL, rbL = forces
        Ax, Ay, aRdd, bRdd, aLdd, bLdd = _schur_solve(ws[p + P_MT * L], ws[p + P_KA * L], ws[p + P_KB * L],
                                                      ws[p + P_JA * L], ws[p + P_JB * L], ws[p + P_KC * L],
                                                      rVx, rVy, raR, rbR, raL, rbL, trig)
        k = W_K * L + l
        ws[k] = Xd
        ws[k + 1 * L] = Yd
        ws[k + 2 * L] = aRd
        ws[k + 3 * L] = bRd
        ws[k + 4 * L] = aLd
        ws[k + 5 * L] = bLd
        ws[k + 6 * L] = Ax
        ws[k + 7 * L] = Ay
        ws[k + 8 * L] = aRdd
        ws[k + 9 * L] = bRdd
        ws[k + 10 * L] = aLdd
        ws[k + 11 * L] = bLdd


@njit(**_JIT)
def _load_block(ws, state, params, aux, b):
    """Copy block ``b`` of the global arrays into a workspace."""
    s0 = b * N_STATE * L
    for i in range(N_STATE * L):
        ws[W_S * L + i] = state[s0 + i]
    p0 = b * N_PARAM * L
    for i in range(N_PARAM * L):
        ws[W_P * L + i] = params[p0 + i]
    a0 = b * N_AUX * L
    for i in range(N_AUX * L):
        ws[W_A * L + i] = aux[a0 + i]


@njit(**_JIT)
def _store_block(ws, state, aux, b):
    s0 = b * N_STATE * L
    for i in range(N_STATE * L):
        state[s0 + i] = ws[W_S * L + i]
    a0 = b * N_AUX * L
    for i in range(N_AUX * L):
        aux[a0 + i] = ws[W_A * L + i]


@njit(**_JIT)
def _push(ws: np.ndarray, p: int, w: int, t: float) -> tuple[float, float]:
    q = p + (P_PUSH + 4 * w) * L
    on = 1.0 if (t >= ws[q + 2 * L]) & (t < ws[q + 3 * L]) else 0.0
    return on * ws[q], on * ws[q + L]


@njit(inline="always", **_JIT)
def _begin_step(ws, l, tables, dt, accumulate, X, Y, xR, yR, xL, yL, cR, cL):
    """Once per step, from the state at its start (hip X, Y, ankles, contact flags):
    rest points, touchdown events, double support, push force, fall flag.
    ``accumulate`` (1 or 0) weighs the double-support increment (0 for a probe)."""
    a = W_A * L + l
    p = W_P * L + l
    t = ws[a + AUX_STEPS * L] * dt
    # An ankle above the terrain drags its rest point along; at touchdown it freezes.
    ws[a + AUX_REST_X_R * L] = ws[a + AUX_REST_X_R * L] if cR > 0.0 else xR
    ws[a + AUX_REST_Y_R * L] = ws[a + AUX_REST_Y_R * L] if cR > 0.0 else yR
    ws[a + AUX_REST_X_L * L] = ws[a + AUX_REST_X_L * L] if cL > 0.0 else xL
    ws[a + AUX_REST_Y_L * L] = ws[a + AUX_REST_Y_L * L] if cL > 0.0 else yL
    tdR = (cR > 0.0) & (ws[a + AUX_CONTACT_R * L] == 0.0)
    tdL = (cL > 0.0) & (ws[a + AUX_CONTACT_L * L] == 0.0)
    ws[a + AUX_TD_COUNT_R * L] += 1.0 if tdR else 0.0
    ws[a + AUX_TD_COUNT_L * L] += 1.0 if tdL else 0.0
    ws[a + AUX_TD_TIME_R * L] = t if tdR else ws[a + AUX_TD_TIME_R * L]
    ws[a + AUX_TD_TIME_L * L] = t if tdL else ws[a + AUX_TD_TIME_L * L]
    ws[a + AUX_TD_X_R * L] = xR if tdR else ws[a + AUX_TD_X_R * L]
    ws[a + AUX_TD_X_L * L] = xL if tdL else ws[a + AUX_TD_X_L * L]
    ws[a + AUX_CONTACT_R * L] = cR
    ws[a + AUX_CONTACT_L * L] = cL
    live = ws[a + AUX_ACTIVE * L]
    ws[a + AUX_DOUBLE_SUPPORT * L] += accumulate * dt * cR * cL * live

    fx0, fy0 = _push(ws, p, 0, t)
    fx1, fy1 = _push(ws, p, 1, t)
    fx2, fy2 = _push(ws, p, 2, t)
    fx3, fy3 = _push(ws, p, 3, t)
    fx = (fx0 + fx1) + (fx2 + fx3)
    fy = (fy0 + fy1) + (fy2 + fy3)
    ws[W_F * L + l] = fx
    ws[W_F * L + L + l] = fy

    hip_ground, _ = terrain_lane(ws, l, X, tables)
    fell_now = (Y - hip_ground) < ws[p + P_FALL_HEIGHT * L]
    first = fell_now & (ws[a + AUX_FELL * L] == 0.0)
    ws[a + AUX_FALL_TIME * L] = t if first else ws[a + AUX_FALL_TIME * L]
    ws[a + AUX_FELL * L] = 1.0 if fell_now else ws[a + AUX_FELL * L]
    frozen = fell_now & (ws[p + P_FREEZE_ON_FALL * L] > 0.0)
    ws[a + AUX_ACTIVE * L] = 0.0 if frozen else ws[a + AUX_ACTIVE * L]


# ---- RK4 bookkeeping: one pass over the lanes per stage ------------------------------
# A lone biped takes straight scalar code for lane 0, the 36 state rows written out (six
# calls of six rows; the helpers are plain functions, which LLVM inlines: numba's own
# ``inline="always"`` would copy and re-type each of the hundreds of calls, minutes of
# compilation). Any other block runs all ``LANES`` lanes, in loops of constant length
# over the rows' contiguous values, which LLVM vectorizes whole. The loops they replace,
# 36 loops over ``width`` lanes per stage, spent more on their set-up (and, their bound
# known to be at most 8, on masked loads and stores) than on the arithmetic. A padding
# lane's ACC and Y rows are scratch, and ``_accept_lane`` never takes its step.
# Measured (2-core AMD EPYC, thread CPU time, best of 15, ns per biped-step of RK4):
#
#   bookkeeping                       1 biped   8 bipeds
#   36 loops over the lanes/stage       1007        480
#   one pass per stage (this)            903        416


@njit(**_JIT)
def _stage_row(ws, j, h, first):
    """ACC (+)= weight * K and Y = S + h * K at flat offset ``j`` (row * LANES + lane)."""
    kv = ws[W_K * L + j]
    if first:  # a constant at each call site
        ws[W_ACC * L + j] = kv
    else:
        ws[W_ACC * L + j] += 2.0 * kv
    ws[W_Y * L + j] = ws[W_S * L + j] + h * kv


@njit(**_JIT)
def _stage_rows(ws, j, h, first):
    """``_stage_row`` of six consecutive rows from offset ``j``."""
    _stage_row(ws, j, h, first)
    _stage_row(ws, j + L, h, first)
    _stage_row(ws, j + 2 * L, h, first)
    _stage_row(ws, j + 3 * L, h, first)
    _stage_row(ws, j + 4 * L, h, first)
    _stage_row(ws, j + 5 * L, h, first)


@njit(**_JIT)
def _stage_lane(ws, l, h, first):
    """``_stage_row`` of all 36 rows of lane ``l``."""
    _stage_rows(ws, l, h, first)
    _stage_rows(ws, l + 6 * L, h, first)
    _stage_rows(ws, l + 12 * L, h, first)
    _stage_rows(ws, l + 18 * L, h, first)
    _stage_rows(ws, l + 24 * L, h, first)
    _stage_rows(ws, l + 30 * L, h, first)


@njit(inline="always", **_JIT)
def _rk_stage_update(ws, width, h, first):
    """ACC (+)= weight * K and Y = S + h * K for every state row of the block's lanes."""
    if width == 1:
        _stage_lane(ws, 0, h, first)
        return
    for i in range(N_STATE * L):
        kv = ws[W_K * L + i]
        if first:
            ws[W_ACC * L + i] = kv
        else:
            ws[W_ACC * L + i] += 2.0 * kv
        ws[W_Y * L + i] = ws[W_S * L + i] + h * kv


@njit(**_JIT)
def _candidate_row(ws, j, sixth):
    """RK4's candidate Y = S + dt/6 (ACC + K) at offset ``j``."""
    ws[W_Y * L + j] = ws[W_S * L + j] + sixth * (ws[W_ACC * L + j] + ws[W_K * L + j])


@njit(**_JIT)
def _candidate_rows(ws, j, sixth):
    _candidate_row(ws, j, sixth)
    _candidate_row(ws, j + L, sixth)
    _candidate_row(ws, j + 2 * L, sixth)
    _candidate_row(ws, j + 3 * L, sixth)
    _candidate_row(ws, j + 4 * L, sixth)
    _candidate_row(ws, j + 5 * L, sixth)


@njit(**_JIT)
def _euler_row(ws, j, dt):
    """Explicit Euler's candidate Y = S + dt K at offset ``j``."""
    ws[W_Y * L + j] = ws[W_S * L + j] + dt * ws[W_K * L + j]


@njit(**_JIT)
def _euler_rows(ws, j, dt):
    _euler_row(ws, j, dt)
    _euler_row(ws, j + L, dt)
    _euler_row(ws, j + 2 * L, dt)
    _euler_row(ws, j + 3 * L, dt)
    _euler_row(ws, j + 4 * L, dt)
    _euler_row(ws, j + 5 * L, dt)


@njit(**_JIT)
def _bounded(ws, j, bound):
    """Whether the candidate at offset ``j`` is within ``bound`` (False for NaN too)."""
    return abs(ws[W_Y * L + j]) < bound


@njit(**_JIT)
def _bounded_rows(ws, j, bound):
    return (_bounded(ws, j, bound) & _bounded(ws, j + L, bound) & _bounded(ws, j + 2 * L, bound)
            & _bounded(ws, j + 3 * L, bound) & _bounded(ws, j + 4 * L, bound) & _bounded(ws, j + 5 * L, bound))


@njit(**_JIT)
def _take_row(ws, j, accept):
    ws[W_S * L + j] = ws[W_Y * L + j] if accept else ws[W_S * L + j]


@njit(**_JIT)
def _take_rows(ws, j, accept):
    """S = Y (if ``accept``) for six consecutive rows from offset ``j``."""
    _take_row(ws, j, accept)
    _take_row(ws, j + L, accept)
    _take_row(ws, j + 2 * L, accept)
    _take_row(ws, j + 3 * L, accept)
    _take_row(ws, j + 4 * L, accept)
    _take_row(ws, j + 5 * L, accept)


@njit(**_JIT)
def _accept_lane(ws, l, width, ok, dt):
    """Lane ``l``'s bookkeeping once its candidate state was checked (``ok``): a live lane
    whose candidate is not finite and bounded is flagged diverged and stops; an accepted
    step counts; a lane past ``width`` (padding) is never live. Returns whether the
    candidate is taken."""
    a = W_A * L + l
    live = (ws[a + AUX_ACTIVE * L] > 0.0) & (l < width)
    t = ws[a + AUX_STEPS * L] * dt
    first_bad = live & (not ok)
    ws[a + AUX_DIVERGED * L] = 1.0 if first_bad else ws[a + AUX_DIVERGED * L]
    ws[a + AUX_DIVERGE_TIME * L] = t if first_bad else ws[a + AUX_DIVERGE_TIME * L]
    accept = live & ok
    ws[a + AUX_ACTIVE * L] = 1.0 if accept else (0.0 if l < width else ws[a + AUX_ACTIVE * L])
    ws[a + AUX_STEPS * L] += 1.0 if accept else 0.0
    return accept


@njit(**_JIT)
def _commit_lane_zero(ws, dt):
    """``_commit`` of a lone biped: lane 0, rows written out."""
    ok = (_bounded_rows(ws, 0, DIVERGENCE_BOUND) & _bounded_rows(ws, 6 * L, VELOCITY_BOUND)
          & _bounded_rows(ws, 12 * L, DIVERGENCE_BOUND) & _bounded_rows(ws, 18 * L, DIVERGENCE_BOUND)
          & _bounded_rows(ws, 24 * L, DIVERGENCE_BOUND) & _bounded_rows(ws, 30 * L, DIVERGENCE_BOUND))
    accept = _accept_lane(ws, 0, 1, ok, dt)
    _take_rows(ws, 0, accept)
    _take_rows(ws, 6 * L, accept)
    _take_rows(ws, 12 * L, accept)
    _take_rows(ws, 18 * L, accept)
    _take_rows(ws, 24 * L, accept)
    _take_rows(ws, 30 * L, accept)


@njit(inline="always", **_JIT)
def _commit(ws, width, dt):
    """The step's end for the block's lanes: S = the candidate state (rows ``W_Y``) for
    each live lane whose candidate is finite and bounded; the others keep S (frozen), a
    live one flagged diverged. Positions, angles and neural states are bounded by
    ``DIVERGENCE_BOUND``, velocities (rows 6-11) by ``VELOCITY_BOUND``."""
    if width == 1:
        _commit_lane_zero(ws, dt)
        return
    ok = W_SAVE * L  # a row of per-lane flags (the probe's save area is free here)
    for l in range(L):
        ws[ok + l] = 1.0
    for i in range(N_STATE):
        bound = VELOCITY_BOUND if (i >= 6) & (i < 12) else DIVERGENCE_BOUND
        for l in range(L):
            ws[ok + l] = ws[ok + l] if abs(ws[(W_Y + i) * L + l]) < bound else 0.0  # NaN: not ok
    for l in range(L):
        ws[ok + l] = 1.0 if _accept_lane(ws, l, width, ws[ok + l] > 0.0, dt) else 0.0
    for i in range(N_STATE):
        for l in range(L):
            j = i * L + l
            ws[W_S * L + j] = ws[W_Y * L + j] if ws[ok + l] > 0.0 else ws[W_S * L + j]


@njit(inline="always", **_JIT)
def _rk_finish(ws, width, dt):
    """The RK4 step's candidate S + dt/6 (ACC + k4), then ``_commit``."""
    sixth = dt / 6.0
    if width == 1:
        for r in range(0, N_STATE, 6):
            _candidate_rows(ws, r * L, sixth)
    else:
        for i in range(N_STATE * L):
            ws[W_Y * L + i] = ws[W_S * L + i] + sixth * (ws[W_ACC * L + i] + ws[W_K * L + i])
    _commit(ws, width, dt)


# ---- the semi-implicit step -------------------------------------------------------------


@njit(pipeline_class=NoAliasCompiler, **_JIT)
def _semi_implicit_block(ws: np.ndarray, nl: int, tables: np.ndarray, dt: float) -> None:
    """Candidate mechanical state of one semi-implicit Euler step of ``dt`` s into rows
    ``W_Y`` 0-11 and the neural derivatives into rows ``W_K`` 12-35, for the ``nl`` live
    lanes, in one pass (``_si_finish`` completes the step).

    Velocities from ``(M + dt C) (v' - v) = dt r(q, v)``: the knee dampers (b2 and the
    knee stop's bk) and the ground dampers (bg; the vertical one while the ankle moves
    down) are implicit, through C; everything else, the springs included, is explicit.
    Positions and angles from the new velocities (symplectic Euler). The step-start
    bookkeeping and the work are RK4's (``_lane_forces``)."""
    for l in range(nl):
        y = W_S * L + l
        p = W_P * L + l
        velocities, trig, forces, contact = _lane_forces(ws, l, y, tables, True, False, dt, 1.0)
        Xd, Yd, aRd, bRd, aLd, bLd = velocities
        rVx, rVy, raR, rbR, raL, rbL = forces
        cR, cL, yRd, yLd = contact
        bg = ws[p + P_BG * L]
        b2 = ws[p + P_B2 * L]
        bk = ws[p + P_BK * L]
        cxR = bg * cR
        cxL = bg * cL
        cyR = cxR if yRd < 0.0 else 0.0
        cyL = cxL if yLd < 0.0 else 0.0
        ckR = b2 + bk * _step(ws[y + 2 * L] - ws[y + 3 * L])
        ckL = b2 + bk * _step(ws[y + 4 * L] - ws[y + 5 * L])
        Ax, Ay, aRdd, bRdd, aLdd, bLdd = _implicit_solve(
            ws[p + P_MT * L], ws[p + P_KA * L], ws[p + P_KB * L], ws[p + P_JA * L], ws[p + P_JB * L],
            ws[p + P_KC * L], ws[p + P_L1 * L], ws[p + P_L2 * L], dt, cxR, cyR, ckR, cxL, cyL, ckL,
            rVx, rVy, raR, rbR, raL, rbL, trig)
        c = W_Y * L + l
        ws[c + 6 * L] = Xd + dt * Ax
        ws[c + 7 * L] = Yd + dt * Ay
        ws[c + 8 * L] = aRd + dt * aRdd
        ws[c + 9 * L] = bRd + dt * bRdd
        ws[c + 10 * L] = aLd + dt * aLdd
        ws[c + 11 * L] = bLd + dt * bLdd
        ws[c] = ws[y] + dt * ws[c + 6 * L]
        ws[c + 1 * L] = ws[y + 1 * L] + dt * ws[c + 7 * L]
        ws[c + 2 * L] = ws[y + 2 * L] + dt * ws[c + 8 * L]
        ws[c + 3 * L] = ws[y + 3 * L] + dt * ws[c + 9 * L]
        ws[c + 4 * L] = ws[y + 4 * L] + dt * ws[c + 10 * L]
        ws[c + 5 * L] = ws[y + 5 * L] + dt * ws[c + 11 * L]


@njit(inline="always", **_JIT)
def _si_finish(ws, width, dt):
    """The semi-implicit step's neural candidate (explicit Euler, S + dt K on rows 12-35),
    then ``_commit``."""
    if width == 1:
        for r in range(12, N_STATE, 6):
            _euler_rows(ws, r * L, dt)
    else:
        for i in range(12 * L, N_STATE * L):
            ws[W_Y * L + i] = ws[W_S * L + i] + dt * ws[W_K * L + i]
    _commit(ws, width, dt)


INTEGRATOR_RK4 = 0
INTEGRATOR_SEMI_IMPLICIT = 1


@njit(inline="always", **_JIT)
def _integrate(ws: np.ndarray, nl: int, n_steps: int, dt: float, tables: np.ndarray,
               integrator: int) -> None:
    """``n_steps`` steps of the ``nl`` live lanes of a loaded workspace: classic RK4 (ACC
    collects k1 + 2 k2 + 2 k3 + k4), or semi-implicit Euler (``_semi_implicit_block``)."""
    if integrator == INTEGRATOR_SEMI_IMPLICIT:
        for _ in range(n_steps):
            _semi_implicit_block(ws, nl, tables, dt)
            _si_finish(ws, nl, dt)
        return
    half = 0.5 * dt
    for _ in range(n_steps):
        _derivative_block(ws, nl, tables, True, dt, 1.0)
        _rk_stage_update(ws, nl, half, True)
        _derivative_block(ws, nl, tables, False, dt, 1.0)
        _rk_stage_update(ws, nl, half, False)
        _derivative_block(ws, nl, tables, False, dt, 1.0)
        _rk_stage_update(ws, nl, dt, False)
        _derivative_block(ws, nl, tables, False, dt, 1.0)
        _rk_finish(ws, nl, dt)


@njit(inline="always", **_JIT)
def _probe(ws: np.ndarray, nl: int, tables: np.ndarray, dt: float) -> None:
    """Observables of a loaded workspace's lanes as the next step would see them, into
    rows ``W_O``. The step-start bookkeeping the evaluation performs (rest points,
    counters, the push force) is undone from a copy of those rows; the derivative rows
    it overwrites are rewritten by every step before they are read."""
    for i in range(2 * L):
        ws[W_SAVE * L + i] = ws[W_F * L + i]
    for i in range(N_AUX * L):
        ws[(W_SAVE + 2) * L + i] = ws[W_A * L + i]
    _derivative_block(ws, nl, tables, True, dt, 0.0)
    for i in range(2 * L):
        ws[W_F * L + i] = ws[W_SAVE * L + i]
    for i in range(N_AUX * L):
        ws[W_A * L + i] = ws[(W_SAVE + 2) * L + i]


OP_STEP = 0
OP_PROBE = 1
OP_RECORD = 2
OP_STEP_PROBE = 3


@njit(**_JIT)
def run_blocks(op, first_block, end_block, state, params, aux, tables, n_lanes, n_steps,
               n_records, dt, integrator, out_state, out_obs, out_aux, workspace):
    """The kernel's one entry point, for blocks ``[first_block, end_block)``.

    ``op``: ``OP_STEP`` advances every biped by ``n_steps`` steps of ``dt`` s of the
    ``integrator`` (``INTEGRATOR_RK4``, ``INTEGRATOR_SEMI_IMPLICIT``);
    ``OP_PROBE`` writes the observables at the current state into ``out_obs[0]``
    ``(N_OBS, n_lanes)``; ``OP_STEP_PROBE`` is a step then a probe in one call (an env
    step); ``OP_RECORD`` steps ``n_records`` times ``n_steps`` steps and samples before
    and after each (``out_state (R+1, N, 36)``, ``out_obs (R+1, N_OBS, N)``, ``out_aux
    (R+1, N_AUX, N)``; a block whose bipeds all stopped is not integrated).

    ``state``, ``params``, ``aux`` are the flat block arrays of the layout above
    (``state`` and ``aux`` modified in place by a step or a record); ``n_lanes`` is the
    number of real bipeds; padding lanes of the last block are not integrated.
    ``workspace`` (``WORKSPACE_SIZE`` floats, contents irrelevant) is the caller's, kept
    between calls so that a call allocates nothing. One entry point means one compiled
    copy of the physics: threads (``nogil``, one workspace each) split the blocks
    between them for large batches.
    """
    ws = workspace
    n_passes = n_records + 1 if op == OP_RECORD else 1
    steps_first = (op == OP_STEP) | (op == OP_STEP_PROBE)
    for b in range(first_block, end_block):
        nl = min(L, n_lanes - b * L)
        lane0 = b * L
        _load_block(ws, state, params, aux, b)
        # One call site each for the integration and the probe (each site is a copy).
        for r in range(n_passes):
            live = 0.0
            for l in range(nl):
                live += ws[(W_A + AUX_ACTIVE) * L + l]
            integrate = steps_first if r == 0 else live > 0.0
            if integrate:
                _integrate(ws, nl, n_steps, dt, tables, integrator)
            if op != OP_STEP:
                _probe(ws, nl, tables, dt)
                for k in range(N_OBS):
                    for l in range(nl):
                        out_obs[r, k, lane0 + l] = ws[(W_O + k) * L + l]
            if op == OP_RECORD:
                for l in range(nl):
                    for k in range(N_STATE):
                        out_state[r, lane0 + l, k] = ws[(W_S + k) * L + l]
                    for k in range(N_AUX):
                        out_aux[r, k, lane0 + l] = ws[(W_A + k) * L + l]
        if op != OP_PROBE:
            _store_block(ws, state, aux, b)


@njit(**_JIT)
def terrain_blocks(params, tables, n_lanes, x, height, slope, workspace):
    """Terrain height and slope under each biped at points ``x`` (shape ``(n_lanes, k)``),
    with the kernel's own evaluation (for observations and tests); ``workspace`` as for
    ``run_blocks``."""
    n_blocks = (n_lanes + L - 1) // L
    ws = workspace
    for b in range(n_blocks):
        p0 = b * N_PARAM * L
        for i in range(N_PARAM * L):
            ws[W_P * L + i] = params[p0 + i]
        for l in range(min(L, n_lanes - b * L)):
            lane = b * L + l
            for j in range(x.shape[1]):
                h, s = terrain_lane(ws, l, x[lane, j], tables)
                height[lane, j] = h
                slope[lane, j] = s
