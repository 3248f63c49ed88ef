"""The declared snapshot format of every env kind: what ``get_state`` writes and
``set_state`` accepts (the pieces: ``model.snapshot``).

``SNAPSHOTS`` maps each kind to its ``Record``: ``TagaBipedEnv``, ``TagaBipedVectorEnv``
and ``TagaPairEnv``, and the parts they hold, ``BipedEnvCore`` (drives and step
bookkeeping of k bipeds), ``BipedBatch`` (``model.batch.BATCH_SNAPSHOT``) and
``PairBatch`` / ``GroupBatch`` (``model.group``). Every snapshot carries ``format``
(``model.snapshot.FORMAT``) and ``kind``; an env's ``config`` holds the settings the
snapshot must match (it restores state, not settings). Each field declares its type,
shape (``"k"``: the bipeds the snapshot holds), dtype, range and finiteness; fields of
some configurations only (a curriculum's progress) are None elsewhere; the rules below
each record tie derived fields to what they derive from.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from operator import attrgetter
from typing import Any

import numpy as np

from ..model.batch import BATCH_SNAPSHOT, DRIVE_COLUMNS
from ..model.group import GROUP_SNAPSHOT, PAIR_SNAPSHOT
from ..model.params import BipedParams
from ..model.snapshot import (
    MAX_COUNT,
    Array,
    Context,
    Flag,
    Instance,
    Int,
    OneOf,
    Optional,
    Owned,
    Part,
    Path,
    Real,
    Record,
    RngState,
    Seq,
    Setting,
    Spec,
    Text,
    When,
    refuse,
    refuse_where,
    render,
    same,
    shown,
)
from ..validation import show
from .core import GAIN_OCTAVES, HIP_RANGE, OBS_BOUND, U0_RANGE
from .gate import GATE_GAIN_LIMIT, stride_window
from .mismatch import PHASE_OFFSET_LIMITS

_U0 = DRIVE_COLUMNS.index("u0")
_HIPS = [DRIVE_COLUMNS.index("u0_hip_right"), DRIVE_COLUMNS.index("u0_hip_left")]
_GAINS = [DRIVE_COLUMNS.index(f"gain_{k + 1}") for k in range(8)]


def _agree(values: np.ndarray, kernel: np.ndarray, path: Path, kernel_path: Path) -> None:
    """Refuse the first entry of ``values`` (field ``path``) that differs from what the
    kernel runs with (``kernel``, the same shape, read from ``kernel_path``)."""
    refuse_where(values != kernel, path, lambda at: f"= {shown(values[at])} differs from what the kernel "
                 f"runs with ({render(kernel_path)}: {shown(kernel[at])})")


# --- BipedEnvCore ------------------------------------------------------------------------------
def _core_drives(record: Mapping[str, Any], path: Path, ctx: Context) -> None:
    """u0, hip_drive and the gains nominal x gain_factors are the kernel's drives (batch.drives)."""
    drives, drives_path = record["batch"]["drives"], (*path, "batch", "drives")
    _agree(record["u0"], drives[:, _U0], (*path, "u0"), drives_path)
    _agree(record["hip_drive"], drives[:, _HIPS], (*path, "hip_drive"), drives_path)
    gains = ctx.owner.nominal_gains * record["gain_factors"]
    refuse_where(gains != drives[:, _GAINS], (*path, "gain_factors"),
                 lambda at: f"= {shown(record['gain_factors'][at])} gives the gain {shown(gains[at])}, the "
                 f"kernel runs with {shown(drives[at[0], _GAINS[at[1]]])} ({render(drives_path)})")


