"""The per-step bookkeeping of the envs in numba: actions -> drives, observation, reward.

One env step used to spend more time in small numpy operations on arrays of one row
(clip, map, gather, stack, compare: ~40 us) than the kernel needs for the 100 RK4
steps it integrates; these loops do the same arithmetic in a few microseconds.

The functions take *flat index arrays* (``BipedBatch.flat_index`` of named fields) and
probe rows as arguments instead of importing the kernel's layout constants: numba's on-disk cache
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


# Positions in the ``probe_rows`` argument (``observation.PROBE_INPUTS``).
P_ANKLE_X_R = 0
P_ANKLE_Y_R = 1
P_ANKLE_X_L = 2
P_ANKLE_Y_L = 3
P_CONTACT_R = 4
P_CONTACT_L = 5
# Positions in ``assemble_observation``'s ``state_index`` columns (``observation.STATE_INPUTS``).
S_HIP_Y = 0
S_HIP_V = 1  # x, y
S_ANGLES = 3  # thigh R, shank R, thigh L, shank L
S_RATES = 7
S_U = 11  # u_1..u_12
S_V = 23  # v_1..v_12
# Positions in its ``columns`` (``observation.FASTPATH_BLOCKS``): first observation column of a block.
C_HIP_HEIGHT = 0
C_HIP_VEL = 1
C_ANGLES = 2
C_RATES = 3
C_KNEE = 4
C_ANKLE_HEIGHT = 5
C_CONTACT = 6
C_Y = 7
C_V = 8
C_U0 = 9
C_GAINS = 10
C_HIP_DRIVE = 11
C_PROFILE = 12


@njit(**_JIT)
def profile_points(state, hip_x_index, probe, probe_rows, offsets, points):
    """Where the observation needs the terrain: under the hip, under both ankles and
    ``offsets`` (m) ahead of the hip; ``points (N, 3 + len(offsets))``. ``probe_rows``:
    the probe rows of ``PROBE_INPUTS`` order."""
    for i in range(points.shape[0]):
        x = state[hip_x_index[i]]
        points[i, 0] = x
        points[i, 1] = probe[probe_rows[P_ANKLE_X_R], i]
        points[i, 2] = probe[probe_rows[P_ANKLE_X_L], i]
        for j in range(offsets.shape[0]):
            points[i, 3 + j] = x + offsets[j]


@njit(**_JIT)
def assemble_observation(state, state_index, columns, probe, probe_rows, ground, u0, gains, hip, bound,
                         obs):
    """The observation columns (``observation.BIPED_OBSERVATION``) into ``obs (N, 62)``
    float32, each clipped to +-bound. ``state_index (N, 35)``: flat offsets of the state
    fields ``observation.STATE_INPUTS``; ``columns``: the first column of each block of
    ``observation.FASTPATH_BLOCKS``; ``probe_rows`` as in ``profile_points``. ``ground (N,
    13)`` is the terrain height at ``profile_points``. Returns whether no value was NaN
    (an infinite one is clipped to the bound; the env ends a step with a NaN as diverged)."""
    half_pi = 0.5 * np.pi
    n_profile = ground.shape[1] - 3
    finite = True
    for i in range(obs.shape[0]):
        s = state_index[i]
        hip_ground = ground[i, 0]
        row = np.empty(obs.shape[1])
        row[columns[C_HIP_HEIGHT]] = state[s[S_HIP_Y]] - hip_ground
        row[columns[C_HIP_VEL]] = state[s[S_HIP_V]]
        row[columns[C_HIP_VEL] + 1] = state[s[S_HIP_V + 1]]
        for j in range(4):
            row[columns[C_ANGLES] + j] = state[s[S_ANGLES + j]] - half_pi
            row[columns[C_RATES] + j] = state[s[S_RATES + j]]
        row[columns[C_KNEE]] = state[s[S_ANGLES]] - state[s[S_ANGLES + 1]]
        row[columns[C_KNEE] + 1] = state[s[S_ANGLES + 2]] - state[s[S_ANGLES + 3]]
        row[columns[C_ANKLE_HEIGHT]] = probe[probe_rows[P_ANKLE_Y_R], i] - ground[i, 1]
        row[columns[C_ANKLE_HEIGHT] + 1] = probe[probe_rows[P_ANKLE_Y_L], i] - ground[i, 2]
        row[columns[C_CONTACT]] = probe[probe_rows[P_CONTACT_R], i]
        row[columns[C_CONTACT] + 1] = probe[probe_rows[P_CONTACT_L], i]
        for j in range(12):
            row[columns[C_Y] + j] = max(state[s[S_U + j]], 0.0)
            row[columns[C_V] + j] = state[s[S_V + j]]
        row[columns[C_U0]] = u0[i]
        for j in range(8):
            row[columns[C_GAINS] + j] = gains[i, j]
        row[columns[C_HIP_DRIVE]] = hip[i, 0]
        row[columns[C_HIP_DRIVE] + 1] = hip[i, 1]
        for j in range(n_profile):
            row[columns[C_PROFILE] + j] = ground[i, 3 + j] - hip_ground
        for j in range(obs.shape[1]):
            v = row[j]
            finite = finite and v == v
            obs[i, j] = np.float32(-bound if v < -bound else (bound if v > bound else v))
    return finite


@njit(**_JIT)
def step_outcome(state, hip_x_index, aux, aux_index, steps, max_steps, start_x, prev_x,
                 prev_work, prev_td, ended, control_dt, w_forward, w_alive, w_energy, w_fall,
                 target_speed, out):
    """Rewards, ends and info figures since the last call into ``out (N, N_OUT)``, and
    the running values (``prev_*``, ``ended``) updated in place.

    ``aux_index (N, 5)``: fell, diverged, work, touchdown counts right and left.
    ``target_speed`` NaN means reward forward speed, else -|speed - target|.
    Reward = w_forward progress + w_alive (while up) - w_energy P - w_fall (once).
    Returns whether every value written is finite (the env ends a step with one that is
    not as diverged)."""
    finite = True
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
        for j in range(N_OUT):
            finite = finite and np.isfinite(out[i, j])
    return finite
