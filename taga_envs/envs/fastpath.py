"""The per-step bookkeeping of the envs in numba: actions -> drives, observation, reward.

One env step used to spend more time in small numpy operations on arrays of one row
(clip, map, gather, stack, compare: ~40 us) than the kernel needs for the 100 RK4
steps it integrates; these loops do the same arithmetic in a few microseconds.

The functions take *flat index arrays* (``BipedBatch._index``) and row numbers as
arguments instead of importing the kernel's layout constants: numba's on-disk cache
of this file keys on this file alone, so a layout edit in ``kernel.py`` can never
leave stale offsets compiled in here.

Every result is computed with the same IEEE operations, in the same order, as the
numpy expressions in ``core`` describe, so a biped gives bit-identical numbers alone
or in any batch.
"""

from __future__ import annotations

import numpy as np
from numba import njit

_JIT = dict(cache=True, nogil=True, error_model="numpy", boundscheck=False)

# Columns of the outcome matrix returned by ``step_outcome`` (one row per biped).
OUT_REWARD = 0
OUT_TERMINATED = 1
OUT_TRUNCATED = 2
OUT_FELL = 3
OUT_DIVERGED = 4
OUT_SPEED = 5
OUT_ENERGY = 6
OUT_DISTANCE = 7
OUT_WORK = 8
OUT_TD_RIGHT = 9
OUT_TD_LEFT = 10
OUT_TIME = 11
N_OUT = 12


@njit(inline="always", **_JIT)
def _unit_clip(x: float) -> float:
    return -1.0 if x < -1.0 else (1.0 if x > 1.0 else x)


@njit(**_JIT)
def write_drives(u0, hip, gains, nominal_gains, params, drive_index):
    """Write u0 ``(N,)``, hip drives ``(N, 2)`` and gains nominal x factor ``(N, 8)``
    into the flat parameter array at ``drive_index (N, 11)`` (u0, hip R, hip L, a1..a8)."""
    for i in range(u0.shape[0]):
        params[drive_index[i, 0]] = u0[i]
        params[drive_index[i, 1]] = hip[i, 0]
        params[drive_index[i, 2]] = hip[i, 1]
        for k in range(8):
            params[drive_index[i, 3 + k]] = nominal_gains[k] * gains[i, k]


@njit(**_JIT)
def apply_actions(actions, u0_nominal, u0_range, gain_octaves, hip_range, nominal_gains,
                  u0, gains, hip, params, drive_index):
    """Map actions ``(N, k)`` (k = 1, 9 or 11) clipped to [-1, 1] onto the drives:
    u0 = nominal + u0_range a0, gain factor = 2**(gain_octaves a), hip = hip_range a.

    Returns False, and changes nothing, if any action is not finite."""
    n, k = actions.shape
    for i in range(n):
        for j in range(k):
            if not np.isfinite(actions[i, j]):
                return False
    for i in range(n):
        u0[i] = u0_nominal + u0_range * _unit_clip(actions[i, 0])
        if k >= 9:
            for j in range(8):
                gains[i, j] = np.exp2(gain_octaves * _unit_clip(actions[i, 1 + j]))
        if k == 11:
            hip[i, 0] = hip_range * _unit_clip(actions[i, 9])
            hip[i, 1] = hip_range * _unit_clip(actions[i, 10])
    write_drives(u0, hip, gains, nominal_gains, params, drive_index)
    return True


@njit(**_JIT)
def profile_points(state, hip_x_index, probe, ankle_row, offsets, points):
    """Where the observation needs the terrain: under the hip, under both ankles and
    ``offsets`` (m) ahead of the hip; ``points (N, 3 + len(offsets))``."""
    for i in range(points.shape[0]):
        x = state[hip_x_index[i]]
        points[i, 0] = x
        points[i, 1] = probe[ankle_row, i]
        points[i, 2] = probe[ankle_row + 2, i]
        for j in range(offsets.shape[0]):
            points[i, 3 + j] = x + offsets[j]