CORE_SNAPSHOT = Record({
    "batch": Part("BipedBatch"),
    "u0": Array("float64", ("k",), low=lambda core: core.params.u0 - U0_RANGE,
                high=lambda core: core.params.u0 + U0_RANGE),
    "gain_factors": Array("float64", ("k", 8), low=2.0 ** -GAIN_OCTAVES, high=2.0 ** GAIN_OCTAVES),
    "hip_drive": Array("float64", ("k", 2), low=-HIP_RANGE, high=HIP_RANGE),
    "steps": Array("int64", ("k",), low=0, high=MAX_COUNT),
    "start_x": Array("float64", ("k",)),
    "prev_x": Array("float64", ("k",)),
    "prev_work": Array("float64", ("k",), low=0.0),
    "prev_td": Array("float64", ("k", 2), low=0.0, whole=True),
    "ended": Array("bool", ("k",)),
}, kind="BipedEnvCore", rules=(_core_drives,))
"""k bipeds of an env core: their batch, the drives the actions set (u0 within
+-``U0_RANGE`` of the nominal one, gain factors within 2**+-``GAIN_OCTAVES``, hip drives
within +-``HIP_RANGE``), env steps, and the hip x (m), work (J) and touchdown counts at
the episode start and the last step."""


# --- curricula ---------------------------------------------------------------------------------
def _curriculum_counts(record: Mapping[str, Any], path: Path, ctx: Context) -> None:
    """history holds the last min(episodes_at_level, window) outcomes; episodes >=
    episodes_at_level; reviewing only with review > 0 above level 0."""
    curriculum, history, at_level = ctx.owner, record["history"], record["episodes_at_level"]
    want = min(at_level, curriculum.window)
    if len(history) != want:
        raise refuse((*path, "history"), f"has {len(history)} outcomes; episodes_at_level = {at_level} "
                     f"leaves {want} in the window of {curriculum.window}")
    if record["episodes"] < at_level:
        raise refuse((*path, "episodes"), f"= {record['episodes']} must be >= episodes_at_level = {at_level}")
    if record["reviewing"] and (curriculum.review == 0.0 or record["level_index"] == 0):
        raise refuse((*path, "reviewing"), "= True, but only a curriculum with review > 0 replays earlier "
                     "levels, and only above level 0")


CURRICULUM_STATE = Record({
    "level_index": Int(0, lambda curriculum: curriculum.n_levels - 1),
    "history": Seq(Flag(), max_length=lambda curriculum: curriculum.window),
    "episodes_at_level": Int(0, MAX_COUNT),
    "episodes": Int(0, MAX_COUNT),
    "level_names": Setting(lambda curriculum: [level.name for level in curriculum.levels]),
    "reviewing": Flag(),
}, rules=(_curriculum_counts,))
"""A curriculum's progress (``Curriculum.state_dict``) of a curriculum with these levels."""


def _level_names(curriculum: Any) -> tuple[str, ...] | None:
    return None if curriculum is None else tuple(level.name for level in curriculum.levels)


def _biped_config(curriculum_of: Callable[[Any], Any]) -> Record:
    """The settings of a biped env (single or vector) a snapshot must match."""
    return Record({
        "n": Setting(attrgetter("core.n"), Int(1)),
        "action_mode": Setting(attrgetter("core.action_mode"), Text()),
        "action_deadzone": Setting(attrgetter("core.action_deadzone"), Real()),
        "dt": Setting(attrgetter("core.batch.dt"), Real()),
        "control_dt": Setting(attrgetter("core.control_dt"), Real()),
        "params": Setting(attrgetter("core.params"), Instance(BipedParams, revalidate=False)),
        "curriculum": Setting(lambda env: _level_names(curriculum_of(env))),
    })


# --- TagaBipedEnv ------------------------------------------------------------------------------
def _terrain_spec(record: Mapping[str, Any], path: Path, ctx: Context) -> None:
    """terrain_spec is the spec string of the episode's terrain (core.batch.terrains[0])."""
    want = record["core"]["batch"]["terrains"][0].spec_string()
    if record["terrain_spec"] != want:
        raise refuse((*path, "terrain_spec"), f"= {show(record['terrain_spec'])} differs from {want!r}, "
                     "the spec string of core.batch.terrains[0]")


