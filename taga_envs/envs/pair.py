"""``taga_pair_v0``: two Taga bipeds walking side by side, coupled through their higher centers.

The seed paper's section 4 (the model: ``docs/model.md``): each biped's higher center
receives a pulse at the instant a foot of the *other* biped touches the ground, and may
integrate the position and speed difference into its hip drive (equation (5)). Here the
pulses are part of the environment and the agents are the two higher centers: each agent
sets the hip-only tonic drive ``u0_hip`` of its own biped.
``agents.analytic_coupler.AnalyticCoupler`` is equation (5) written as such a policy.

``model.group.PairBatch`` is the simulator under the env: K pairs (2K bipeds, one
``BipedBatch``) with the touchdown pulses routed inside each pair. The env uses K = 1;
batched experiments (pulse sweeps, coupler tuning) and ``agents.sb3_pair`` use larger K
and the very same code (``pair_observation``, ``pair_rewards``, ``phase_offset_hold``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, fields
from typing import Any

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from ..analysis.phase import wrap_phase
from ..config import Config, ConfigError, build, number
from ..extras import require_pygame
from ..model import NOMINAL, BipedParams, Flat, Terrain
from ..model.fields import perturb_link_angles
from ..model.group import (  # noqa: F401 - the engine's names, importable from here as before it moved
    CHARACTER_RANGES,
    CHUNK_DT,
    INTERACTION_START,
    MAX_SPAN_CHUNKS,
    PULSE_AMPLITUDE,
    PULSE_DURATION,
    SPECULATIVE_MAX_BIPEDS,
    U0_HIP_LIMIT,
    PairBatch,
    character_params,
    initial_state,
)
from ..model.group import HIP_FLEXOR_NEURONS as PULSE_NEURONS  # noqa: F401
from ..model.params import NOMINAL_STRIDE_PERIOD
from ..model.snapshot import Context
from ..validation import InputTypeError, action_array, choice, flag, integer, real, show
from .core import (
    CONTROL_DT,
    ENV_DT,
    MAX_EPISODE_STEPS,
    OBS_BOUND,
    OBS_SIZE,  # noqa: F401 - re-exported
    REWARD_WEIGHT_MAX,
    BipedEnvCore,
    TerrainSource,
    check_deadzone,
    check_render_mode,
    check_reset_options,
    deadband,
    refuse_together,
    resolve_terrain,
    rng_state,
    set_rng_state,
    terrain_spec,
)
from .gate import (
    GATE_DISTANCE_GAIN_MAX,
    GATE_GAIN,
    GATE_GAIN_PROPORTIONAL_MAX,
    RESIDUAL_GATES,
    PhaseGate,
    stride_window,
)
from .mismatch import PHASE_OFFSET_LIMITS, character_boxes, draw_character, draw_phase_offset, phase_range
from .observation import PAIR_EXTRA, PAIR_OBS_SIZE, PAIR_OWN_ROW
from .snapshot import PAIR_ENV_SNAPSHOT

AGENTS = ("biped_0", "biped_1")
U0_HIP_LIMIT_MAX = 3.0
"""The largest ``u0_hip_limit`` the env takes (a hip drive past about -2 stops the walk:
docs/rationale/pair-coordinator.md)."""
RATE_SCALE = 0.5
"""``action_mode="rate"``: d(u0_hip)/dt = RATE_SCALE * a (1/s), a in [-1, 1]."""
DEFAULT_CHARACTER: dict[str, float] = {"u0_offset": 0.15, "leg_scale": 1.0, "mass_scale": 1.0}
"""biped_1's default difference from biped_0 (``character_params``): u0 + 0.15, a slightly
faster walker (measured drift in ``docs/rationale/pair-coupling.md``)."""
EQ5_TAU0 = 1.0
"""Time constant of equation (5) (s); constants measured in ``docs/rationale/pair-coupling.md``."""
EQ5_C1 = 0.5
"""Position gain of equation (5) (1/m)."""
EQ5_C2 = 2.0
"""Speed gain of equation (5) (s/m)."""
ACTION_MODES = ("rate", "level", "residual", "differential")
RESIDUAL_MODES = ("residual", "differential")
"""The action modes that add the action to equation (5)'s rate action."""
REWARD_MODES = ("shared", "individual")
DX_INDEX = PAIR_EXTRA.start("hip_distance")
"""Observation column of the hip distance dx (other - own, m) that equation (5) reads."""
DV_INDEX = PAIR_EXTRA.start("hip_speed_difference")
"""Observation column of the hip speed difference dv (other - own, m/s)."""
# The other pair columns, looked up once (by name, so that the table stays the one source).
_AGE_INDEX = PAIR_EXTRA.start("other_right_touchdown_age")  # right, then left
_PHASE_INDEX = PAIR_EXTRA.start("own_phase")
_PULSE_INDEX = PAIR_EXTRA.start("pulse_right")  # right, then left
U0_HIP_INDEX = PAIR_EXTRA.start("u0_hip")
"""Observation column of the agent's own hip drive u0_hip (the higher center's output)."""
_INTERACTION_INDEX = PAIR_EXTRA.start("interaction_on")
assert DV_INDEX == DX_INDEX + 1 and PAIR_EXTRA.start("other_left_touchdown_age") == _AGE_INDEX + 1
assert PAIR_EXTRA.start("pulse_left") == _PULSE_INDEX + 1


def equation5_action(dx: np.ndarray, dv: np.ndarray, tau0: float = EQ5_TAU0, c1: float = EQ5_C1,
                     c2: float = EQ5_C2, rate_scale: float = RATE_SCALE) -> np.ndarray:
    """Equation (5) as a ``rate`` action: ``(c1 dx + c2 dv) / tau0 / rate_scale`` clipped to
    [-1, 1] and rounded to float32 (an action's type), for hip distances ``dx`` (m) and
    speed differences ``dv`` (m/s) read from float32 observations."""
    rate = (c1 * np.asarray(dx, dtype=np.float64) + c2 * np.asarray(dv, dtype=np.float64)) / tau0
    return np.clip(rate / rate_scale, -1.0, 1.0).astype(np.float32).astype(np.float64)


def distance_action(dx: np.ndarray) -> np.ndarray:
    """Equation (5)'s hip-distance term ``c1 dx / tau0`` as a rate action (unclipped), for
    hip distances ``dx`` (m): what ``gate_distance_gain`` multiplies behind the open gate."""
    return EQ5_C1 * np.asarray(dx, dtype=np.float64) / EQ5_TAU0 / RATE_SCALE


