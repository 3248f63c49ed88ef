"""The envs' keyword arguments as config classes: the keys a train YAML's ``env`` section may hold.

``BipedEnvConfig`` lists the keyword arguments of ``TagaBipedEnv`` (and, with ``num_envs``
in front, ``TagaBipedVectorEnv``), ``PairEnvConfig`` those of ``TagaPairEnv``; a test holds
their fields equal to the constructors' parameters (``inspect.signature``), so the lists
cannot drift. Values are the constructors' business (they check every one, naming it);
the config classes check the keys and turn a ``reward_weights`` mapping into the env's
weights dataclass. Fields marked ``yaml=False`` (``params`` objects, ``render_mode``,
``curriculum``) are not keys of a train YAML's ``env`` section (``params`` of the pair is,
as a preset name).

    env_kwargs(BipedEnvConfig, {"control_dt": 0.02, "reward_weights": {"alive": 2.0}})
    # -> {"control_dt": 0.02, "reward_weights": RewardWeights(alive=2.0, ...)}
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from enum import Enum
from typing import Any

from gymnasium.vector import AutoresetMode

from ..config import (
    Choice,
    Config,
    ConfigError,
    Custom,
    Flag,
    Integer,
    ListOf,
    Nested,
    Number,
    Optional,
    Text,
    anything,
    check_keys,
    custom,
    describe,
)
from ..model import MAX_PUSHES, NOMINAL
from ..model.params import DT_MAX, DT_MIN
from .core import ACTION_MODES, CONTROL_DT, CONTROL_DT_MAX, ENV_DT, MAX_EPISODE_STEPS, RewardWeights
from .gate import GATE_DISTANCE_GAIN_MAX, GATE_GAIN_PROPORTIONAL_MAX, RESIDUAL_GATES
from .mismatch import PHASE_OFFSET_LIMITS
from .pair import ACTION_MODES as PAIR_ACTION_MODES
from .pair import (
    CHARACTER_RANGES,
    CHUNK_DT,
    INTERACTION_START,
    PULSE_AMPLITUDE,
    PULSE_DURATION,
    REWARD_MODES,
    U0_HIP_LIMIT,
    U0_HIP_LIMIT_MAX,
    PairRewardWeights,
)
from .vector import MAX_NUM_ENVS

__all__ = ["BipedEnvConfig", "PairEnvConfig", "VectorEnvConfig", "arguments_table", "argument_rows",
           "format_default", "env_kwargs", "yaml_keys"]


def _weights(cls: type) -> Any:
    """A reward-weights check: ``None``, a ``cls`` or a mapping of its fields."""

    def check(value: Any) -> Any:
        if value is None:
            return None
        if not isinstance(value, (cls, Mapping)):
            raise ConfigError("", f"must be a mapping of {cls.__name__} fields, got {describe(value)}",
                              type_error=True)
        return Nested(cls)(value)

    return check


@dataclass(frozen=True)
class BipedEnvConfig(Config):
    """Keyword arguments of ``TagaBipedEnv`` / ``TagaBipedVectorEnv`` (see their docstrings).

    Each field's metadata says what the docs' Arguments table prints (``arguments_table``):
    ``doc`` the meaning, ``bounds`` the numeric range the constructor checks ``(low, high,
    low_open, high_open)`` with its ``unit``, ``allowed`` the values in words, ``kind`` the
    type where the annotation does not say it."""

    terrain: Any = anything(None, kind="Terrain, str, callable or None",
                            allowed="a `Terrain`; a spec string (`slope:0.05@3`); a callable `rng -> "
                                    "Terrain`, drawn at every reset; the vector env also takes a list of "
                                    "`num_envs` of these; not with `curriculum`",
                            doc="the ground of every episode (None: flat)")
    action_mode: str = anything("u0+gains", allowed=ACTION_MODES,
                                doc="what the action sets: u0; u0 and the gains a1-a8; and the hip drives")
    control_dt: float = anything(CONTROL_DT, bounds=(0.0, CONTROL_DT_MAX, True, False), unit="s",
                                 allowed="a whole number of `dt`", doc="simulated time of one env step")
    dt: float = anything(ENV_DT, bounds=(DT_MIN, DT_MAX, False, False), unit="s", doc="RK4 step")
    params: Any = anything(NOMINAL, yaml=False, kind="BipedParams",
                           allowed="a `BipedParams` (`NOMINAL`, `CORRECTED_1991`, `PAPER_1991`, "
                                   "or one made with `.with_(...)`)",
                           doc="the biped's parameters; action 0 walks with these")
    max_episode_steps: int | None = anything(1000, bounds=(1, MAX_EPISODE_STEPS, False, False),
                                             allowed="or None (single env: no truncation of its own, "
                                                     "a `TimeLimit` wrapper's)",
                                             doc="env steps before truncation")
    reward_weights: RewardWeights | None = custom(_weights(RewardWeights), default=None,
                                                  text="a `RewardWeights` (each weight in [0, 1e6]) or None",
                                                  doc="reward terms (None: `RewardWeights()`)")
    target_speed: float | None = anything(None, bounds=(0.0, 5.0, True, True), unit="m/s",
                                          allowed="or None; not with a `reward_weights.target_speed`",
                                          doc="reward tracking this speed instead of forward progress")
    init_noise: float = anything(0.0, bounds=(0.0, 0.2, False, False), unit="rad",
                                 doc="std of the noise on the initial link angles, drawn at every reset")
    pushes: Any = anything((), kind="list of Push",
                           allowed=f"at most {MAX_PUSHES} `Push` or `(force_x, duration, start[, force_y])` "
                                   "tuples (N, s, s, N); not with `curriculum`",
                           doc="pushes on the hip in every episode")
    curriculum: Any = anything(None, yaml=False, kind="Curriculum, str or None",
                               allowed="a `Curriculum`, a shipped name (`\"slopes\"`) or a YAML path",
                               doc="terrain curriculum: each episode's terrain and pushes from its level")
    action_deadzone: float = anything(0.0, bounds=(0.0, 0.5, False, True),
                                      doc="dead band on every action component: |a| within it acts as 0")
    render_mode: str | None = anything(None, yaml=False, allowed=("human", "rgb_array"),
                                       doc="rendering (the vector env: `\"rgb_array\"` only)")


@dataclass(frozen=True)
class VectorEnvConfig(Config):
    """The vector env's own keyword arguments, before ``BipedEnvConfig``'s (not train YAML keys:
    a train config's ``n_envs`` sets the number of envs)."""

    num_envs: int = anything(1, yaml=False, bounds=(1, MAX_NUM_ENVS, False, False),
                             doc="bipeds stepped by one kernel call")
    autoreset_mode: Any = anything(AutoresetMode.NEXT_STEP, yaml=False, kind="AutoresetMode or str",
                                   allowed="`AutoresetMode.NEXT_STEP`, `AutoresetMode.DISABLED` (or "
                                           "`\"NextStep\"`, `\"Disabled\"`)",
                                   doc="ended envs restart on their next step, or wait for "
                                       "`reset(options={\"reset_mask\": mask})`")


_PHASE_GATE = "with `residual_gate=\"phase\"` and a residual `action_mode`"


@dataclass(frozen=True)
class PairEnvConfig(Config):
    """Keyword arguments of ``TagaPairEnv`` (see its docstring; metadata as ``BipedEnvConfig``'s)."""

    params: Any = anything(NOMINAL, kind="BipedParams",
                           allowed="a `BipedParams`; in a train YAML a preset name (`nominal`, "
                                   "`corrected1991`, `claim`)",
                           doc="biped_0's parameters; biped_1's are these with its `character`")
    character: Any = anything(None, kind="dict or None",
                              allowed="keys " + ", ".join(f"`{key}` [{low:g}, {high:g}]"
                                                          for key, (low, high) in CHARACTER_RANGES.items()),
                              doc="biped_1 relative to biped_0 (None: u0 + 0.15; `{}`: identical)")
    pulse: bool = anything(True, doc="touchdown pulses into the other biped's same-side hip flexor")
    pulse_amplitude: float = anything(PULSE_AMPLITUDE, bounds=(-10.0, 10.0, False, False),
                                      doc="input added to the hip flexor neuron by a pulse (the default "
                                          "with `pulse=False`)")
    pulse_duration: float = anything(PULSE_DURATION, bounds=(CHUNK_DT, 1.0, False, False), unit="s",
                                     doc="length of a pulse (the default with `pulse=False`)")
    higher_center: bool = anything(True, doc="the agents' actions act (False: u0_hip stays 0)")
    action_mode: str = anything("rate", allowed=PAIR_ACTION_MODES,
                                doc="what the action sets: the hip drive's rate, its level, or a residual "
                                    "on equation (5) (the default with `higher_center=False`)")
    phase_offset: float = anything(0.0, bounds=(*PHASE_OFFSET_LIMITS, False, False), unit="cycles",
                                   doc="biped_1 starts this fraction of a stride later (negative: biped_0)")
    interaction_start: float = anything(INTERACTION_START, bounds=(0.0, 600.0, False, False), unit="s",
                                        doc="from this long after the later start, pulses and actions act")
    max_cycles: int = anything(1500, bounds=(1, MAX_EPISODE_STEPS, False, False),
                               doc="env steps before truncation")
    control_dt: float = anything(CONTROL_DT, bounds=(CHUNK_DT, 1.0, False, False), unit="s",
                                 allowed=f"a whole number of {CHUNK_DT:g} s",
                                 doc="simulated time of one env step")
    dt: float = anything(ENV_DT, bounds=(DT_MIN, DT_MAX, False, False), unit="s", doc="RK4 step")
    reward_mode: str = anything("shared", allowed=REWARD_MODES,
                                doc="both agents get the mean reward, or each its own")
    reward_weights: PairRewardWeights | None = custom(_weights(PairRewardWeights), default=None,
                                                      text="a `PairRewardWeights`, a mapping of its fields "
                                                           "(each weight in [0, 1e6]), or None",
                                                      doc="reward terms, the dataclass or a mapping "
                                                          "(None: `PairRewardWeights()`)")
    terrain: Any = anything(None, kind="Terrain, str, callable or None",
                            allowed="as `TagaBiped-v0`'s", doc="the ground, the same for both bipeds")
    init_noise: float = anything(0.0, bounds=(0.0, 0.2, False, False), unit="rad",
                                 doc="std of the noise on each biped's initial link angles")
    residual_deadzone: float = anything(0.0, bounds=(0.0, 0.5, False, True),
                                        doc="residual modes: |a| within it acts as equation (5) alone")
    residual_delay: float = anything(0.0, bounds=(0.0, 600.0, False, False), unit="s",
                                     doc="residual modes: the residual acts this long after the interaction "
                                         "starts (phase gate: from then on a stall opens it)")
    residual_gate: str = anything("time", allowed=RESIDUAL_GATES,
                                  doc="when the residual starts: after the delay, or when the pair's phase "
                                      "has settled (`envs.gate.PhaseGate`)")
    gate_slowing: float = anything(0.0, bounds=(0.0, 1.0, False, False), unit="rate-action units",
                                   allowed=_PHASE_GATE,
                                   doc="behind the open gate, both hip drives lowered together while the "
                                       "pair is out of phase")
    gate_gain_rate: float = anything(0.0, bounds=(0.0, 1.0, False, False), unit="1/s per cycle",
                                     allowed=_PHASE_GATE,
                                     doc="behind the open gate, each biped's sensory gain a2 moves against "
                                         "its phase lead (within x 0.8-1.2)")
    gate_gain_proportional: float = anything(0.0, bounds=(0.0, GATE_GAIN_PROPORTIONAL_MAX, False, False),
                                             unit="per cycle", allowed=_PHASE_GATE,
                                             doc="the a2 factor is the gain integral minus this times the "
                                                 "phase difference")
    gate_distance_gain: float = anything(0.0, bounds=(0.0, GATE_DISTANCE_GAIN_MAX, False, False),
                                         unit="times equation (5)'s c1 term", allowed=_PHASE_GATE,
                                         doc="behind the open gate, extra hip-distance term in each rate "
                                             "action")
    u0_hip_limit: float = anything(U0_HIP_LIMIT, bounds=(0.0, U0_HIP_LIMIT_MAX, False, False),
                                   doc="bound of every hip drive u0_hip (the default with "
                                       "`higher_center=False`)")
    character_ranges: Any = anything(None, kind="list of dict or None",
                                     allowed="boxes `{key: [low, high]}` over the `character` keys; not "
                                             "with `character`",
                                     doc="biped_1's character drawn at every reset, in one box")
    phase_offset_range: Any = anything(None, kind="[low, high] or None",
                                       allowed="cycles, within [{:g}, {:g}]; not with a nonzero "
                                               "`phase_offset`".format(*PHASE_OFFSET_LIMITS),
                                       doc="the start phase drawn at every reset (instead of `phase_offset`)")
    render_mode: str | None = anything(None, yaml=False, allowed=("human", "rgb_array"), doc="rendering")


def yaml_keys(cls: type) -> tuple[str, ...]:
    """The keys of ``cls`` a train YAML's ``env`` section may hold."""
    return tuple(f.name for f in dataclasses.fields(cls) if f.metadata.get("yaml", True))


def env_kwargs(cls: type, data: Any) -> dict[str, Any]:
    """The given keys of an ``env`` mapping as constructor kwargs (``reward_weights`` as the
    weights dataclass); an unknown key or bad weights raise :class:`ConfigError` naming the key."""
    check_keys(data, yaml_keys(cls))
    out = dict(data)
    if out.get("reward_weights") is not None:
        field = next(f for f in dataclasses.fields(cls) if f.name == "reward_weights")
        try:
            out["reward_weights"] = field.metadata["check"](out["reward_weights"])
        except ConfigError as err:
            raise err.under("reward_weights") from None
    return out


# ---------------------------------------------------------------------------------------------------------
# The docs' Arguments tables, from the fields' metadata


def _number_text(value: float) -> str:
    """A bound as the table prints it: ``0.2``, ``1e-6``, ``10**9`` as ``1e9``, ``2**20`` and
    ``2**32 - 1`` so."""
    if isinstance(value, int):
        digits = str(value)
        if value < 10**6:
            return digits
        if digits.strip("0") == "1":
            return f"1e{len(digits) - 1}"
        if value & (value - 1) == 0:
            return f"2**{value.bit_length() - 1}"
        return f"2**{value.bit_length()} - 1" if value & (value + 1) == 0 else digits
    text = f"{value:g}"
    mantissa, _, exponent = text.partition("e")
    return f"{mantissa}e{int(exponent)}" if exponent else text


def format_default(value: Any) -> str:
    """A default as the Arguments table prints it (``NOMINAL`` by name, strings quoted)."""
    if value is NOMINAL:
        return "NOMINAL"
    if isinstance(value, str):
        return f'"{value}"'
    if isinstance(value, Enum):
        return f"{type(value).__name__}.{value.name}"
    if dataclasses.is_dataclass(value) and not isinstance(value, type) and value == type(value)():
        return f"{type(value).__name__}()"
    return repr(value)


def _interval(low: Any, high: Any, low_open: bool = False, high_open: bool = False) -> str:
    """``[low, high]``, ``(low, high]``, ``>= low`` or ``<= high`` (infinite or None ends left out)."""
    has_low = low is not None and low != -math.inf
    has_high = high is not None and high != math.inf
    if has_low and has_high:
        ends = f"{_number_text(low)}, {_number_text(high)}"
        return f"{'(' if low_open else '['}{ends}{')' if high_open else ']'}"
    if has_low:
        return f"{'>' if low_open else '>='} {_number_text(low)}"
    return f"{'<' if high_open else '<='} {_number_text(high)}" if has_high else ""


def _options(options: tuple[Any, ...]) -> str:
    return ", ".join(f'`"{o}"`' if isinstance(o, str) else f"`{o!r}`" for o in options)


def _check_text(check: Any) -> str:
    """The values a config field's check takes, in words (the fields of ``taga_envs.config``)."""
    if isinstance(check, Number):
        return _interval(check.low, check.high, check.low_open, check.high_open)
    if isinstance(check, Integer):
        return " ".join(p for p in ("an integer", _interval(check.low, check.high)) if p)
    if isinstance(check, Choice):
        return _options(check.options)
    if isinstance(check, Flag):
        return "`true`, `false`"
    if isinstance(check, Optional):
        inner = _check_text(check.inner)
        return f"{inner}, or null" if inner else "or null"
    if isinstance(check, ListOf):
        inner = _check_text(check.item)
        return "a list" + (f" of {inner}" if inner else "")
    if isinstance(check, Text):
        return "a string"
    if isinstance(check, Nested):
        return f"a mapping of `{check.cls.__name__}`'s keys"
    if isinstance(check, Custom):
        return check.text
    return ""


def _allowed_text(f: dataclasses.Field) -> str:
    meta = f.metadata
    parts = []
    if "bounds" in meta:
        parts.append(" ".join(p for p in (_interval(*meta["bounds"]), meta.get("unit", "")) if p))
    elif meta.get("unit"):
        parts.append(meta["unit"])
    allowed = meta.get("allowed") or _check_text(meta.get("check"))
    if isinstance(allowed, tuple):
        parts.append(_options(allowed))
    elif allowed:
        parts.append(allowed)
    if not parts and f.type in ("bool", bool):
        parts.append("`True`, `False`")
    return "; ".join(parts)


def argument_rows(cls: type) -> list[tuple[str, str, str, str, str]]:
    """``(name, type, allowed, default, meaning)`` of every field of config class ``cls``."""
    rows = []
    for f in dataclasses.fields(cls):
        kind = f.metadata.get("kind") or str(f.type).replace(" | ", " or ")
        default = f.default if f.default_factory is dataclasses.MISSING else f.default_factory()
        if default is dataclasses.MISSING:
            default = "(required)"
        rows.append((f.name, kind, _allowed_text(f), format_default(default), f.metadata.get("doc", "")))
    return rows


def _escape(text: str) -> str:
    """``text`` for a Markdown table cell: ``<`` outside code spans escaped (not a tag)."""
    parts = text.split("`")
    return "`".join(p.replace("<", "\\<") if i % 2 == 0 else p for i, p in enumerate(parts))


def arguments_table(*classes: type, head: str = "argument") -> str:
    """The Markdown table ``| argument | type | allowed | default | meaning |`` of the fields of
    config classes ``classes`` in order (``VectorEnvConfig, BipedEnvConfig`` for the vector
    env): what the docs' env pages print, so that they cannot drift from the constructors (a
    test holds the config classes equal to them). Any ``taga_envs.config.Config`` class
    works (the docs print the train, bench and sweep YAMLs' keys so, ``head="key"``): the
    allowed values come from the fields' checks where no ``bounds`` / ``allowed`` is given."""
    lines = [f"| {head} | type | allowed | default | meaning |", "|---|---|---|---|---|"]
    for cls in classes:
        for name, kind, allowed, default, doc in argument_rows(cls):
            cells = [f"`{name}`", _escape(kind), _escape(allowed), f"`{default}`", _escape(doc)]
            lines.append("| " + " | ".join(c.replace("|", "\\|") for c in cells) + " |")
    return "\n".join(lines)