BIPED_SNAPSHOT = Record({
    "config": _biped_config(attrgetter("curriculum")),
    "core": Part("BipedEnvCore"),
    "rng": RngState(lambda env: env.np_random),
    "action_space_rng": RngState(lambda env: env.action_space.np_random),
    "episode_open": Flag(),
    "terrain_spec": Text(),
    "curriculum": When(lambda ctx: ctx.owner.curriculum is not None,
                       Owned(attrgetter("curriculum"), CURRICULUM_STATE, "curriculum"),
                       "this env has no curriculum"),
}, kind="TagaBipedEnv", rules=(_terrain_spec,))
"""``TagaBipedEnv``: its settings, the core of its one biped, the env's and the action
space's generator states, whether an episode is open, its terrain's spec string and the
curriculum's progress (None without one)."""


# --- TagaBipedVectorEnv ------------------------------------------------------------------------
def _terrain_specs(record: Mapping[str, Any], path: Path, ctx: Context) -> None:
    """terrain_specs are the spec strings of the envs' terrains (core.batch.terrains)."""
    specs: dict[int, str] = {}
    for j, terrain in enumerate(record["core"]["batch"]["terrains"]):
        want = specs.setdefault(id(terrain), terrain.spec_string())
        if record["terrain_specs"][j] != want:
            raise refuse((*path, "terrain_specs", j), f"= {show(record['terrain_specs'][j])} differs from "
                         f"{want!r}, the spec string of core.batch.terrains[{j}]")


def _vector_curriculum(env: Any) -> Any:
    return None if env.curricula is None else env.curricula[0]


VECTOR_SNAPSHOT = Record({
    "config": _biped_config(_vector_curriculum),
    "index": Optional(Int(0, lambda env: env.num_envs - 1)),
    "core": Part("BipedEnvCore"),
    "rngs": Seq(RngState(), "k"),
    "action_space_rng": When(lambda ctx: ctx.record["index"] is None,
                             RngState(lambda env: env.action_space.np_random),
                             "a one-env snapshot leaves the action space's generator alone"),
    "autoreset": Array("bool", ("k",)),
    "episode_open": Array("bool", ("k",)),
    "terrain_specs": Seq(Text(), "k"),
    "curricula": When(lambda ctx: ctx.owner.curricula is not None,
                      Seq(Owned(_vector_curriculum, CURRICULUM_STATE, "curriculum"), "k"),
                      "this env has no curriculum"),
}, kind="TagaBipedVectorEnv", rules=(_terrain_specs,))
"""``TagaBipedVectorEnv``: all ``num_envs`` envs (``index`` None) or env ``index`` alone
(k = 1): settings, the core of the k bipeds, each env's generator state, pending
autoresets, open episodes, terrain spec strings and curriculum progress, and for all
envs the action space's generator state."""


# --- TagaPairEnv -------------------------------------------------------------------------------
@dataclass(frozen=True)
class Character(Spec):
    """biped_1's character: without ``character_ranges`` the env's own ``character``,
    else a draw of them (the keys of one box, each within its range)."""

    def check(self, value: Any, path: Path, ctx: Context) -> None:
        env = ctx.owner
        if env.character_ranges is None:
            Setting(attrgetter("character")).check(value, path, ctx)
            return
        if not isinstance(value, Mapping):
            raise refuse(path, f"must be a dict, got {show(value)}", type_error=True)
        boxes = [box for box in env.character_ranges if {key for key, _, _ in box} == set(value)]
        if not boxes:
            keys = [[key for key, _, _ in box] for box in env.character_ranges]
            raise refuse(path, f"has keys {sorted(map(str, value))}; a draw of character_ranges has the keys "
                         f"of one box: {keys}")
        for n, box in enumerate(boxes):
            try:
                for key, low, high in box:
                    Real(low, high).check(value[key], (*path, key), ctx)
                return
            except ValueError:
                if n == len(boxes) - 1:
                    raise