def residual_action(mode: str, action: np.ndarray, deadzone: float,
                    acting: bool | np.ndarray = True) -> np.ndarray:
    """The action that acts (and is priced) for the clipped ``(2K,)`` ``action`` of K pairs
    (partners in rows 2k, 2k + 1) in ``mode``. ``residual``: each ``sign(a) max(|a| -
    deadzone, 0) / (1 - deadzone)``, so that a whole band |a| <= ``deadzone`` is equation
    (5) exactly and |a| = 1 still reaches the bound. ``differential``: those residuals r,
    then half the pair's difference, ``(r_i - r_j) / 2`` for biped i and ``(r_j - r_i) / 2``
    for its partner j. In both, rows where ``acting`` (a bool or ``(2K,)`` bools, the
    same for partners) is False get 0: equation (5) alone (``residual_delay``).
    Otherwise ``action`` itself."""
    if mode not in RESIDUAL_MODES:
        return action
    residual = deadband(action, deadzone)
    if acting is not True:
        residual = np.where(acting, residual, 0.0)
    if mode == "residual":
        return residual
    # Equation (5) moves the two drives by opposite amounts, so their mean has no restoring
    # force: a residual common to both agents would integrate it (a slower pair that locks
    # later, docs/rationale/pair-coordinator.md). Only the difference acts, and the mean stays put.
    half = 0.5 * (residual[0::2] - residual[1::2])
    out = np.empty_like(residual)
    out[0::2], out[1::2] = half, -half
    return out


def residual_acting(delay: float, time: float | np.ndarray, interaction_time: float | np.ndarray
                    ) -> bool | np.ndarray:
    """``residual_action``'s ``acting`` at episode ``time`` (s) for a ``residual_delay`` of
    ``delay`` s after ``interaction_time``: True without a delay (so that nothing changes,
    the price of the residual before the interaction included), else whether the delay is over."""
    return delay == 0.0 or time >= interaction_time + delay - 1e-9


def hip_drive_target(mode: str, u0_hip: np.ndarray, action: np.ndarray, obs_dx: np.ndarray,
                     obs_dv: np.ndarray, control_dt: float, limit: float) -> np.ndarray:
    """u0_hip after one control step of ``action`` (clipped to [-1, 1]) in ``mode``, before
    the clip to +-``limit`` (the env's ``u0_hip_limit``):
    ``rate`` integrates ``RATE_SCALE * a``, ``level`` sets ``limit * a``, ``residual``
    integrates equation (5)'s rate action (from the last observation's dx, dv) plus ``a``,
    the sum clipped to [-1, 1] (the same rate bound as equation 5 alone); ``differential``
    as ``residual`` (with ``residual_action``'s antisymmetric residual)."""
    if mode == "level":
        return limit * action
    if mode in RESIDUAL_MODES:
        action = np.clip(equation5_action(obs_dx, obs_dv) + action, -1.0, 1.0)
    return u0_hip + RATE_SCALE * control_dt * action


def check_gate_rate(name: str, value: Any, gate: str, mode: str, high: float = 1.0) -> float:
    """A rule of the open gate (``gate_slowing``, ``gate_gain_rate``,
    ``gate_gain_proportional``, ``gate_distance_gain``) as a float in [0, ``high``], or a
    ``ValueError`` naming it: above 0 it needs the phase gate (``residual_gate="phase"``) and a residual
    ``action_mode``."""
    rate = _number(name, value, 0.0, high)
    if rate > 0.0 and (gate != "phase" or mode not in RESIDUAL_MODES):
        raise ValueError(f"{name} = {rate:g} needs residual_gate='phase' and action_mode in "
                         f"{RESIDUAL_MODES}, got residual_gate={gate!r}, action_mode={mode!r}")
    return rate


def phase_offset_hold(phase_offset: float) -> np.ndarray:
    """``(2,)`` chunks biped_0, biped_1 are held frozen at the start so that biped_1 starts
    ``phase_offset`` strides of ``NOMINAL_STRIDE_PERIOD`` later (negative: biped_0 later)."""
    hold_chunks = int(round(abs(phase_offset) * NOMINAL_STRIDE_PERIOD / CHUNK_DT))
    return np.array([0, hold_chunks] if phase_offset >= 0 else [hold_chunks, 0])


def _number(name: str, value: Any, low: float, high: float) -> float:
    return real(name, value, low, high)


def set_biped_params(sim: PairBatch, core: BipedEnvCore, biped: int, params: BipedParams) -> None:
    """Give ``biped`` of ``sim`` new ``params`` (a drawn character), its observed u0 included."""
    sim.batch.set_params(biped, params)
    core.u0[biped] = params.u0


def pair_phase_difference(sim: PairBatch, phase: np.ndarray | None = None) -> np.ndarray:
    """``(2K,)`` each partner's phase lag behind its biped (cycles, wrapped to [-0.5, 0.5));
    ``phase``: ``sim.phase()`` if the caller has it already."""
    ph = sim.phase() if phase is None else phase
    return wrap_phase(ph - ph[sim.partner])


def pair_observation(core: BipedEnvCore, sim: PairBatch, interaction_on: np.ndarray,
                     phase: np.ndarray | None = None) -> np.ndarray:
    """``(2K, 71)`` float32 observations of every biped of ``sim`` (``PAIR_OBSERVATION``):
    the biped columns from ``core`` (over ``sim.batch``), then the pair columns;
    ``interaction_on (2K,)`` bool; ``phase``: ``sim.phase()`` if the caller has it
    already. The one implementation of the env and the batched SB3 adapter."""
    # Every column is written into one float64 matrix, clipped and rounded to float32
    # once: the same numbers as clipping the biped and the pair columns joined.
    obs = np.empty((sim.n, PAIR_OBS_SIZE))
    obs[:, :PAIR_EXTRA.first] = core.observe()["obs"]
    motion, other = sim.hip_motion(), sim.partner
    time = sim.episode_time()
    obs[:, DX_INDEX:DX_INDEX + 2] = motion[other] - motion  # dx, dv
    obs[:, _AGE_INDEX:_AGE_INDEX + 2] = time[:, None] - sim.last_touchdown[other]
    obs[:, _PHASE_INDEX] = sim.phase(time) if phase is None else phase
    obs[:, _PULSE_INDEX:_PULSE_INDEX + 2] = sim.pulse_input()
    obs[:, U0_HIP_INDEX] = sim.u0_hip
    obs[:, _INTERACTION_INDEX] = interaction_on
    np.clip(obs, -OBS_BOUND, OBS_BOUND, out=obs)
    return obs.astype(np.float32)


