"""The agents' config files as typed classes: train (SB3 and ``backend: rllib``), bench, sweep.

Each class is a frozen dataclass on the one validator (``taga_envs.config``): every field
declares its type and range, ``Cls.load(path or mapping)`` reads a YAML file (``base:``
merged for train configs), and every error names the file and the dotted key::

    configs/train/x.yaml: ppo.learning_rate: -1 is outside the allowed range [1e-08, 1.0]

``to_dict()`` gives the resolved config as plain data (what a run folder's
``config.yaml`` holds and what ``agents.ppo`` and ``agents.rllib_backend`` read). The env
keys of a train config are those of the env config classes (``taga_envs.envs.config``);
their values are checked by building the envs once, as training will.
"""

from __future__ import annotations

import copy
import logging
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from agents.bench_draw import DrawConfig
from taga_envs import data
from taga_envs.config import (
    Config,
    ConfigError,
    Integer,
    ListOf,
    Nested,
    build,
    check_choice,
    check_keys,
    check_mapping,
    check_number,
    choice,
    custom,
    flag,
    integer,
    listof,
    nested,
    number,
    optional,
    show,
    text,
)
from taga_envs.envs.config import BipedEnvConfig, PairEnvConfig, env_kwargs
from taga_envs.envs.curriculum import load_unique_yaml, yaml_error_text
from taga_envs.envs.mismatch import PHASE_OFFSET_LIMITS
from taga_envs.model import NOMINAL
from taga_envs.model.group import character_params
from taga_envs.model.params import NOMINAL_STRIDE_PERIOD
from taga_envs.model.terrain import SEED_MAX as TERRAIN_SEED_MAX
from taga_envs.validation import real

REPO_ROOT = Path(__file__).resolve().parents[1]
ACTIVATIONS = ("tanh", "relu", "elu", "leaky_relu")
NORMALIZE_DEFAULTS: dict[str, Any] = {"norm_obs": True, "norm_reward": True, "clip_obs": 10.0,
                                      "clip_reward": 10.0}
"""``VecNormalize`` settings of ``normalize: true`` (SB3's defaults)."""
SAMPLERS = ("choice", "uniform", "loguniform", "randint", "grid")
METRIC = "episode_return_mean"
MAX_SHADOW_FALL = 1.0e6
"""Largest ``shadow_fall`` (reward units)."""
SEED_MAX = 2**32 - 1
"""Largest seed of a train, bench or sweep config (numpy's legacy seeding, which SB3's
``set_random_seed`` calls, takes seeds below 2**32)."""
COUNT_MAX = 10**9
"""Largest count of iterations of a sweep's scheduler."""
PAIR_PARAMS = ("nominal", "corrected1991", "claim")
"""The preset names a pair train config's ``env.params`` takes (``agents.ppo``'s ``_params``)."""
REMOVED_TRAIN_KEYS = ("shadow_speed_term", "shadow_action_price")
"""Train config keys that are refused with a message of their own: the fixed-CPG shadow
takes ``shadow_fall`` and ``shadow_replay`` only."""
WHOLE_TRAINING_KEYS = ("kind", "backend", "normalize", "out_dir", "time_limit_minutes", "stages")
"""Train config keys a ``stages`` entry may not change: they belong to the whole training (a
stage goes on with the previous stage's model and its VecNormalize statistics)."""


# --- reading YAML -----------------------------------------------------------------------------