def _pair_params(env: Any) -> Any:
    """biped_0's params and biped_1's, or its ``character_ranges`` (a drawn character is state)."""
    return tuple(env.params) if env.character_ranges is None else (env.params[0], env.character_ranges)


def _pair_setting(name: str, spec: Spec) -> Setting:
    return Setting(attrgetter(name), spec)


PAIR_CONFIG = Record({
    "params": Setting(_pair_params),
    "pulse": _pair_setting("pulse", Flag()),
    "pulse_amplitude": _pair_setting("pulse_amplitude", Real()),
    "pulse_duration": _pair_setting("pulse_duration", Real()),
    "higher_center": _pair_setting("higher_center", Flag()),
    "action_mode": _pair_setting("action_mode", Text()),
    "residual_deadzone": _pair_setting("residual_deadzone", Real()),
    "residual_delay": _pair_setting("residual_delay", Real()),
    "residual_gate": _pair_setting("residual_gate", Text()),
    "gate_slowing": _pair_setting("gate_slowing", Real()),
    "gate_gain_rate": _pair_setting("gate_gain_rate", Real()),
    "gate_gain_proportional": _pair_setting("gate_gain_proportional", Real()),
    "gate_distance_gain": _pair_setting("gate_distance_gain", Real()),
    "u0_hip_limit": _pair_setting("u0_hip_limit", Real()),
    "dt": _pair_setting("sim.batch.dt", Real()),
    "control_dt": _pair_setting("control_dt", Real()),
})
"""The pair env's settings a snapshot must match."""


def _gate_at_rest(record: Mapping[str, Any], path: Path, ctx: Context) -> None:
    """Without the phase gate the gate stays closed and empty; without a gain rule its
    factors stay 1; without the proportional part the walked factor is the integral."""
    env = ctx.owner
    no_rule = env.gate_gain_rate == 0.0 and env.gate_gain_proportional == 0.0
    rest = {"history": 0.0, "samples": 0, "open": False, "gain": 1.0, "factor": 1.0}
    if env.residual_gate == "phase":
        rest = {"gain": 1.0, "factor": 1.0} if no_rule else {}
    for key, value in rest.items():
        refuse_where(record[key] != value, (*path, key), lambda at, key=key, value=value: (
            f"= {shown(record[key][at])}, but it stays {value!r} with "
            f"residual_gate = {env.residual_gate!r}, gate_gain_rate = {env.gate_gain_rate!r}, "
            f"gate_gain_proportional = {env.gate_gain_proportional!r}"))
    if env.gate_gain_proportional == 0.0:
        refuse_where(record["factor"] != record["gain"], (*path, "factor"),
                     lambda at: f"= {shown(record['factor'][at])} differs from gain = "
                                f"{shown(record['gain'][at])} (without gate_gain_proportional the walked "
                                "factor is the integral)")


_GAIN_LOW, _GAIN_HIGH = 1.0 - GATE_GAIN_LIMIT, 1.0 + GATE_GAIN_LIMIT
GATE_STATE = Record({
    "history": Array("float64", (1, lambda env: 2 * stride_window(env.control_dt)), low=0.0, high=0.5),
    "samples": Array("int64", (1,), low=0, high=MAX_COUNT),
    "open": Array("bool", (1,)),
    "gain": Array("float64", (1, 2), low=_GAIN_LOW, high=_GAIN_HIGH),
    "factor": Array("float64", (1, 2), low=_GAIN_LOW, high=_GAIN_HIGH),
}, rules=(_gate_at_rest,))
"""The pair env's ``PhaseGate``: two strides of |phase difference| samples (cycles),
the sample count, the latch, the integral and walked a2 factors (1 +- ``GATE_GAIN_LIMIT``)."""