@njit(**_JIT)
def assemble_observation(state, state_index, probe, ground, u0, gains, hip, ankle_row,
                         contact_right_row, contact_left_row, bound, obs):
    """The 62 observation columns (table in ``TagaBipedEnv``) into ``obs (N, 62)``
    float32, each clipped to +-bound. ``ground (N, 13)`` is the terrain height at
    ``profile_points``."""
    half_pi = 0.5 * np.pi
    n_profile = ground.shape[1] - 3
    for i in range(obs.shape[0]):
        s = state_index[i]
        hip_ground = ground[i, 0]
        row = np.empty(obs.shape[1])
        row[0] = state[s[1]] - hip_ground
        row[1] = state[s[6]]
        row[2] = state[s[7]]
        for j in range(4):
            row[3 + j] = state[s[2 + j]] - half_pi
            row[7 + j] = state[s[8 + j]]
        row[11] = state[s[2]] - state[s[3]]
        row[12] = state[s[4]] - state[s[5]]
        row[13] = probe[ankle_row + 1, i] - ground[i, 1]
        row[14] = probe[ankle_row + 3, i] - ground[i, 2]
        row[15] = probe[contact_right_row, i]
        row[16] = probe[contact_left_row, i]
        for j in range(12):
            row[17 + j] = max(state[s[12 + j]], 0.0)
            row[29 + j] = state[s[24 + j]]
        row[41] = u0[i]
        for j in range(8):
            row[42 + j] = gains[i, j]
        row[50] = hip[i, 0]
        row[51] = hip[i, 1]
        for j in range(n_profile):
            row[52 + j] = ground[i, 3 + j] - hip_ground
        for j in range(obs.shape[1]):
            v = row[j]
            obs[i, j] = np.float32(-bound if v < -bound else (bound if v > bound else v))


@njit(**_JIT)
def step_outcome(state, hip_x_index, aux, aux_index, steps, max_steps, start_x, prev_x,
                 prev_work, prev_td, ended, control_dt, w_forward, w_alive, w_energy, w_fall,
                 target_speed, out):
    """Rewards, ends and info figures since the last call into ``out (N, N_OUT)``, and
    the running values (``prev_*``, ``ended``) updated in place.

    ``aux_index (N, 5)``: fell, diverged, work, touchdown counts right and left.
    ``target_speed`` NaN means reward forward speed, else -|speed - target|.
    Reward = w_forward progress + w_alive (while up) - w_energy P - w_fall (once)."""
    for i in range(out.shape[0]):
        fell = aux[aux_index[i, 0]] > 0.0
        diverged = aux[aux_index[i, 1]] > 0.0
        work = aux[aux_index[i, 2]]
        td_right = aux[aux_index[i, 3]]
        td_left = aux[aux_index[i, 4]]
        x = state[hip_x_index[i]]
        speed = (x - prev_x[i]) / control_dt
        energy = work - prev_work[i]
        terminated = fell or diverged
        progress = speed if np.isnan(target_speed) else -abs(speed - target_speed)
        reward = (w_forward * progress + w_alive * (0.0 if terminated else 1.0)
                  - w_energy * energy / control_dt)
        reward = reward - w_fall * (1.0 if (terminated and not ended[i]) else 0.0)
        out[i, OUT_REWARD] = reward
        out[i, OUT_TERMINATED] = 1.0 if terminated else 0.0
        out[i, OUT_TRUNCATED] = 1.0 if (steps[i] >= max_steps and not terminated) else 0.0
        out[i, OUT_FELL] = 1.0 if fell else 0.0
        out[i, OUT_DIVERGED] = 1.0 if diverged else 0.0
        out[i, OUT_SPEED] = speed
        out[i, OUT_ENERGY] = energy
        out[i, OUT_DISTANCE] = x - start_x[i]
        out[i, OUT_WORK] = work
        out[i, OUT_TD_RIGHT] = td_right - prev_td[i, 0]
        out[i, OUT_TD_LEFT] = td_left - prev_td[i, 1]
        out[i, OUT_TIME] = steps[i] * control_dt
        prev_x[i] = x
        prev_work[i] = work
        prev_td[i, 0] = td_right
        prev_td[i, 1] = td_left
        ended[i] = ended[i] or terminated
