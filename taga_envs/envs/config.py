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
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from ..config import Config, ConfigError, Nested, anything, check_keys, custom, describe
from ..model import NOMINAL
from .core import ENV_DT, RewardWeights
from .pair import INTERACTION_START, PULSE_AMPLITUDE, PULSE_DURATION, U0_HIP_LIMIT, PairRewardWeights

__all__ = ["BipedEnvConfig", "PairEnvConfig", "env_kwargs", "yaml_keys"]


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
    """Keyword arguments of ``TagaBipedEnv`` / ``TagaBipedVectorEnv`` (see their docstrings)."""

    terrain: Any = anything(None, doc="a terrain, a spec string, a callable(rng), or (vector) a list")
    action_mode: str = anything("u0+gains")
    control_dt: float = anything(0.02, doc="s")
    dt: float = anything(ENV_DT, doc="RK4 step, s")
    params: Any = anything(NOMINAL, yaml=False)
    max_episode_steps: int | None = anything(1000)
    reward_weights: RewardWeights | None = custom(_weights(RewardWeights), default=None)
    target_speed: float | None = anything(None, doc="m/s")
    init_noise: float = anything(0.0)
    pushes: Any = anything((), doc="Push or (force_x, duration, start[, force_y]) tuples")
    curriculum: Any = anything(None, yaml=False, doc="a Curriculum or a configs/terrain/*.yaml path")
    action_deadzone: float = anything(0.0)
    render_mode: str | None = anything(None, yaml=False)


@dataclass(frozen=True)
class PairEnvConfig(Config):
    """Keyword arguments of ``TagaPairEnv`` (see its docstring)."""

    params: Any = anything(NOMINAL, doc="a BipedParams (in a train YAML: a preset name)")
    character: Any = anything(None)
    pulse: bool = anything(True)
    pulse_amplitude: float = anything(PULSE_AMPLITUDE)
    pulse_duration: float = anything(PULSE_DURATION, doc="s")
    higher_center: bool = anything(True)
    action_mode: str = anything("rate")
    phase_offset: float = anything(0.0, doc="cycles")
    interaction_start: float = anything(INTERACTION_START, doc="s")
    max_cycles: int = anything(1500)
    control_dt: float = anything(0.02, doc="s")
    dt: float = anything(ENV_DT, doc="RK4 step, s")
    reward_mode: str = anything("shared")
    reward_weights: PairRewardWeights | None = custom(_weights(PairRewardWeights), default=None)
    terrain: Any = anything(None)
    init_noise: float = anything(0.0)
    residual_deadzone: float = anything(0.0)
    residual_delay: float = anything(0.0, doc="s")
    residual_gate: str = anything("time")
    gate_slowing: float = anything(0.0, doc="rate-action units, with residual_gate phase")
    gate_gain_rate: float = anything(0.0, doc="1/s per cycle of phase lead, with residual_gate phase")
    gate_gain_proportional: float = anything(0.0, doc="per cycle of phase lead, with residual_gate phase")
    gate_distance_gain: float = anything(0.0, doc="times equation (5)'s c1 term, with residual_gate phase")
    u0_hip_limit: float = anything(U0_HIP_LIMIT)
    character_ranges: Any = anything(None, doc="boxes key -> [low, high], one drawn per reset")
    phase_offset_range: Any = anything(None, doc="[low, high] cycles, drawn per reset")
    render_mode: str | None = anything(None, yaml=False)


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