def _pair_derived(record: Mapping[str, Any], path: Path, ctx: Context) -> None:
    """steps x chunks_per_step = sim.chunk; prev_counts are the touchdowns in sim.events;
    hip_drive is sim.u0_hip on both hips; both bipeds walk the terrain terrain_spec names;
    without phase_offset_range phase_offset is the env's own, with it inside that range."""
    env, sim = ctx.owner, record["sim"]
    steps, chunk = record["steps"], sim["chunk"]
    if steps * env.chunks_per_step != chunk:
        raise refuse((*path, "steps"), f"= {steps}, but sim.chunk = {chunk} is "
                     f"{chunk / env.chunks_per_step:g} env steps of {env.chunks_per_step} chunks")
    counts = np.array([[len(side) for side in biped] for biped in sim["events"]], np.float64)
    refuse_where(record["prev_counts"] != counts, (*path, "prev_counts"),
                 lambda at: f"= {shown(record['prev_counts'][at])} differs from the {counts[at]:g} "
                            f"touchdowns in sim.events[{at[0]}][{at[1]}]")
    hips = np.repeat(sim["u0_hip"][:, None], 2, axis=1)
    _agree(record["hip_drive"], hips, (*path, "hip_drive"), (*path, "sim", "u0_hip"))
    terrains = sim["batch"]["terrains"]
    if not same(terrains[1], terrains[0]):
        raise refuse((*path, "sim", "batch", "terrains", 1), "differs from terrains[0] (both bipeds walk one "
                     "terrain)")
    want = terrains[0].spec_string()
    if record["terrain_spec"] != want:
        raise refuse((*path, "terrain_spec"), f"= {show(record['terrain_spec'])} differs from {want!r}, the "
                     "spec string of sim.batch.terrains[0]")
    offset, interval = record["phase_offset"], env.phase_offset_range
    low, high = (env.phase_offset, env.phase_offset) if interval is None else interval
    if not low <= offset <= high:
        where = "the env's own" if interval is None else "within phase_offset_range"
        raise refuse((*path, "phase_offset"), f"= {offset!r} must be {where}: [{low!r}, {high!r}]")


PAIR_ENV_SNAPSHOT = Record({
    "config": PAIR_CONFIG,
    "character": Character(),
    "phase_offset": Real(*PHASE_OFFSET_LIMITS),
    "sim": Part("PairBatch"),
    "rng": RngState(),
    "action_space_rngs": Seq(RngState(), 2),
    "steps": Int(0, MAX_COUNT),
    "prev_counts": Array("float64", (2, 2), low=0.0, whole=True),
    "interaction_time": Real(0.0, 1.0e4),
    "agents": OneOf(lambda env: ([], list(env.possible_agents))),
    "hip_drive": Array("float64", (2, 2)),
    "terrain_spec": Text(),
    "last_dx": Array("float64", (2,), low=-OBS_BOUND, high=OBS_BOUND),
    "last_dv": Array("float64", (2,), low=-OBS_BOUND, high=OBS_BOUND),
    "gate": GATE_STATE,
}, kind="TagaPairEnv", rules=(_pair_derived,))
"""``TagaPairEnv``: settings, the episode's character and start phase, the two bipeds'
``PairBatch``, the env's and both action spaces' generator states, env steps, the
touchdown counts at the last step, the interaction start (s), the live agents
(all or none), the hip drives, the terrain's spec string, the last observation's hip
distance (m) and speed difference (m/s), and the phase gate."""

SNAPSHOTS: dict[str, Record] = {
    "TagaBipedEnv": BIPED_SNAPSHOT, "TagaBipedVectorEnv": VECTOR_SNAPSHOT, "TagaPairEnv": PAIR_ENV_SNAPSHOT,
    "BipedEnvCore": CORE_SNAPSHOT, "BipedBatch": BATCH_SNAPSHOT, "GroupBatch": GROUP_SNAPSHOT,
    "PairBatch": PAIR_SNAPSHOT,
}
"""Every snapshot kind's declared format."""

__all__ = ["BIPED_SNAPSHOT", "CORE_SNAPSHOT", "CURRICULUM_STATE", "GATE_STATE", "PAIR_CONFIG",
           "PAIR_ENV_SNAPSHOT", "SNAPSHOTS", "VECTOR_SNAPSHOT", "Character"]