def pair_rewards(w: PairRewardWeights, obs: np.ndarray, dphi: np.ndarray, down: np.ndarray,
                 ended: np.ndarray, last_action: np.ndarray, reward_mode: str) -> np.ndarray:
    """``(2K,)`` rewards of every agent (``PairRewardWeights``) from the observations
    ``(2K, 71)``, phase differences ``dphi (2K,)``, per-biped ``down`` flags, per-pair
    ``ended (K,)`` and the clipped actions; ``"shared"`` mode gives both agents the mean."""
    # Plain Python floats per pair (a K = 1 env pays no numpy call per term); the
    # arithmetic is term for term that of the float64 array expressions it replaced.
    dx, dv, lag = obs[0::2, DX_INDEX].tolist(), obs[0::2, DV_INDEX].tolist(), dphi[0::2].tolist()
    fallen, over, action = down.tolist(), np.asarray(ended).tolist(), last_action.tolist()
    u0_hip = obs[:, U0_HIP_INDEX].tolist() if w.drive > 0.0 else None
    out = np.empty(len(obs))
    for k in range(len(obs) // 2):
        shared = w.phase * math.cos(2.0 * math.pi * lag[k]) - w.distance * abs(dx[k]) - w.speed * abs(dv[k])
        if u0_hip is not None:
            # Equation (5) moves the two drives in opposite directions; their mean has no
            # restoring force, so a residual's bias would integrate it to the bound.
            common = 0.5 * (u0_hip[2 * k] + u0_hip[2 * k + 1])
            shared -= w.drive * common * common
        if w.lock > 0.0 and abs(lag[k]) <= w.lock_band:
            shared += w.lock
        # ``ended`` happens once per episode (the agents leave), so the fall term is paid once.
        alive = shared + (0.0 if over[k] else w.alive)
        own = [alive - w.fall * float(fallen[i]) for i in (2 * k, 2 * k + 1)]
        if w.action > 0.0:
            own = [r - w.action * (a * a) for r, a in zip(own, action[2 * k:2 * k + 2], strict=True)]
        if reward_mode == "shared":
            # As np.mean adds: from 0.0 (so that -0.0 and -0.0 give 0.0), then / 2.
            own = [(0.0 + (own[0] + own[1])) / 2] * 2
        out[2 * k:2 * k + 2] = own
    return out


def contain_pairs(obs: np.ndarray, rewards: np.ndarray, fall: float) -> np.ndarray | None:
    """Make a step's observations ``(2K, 71)`` and rewards ``(2K,)`` of K pairs finite, in
    place: None when they were (one ``np.isfinite`` per array, every step), else the
    ``(2K,)`` bipeds of the pairs that held a non-finite value, which end their episode as
    a diverging pair does (a reward that was not finite becomes ``-fall``, the other values 0)."""
    if np.isfinite(obs).all() and np.isfinite(rewards).all():
        return None
    bad = ~(np.isfinite(obs).all(axis=1) & np.isfinite(rewards))
    rewards[~np.isfinite(rewards)] = -fall
    np.nan_to_num(obs, copy=False, nan=0.0, posinf=0.0, neginf=0.0)
    return np.repeat(bad.reshape(-1, 2).any(axis=1), 2)


@dataclass(frozen=True)
class PairRewardWeights(Config):
    """Per-agent reward = ``phase * cos(2 pi dphi) - distance * |dx| - speed * |dv| + alive``
    ``- fall`` (once, when the episode ends by a fall or divergence); dphi the phase
    difference (cycles), dx the hip x difference (m), dv the hip speed difference (m/s);
    ``- action * a**2`` with a the agent's own clipped action (a price for a residual's
    departure from equation 5); ``- drive * m**2`` with m the mean of the pair's two hip
    drives u0_hip (equation 5 keeps it 0); ``+ lock`` while |dphi| <= ``lock_band``
    (cycles, in (0, 0.5]). ``action``, ``drive`` and ``lock`` are 0 by default; every
    weight is in [0, ``REWARD_WEIGHT_MAX``]."""

    phase: float = number(0.0, REWARD_WEIGHT_MAX, default=1.0, doc="times cos(2 pi dphi)")
    distance: float = number(0.0, REWARD_WEIGHT_MAX, default=0.5, doc="per m of |dx|")
    speed: float = number(0.0, REWARD_WEIGHT_MAX, default=0.5, doc="per m/s of |dv|")
    alive: float = number(0.0, REWARD_WEIGHT_MAX, default=0.5, doc="per step while both are up")
    fall: float = number(0.0, REWARD_WEIGHT_MAX, default=10.0, doc="once, on a fall or divergence")
    action: float = number(0.0, REWARD_WEIGHT_MAX, default=0.0, doc="times a**2")
    drive: float = number(0.0, REWARD_WEIGHT_MAX, default=0.0, doc="times the mean hip drive squared")
    lock: float = number(0.0, REWARD_WEIGHT_MAX, default=0.0, doc="per step within lock_band")
    lock_band: float = number(0.0, 0.5, low_open=True, default=0.04, doc="cycles")


class TagaPairEnv(ParallelEnv):
    """Two Taga bipeds side by side; each agent is one biped's higher center.

    ## Description

    Two bipeds (one ``BipedBatch`` of 2) walk on their own copies of the same terrain,
    by their own CPGs (the model: ``docs/model.md``). biped_1 differs slightly
    (``character``), so without interaction they drift apart in phase and position.
    Two couplings implement the seed paper's section 4:

    * **pulses** (``pulse=True``, part of the env): when one biped's right (left) ankle
      touches down, ``pulse_amplitude`` is added for ``pulse_duration`` to the input of
      the *other* biped's right (left) hip flexor neuron (neuron 1 / 3). The kernel runs
      in 2 ms chunks; a pulse starts at the first chunk boundary after the touchdown.
      Defaults -0.75 for 0.4 s: with them two identical bipeds always end in phase
      (``taga-envs reproduce fig7map`` maps other pulses).
    * **the higher center** (the agents): each agent sets its biped's hip-only tonic
      drive ``u0_hip`` (added to u0 on neurons 1-4, both hips). In ``action_mode="rate"``
      the action is d(u0_hip)/dt, so equation (5), ``tau0 du0_hip/dt = c1 dx + c2 dv``,
      is a stateless policy of the observation (``agents.analytic_coupler``).

    ## Agents

    ``"biped_0"``, ``"biped_1"``. Both live and end together.

    ## Action Space

    Per agent: ``Box(-1, 1, (1,), float32)``; clipped; non-finite, mis-shaped or
    unknown-agent actions raise ``ValueError``. Held for one control step (20 ms).

    | action_mode | meaning |
    |---|---|
    | ``"rate"`` (default) | d(u0_hip)/dt = 0.5 a (1/s) |
    | ``"level"`` | u0_hip = L a |
    | ``"residual"`` | d(u0_hip)/dt = 0.5 clip(e + r, -1, 1), e = equation (5)'s rate action (obs 62-63) |
    | ``"differential"`` | as ``"residual"``, r = (r_own - r_other) / 2: the mean u0_hip stays put |

    In every mode u0_hip is kept within +-L, L = ``u0_hip_limit`` (1.0 by default). In
    ``residual`` and ``differential`` mode ``r`` is ``a`` shrunk by ``residual_deadzone``
    (0 by default).
    Actions are checked but ignored (u0_hip stays 0) with ``higher_center=False`` and
    until the interaction starts (obs 70).

    ## Observation Space

    Per agent: ``Box(-1e4, 1e4, (71,), float32)`` (``envs.observation``):

    {observation_table}

    Columns 50-51 (hip drives right, left) both hold u0_hip. Times before the first
    touchdown count from the episode start; the stride period
    before two right touchdowns is ``NOMINAL_STRIDE_PERIOD`` = 1.185 s.

    ## Rewards

    ``PairRewardWeights`` (kwarg ``reward_weights``: the dataclass or a dict), per agent
    ``phase * cos(2 pi dphi) - distance * |dx| - speed * |dv| + alive - fall`` with dphi
    the difference of the two step phases (obs 66), dx, dv as obs 62-63; defaults 1.0,
    0.5 /m, 0.5 s/m, 0.5, 10 (fall: once, when either biped falls or diverges). Optional
    terms (0 by default): ``- action * a**2``, ``- drive * m**2`` (m the mean of the two
    u0_hip) and ``+ lock`` while |dphi| <= ``lock_band``.
    ``reward_mode="shared"`` gives both agents the mean, ``"individual"`` each its own
    (they differ only in the alive and fall terms).

    ## Starting State

    Both bipeds start as ``TagaBiped-v0``'s (the hip at rest 1.09 m above the terrain at
    x = 0, scaled by the leg length; ``init_noise`` on each biped's link angles) on the same
    terrain, u0_hip 0. With ``phase_offset`` the later biped is held frozen at that state
    for its share of a stride. ``reset(seed=...)`` seeds the draws of ``character_ranges``,
    ``phase_offset_range``, the terrain, the noise and the action spaces: the same seed
    gives the same episode.

    ## Episode End

    Terminated for both agents when either biped falls (hip below 0.6 m above the
    terrain) or its simulation diverges; truncated after ``max_cycles`` steps (default
    1500 = 30 s). Ended agents leave ``env.agents``.

    ## Info (per agent)

    ``time`` (s), ``hip_x`` (m), ``hip_speed`` (m/s), ``hip_distance`` (other - own, m),
    ``phase_difference`` (other's lag, cycles in [-0.5, 0.5)), ``u0_hip``, ``a2_factor``
    (the factor ``gate_gain_rate`` has put on the biped's a2; 1 without it),
    ``touchdowns`` (right, left in the step), ``pulses_received`` (right, left so far),
    ``fell``, ``diverged``, ``terrain`` (the episode's terrain as its spec string). The
    same keys after ``reset`` and ``step``; numbers, bools, arrays and strings only.

    ## State save and restore

    ``snapshot = env.get_state()`` returns a small picklable dict: both bipeds' kernel
    arrays and all of ``PairBatch``'s bookkeeping (touchdown counts and events, pulse
    timers, holds, the chunk clock, last touchdowns and stride periods, u0_hip), the
    env's step count, live agents, RNG state and the action spaces' RNG states.
    ``env.set_state(snapshot)`` puts the env back there; it continues bit for bit
    (pulses and touchdowns included). A snapshot of another env kind, settings
    (params, character, pulses, action mode, dt, control_dt) or format, or with any
    field malformed, is refused with a ``ValueError`` naming the field, the env
    unchanged (the declared format: ``envs.snapshot``). ``PairBatch.get_state`` /
    ``set_state`` do the same for K pairs.

    ## Arguments

    ``pair_v0.parallel_env(params=NOMINAL, character={"u0_offset": 0.15},
    pulse=True, pulse_amplitude=-0.75, pulse_duration=0.4, higher_center=True,
    action_mode="rate", phase_offset=0.0, interaction_start=3.0, max_cycles=1500,
    control_dt=0.02, dt=2e-4, reward_mode="shared", reward_weights=None, terrain=None,
    init_noise=0.0, render_mode=None)``. ``character`` (biped_1 relative to biped_0): ``u0_offset``
    (added to u0), ``leg_scale`` (thigh and shank length), ``mass_scale`` (all masses);
    ``{}`` makes the bipeds identical. ``phase_offset``: biped_1 starts this fraction of
    a stride (T = ``model.params.NOMINAL_STRIDE_PERIOD`` = 1.185 s) later, held frozen
    at the initial condition meanwhile (rounded to 2 ms); negative: biped_0 starts later.
    ``interaction_start``: seconds after the later biped's start from which pulses are
    sent and actions act. ``terrain``: a ``Terrain``, a CLI spec or a callable ``rng ->
    Terrain`` drawn at every reset.
    ``init_noise``: std (rad) of noise on each biped's initial link angles.
    ``residual_deadzone`` (``residual`` and ``differential`` mode, in [0, 0.5)): actions
    with |a| at most this act as 0, i.e. as equation (5) itself; larger ones are shifted
    and rescaled so that |a| = 1 still acts as 1 (``residual_action``). It lets a
    deterministic policy be the analytic coupler exactly where it has nothing to add.
    ``residual_delay`` (s, in [0, 600]): in those modes the residual acts only from this
    long after the interaction starts (equation 5 alone before). ``residual_gate``:
    ``"time"`` (that), or ``"phase"``: equation (5) alone until the pair's stride-mean
    phase difference is within 0.03 cycles, or two strides in a row within 0.05, or (from
    ``residual_delay`` on) equation (5) stalls below 0.4; from then on the residual acts
    (``envs.gate.PhaseGate``). ``gate_slowing`` (in [0, 1], with the phase gate in
    ``residual`` or ``differential`` mode): behind an open gate, both hip drives also get a
    common rate action of up to minus this while the pair's stride-mean phase difference is
    above 0.03 cycles (``PhaseGate.slowing``): a slower pair locks the steady errors that
    equation (5) leaves on shorter legs. ``gate_gain_rate`` (in [0, 1], 1/s per cycle, with
    the phase gate in those modes): behind an open gate, each biped's sensory gain a2 is
    scaled by a factor that moves against its phase lead, ``d(factor)/dt = -rate * dphi``,
    within 1 +- 0.2 (``PhaseGate.adapt_gain``): the leader's rhythm slows and the
    follower's quickens, which the hip drives cannot do for shorter legs than about x 0.958
    (the observation's gain factors are the higher center's and stay 1; this scales the
    biped's own a2). ``gate_gain_proportional`` (in [0, 5], per cycle, with the phase gate in
    those modes): the factor a biped walks with is that integral minus this times dphi,
    within the same bound, which damps the overshoot of the integral behind an early gate.
    ``gate_distance_gain`` (in [0, 10], with the phase gate in those modes): behind the open
    gate each biped's rate action also gets this many times equation (5)'s hip-distance term
    (``distance_action``), a stiffer distance loop that closes what an anti-phase start
    leaves before the step lengths are read (``PhaseGate.stiffened``).
    ``u0_hip_limit`` (in [0,
    3]): the bound of every hip drive; equation (5) alone stays well inside 1, and a
    slower pair (mean drive down to about -1.6) locks mismatches that it cannot
    (``docs/rationale/pair-coordinator.md``). ``character_ranges`` (instead of ``character``): a
    list of boxes ``{key: [low, high]}`` over the character keys; every reset picks a box
    and draws biped_1's character in it; ``phase_offset_range`` ``[low, high]`` draws the
    start phase (``envs.mismatch``; ``env.character`` and ``env.phase_offset`` hold the
    episode's draw). ``reset(seed=...)`` seeds those draws, the terrain, the noise and the
    action spaces: the same seed gives the same episode.

    Refused together, with a ``ValueError`` naming both (one would override the other
    without a word): ``character`` with ``character_ranges``; a nonzero ``phase_offset``
    with ``phase_offset_range``; ``pulse_amplitude`` or ``pulse_duration`` other than the
    default with ``pulse=False``; ``residual_deadzone``, ``residual_delay`` above 0 or
    ``residual_gate="phase"`` with the ``rate`` or ``level`` action mode; ``action_mode``
    or ``u0_hip_limit`` other than the default with ``higher_center=False``.

    ## Version History

    * v0: initial release.
    """

    metadata = {"name": "taga_pair_v0", "render_modes": ["human", "rgb_array"], "render_fps": 50,
                "is_parallelizable": True}

    def __init__(self, *, params: BipedParams = NOMINAL, character: Mapping[str, float] | None = None,
                 pulse: bool = True, pulse_amplitude: float = PULSE_AMPLITUDE,
                 pulse_duration: float = PULSE_DURATION, higher_center: bool = True,
                 action_mode: str = "rate", phase_offset: float = 0.0,
                 interaction_start: float = INTERACTION_START, max_cycles: int = 1500,
                 control_dt: float = CONTROL_DT, dt: float = ENV_DT, reward_mode: str = "shared",
                 reward_weights: PairRewardWeights | Mapping[str, float] | None = None,
                 terrain: TerrainSource = None, init_noise: float = 0.0,
                 residual_deadzone: float = 0.0, residual_delay: float = 0.0,
                 residual_gate: str = "time", gate_slowing: float = 0.0, gate_gain_rate: float = 0.0,
                 gate_gain_proportional: float = 0.0, gate_distance_gain: float = 0.0,
                 u0_hip_limit: float = U0_HIP_LIMIT, character_ranges: Any = None,
                 phase_offset_range: Any = None,
                 render_mode: str | None = None) -> None:
        if not isinstance(params, BipedParams):
            raise InputTypeError(f"params must be a BipedParams, got {show(params)}")
        self.character_ranges = character_boxes(character_ranges)
        self.phase_offset_range = phase_range(phase_offset_range)
        if self.character_ranges is not None and character is not None:
            refuse_together("character", "character_ranges", "the ranges draw biped_1's character at every "
                            "reset; give one")
        character = DEFAULT_CHARACTER if character is None else character
        self.params = (params, character_params(params, character))
        self.character = dict(character)
        self.pulse = flag("pulse", pulse)
        self.higher_center = flag("higher_center", higher_center)
        self.pulse_amplitude = _number("pulse_amplitude", pulse_amplitude, -10.0, 10.0)
        self.pulse_duration = _number("pulse_duration", pulse_duration, CHUNK_DT, 1.0)
        self.action_mode = choice("action_mode", action_mode, ACTION_MODES)
        self.residual_deadzone = check_deadzone("residual_deadzone", residual_deadzone)
        self.residual_delay = _number("residual_delay", residual_delay, 0.0, 600.0)
        self.residual_gate = choice("residual_gate", residual_gate, RESIDUAL_GATES)
        gate, mode = self.residual_gate, self.action_mode
        self.gate_slowing = check_gate_rate("gate_slowing", gate_slowing, gate, mode)
        self.gate_gain_rate = check_gate_rate("gate_gain_rate", gate_gain_rate, gate, mode)
        self.gate_gain_proportional = check_gate_rate("gate_gain_proportional", gate_gain_proportional, gate,
                                                      mode, GATE_GAIN_PROPORTIONAL_MAX)
        self._gain_rule = self.gate_gain_rate > 0.0 or self.gate_gain_proportional > 0.0
        self.gate_distance_gain = check_gate_rate("gate_distance_gain", gate_distance_gain, gate, mode,
                                                  GATE_DISTANCE_GAIN_MAX)
        self.u0_hip_limit = _number("u0_hip_limit", u0_hip_limit, 0.0, U0_HIP_LIMIT_MAX)
        self.phase_offset = _number("phase_offset", phase_offset, *PHASE_OFFSET_LIMITS)
        self.interaction_start = _number("interaction_start", interaction_start, 0.0, 600.0)
        self.max_cycles = integer("max_cycles", max_cycles, 1, MAX_EPISODE_STEPS)
        self._refuse_conflicts()
        control_dt = _number("control_dt", control_dt, CHUNK_DT, 1.0)
        chunks = control_dt / CHUNK_DT
        if abs(chunks - round(chunks)) > 1e-6:
            raise ValueError(f"control_dt = {control_dt!r} must be a multiple of {CHUNK_DT} s")
        self.chunks_per_step = int(round(chunks))
        self.control_dt = self.chunks_per_step * CHUNK_DT
        self.reward_mode = choice("reward_mode", reward_mode, REWARD_MODES)
        if reward_weights is None:
            reward_weights = PairRewardWeights()
        elif isinstance(reward_weights, Mapping):
            names = {f.name for f in fields(PairRewardWeights)}
            unknown = [show(k) for k in reward_weights if not (isinstance(k, str) and k in names)]
            if unknown:
                raise ValueError(f"reward_weights has unknown key(s) {', '.join(unknown)}")
            try:
                reward_weights = build(PairRewardWeights, reward_weights)
            except ConfigError as err:  # ``reward_weights.phase = 1e+308 is outside ...``
                raise err.for_argument("reward_weights") from None
        elif not isinstance(reward_weights, PairRewardWeights):
            raise InputTypeError(f"reward_weights must be a PairRewardWeights, a dict or None, "
                                 f"got {show(reward_weights)}")
        self.reward_weights = reward_weights
        self.init_noise = _number("init_noise", init_noise, 0.0, 0.2)
        self.terrain_source = terrain
        if not callable(terrain) or isinstance(terrain, Terrain):
            resolve_terrain(terrain, np.random.default_rng(0))  # a bad terrain spec fails here
        self.render_mode = check_render_mode(render_mode, self.metadata["render_modes"])
        if render_mode is not None:
            require_pygame()  # fail here, naming the extra, not at the first frame

        self.possible_agents = list(AGENTS)
        self.agents: list[str] = []
        self.sim = PairBatch(self.params, Flat(), dt=dt,
                             pulse_amplitude=self.pulse_amplitude if self.pulse else 0.0,
                             pulse_duration=self.pulse_duration, u0_hip_limit=self.u0_hip_limit)
        # The observation columns of TagaBiped-v0 come from a core over this pair's batch.
        self._core = BipedEnvCore.over_batch(self.sim.batch, params=params, u0=[p.u0 for p in self.params],
                                             control_dt=self.control_dt)
        self._rng = np.random.default_rng()
        self._viewer: Any = None
        self.steps = 0
        self._prev_counts = np.zeros((2, 2))
        self._interaction_time = self.interaction_start
        self._terrain_spec = "flat"
        self._last_dx = np.zeros(2)  # the last observation's dx, dv (residual mode's equation 5)
        self._last_dv = np.zeros(2)
        self._last_action = np.zeros(2)
        self._gate = PhaseGate(1, stride_window(self.control_dt), self.residual_delay)
        # Built once per env, held by the env: a functools.lru_cache on the methods (the
        # PettingZoo habit) would hold every env ever made, and never free it.
        self.observation_spaces = {agent: spaces.Box(-OBS_BOUND, OBS_BOUND, (PAIR_OBS_SIZE,), np.float32)
                                   for agent in AGENTS}
        self.action_spaces = {agent: spaces.Box(-1.0, 1.0, (1,), np.float32) for agent in AGENTS}

    def _refuse_conflicts(self) -> None:
        """Refuse (``ValueError`` naming both) the options another one would override without
        a word (the class docstring's Arguments lists them); called once their values are checked."""
        if self.phase_offset != 0.0 and self.phase_offset_range is not None:
            refuse_together("phase_offset", "phase_offset_range", "the range draws the start phase at "
                            "every reset; give one")
        if not self.pulse:
            for name, default in (("pulse_amplitude", PULSE_AMPLITUDE), ("pulse_duration", PULSE_DURATION)):
                if getattr(self, name) != default:
                    refuse_together(name, "pulse=False", "there are no pulses")
        if self.action_mode not in RESIDUAL_MODES:
            for name, off in (("residual_deadzone", 0.0), ("residual_delay", 0.0), ("residual_gate", "time")):
                if getattr(self, name) != off:
                    refuse_together(name, f"action_mode={self.action_mode!r}",
                                    f"it acts in the residual modes {RESIDUAL_MODES} only")
        if not self.higher_center:
            for name, default in (("action_mode", "rate"), ("u0_hip_limit", U0_HIP_LIMIT)):
                if getattr(self, name) != default:
                    refuse_together(name, "higher_center=False", "the actions do not act (u0_hip stays 0)")

    # --- spaces ---------------------------------------------------------------------------
    def observation_space(self, agent: str) -> spaces.Box:
        return self.observation_spaces[AGENTS[self._agent_index(agent, "agent")]]

    def action_space(self, agent: str) -> spaces.Box:
        return self.action_spaces[AGENTS[self._agent_index(agent, "agent")]]

    def _agent_index(self, agent: Any, what: str) -> int:
        if isinstance(agent, str) and agent in AGENTS:
            return AGENTS.index(agent)
        raise ValueError(f"{what} must be one of {AGENTS}, got {show(agent)}")

    # --- episode --------------------------------------------------------------------------
    def reset(self, seed: int | None = None, options: dict | None = None
              ) -> tuple[dict[str, np.ndarray], dict[str, dict]]:
        check_reset_options(options, any_mapping=True)
        if seed is not None:
            seed = integer("seed", seed, 0)
            self._rng = np.random.default_rng(seed)
            for i, agent in enumerate(AGENTS):
                self.action_space(agent).seed(int(seed) + i)
        if self.draw_episode(self._rng):
            set_biped_params(self.sim, self._core, 1, self.params[1])
        terrain = resolve_terrain(self.terrain_source, self._rng)
        self._terrain_spec = terrain_spec(terrain)
        for i in range(2):
            self.sim.batch.set_terrain(i, terrain)
        states = np.stack([initial_state(p, terrain) for p in self.params])
        if self.init_noise > 0:
            perturb_link_angles(states, self._rng.normal(0.0, self.init_noise, (2, 4)))
        hold = phase_offset_hold(self.phase_offset)
        self._interaction_time = self.interaction_start + int(hold.max()) * CHUNK_DT
        self.sim.pulse_start[:] = self._interaction_time
        self.sim.reset(states, hold)
        self._gate.restart()
        if self._gain_rule:  # the last episode's factors go
            self.sim.set_gain_factor(GATE_GAIN, self._gate.factor.reshape(-1))
        self._core.hip_drive = np.zeros((2, 2))
        self.agents = list(AGENTS)
        self.steps = 0
        self._prev_counts = np.zeros((2, 2))
        phase = self.sim.phase()
        obs = self._observe(phase)
        infos = self._infos(np.zeros((2, 2)), np.zeros(2, bool), np.zeros(2, bool),
                            pair_phase_difference(self.sim, phase))
        if self.render_mode == "human":
            self.render()
        return self._per_agent(obs), infos

    def draw_episode(self, rng: np.random.Generator) -> bool:
        """Draw the next episode's ``character`` (and ``params``) and ``phase_offset`` from
        ``rng`` where ``character_ranges`` / ``phase_offset_range`` are set (before the
        terrain: a pair without ranges draws nothing); True if the character changed."""
        if self.phase_offset_range is not None:
            self.phase_offset = draw_phase_offset(rng, self.phase_offset_range)
        if self.character_ranges is None:
            return False
        self._set_character(draw_character(rng, self.character_ranges))
        return True

    def _set_character(self, character: Mapping[str, float]) -> None:
        partner = character_params(self.params[0], character)  # checks before anything changes
        self.character, self.params = dict(character), (self.params[0], partner)

    def _use_character(self, character: Mapping[str, float]) -> None:
        """``_set_character``, and this env's biped_1 walks with it."""
        self._set_character(character)
        set_biped_params(self.sim, self._core, 1, self.params[1])

    def _actions(self, actions: Mapping[str, Any]) -> np.ndarray:
        """The ``(2,)`` clipped actions, checked: a dict of both agents' finite ``(1,)`` actions."""
        if not isinstance(actions, Mapping):
            raise InputTypeError(f"actions must be a dict agent -> action, got {show(actions)}")
        for agent in actions:
            self._agent_index(agent, "actions key")
        clipped = []
        for agent in AGENTS:
            if agent not in actions:
                raise ValueError(f"actions has no entry for live agent {agent!r}")
            clipped.append(self.check_action(agent, actions[agent]))
        return np.array(clipped)

    def check_action(self, agent: str, action: Any) -> float:
        """``agent``'s action (a finite ``(1,)`` array) clipped to [-1, 1], or a
        ``ValueError`` naming the agent (the AEC env checks each action at its own step)."""
        value = action_array(f"action for {agent}", action, (1,))
        a = float(value[0])  # one element: Python float arithmetic beats np.clip on a scalar
        if not math.isfinite(a):
            raise ValueError(f"action for {agent} must be finite, got {value}")
        return min(max(a, -1.0), 1.0)

    def step(self, actions: Mapping[str, Any]):
        if not self.agents:
            raise RuntimeError("call reset() before step(), and again after the episode ended")
        sim = self.sim
        if self.residual_gate == "phase":
            acting: bool | np.ndarray = np.repeat(self._gate.open, 2)
        else:
            acting = residual_acting(self.residual_delay, sim.time, self._interaction_time)
        a = residual_action(self.action_mode, self._actions(actions), self.residual_deadzone, acting)
        self._last_action = a  # what the reward prices: the policy's own, not the slowing
        a = self._gate.slowed(a, self.gate_slowing)
        if self.gate_distance_gain > 0.0:
            a = self._gate.stiffened(a, self.gate_distance_gain, distance_action(self._last_dx))
        if self.higher_center and self._interaction_on():
            sim.set_u0_hip(hip_drive_target(self.action_mode, sim.u0_hip, a, self._last_dx,
                                            self._last_dv, self.control_dt, self.u0_hip_limit))
        self._core.hip_drive[:] = sim.u0_hip[:, None]  # both hips (the core's own array: get_state copies)
        if self._gain_rule:
            factor = self._gate.adapt_gain(self.gate_gain_rate, pair_phase_difference(sim), self.control_dt,
                                           self.gate_gain_proportional)
            sim.set_gain_factor(GATE_GAIN, factor)
        sim.advance(self.chunks_per_step)
        self.steps += 1
        fell, diverged = sim.ended()
        down = fell | diverged
        ended = bool(down.any())
        # The phase after the step, once: the observation, the rewards and the infos read it.
        phase = sim.phase()
        dphi = pair_phase_difference(sim, phase)
        if self.residual_gate == "phase":
            self._gate.update(np.abs(dphi[0::2]), np.array([sim.time - self._interaction_time]))
        obs = self._observe(phase)
        own = self._rewards(obs, dphi, down, ended)
        bad = contain_pairs(obs, own, self.reward_weights.fall)  # nothing non-finite leaves a step
        if bad is not None:
            diverged, ended = diverged | bad, True
        rewards = dict(zip(AGENTS, own.tolist(), strict=True))
        counts = sim.event_counts.copy()
        new_td, self._prev_counts = counts - self._prev_counts, counts
        infos = self._infos(new_td, fell, diverged, dphi)
        truncated = not ended and self.steps >= self.max_cycles
        terminations = dict.fromkeys(AGENTS, ended)
        truncations = dict.fromkeys(AGENTS, truncated)
        if ended or truncated:
            self.agents = []
        if self.render_mode == "human":
            self.render()
        return self._per_agent(obs), rewards, terminations, truncations, infos

    # --- pieces ---------------------------------------------------------------------------
    def _interaction_on(self) -> bool:
        return self.sim.time >= self._interaction_time - 1e-9

    def _observe(self, phase: np.ndarray) -> np.ndarray:
        """The ``(2, 71)`` observations now (``phase``: ``sim.phase()``); keeps their dx, dv."""
        obs = pair_observation(self._core, self.sim, np.full(2, self._interaction_on()), phase)
        self._last_dx = obs[:, DX_INDEX].astype(np.float64)  # what equation (5) reads, as a policy would
        self._last_dv = obs[:, DV_INDEX].astype(np.float64)
        return obs

    @staticmethod
    def _per_agent(obs: np.ndarray) -> dict[str, np.ndarray]:
        return {agent: obs[i] for i, agent in enumerate(AGENTS)}

    def _rewards(self, obs: np.ndarray, dphi: np.ndarray, down: np.ndarray, ended: bool) -> np.ndarray:
        """Both agents' rewards ``(2,)``."""
        return pair_rewards(self.reward_weights, obs, dphi, down, np.array([ended]), self._last_action,
                            self.reward_mode)

    def _infos(self, new_td: np.ndarray, fell: np.ndarray, diverged: np.ndarray,
               dphi: np.ndarray) -> dict[str, dict]:
        """Both agents' infos; ``dphi`` is ``pair_phase_difference`` now."""
        sim = self.sim
        # Python floats and bools by ``tolist`` (one call per array, not one per value).
        (x0, v0), (x1, v1) = sim.hip_motion().tolist()
        x, v = (x0, x1), (v0, v1)
        u0_hip, lag, a2 = sim.u0_hip.tolist(), dphi.tolist(), self._gate.factor.reshape(-1).tolist()
        fell, diverged = fell.tolist(), diverged.tolist()
        return {agent: {"time": sim.time, "hip_x": x[i], "hip_speed": v[i], "hip_distance": x[1 - i] - x[i],
                        "phase_difference": lag[i], "u0_hip": u0_hip[i], "a2_factor": a2[i],
                        "touchdowns": new_td[i].copy(),
                        "pulses_received": sim.pulses_received[i].astype(np.float64),
                        "fell": fell[i], "diverged": diverged[i], "terrain": self._terrain_spec}
                for i, agent in enumerate(AGENTS)}

    # --- rendering ------------------------------------------------------------------------
    def render(self) -> np.ndarray | None:
        """``rgb_array``: an ``(H, W, 3)`` uint8 frame with both bipeds (biped_0 blue,
        biped_1 red; the camera follows their mean hip x). ``human``: shows it."""
        if self.render_mode is None:
            import gymnasium as gym

            gym.logger.warn("render() called without a render_mode; pass render_mode='rgb_array' or 'human'")
            return None
        from ..render.frames import PALETTE, render_frame

        sim = self.sim
        states = sim.batch.state_matrix()
        x = sim.batch.hip_x
        bodies = [p.body for p in self.params]
        dphi = float(pair_phase_difference(sim)[0])
        frame = render_frame(states, sim.batch.terrains[0], [b.thigh_length for b in bodies],
                             [b.shank_length for b in bodies],
                             contacts=sim.batch.contacts(),
                             colors=PALETTE[:2], camera_x=float(x.mean()),
                             text=f"t = {sim.time:5.2f} s  dx = {x[1] - x[0]:+5.2f} m\n"
                                  f"phase diff = {dphi:+5.2f}")
        if self.render_mode == "rgb_array":
            return frame
        if self._viewer is None:
            from ..render.viewer import HumanViewer

            self._viewer = HumanViewer("Taga pair")
        self._viewer.show(frame, self.metadata["render_fps"])
        return None

    def close(self) -> None:
        if self._viewer is not None:
            self._viewer.close()
            self._viewer = None

    # --- analysis helpers -----------------------------------------------------------------
    def touchdowns(self, agent: str, side: str = "right") -> np.ndarray:
        """``(k, 2)`` this episode's touchdowns of ``agent``'s ``side`` ankle: time (s,
        episode time), ankle x (m)."""
        side = choice("side", side, ("right", "left"))
        return self.sim.touchdowns(self._agent_index(agent, "agent"), 0 if side == "right" else 1)

    # --- state save and restore -------------------------------------------------------------
    def get_state(self) -> dict[str, Any]:
        """A small picklable snapshot of the env (see "State save and restore" above), in
        the format ``envs.snapshot.PAIR_ENV_SNAPSHOT`` declares."""
        return PAIR_ENV_SNAPSHOT.write(
            self, character=dict(self.character), phase_offset=self.phase_offset, sim=self.sim.get_state(),
            rng=rng_state(self._rng),
            action_space_rngs=[rng_state(self.action_spaces[a].np_random) for a in AGENTS],
            steps=self.steps, prev_counts=self._prev_counts.copy(), interaction_time=self._interaction_time,
            agents=list(self.agents), hip_drive=self._core.hip_drive.copy(), terrain_spec=self._terrain_spec,
            last_dx=self._last_dx.copy(), last_dv=self._last_dv.copy(), gate=self._gate.get_state())

    def check_state(self, snapshot: Any) -> None:
        """Raise the ``SnapshotError`` (a ``ValueError`` naming the field) ``set_state``
        would raise for ``snapshot``; changes nothing."""
        def sim_part(value: Any, path: tuple[Any, ...], ctx: Context) -> Any:
            # A drawn character is the episode's: biped_1 walks with the snapshot's.
            params = list(self.params) if self.character_ranges is None else \
                [self.params[0], character_params(self.params[0], ctx.record["character"])]
            return self.sim.check_state(value, path=path, params=params)

        PAIR_ENV_SNAPSHOT.check(snapshot, (), Context(owner=self, parts={"PairBatch": sim_part}))

    def set_state(self, snapshot: dict[str, Any]) -> None:
        """Restore a ``get_state`` snapshot; the env continues bit for bit from there.
        Refused (``SnapshotError``, a ``ValueError`` naming the field; the env unchanged)
        for a snapshot of another env kind, settings or format, or with any field malformed."""
        self.check_state(snapshot)  # every part before any is restored: a refused snapshot changes nothing
        if self.character_ranges is not None:
            self._use_character(snapshot["character"])
        self.sim.set_state(snapshot["sim"], checked=True)
        self.phase_offset = float(snapshot["phase_offset"])
        self._rng = np.random.Generator(np.random.PCG64())
        set_rng_state(self._rng, snapshot["rng"])
        for agent, state in zip(AGENTS, snapshot["action_space_rngs"], strict=True):
            set_rng_state(self.action_spaces[agent].np_random, state, "action_space_rngs")
        self.steps = int(snapshot["steps"])
        self._prev_counts = snapshot["prev_counts"].copy()
        self._interaction_time = float(snapshot["interaction_time"])
        self.agents = list(snapshot["agents"])
        self._core.hip_drive = snapshot["hip_drive"].copy()
        self._terrain_spec = snapshot["terrain_spec"]
        self._last_dx, self._last_dv = snapshot["last_dx"].copy(), snapshot["last_dv"].copy()
        self._gate.set_state(snapshot["gate"])


TagaPairEnv.__doc__ = TagaPairEnv.__doc__.replace(
    "{observation_table}", PAIR_EXTRA.table(head=[PAIR_OWN_ROW]).replace("\n", "\n    "))