def merge(base: Mapping[str, Any], over: Mapping[str, Any]) -> dict[str, Any]:
    """``over`` merged into ``base``, recursively for mappings (except a ``character`` value,
    which replaces)."""
    out = copy.deepcopy(dict(base))
    for key, value in over.items():
        if isinstance(value, Mapping) and isinstance(out.get(key), Mapping) and key != "character":
            out[key] = merge(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def eval_env_kwargs(cfg: Mapping[str, Any]) -> dict[str, Any]:
    """The env kwargs a run's model is evaluated and benchmarked with: ``env`` with
    ``eval.env``'s overrides merged on top (missing sections count as empty)."""
    return merge(cfg.get("env") or {}, (cfg.get("eval") or {}).get("env") or {})


def read_yaml(path: Path, *, with_base: bool = False, _chain: tuple[Path, ...] = ()) -> dict[str, Any]:
    """A YAML mapping from ``path`` (``ValueError`` naming the file); with ``with_base``,
    ``base: other.yaml`` (relative to the file) is read and this file merged over it
    (a ``base`` chain that comes back to a file raises a ``ConfigError`` naming it)."""
    if not path.is_file():
        raise ValueError(f"{path}: config file not found")
    try:
        data = load_unique_yaml(path.read_text())
    except yaml.YAMLError as err:  # a duplicate key among them: PyYAML would keep the last
        raise ConfigError("", f"malformed YAML: {yaml_error_text(err)}", str(path)) from None
    if data is None:
        data = {}
    if not isinstance(data, Mapping):
        raise ValueError(f"{path}: the config must be a mapping, got {type(data).__name__}")
    if with_base and "base" in data:
        base_path = Path(str(data["base"]))
        base_path = base_path if base_path.is_absolute() else path.parent / base_path
        chain = (*_chain, path.resolve())
        if base_path.resolve() in chain:  # else it recurses until Python's limit, slowly
            files = " -> ".join(str(p) for p in (*chain, base_path.resolve()))
            raise ConfigError("base", f"the base chain comes back to a file: {files}", str(path))
        data = merge(read_yaml(base_path, with_base=True, _chain=chain),
                     {k: v for k, v in data.items() if k != "base"})
    return dict(data)


def _find_path(value: str) -> Path:
    p = Path(value)
    if p.is_absolute() or p.exists():
        return p.resolve()
    return (REPO_ROOT / p).resolve()


def _curriculum(value: str) -> str:
    """A train config's ``curriculum``: a file (from the working folder, else the repository
    root) as its absolute path, else a shipped curriculum's name as given (so a run's
    ``config.yaml`` names it and reads on any install); neither raises a ``ConfigError``."""
    path = _find_path(value)
    if path.is_file():
        return str(path)
    try:
        data.resolve("curricula", value, "curriculum")
    except ValueError:
        raise ConfigError("curriculum", f"{value!r} is neither a file nor a shipped curriculum "
                          f"(shipped: {', '.join(data.names('curricula'))})") from None
    return value


def _refuse_removed(raw: Mapping[str, Any], source: str) -> None:
    """A ``ConfigError`` for a key of ``REMOVED_TRAIN_KEYS`` at the top or in a stage."""
    places: list[tuple[str, Mapping[str, Any]]] = [("", raw)]
    stages = raw.get("stages")
    if isinstance(stages, (list, tuple)):
        places += [(f"stages[{k}].", stage) for k, stage in enumerate(stages) if isinstance(stage, Mapping)]
    for prefix, mapping in places:
        for key in REMOVED_TRAIN_KEYS:
            if key in mapping:
                raise ConfigError(f"{prefix}{key}", "this option was removed; the fixed-CPG shadow "
                                  "takes shadow_fall and shadow_replay", source)


# --- train ------------------------------------------------------------------------------------


def _net_arch(value: Any) -> Any:
    """``[64, 64]`` or ``{pi: [...], vf: [...]}`` (SB3's two forms)."""
    layers = ListOf(Integer(1, 65536))
    if isinstance(value, Mapping):
        check_keys(value, ("pi", "vf"))
        out = {}
        for key, sizes in value.items():
            try:
                out[key] = list(layers(sizes))
            except ConfigError as err:
                raise err.under(key) from None
        return out
    return list(layers(value))


@dataclass(frozen=True)
class PolicyKwargs(Config):
    """SB3 ``policy_kwargs``; keys left out take SB3's defaults."""

    net_arch: Any = custom(lambda v: None if v is None else _net_arch(v), default=None,
                           text="a list of layer sizes or {pi: [...], vf: [...]}")
    activation_fn: str | None = optional(choice(*ACTIVATIONS), omit_none=True)
    log_std_init: float | None = optional(number(), omit_none=True)
    ortho_init: bool | None = optional(flag(), omit_none=True)
    squash_output: bool | None = optional(flag(), omit_none=True)

    def to_dict(self) -> dict[str, Any]:
        out = super().to_dict()
        if out["net_arch"] is None:
            del out["net_arch"]
        return out


@dataclass(frozen=True)
class PPOSettings(Config):
    """SB3 ``PPO`` hyperparameters (the optional ones, left out, take SB3's defaults)."""

    n_steps: int = integer(2, 10**6, default=256, doc="env steps per env per rollout")
    batch_size: int = integer(2, 10**7, default=256)
    learning_rate: float = number(1e-8, 1.0, default=3e-4)
    gamma: float = number(0.0, 1.0, default=0.99)
    gae_lambda: float = number(0.0, 1.0, default=0.95)
    ent_coef: float = number(0.0, 1.0, default=0.0)
    vf_coef: float | None = optional(number(0.0, 10.0), omit_none=True)
    clip_range: float = number(1e-6, 1.0, default=0.2)
    n_epochs: int = integer(1, 1000, default=10)
    max_grad_norm: float | None = optional(number(0.0, 1e3), omit_none=True)
    target_kl: float | None = optional(number(1e-6, 10.0), omit_none=True)
    normalize_advantage: bool | None = optional(flag(), omit_none=True)
    use_sde: bool | None = optional(flag(), omit_none=True)
    sde_sample_freq: int | None = optional(integer(-1, 10**6), omit_none=True)
    policy: str = text("MlpPolicy", nonempty=True)
    policy_kwargs: PolicyKwargs = nested(PolicyKwargs)


@dataclass(frozen=True)
class EvalSettings(Config):
    """Held-out evaluation: one eval env per seed."""

    seeds: tuple[int, ...] = listof(integer(0, SEED_MAX), default=(1000, 1001), min_len=1)
    terrains: tuple[Any, ...] | None = optional(listof(text()), omit_none=True,
                                                doc="biped: one terrain spec per seed")
    env: Mapping[str, Any] = custom(check_mapping, default={}, text="overrides of env for evaluation")
    eval_freq: int = integer(1, 10**10, default=20_000, doc="env steps")
    n_eval_episodes: int = integer(1, 10**5, default=2)


@dataclass(frozen=True)
class RLlibSettings(Config):
    """The ``rllib`` section (``backend: rllib``)."""

    num_env_runners: int | None = optional(integer(0, 4096), omit_none=True)
    num_cpus: int | None = optional(integer(1, 10**5), omit_none=True)
    policies: str | None = optional(choice("shared", "separate"), omit_none=True)
    """Pair only: one policy for every higher center, or one per side (biped_0, biped_1)."""


@dataclass(frozen=True)
class NormalizeSettings(Config):
    """SB3 ``VecNormalize`` settings."""

    norm_obs: bool = flag(True)
    norm_reward: bool = flag(True)
    clip_obs: float = number(0.0, low_open=True, default=10.0)
    clip_reward: float = number(0.0, low_open=True, default=10.0)


def _normalize(value: Any) -> NormalizeSettings | None:
    """``false``/null: off; ``true``: SB3's defaults; a mapping: those settings."""
    if value is None or value is False:
        return None
    if value is True:
        return NormalizeSettings()
    if isinstance(value, NormalizeSettings):
        return value
    if not isinstance(value, Mapping):
        raise ConfigError("", f"must be true, false or a mapping, got {show(value)}", type_error=True)
    return build(NormalizeSettings, value)


def _stages(value: Any) -> tuple[dict[str, Any], ...]:
    """A list of mappings, each the overrides of one follow-on stage (checked whole in
    ``TrainConfig.load``); none of them changes a key of ``WHOLE_TRAINING_KEYS``."""
    if value is None:
        return ()
    if not isinstance(value, (list, tuple)):
        raise ConfigError("", f"must be a list of mappings, got {show(value)}", type_error=True)
    for k, stage in enumerate(value):
        if not isinstance(stage, Mapping):
            raise ConfigError(f"[{k}]", f"must be a mapping of train config keys, got {show(stage)}",
                              type_error=True)
        for key in stage:
            if key in WHOLE_TRAINING_KEYS:
                raise ConfigError(f"[{k}].{key}", "belongs to the whole training, not to one stage "
                                  f"(a stage may not set {', '.join(WHOLE_TRAINING_KEYS)})")
    return tuple(copy.deepcopy(dict(stage)) for stage in value)


@dataclass(frozen=True)
class TrainConfig(Config):
    """A train YAML (see ``agents.ppo``'s docstring for what each key does)."""

    name: str = text("ppo", nonempty=True, forbid="/", doc="run name; the folder is <out_dir>/<name>-<time>")
    kind: str = choice("biped", "pair", default="biped")
    seed: int = integer(0, 2**32 - 1, default=0)
    n_envs: int = integer(1, 4096, default=8, doc="bipeds (biped) or pairs (pair)")
    total_timesteps: int = integer(1, 10**10, default=100_000)
    env: Mapping[str, Any] = custom(check_mapping, default={}, text="env kwargs")
    curriculum: str | None = optional(text(), doc="a shipped curriculum's name or a YAML path (biped only)")
    ppo: PPOSettings = nested(PPOSettings)
    eval: EvalSettings = nested(EvalSettings)
    checkpoint_freq: int = integer(1, 10**10, default=50_000)
    progress_bar: bool = flag(False)
    out_dir: str = text("runs")
    device: str = text("cpu")
    time_limit_minutes: float | None = optional(number(0.01, 10**6))
    backend: str = choice("sb3", "rllib", default="sb3")
    rllib: RLlibSettings = nested(RLlibSettings)
    normalize: NormalizeSettings | None = custom(_normalize, default=None, text="true, false or a mapping")
    shadow_fall: float = number(0.0, MAX_SHADOW_FALL, default=0.0,
                                doc="extra fall penalty where the fixed CPG is still up (agents.cpg_shadow)")
    shadow_replay: float = number(0.0, 1.0, default=0.0,
                                  doc="probability that an episode restarts one with an avoidable fall")
    stages: tuple[dict[str, Any], ...] = custom(_stages, default=(), text="a list of mappings",
                                                doc="follow-on trainings, each from the previous model")

    def stage_configs(self) -> list[TrainConfig]:
        """The trainings this config runs, in order: itself without ``stages``, then each
        entry of ``stages`` merged over that (a stage's ``name`` defaults to
        ``<name>_stage<k>``, k from 2). A bad stage raises the ``ConfigError`` of its
        key under ``stages[i]``."""
        first = {k: v for k, v in self.to_dict().items() if k != "stages"}
        out = [build(TrainConfig, first)]
        for i, stage in enumerate(self.stages):
            named = merge(first, {"name": f"{self.name}_stage{i + 2}"})
            try:
                out.append(build(TrainConfig, merge(named, stage)))
            except ConfigError as err:
                raise err.under(f"stages[{i}]") from None
        return out

    @property
    def env_config_class(self) -> type:
        """``BipedEnvConfig`` or ``PairEnvConfig``."""
        return BipedEnvConfig if self.kind == "biped" else PairEnvConfig

    def _check_together(self) -> None:
        for key, mapping in (("env", self.env), ("eval.env", self.eval.env)):
            try:
                env_kwargs(self.env_config_class, mapping)
                if self.kind == "pair" and "params" in mapping:  # a preset's name, not a BipedParams
                    try:
                        check_choice(mapping["params"], PAIR_PARAMS)
                    except ConfigError as err:
                        raise err.under("params") from None
            except ConfigError as err:
                raise err.under(key) from None
        rollout = self.ppo.n_steps * self.n_envs * (2 if self.kind == "pair" else 1)
        if self.ppo.batch_size > rollout:
            raise ConfigError("ppo.batch_size", f"= {self.ppo.batch_size} exceeds the rollout size "
                              f"n_steps x envs = {rollout}")
        for key in ("shadow_fall", "shadow_replay"):
            if getattr(self, key) > 0.0 and (self.kind != "biped" or self.backend != "sb3"):
                raise ConfigError(key, "the fixed-CPG shadow is for kind: biped with backend: sb3")
        if self.curriculum is not None:
            if self.kind != "biped":
                raise ConfigError("curriculum", "only kind: biped takes a curriculum")
            object.__setattr__(self, "curriculum", _curriculum(self.curriculum))
        if self.eval.terrains is not None:
            if self.kind != "biped":
                raise ConfigError("eval.terrains", "only kind: biped takes eval terrains")
            if len(self.eval.terrains) != len(self.eval.seeds):
                raise ConfigError("eval.terrains", f"must be a list of {len(self.eval.seeds)} terrain "
                                  "specs (one per seed)")

    def to_dict(self) -> dict[str, Any]:
        out = super().to_dict()
        out["normalize"] = False if self.normalize is None else self.normalize.to_dict()
        return out

    @classmethod
    def load(cls, config: str | Path | Mapping[str, Any], overrides: Mapping[str, Any] | None = None,
             *, source: str | None = None, check_envs: bool = True) -> TrainConfig:
        """The config from a YAML path (``base:`` merged) or a mapping, ``overrides`` merged on
        top; with ``check_envs`` the env kwargs are checked by building the envs once.
        Errors name the file (or ``source``, default ``<dict>``) and the dotted key."""
        if isinstance(config, (str, Path)):
            name, raw = str(config), read_yaml(Path(config), with_base=True)
        elif isinstance(config, Mapping):
            name, raw = "<dict>", {k: v for k, v in config.items() if k != "base"}
        else:
            raise ValueError(f"config must be a YAML path or a dict, got {type(config).__name__}")
        name = source or name
        if overrides:
            raw = merge(raw, overrides)
            name = f"{name} (+ overrides)"
        _refuse_removed(raw, name)
        cfg = build(cls, raw, name)
        if check_envs:
            cfg._check_envs(name)
        if cfg.stages and cfg.backend != "sb3":
            raise ConfigError("stages", "follow-on stages are for backend: sb3", name)
        try:
            stages = cfg.stage_configs()[1:] if cfg.stages else []
        except ConfigError as err:
            raise err.in_source(name) from None
        for i, stage in enumerate(stages if check_envs else ()):
            try:
                stage._check_envs(name)
            except ConfigError as err:
                raise err.under(f"stages[{i}]") from None
        return cfg

    @classmethod
    def from_yaml(cls, path: str | Path, overrides: Mapping[str, Any] | None = None) -> TrainConfig:
        """``load`` of a YAML file."""
        return cls.load(Path(path), overrides)

    @classmethod
    def from_mapping(cls, data: Any, source: str | None = "<dict>",
                     overrides: Mapping[str, Any] | None = None) -> TrainConfig:
        """``load`` of a mapping (``source`` names it in errors)."""
        if not isinstance(data, Mapping):
            raise ConfigError("", f"must be a mapping, got {show(data)}", source, type_error=True)
        return cls.load(data, overrides, source=source)

    def _check_envs(self, source: str) -> None:
        """Every env kwarg value checked by the env constructors (a train and an eval env)."""
        from agents.ppo import make_eval_env, make_vec_env

        settings = self.to_dict()
        for key in ("env", "eval.env"):
            kwargs = settings["env"] if key == "env" else eval_env_kwargs(settings)
            try:
                make_vec_env(settings, n=1, env_kwargs=kwargs).close()
            except (ValueError, TypeError) as exc:  # the env constructors name the argument
                raise ConfigError(key, str(exc), source, type_error=isinstance(exc, TypeError)) from exc
            if self.kind == "pair":
                self._check_pair_lists(key, kwargs, source)
        if self.eval.terrains is not None:
            try:
                make_eval_env(settings).close()
            except ValueError as exc:
                raise ConfigError("eval.terrains", str(exc), source) from exc


    def _check_pair_lists(self, key: str, kwargs: Mapping[str, Any], source: str) -> None:
        """Every entry of a per-pair list (``character: [...]``, pair k takes entry
        ``k % len``), not only pair 0's that the one-pair env above was built with; an
        ``env`` list longer than ``n_envs`` is logged (its tail is never used)."""
        from agents.sb3_vec import PER_PAIR_KEYS

        checks = {"character": lambda v: character_params(NOMINAL, v),
                  "phase_offset": lambda v: real("phase_offset", v, *PHASE_OFFSET_LIMITS)}
        for name in PER_PAIR_KEYS:
            values = kwargs.get(name)
            if not isinstance(values, (list, tuple)):
                continue
            for k, value in enumerate(values):
                try:
                    checks[name](value)
                except ValueError as exc:
                    raise ConfigError(f"{key}.{name}[{k}]", str(exc), source) from None
            if key == "env" and len(values) > self.n_envs:
                logging.getLogger(__name__).warning(
                    "%s: %s.%s has %d entries for n_envs = %d pairs: entries %d on are never used",
                    source, key, name, len(values), self.n_envs, self.n_envs)


# --- bench ------------------------------------------------------------------------------------


@dataclass(frozen=True)
class PushSuite(Config):
    """Pushes of the biped suite: forces (N) x phases (of the NOMINAL stride)."""

    forces: tuple[float, ...] = listof(number(), default=(200.0, 280.0, 400.0), doc="N")
    phases: tuple[float, ...] = listof(number(0.0, 1.0, high_open=True), default=(0.0, 0.25, 0.5, 0.75),
                                       doc="stride fraction")
    start: float = number(0.0, default=8.0, doc="s")
    duration: float = number(0.0, low_open=True, default=0.2, doc="s")


@dataclass(frozen=True)
class BipedSuite(Config):
    """The single-biped suite of the benchmark."""

    duration: float = number(0.1, 600.0, default=20.0, doc="s per run")
    seeds: tuple[int, ...] = listof(integer(0, SEED_MAX), default=(0,))
    init_noise: float = number(0.0, 0.2, default=0.0, doc="rad (the env's limit)")
    model: str | None = optional(text(), doc="a shipped model's name (biped_terrain), a model.zip or "
                                 "an RLlib run folder")
    slopes: tuple[float, ...] = listof(number(-1.0, 1.0), default=(-0.20, -0.15, -0.10, -0.05, 0.0, 0.05,
                                                                  0.10, 0.15))
    slope_start: float = number(default=3.0, doc="m")
    terrains: tuple[str, ...] = listof(text(), default=("hill:0.09,-0.09@3", "sine:8,0.08", "sine:8,0.16"))
    irregular_seeds: tuple[int, ...] = listof(integer(0, TERRAIN_SEED_MAX), default=(1, 2, 3, 4, 5, 6))
    irregular_roughness: float = number(0.0, 1.0, default=0.04, doc="m")
    pushes: PushSuite | None = custom(lambda v: None if v is None else Nested(PushSuite)(v),
                                      default=PushSuite, text="a mapping of push settings or null")

    def _check_together(self) -> None:
        p = self.pushes
        if p is not None and p.forces and p.phases:  # a push after the run's end would be skipped silently
            last = p.start + max(p.phases) * NOMINAL_STRIDE_PERIOD
            if last >= self.duration:
                raise ConfigError("pushes.start", f"the push at phase {max(p.phases):g} starts at "
                                  f"{last:.3f} s, not before the run's duration = {self.duration:g} s")


def _character(value: Any) -> Mapping[str, Any]:
    """A pair mismatch: biped_1's ``character_params`` dict (known keys, values in range)."""
    check_mapping(value)
    try:
        character_params(NOMINAL, value)
    except ValueError as err:
        raise ConfigError("", str(err)) from None
    return value


@dataclass(frozen=True)
class PairSuite(Config):
    """The pair suite of the benchmark."""

    duration: float = number(0.1, 600.0, default=40.0, doc="s per run")
    seeds: tuple[int, ...] = listof(integer(0, SEED_MAX), default=(0,))
    model: str | None = optional(text(), doc="a shipped model's name (pair_sync) or a model.zip")
    tol: float = number(0.0, 1.0, low_open=True, default=0.05, doc="cycles")
    mismatches: tuple[Mapping[str, Any], ...] = listof(
        _character, default=({"u0_offset": 0.15}, {"u0_offset": -0.3}, {"leg_scale": 1.03}),
        doc="biped_1's character")
    phase_offsets: tuple[float, ...] = listof(number(-1.0, 1.0), default=(0.3, -0.3, 0.45), doc="cycles")


def _suite(cls: type) -> Any:
    return custom(lambda v: None if v is None else Nested(cls)(v), default=cls,
                  text=f"a mapping of {cls.__name__} settings or null (skip)")


DRAWN_SUITE_KEYS = ("model",)
"""What ``biped:`` / ``pair:`` may set beside a ``draw:`` block (the draw gives the conditions)."""


@dataclass(frozen=True)
class BenchConfig(Config):
    """A bench YAML: the defaults are the full benchmark; ``biped: null`` / ``pair: null`` skips
    a suite. With a ``draw:`` block (``agents.bench_draw.DrawConfig``) the conditions are drawn
    from it and ``biped`` / ``pair`` may set only ``model``."""

    name: str = text("bench", nonempty=True, forbid="/")
    out_dir: str | None = optional(text())
    biped: BipedSuite | None = _suite(BipedSuite)
    pair: PairSuite | None = _suite(PairSuite)
    draw: DrawConfig | None = optional(Nested(DrawConfig), omit_none=True,
                                       doc="draw the suites from this family (agents.bench_draw)")

    @classmethod
    def load(cls, config: str | Path | Mapping[str, Any] | None) -> BenchConfig:
        """From a YAML path, a mapping or ``None`` (the defaults)."""
        if config is None:
            return cls()
        if isinstance(config, (str, Path)):
            source, raw = str(config), read_yaml(Path(config))
        else:
            source, raw = "<dict>", config
        if isinstance(raw, Mapping) and raw.get("draw") is not None:
            for suite in ("biped", "pair"):
                if suite in raw and raw[suite] is None:
                    raise ConfigError(suite, f"null beside a draw: block: to draw no {suite} suite, "
                                      f"write draw.{suite}: null", source)
                extra = [k for k in (raw.get(suite) or {}) if k not in DRAWN_SUITE_KEYS] \
                    if isinstance(raw.get(suite), Mapping) else []
                if extra:
                    raise ConfigError(f"{suite}.{extra[0]}", "is drawn: beside a draw: block "
                                      f"{suite}: may set only {', '.join(DRAWN_SUITE_KEYS)}", source)
        return build(cls, raw, source)


# --- sweep ------------------------------------------------------------------------------------


@dataclass(frozen=True)
class SchedulerSettings(Config):
    """Early stopping: ``asha`` (Ray Tune's ASHAScheduler) or ``none``."""

    type: str = choice("asha", "none", default="asha")
    grace_period: int = integer(1, COUNT_MAX, default=1, doc="iterations")
    reduction_factor: float = number(1.0, low_open=True, default=2.0)
    max_t: int = integer(1, COUNT_MAX, default=10**6, doc="iterations")


def _sampler(spec: Any) -> Any:
    """A fixed value or ``{sampler: [args]}``; ranges are ``[low, high]`` with low < high."""
    if not isinstance(spec, Mapping):
        return spec
    if len(spec) != 1 or next(iter(spec)) not in SAMPLERS:
        raise ConfigError("", f"must be a value or one of {{{', '.join(SAMPLERS)}: ...}}")
    kind, args = next(iter(spec.items()))
    if not isinstance(args, list) or not args:
        raise ConfigError(kind, f"must be a non-empty list, got {show(args)}")
    if kind in ("uniform", "loguniform", "randint"):
        try:
            ends = [check_number(a) for a in args] if len(args) == 2 else None
        except ConfigError:
            ends = None
        if ends is None or not ends[0] < ends[1] or (kind == "loguniform" and ends[0] <= 0):
            raise ConfigError(kind, f"must be [low, high] with low < high, got {show(args)}")
    return dict(spec)


def _search_space(value: Any) -> dict[str, Any]:
    if not isinstance(value, Mapping):
        raise ConfigError("", "must be a mapping of dotted keys", type_error=True)
    out = {}
    for key, spec in value.items():
        try:
            out[str(key)] = _sampler(spec)
        except ConfigError as err:
            raise err.under(str(key)) from None
    return out


@dataclass(frozen=True)
class SweepConfig(Config):
    """A sweep YAML (see ``agents.sweep``)."""

    train: str = text(nonempty=True, doc="the train YAML, relative to the sweep file")
    name: str | None = optional(text(nonempty=True, forbid="/"), doc="default: the file's stem")
    metric: str = text(METRIC)
    mode: str = choice("max", "min", default="max")
    num_samples: int = integer(1, 10**6, default=1)
    cpus_per_trial: int = integer(1, 10**5, default=1)
    scheduler: SchedulerSettings = nested(SchedulerSettings)
    search_space: Mapping[str, Any] = custom(_search_space, default={}, text="dotted key -> sampler")
    seed: int = integer(1, SEED_MAX, default=1)

    @classmethod
    def load(cls, path: str | Path) -> SweepConfig:
        """From a sweep YAML; ``train`` resolved to an absolute path that exists, ``name``
        defaulting to the file's stem."""
        path = Path(path)
        source = str(path)
        if not path.is_file():
            raise ValueError(f"{source}: sweep config not found")
        raw = read_yaml(path)
        if "train" not in raw:
            raise ConfigError("train", "is required (the train YAML to sweep over)", source)
        cfg = build(cls, raw, source)
        train = Path(cfg.train)
        train = (train if train.is_absolute() else path.parent / train).resolve()
        if not train.is_file():
            raise ConfigError("train", f"file {cfg.train!r} not found", source)
        for key, spec in cfg.search_space.items():  # a misspelt key would sweep nothing, silently
            try:
                TrainConfig.load(train, _dotted_override(key, _sample(spec)), check_envs=False)
            except ValueError as err:
                raise ConfigError(f"search_space.{key}", f"not a valid train config key or value ({err})",
                                  source) from None
        return build(cls, {**cfg.to_dict(), "train": str(train), "name": cfg.name or path.stem}, source)


def _sample(spec: Any) -> Any:
    """One value a search-space entry can take (a fixed value, a list's first, a range's low end)."""
    return next(iter(spec.values()))[0] if isinstance(spec, Mapping) else spec


def _dotted_override(dotted: str, value: Any) -> dict[str, Any]:
    """``("ppo.learning_rate", x)`` -> ``{"ppo": {"learning_rate": x}}`` (as a trial merges it)."""
    out: Any = value
    for head in reversed(dotted.split(".")):
        out = {head: out}
    return out

