"""PPO (Stable-Baselines3) for the Taga biped's higher center and the pair coordinator.

Read top to bottom, CleanRL style: the config schema and its validation, the env
builders, ``train`` (one run folder per run) and ``evaluate`` (reload, measure, GIF).

    python -m agents.ppo train --config configs/train/biped_terrain.yaml
    python -m agents.ppo evaluate runs/biped_terrain-20260101-120000 --episodes 3 --gif walk.gif

Config (YAML, rl-zoo3 style; ``base: other.yaml`` merges this file over another):

=================  ==========================================================================
key                meaning
=================  ==========================================================================
name               run name; the folder is ``<out_dir>/<name>-<timestamp>/``
kind               ``biped`` (``TagaBiped-v0`` higher center) or ``pair`` (both higher centers
                   of ``taga_pair_v0``, one parameter-shared policy)
seed               int: PPO, torch and the envs (env i gets ``seed + i``)
n_envs             bipeds (biped) or pairs (pair: 2 SB3 envs per pair), one kernel call each step
total_timesteps    SB3 env steps over all envs
env                kwargs of ``TagaBipedVectorEnv`` / ``TagaPairEnv`` (YAML-representable ones)
curriculum         path of a ``configs/terrain/*.yaml`` curriculum (biped only) or null
ppo                SB3 ``PPO`` hyperparameters (``PPO_KEYS``); ``policy_kwargs.activation_fn``
                   is a name (``tanh``, ``relu``, ``elu``)
eval               ``seeds`` (held-out reset seeds, one eval env each), ``terrains`` (biped:
                   one terrain spec per seed, e.g. ``irregular:101,0.04``), ``env`` (overrides
                   of ``env`` for evaluation), ``eval_freq`` (env steps), ``n_eval_episodes``
checkpoint_freq    env steps between checkpoints (``checkpoints/``)
normalize          observation (and reward) normalization, SB3 ``VecNormalize``: ``false``
                   (default), ``true`` (``norm_obs`` and ``norm_reward``, ``clip_obs`` 10) or a
                   mapping of ``NORMALIZE_KEYS``; its statistics are saved beside every model
                   (``<model>.vecnormalize.pkl``) and used, frozen, by ``evaluate`` and ``bench``
progress_bar       SB3's progress bar (needs tqdm and rich), default false
out_dir            parent of run folders, default ``runs``
device             torch device, default ``cpu``
=================  ==========================================================================

A run folder holds ``config.yaml`` (the resolved config), ``tb/`` (TensorBoard),
``checkpoints/``, ``eval/`` (``EvalCallback``: ``best_model.zip``, ``evaluations.npz``) and
``model.zip``; with ``normalize``, ``model.vecnormalize.pkl``, ``eval/best_model.vecnormalize.pkl``
and ``checkpoints/ppo_vecnormalize_<steps>_steps.pkl`` beside them (``load_policy`` finds them).
"""

from __future__ import annotations

import copy
import datetime as _dt
import json
import math
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from taga_envs.console import OneLineParser

REPO_ROOT = Path(__file__).resolve().parents[1]

# --- 1. the config schema ---------------------------------------------------------------------

TOP_KEYS = (
    "base",
    "name",
    "kind",
    "seed",
    "n_envs",
    "total_timesteps",
    "env",
    "curriculum",
    "ppo",
    "eval",
    "checkpoint_freq",
    "progress_bar",
    "out_dir",
    "device",
    "time_limit_minutes",
    "backend",
    "rllib",
    "normalize",
)
BACKENDS = ("sb3", "rllib")
NORMALIZE_KEYS = ("norm_obs", "norm_reward", "clip_obs", "clip_reward")
NORMALIZE_DEFAULTS: dict[str, Any] = {"norm_obs": True, "norm_reward": True, "clip_obs": 10.0,
                                      "clip_reward": 10.0}
"""``VecNormalize`` settings of ``normalize: true`` (SB3's defaults)."""
PPO_KEYS = (
    "n_steps",
    "batch_size",
    "learning_rate",
    "gamma",
    "gae_lambda",
    "ent_coef",
    "vf_coef",
    "clip_range",
    "n_epochs",
    "max_grad_norm",
    "target_kl",
    "normalize_advantage",
    "use_sde",
    "sde_sample_freq",
    "policy",
    "policy_kwargs",
)
POLICY_KWARGS_KEYS = ("net_arch", "activation_fn", "log_std_init", "ortho_init", "squash_output")
EVAL_KEYS = ("seeds", "terrains", "env", "eval_freq", "n_eval_episodes")
BIPED_ENV_KEYS = (
    "terrain",
    "action_mode",
    "control_dt",
    "dt",
    "max_episode_steps",
    "target_speed",
    "init_noise",
    "pushes",
    "reward_weights",
)
PAIR_ENV_KEYS = (
    "character",
    "pulse",
    "pulse_amplitude",
    "pulse_duration",
    "higher_center",
    "action_mode",
    "phase_offset",
    "interaction_start",
    "max_cycles",
    "control_dt",
    "dt",
    "reward_mode",
    "reward_weights",
    "terrain",
    "init_noise",
    "params",
)
ACTIVATIONS = ("tanh", "relu", "elu", "leaky_relu")
KINDS = ("biped", "pair")

DEFAULTS: dict[str, Any] = {
    "name": "ppo",
    "kind": "biped",
    "seed": 0,
    "n_envs": 8,
    "total_timesteps": 100_000,
    "env": {},
    "curriculum": None,
    "checkpoint_freq": 50_000,
    "progress_bar": False,
    "out_dir": "runs",
    "device": "cpu",
    "time_limit_minutes": None,
    "backend": "sb3",
    "rllib": {},
    "normalize": False,
    "ppo": {
        "n_steps": 256,
        "batch_size": 256,
        "learning_rate": 3e-4,
        "gamma": 0.99,
        "gae_lambda": 0.95,
        "ent_coef": 0.0,
        "clip_range": 0.2,
        "n_epochs": 10,
        "policy": "MlpPolicy",
        "policy_kwargs": {},
    },
    "eval": {"seeds": [1000, 1001], "eval_freq": 20_000, "n_eval_episodes": 2},
}
"""Values of keys a config leaves out."""

_RANGES: dict[str, tuple[type | tuple[type, ...], float, float]] = {
    "seed": (int, 0, 2**32 - 1),
    "n_envs": (int, 1, 4096),
    "total_timesteps": (int, 1, 10**10),
    "checkpoint_freq": (int, 1, 10**10),
    "time_limit_minutes": (float, 0.01, 10**6),
    "ppo.n_steps": (int, 2, 10**6),
    "ppo.batch_size": (int, 2, 10**7),
    "ppo.learning_rate": (float, 1e-8, 1.0),
    "ppo.gamma": (float, 0.0, 1.0),
    "ppo.gae_lambda": (float, 0.0, 1.0),
    "ppo.ent_coef": (float, 0.0, 1.0),
    "ppo.vf_coef": (float, 0.0, 10.0),
    "ppo.clip_range": (float, 1e-6, 1.0),
    "ppo.n_epochs": (int, 1, 1000),
    "ppo.max_grad_norm": (float, 0.0, 1e3),
    "ppo.target_kl": (float, 1e-6, 10.0),
    "ppo.sde_sample_freq": (int, -1, 10**6),
    "eval.eval_freq": (int, 1, 10**10),
    "eval.n_eval_episodes": (int, 1, 10**5),
    "rllib.num_env_runners": (int, 0, 4096),
    "rllib.num_cpus": (int, 1, 10**5),
}
"""``dotted key -> (type, low, high)``, inclusive."""


def _fail(source: str, key: str, detail: str) -> ValueError:
    return ValueError(f"{source}: {key}: {detail}")


def _merge(base: Mapping[str, Any], over: Mapping[str, Any]) -> dict[str, Any]:
    """``over`` merged into ``base``, recursively for mappings (except env kwargs values)."""
    out = copy.deepcopy(dict(base))
    for key, value in over.items():
        if isinstance(value, Mapping) and isinstance(out.get(key), Mapping) and key != "character":
            out[key] = _merge(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def _read_yaml(path: Path) -> dict[str, Any]:
    if not path.is_file():
        raise ValueError(f"{path}: config file not found")
    data = yaml.safe_load(path.read_text())
    if data is None:
        data = {}
    if not isinstance(data, Mapping):
        raise ValueError(f"{path}: the config must be a mapping, got {type(data).__name__}")
    if "base" in data:
        base_path = Path(str(data["base"]))
        base_path = base_path if base_path.is_absolute() else path.parent / base_path
        data = _merge(_read_yaml(base_path), {k: v for k, v in data.items() if k != "base"})
    return dict(data)


def _find_path(value: str) -> Path:
    p = Path(value)
    if p.is_absolute() or p.exists():
        return p.resolve()
    return (REPO_ROOT / p).resolve()


def _check_number(source: str, key: str, value: Any) -> None:
    kind, low, high = _RANGES[key]
    ok_type = (
        isinstance(value, (int, np.integer))
        if kind is int
        else isinstance(value, (int, float, np.integer, np.floating))
    )
    if isinstance(value, bool) or not ok_type:
        raise _fail(source, key, f"must be {'an integer' if kind is int else 'a number'}, got {value!r}")
    if not (math.isfinite(float(value)) and low <= value <= high):
        raise _fail(source, key, f"= {value!r} is out of range [{low}, {high}]")


def _check_keys(source: str, where: str, data: Mapping[str, Any], allowed: Sequence[str]) -> None:
    unknown = sorted(set(data) - set(allowed))
    if unknown:
        name = f"{where}.{unknown[0]}" if where else unknown[0]
        raise _fail(source, name, f"unknown key (allowed: {', '.join(allowed)})")


def _normalize_settings(source: str, value: Any) -> dict[str, Any] | bool:
    """``normalize`` resolved: ``False`` or the full ``VecNormalize`` settings."""
    if value is None or value is False:
        return False
    if value is True:
        return dict(NORMALIZE_DEFAULTS)
    if not isinstance(value, Mapping):
        raise _fail(source, "normalize", f"must be true, false or a mapping, got {value!r}")
    _check_keys(source, "normalize", value, NORMALIZE_KEYS)
    out = {**NORMALIZE_DEFAULTS, **value}
    for key in ("norm_obs", "norm_reward"):
        if not isinstance(out[key], bool):
            raise _fail(source, f"normalize.{key}", f"must be true or false, got {out[key]!r}")
    for key in ("clip_obs", "clip_reward"):
        v = out[key]
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not (math.isfinite(v) and v > 0):
            raise _fail(source, f"normalize.{key}", f"must be a number > 0, got {v!r}")
        out[key] = float(v)
    return out


def load_config(
    config: str | Path | Mapping[str, Any], overrides: Mapping[str, Any] | None = None
) -> dict[str, Any]:
    """The resolved, validated config from a YAML path or a dict (plus ``overrides``).

    Raises ``ValueError`` naming the file (or ``<dict>``) and the key for unknown keys,
    wrong types and out-of-range values.
    """
    if isinstance(config, (str, Path)):
        source = str(config)
        raw = _read_yaml(Path(config))
    elif isinstance(config, Mapping):
        source, raw = "<dict>", dict(config)
        raw.pop("base", None)
    else:
        raise ValueError(f"config must be a YAML path or a dict, got {type(config).__name__}")
    if overrides:
        raw = _merge(raw, overrides)
        source = f"{source} (+ overrides)"
    _check_keys(source, "", raw, TOP_KEYS)
    for key in ("ppo", "eval", "env", "rllib"):
        if key in raw and not isinstance(raw[key], Mapping):
            raise _fail(source, key, f"must be a mapping, got {raw[key]!r}")
    if "ppo" in raw:
        _check_keys(source, "ppo", raw["ppo"], PPO_KEYS)
    if "eval" in raw:
        _check_keys(source, "eval", raw["eval"], EVAL_KEYS)
    cfg = _merge(DEFAULTS, raw)
    cfg.pop("base", None)

    if cfg["kind"] not in KINDS:
        raise _fail(source, "kind", f"must be one of {KINDS}, got {cfg['kind']!r}")
    if cfg["backend"] not in BACKENDS:
        raise _fail(source, "backend", f"must be one of {BACKENDS}, got {cfg['backend']!r}")
    from agents.rllib_backend import RLLIB_KEYS

    _check_keys(source, "rllib", cfg["rllib"], RLLIB_KEYS)
    if not isinstance(cfg["name"], str) or not cfg["name"] or "/" in cfg["name"]:
        raise _fail(source, "name", f"must be a non-empty string without '/', got {cfg['name']!r}")
    for key in ("progress_bar",):
        if not isinstance(cfg[key], bool):
            raise _fail(source, key, f"must be true or false, got {cfg[key]!r}")
    for key in ("out_dir", "device"):
        if not isinstance(cfg[key], str):
            raise _fail(source, key, f"must be a string, got {cfg[key]!r}")
    for dotted in _RANGES:
        head, _, tail = dotted.partition(".")
        value = cfg[head] if not tail else cfg[head].get(tail)
        if value is not None:
            _check_number(source, dotted, value)

    cfg["normalize"] = _normalize_settings(source, cfg["normalize"])
    env_keys = BIPED_ENV_KEYS if cfg["kind"] == "biped" else PAIR_ENV_KEYS
    _check_keys(source, "env", cfg["env"], env_keys)
    ppo = cfg["ppo"]
    rollout = ppo["n_steps"] * cfg["n_envs"] * (2 if cfg["kind"] == "pair" else 1)
    if ppo["batch_size"] > rollout:
        raise _fail(
            source,
            "ppo.batch_size",
            f"= {ppo['batch_size']} exceeds the rollout size n_steps x envs = {rollout}",
        )
    pk = ppo.get("policy_kwargs") or {}
    if not isinstance(pk, Mapping):
        raise _fail(source, "ppo.policy_kwargs", f"must be a mapping, got {pk!r}")
    _check_keys(source, "ppo.policy_kwargs", pk, POLICY_KWARGS_KEYS)
    if "activation_fn" in pk and pk["activation_fn"] not in ACTIVATIONS:
        raise _fail(
            source,
            "ppo.policy_kwargs.activation_fn",
            f"must be one of {ACTIVATIONS}, got {pk['activation_fn']!r}",
        )

    if cfg["curriculum"] is not None:
        if cfg["kind"] != "biped":
            raise _fail(source, "curriculum", "only kind: biped takes a curriculum")
        path = _find_path(str(cfg["curriculum"]))
        if not path.is_file():
            raise _fail(source, "curriculum", f"file {cfg['curriculum']!r} not found")
        cfg["curriculum"] = str(path)

    ev = cfg["eval"]
    seeds = ev.get("seeds")
    if (
        not isinstance(seeds, list)
        or not seeds
        or not all(isinstance(s, int) and not isinstance(s, bool) and s >= 0 for s in seeds)
    ):
        raise _fail(source, "eval.seeds", f"must be a non-empty list of integers >= 0, got {seeds!r}")
    if ev.get("terrains") is not None:
        if cfg["kind"] != "biped":
            raise _fail(source, "eval.terrains", "only kind: biped takes eval terrains")
        if not isinstance(ev["terrains"], list) or len(ev["terrains"]) != len(seeds):
            raise _fail(
                source, "eval.terrains", f"must be a list of {len(seeds)} terrain specs (one per seed)"
            )
    ev.setdefault("env", {})
    if not isinstance(ev["env"], Mapping):
        raise _fail(source, "eval.env", f"must be a mapping, got {ev['env']!r}")
    _check_keys(source, "eval.env", ev["env"], env_keys)
    for key in ("env", "eval.env"):  # constructing the envs checks every kwarg value
        kwargs = cfg["env"] if key == "env" else _merge(cfg["env"], ev["env"])
        try:
            make_vec_env(cfg, n=1, env_kwargs=kwargs).close()
        except ValueError as exc:
            raise _fail(source, key, str(exc)) from exc
    if ev.get("terrains") is not None:
        try:
            make_eval_env(cfg).close()
        except ValueError as exc:
            raise _fail(source, "eval.terrains", str(exc)) from exc
    return cfg


# --- 2. envs ----------------------------------------------------------------------------------


def _reward_weights(kind: str, value: Any) -> Any:
    """``reward_weights`` from a YAML mapping: ``RewardWeights`` (biped) or
    ``PairRewardWeights`` (pair); unknown names raise ``ValueError`` naming them."""
    import dataclasses

    from taga_envs.envs.core import RewardWeights
    from taga_envs.envs.pair import PairRewardWeights

    cls = RewardWeights if kind == "biped" else PairRewardWeights
    if not isinstance(value, Mapping):
        return value  # the env rejects it with its own message
    names = [f.name for f in dataclasses.fields(cls)]
    unknown = sorted(set(value) - set(names))
    if unknown:
        raise ValueError(f"reward_weights.{unknown[0]}: unknown key (allowed: {', '.join(names)})")
    return cls(**value)


def _env_kwargs(cfg: Mapping[str, Any], env_kwargs: Mapping[str, Any]) -> dict[str, Any]:
    kwargs = dict(env_kwargs)
    if "reward_weights" in kwargs:
        kwargs["reward_weights"] = _reward_weights(cfg["kind"], kwargs["reward_weights"])
    if cfg["kind"] == "pair":
        if "params" in kwargs:  # a preset name: "nominal" / "corrected1991" / "claim"
            kwargs["params"] = _params(kwargs["params"])
        else:
            from agents.analytic_coupler import CLAIM_PARAMS

            kwargs["params"] = CLAIM_PARAMS
    return kwargs


def _params(name: Any) -> Any:
    from taga_envs.model import CORRECTED_1991, NOMINAL

    presets = {"nominal": NOMINAL, "corrected1991": CORRECTED_1991, "claim": CORRECTED_1991}
    if name not in presets:
        raise ValueError(f"params must be one of {sorted(presets)}, got {name!r}")
    return presets[name]


def make_vec_env(
    cfg: Mapping[str, Any],
    n: int | None = None,
    *,
    env_kwargs: Mapping[str, Any] | None = None,
    seeds: Sequence[int] | None = None,
    curriculum: bool = True,
    **extra: Any,
) -> Any:
    """The training ``VecEnv`` (not monitored): ``TagaSB3VecEnv`` or, for pairs,
    ``PairBatchSB3VecEnv`` (all pairs in one batch; ``PairSB3VecEnv``, the same numbers
    from separate envs, where frames are asked for with ``render_mode``)."""
    from agents.sb3_pair import PairBatchSB3VecEnv
    from agents.sb3_vec import PairSB3VecEnv, TagaSB3VecEnv

    n = cfg["n_envs"] if n is None else n
    kwargs = _env_kwargs(cfg, cfg["env"] if env_kwargs is None else env_kwargs)
    kwargs.update(extra)
    if cfg["kind"] == "pair":
        if kwargs.get("render_mode") is not None:
            return PairSB3VecEnv(n, seeds=seeds, **kwargs)
        return PairBatchSB3VecEnv(n, seeds=seeds, **kwargs)
    if curriculum and cfg.get("curriculum"):
        kwargs["curriculum"] = cfg["curriculum"]
    return TagaSB3VecEnv(n, seeds=seeds, **kwargs)


def make_eval_env(cfg: Mapping[str, Any], n: int | None = None, **extra: Any) -> Any:
    """The held-out ``VecEnv``: one env per ``eval.seeds`` entry (cycled to ``n``), biped
    terrains from ``eval.terrains`` (no curriculum), env kwargs overridden by ``eval.env``."""
    ev = cfg["eval"]
    seeds = list(ev["seeds"])
    terrains = ev.get("terrains")
    n = len(seeds) if n is None else n
    seeds_n = [seeds[i % len(seeds)] + (i // len(seeds)) * 7919 for i in range(n)]
    kwargs = _merge(cfg["env"], ev.get("env") or {})
    if terrains is not None:
        kwargs["terrain"] = [terrains[i % len(terrains)] for i in range(n)]
    return make_vec_env(
        cfg,
        n,
        env_kwargs=kwargs,
        seeds=seeds_n,
        curriculum=terrains is None and "terrain" not in (ev.get("env") or {}),
        **extra,
    )


# --- 3. train ---------------------------------------------------------------------------------


def _ppo_kwargs(cfg: Mapping[str, Any]) -> dict[str, Any]:
    import torch

    ppo = copy.deepcopy(dict(cfg["ppo"]))
    ppo.pop("policy", None)
    pk = dict(ppo.pop("policy_kwargs", None) or {})
    if "activation_fn" in pk:
        pk["activation_fn"] = {
            "tanh": torch.nn.Tanh,
            "relu": torch.nn.ReLU,
            "elu": torch.nn.ELU,
            "leaky_relu": torch.nn.LeakyReLU,
        }[pk["activation_fn"]]
    ppo["policy_kwargs"] = pk or None
    return ppo


def _wall_clock_limit(minutes: float) -> Any:
    """An SB3 callback that stops ``learn`` once ``minutes`` of wall-clock have passed
    (the training budget is time on this machine, not steps)."""
    import time

    from stable_baselines3.common.callbacks import BaseCallback

    class WallClockLimit(BaseCallback):
        def _on_training_start(self) -> None:
            self.deadline = time.monotonic() + 60.0 * minutes

        def _on_step(self) -> bool:
            return time.monotonic() < self.deadline

    return WallClockLimit()


def _curriculum_logger() -> Any:
    """An SB3 callback that logs the curriculum level of the training envs (mean and max
    over envs) to TensorBoard as ``curriculum/level_mean`` and ``curriculum/level_max``."""
    from stable_baselines3.common.callbacks import BaseCallback

    class CurriculumLevels(BaseCallback):
        def _on_step(self) -> bool:
            levels = [info["level"] for info in self.locals.get("infos", ()) if "level" in info]
            if levels:
                self.logger.record_mean("curriculum/level_mean", float(np.mean(levels)))
                self.logger.record("curriculum/level_max", int(max(levels)))
            return True

    return CurriculumLevels()


def _save_normalizer_on_best(path: Path) -> Any:
    """An SB3 callback for ``EvalCallback(callback_on_new_best=...)``: saves the training
    env's ``VecNormalize`` statistics beside ``eval/best_model.zip``."""
    from stable_baselines3.common.callbacks import BaseCallback

    class SaveNormalizer(BaseCallback):
        def _on_step(self) -> bool:
            env = self.model.get_vec_normalize_env()
            if env is not None:
                path.parent.mkdir(parents=True, exist_ok=True)
                env.save(str(path))
            return True

    return SaveNormalizer()


def _normalized(cfg: Mapping[str, Any], env: Any, *, training: bool) -> Any:
    """``env`` wrapped in ``VecNormalize`` per ``cfg["normalize"]`` (unchanged if off); the
    eval env (``training=False``) keeps raw rewards and gets its statistics from training."""
    norm = cfg.get("normalize")
    if not norm:
        return env
    from stable_baselines3.common.vec_env import VecNormalize

    settings = dict(norm)
    if not training:
        settings["norm_reward"] = False
    return VecNormalize(env, training=training, gamma=cfg["ppo"]["gamma"], **settings)


def normalizer_path(model_path: str | Path) -> Path | None:
    """The ``VecNormalize`` statistics saved with a model, or ``None``: ``<stem>.vecnormalize.pkl``
    beside ``<stem>.zip``, or for an SB3 checkpoint ``<prefix>_<n>_steps.zip`` its
    ``<prefix>_vecnormalize_<n>_steps.pkl``."""
    import re

    path = Path(model_path)
    candidates = [path.with_name(f"{path.stem}.vecnormalize.pkl")]
    match = re.fullmatch(r"(.*)_(\d+)_steps", path.stem)
    if match:
        candidates.append(path.with_name(f"{match[1]}_vecnormalize_{match[2]}_steps.pkl"))
    return next((c for c in candidates if c.is_file()), None)


class NormalizedPolicy:
    """A PPO model behind frozen ``VecNormalize`` statistics: ``predict`` normalizes the raw
    observations as the training env did, then asks the model."""

    def __init__(self, model: Any, normalizer: Any) -> None:
        self.model = model
        self.normalizer = normalizer
        self.normalizer.training = False
        self.normalizer.norm_reward = False

    def predict(self, observation: np.ndarray, state: Any = None, episode_start: Any = None,
                deterministic: bool = False) -> tuple[np.ndarray, Any]:
        """``model.predict`` on ``normalize_obs(observation)``."""
        obs = self.normalizer.normalize_obs(np.asarray(observation))
        return self.model.predict(obs, state=state, episode_start=episode_start, deterministic=deterministic)


def load_policy(model_path: str | Path) -> Any:
    """A saved PPO model, wrapped in ``NormalizedPolicy`` when ``normalizer_path`` finds its
    ``VecNormalize`` statistics (anything with ``predict(obs, deterministic=...)``)."""
    import pickle

    from stable_baselines3 import PPO

    model = PPO.load(Path(model_path), device="cpu")
    stats = normalizer_path(model_path)
    if stats is None:
        return model
    with open(stats, "rb") as handle:
        normalizer = pickle.load(handle)  # noqa: S301 - our own file, written by VecNormalize.save
    return NormalizedPolicy(model, normalizer)


def _run_dir(cfg: Mapping[str, Any]) -> Path:
    stamp = _dt.datetime.now().strftime("%Y%m%d-%H%M%S")
    parent = Path(cfg["out_dir"])
    run_dir = parent / f"{cfg['name']}-{stamp}"
    k = 1
    while run_dir.exists():
        k += 1
        run_dir = parent / f"{cfg['name']}-{stamp}-{k}"
    run_dir.mkdir(parents=True)
    return run_dir


def _rollout_reporter(report: Callable[[Mapping[str, Any]], None]) -> Any:
    """An SB3 callback that passes the episode figures of every rollout to ``report``
    (a Tune trial's ``tune.report``)."""
    from stable_baselines3.common.callbacks import BaseCallback

    class RolloutReport(BaseCallback):
        def _on_step(self) -> bool:
            return True

        def _on_rollout_end(self) -> None:
            episodes = list(self.model.ep_info_buffer)
            report({"env_steps": int(self.model.num_timesteps),
                    "episode_return_mean": float(np.mean([e["r"] for e in episodes])) if episodes else None,
                    "episode_len_mean": float(np.mean([e["l"] for e in episodes])) if episodes else None})

    return RolloutReport()


def train(config: str | Path | Mapping[str, Any], overrides: Mapping[str, Any] | None = None,
          report: Callable[[Mapping[str, Any]], None] | None = None) -> Path:
    """Train PPO from a config (YAML path or dict, ``overrides`` merged on top); returns the
    run folder with ``config.yaml``, ``tb/``, ``checkpoints/``, ``eval/`` and ``model.zip``.
    ``report`` receives the episode figures after every rollout (SB3) or iteration (RLlib)."""
    return train_run(config, overrides, report)[0]


def train_run(config: str | Path | Mapping[str, Any], overrides: Mapping[str, Any] | None = None,
              report: Callable[[Mapping[str, Any]], None] | None = None) -> tuple[Path, Any, Any]:
    """``train``, returning ``(run folder, the trained PPO model, its training VecEnv)`` (the
    env closed; with ``normalize`` a ``VecNormalize`` whose statistics were saved; an RLlib
    run returns ``(run folder, None, None)``)."""
    from stable_baselines3 import PPO
    from stable_baselines3.common.callbacks import CallbackList, CheckpointCallback, EvalCallback
    from stable_baselines3.common.vec_env import VecMonitor

    cfg = load_config(config, overrides)
    run_dir = _run_dir(cfg)
    (run_dir / "config.yaml").write_text(yaml.safe_dump(cfg, sort_keys=False))
    if cfg["backend"] == "rllib":
        from agents import rllib_backend

        env_config = _env_kwargs(cfg, cfg["env"])
        if cfg["curriculum"]:
            env_config["curriculum"] = cfg["curriculum"]
        return rllib_backend.train(cfg, env_config, run_dir, report=report), None, None

    # Envs: one kernel call steps all training envs; the eval envs replay held-out seeds.
    # With ``normalize`` both are VecNormalize-wrapped; EvalCallback copies the training
    # statistics into the eval env before every evaluation.
    env = _normalized(cfg, VecMonitor(make_vec_env(cfg)), training=True)
    env.seed(cfg["seed"])
    eval_env = _normalized(cfg, VecMonitor(make_eval_env(cfg)), training=False)
    n_sb3 = env.num_envs

    # Callbacks count vector steps; the config counts env steps.
    checkpoint = CheckpointCallback(
        save_freq=max(cfg["checkpoint_freq"] // n_sb3, 1),
        save_path=str(run_dir / "checkpoints"),
        name_prefix="ppo",
        save_vecnormalize=bool(cfg["normalize"]),
    )
    evaluation = EvalCallback(
        eval_env,
        n_eval_episodes=cfg["eval"]["n_eval_episodes"],
        eval_freq=max(cfg["eval"]["eval_freq"] // n_sb3, 1),
        best_model_save_path=str(run_dir / "eval"),
        log_path=str(run_dir / "eval"),
        deterministic=True,
        verbose=0,
        callback_on_new_best=(_save_normalizer_on_best(run_dir / "eval" / "best_model.vecnormalize.pkl")
                              if cfg["normalize"] else None),
    )

    model = PPO(
        cfg["ppo"].get("policy", "MlpPolicy"),
        env,
        seed=cfg["seed"],
        device=cfg["device"],
        tensorboard_log=str(run_dir / "tb"),
        verbose=0,
        **_ppo_kwargs(cfg),
    )
    callbacks = [checkpoint, evaluation]
    if cfg["curriculum"] is not None:
        callbacks.append(_curriculum_logger())
    if cfg["time_limit_minutes"] is not None:
        callbacks.append(_wall_clock_limit(float(cfg["time_limit_minutes"])))
    if report is not None:
        callbacks.append(_rollout_reporter(report))
    started = _dt.datetime.now()
    try:
        model.learn(
            total_timesteps=cfg["total_timesteps"],
            callback=CallbackList(callbacks),
            progress_bar=cfg["progress_bar"],
            tb_log_name="ppo",
        )
    except KeyboardInterrupt:  # an interrupted run keeps what it learned so far
        print(f"interrupted at {model.num_timesteps} steps; saving {run_dir / 'model.zip'}")
    model.save(run_dir / "model.zip")
    if cfg["normalize"]:
        env.save(str(run_dir / "model.vecnormalize.pkl"))
    wall = (_dt.datetime.now() - started).total_seconds()
    (run_dir / "training.json").write_text(json.dumps(
        {"steps": int(model.num_timesteps), "wall_clock_s": round(wall, 1),
         "steps_per_s": round(model.num_timesteps / max(wall, 1e-9), 1)}, indent=2))
    env.close()
    eval_env.close()
    return run_dir, model, env


# --- 4. evaluate ------------------------------------------------------------------------------


def _model_path(run_dir: Path, checkpoint: str | None) -> Path:
    if checkpoint is not None:
        path = Path(checkpoint)
        return path if path.is_absolute() else run_dir / path
    if (run_dir / "model.zip").is_file():
        return run_dir / "model.zip"
    found = sorted((run_dir / "checkpoints").glob("*.zip"), key=lambda p: p.stat().st_mtime)
    if not found:
        raise ValueError(f"{run_dir}: no model.zip and no checkpoint")
    return found[-1]


def _load_policy(run_dir: Path, checkpoint: str | None) -> Any:
    """The run's policy: an SB3 model (behind its frozen normalization, ``load_policy``)
    or, for an RLlib run, an ``RLlibPolicy``; all answer ``predict(obs, deterministic=True)``."""
    from agents import rllib_backend

    if rllib_backend.is_rllib_run(run_dir):
        path = Path(checkpoint) if checkpoint else run_dir / rllib_backend.CHECKPOINT_DIR
        return rllib_backend.RLlibPolicy(path)
    return load_policy(_model_path(run_dir, checkpoint))


def evaluate(
    run_dir: str | Path,
    episodes: int = 3,
    gif: str | Path | None = None,
    checkpoint: str | None = None,
    max_steps: int | None = None,
    verbose: bool = True,
) -> dict[str, Any]:
    """Reload a run's model (``model.zip``, else the newest checkpoint; or ``checkpoint``)
    with its ``VecNormalize`` statistics if it was trained with ``normalize`` (frozen, raw
    rewards), run ``episodes`` deterministic episodes on the held-out eval envs, print and return the
    metrics; with ``gif`` write an animated GIF of the first episode.

    Returned keys: ``episodes``, ``mean_return``, ``mean_length``, ``success_rate``,
    ``fall_rate`` and, biped: ``mean_distance``, ``mean_speed``; pair: ``mean_abs_phase_difference``
    (at episode end), ``mean_abs_hip_distance``.
    """
    run_dir = Path(run_dir)
    cfg = load_config(run_dir / "config.yaml")
    model = _load_policy(run_dir, checkpoint)
    if isinstance(episodes, bool) or not isinstance(episodes, int) or episodes < 1:
        raise ValueError(f"episodes must be an integer >= 1, got {episodes!r}")
    # biped: one env per episode; pair: one pair per episode (its two agents are two SB3 envs)
    venv = make_eval_env(cfg, n=episodes, render_mode="rgb_array" if gif else None)
    n = venv.num_envs
    obs = venv.reset()
    done_once = np.zeros(n, bool)
    returns, lengths = np.zeros(n), np.zeros(n, int)
    finals: list[dict[str, Any] | None] = [None] * n
    frames: list[np.ndarray] = []
    limit = max_steps if max_steps is not None else 10**9
    step = 0
    while not done_once.all() and step < limit:
        if gif is not None and not done_once[0] and step % 5 == 0:
            frames.append(np.asarray(venv.get_images()[0]))
        action, _ = model.predict(obs, deterministic=True)
        obs, reward, dones, infos = venv.step(action)
        live = ~done_once
        returns[live] += reward[live]
        lengths[live] += 1
        for i in np.nonzero(dones & live)[0]:
            finals[i] = infos[i]
        done_once |= dones
        step += 1
    for i in range(n):  # episodes cut by max_steps: their last info
        if finals[i] is None:
            finals[i] = infos[i]
    venv.close()
    metrics: dict[str, Any] = {
        "episodes": int(episodes),
        "mean_return": float(returns.mean()),
        "mean_length": float(lengths.mean()),
        "success_rate": float(np.mean([bool(f.get("is_success", False)) for f in finals])),
        "fall_rate": float(np.mean([bool(f.get("fell") or f.get("diverged")) for f in finals])),
    }
    if cfg["kind"] == "biped":
        metrics["mean_distance"] = float(np.mean([f["distance"] for f in finals]))
        metrics["mean_speed"] = float(np.mean([f["distance"] / max(f["time"], 1e-9) for f in finals]))
    else:
        metrics["mean_abs_phase_difference"] = float(np.mean([abs(f["phase_difference"]) for f in finals]))
        metrics["mean_abs_hip_distance"] = float(np.mean([abs(f["hip_distance"]) for f in finals]))
    if gif is not None and frames:
        import imageio.v2 as imageio

        gif = Path(gif)
        gif.parent.mkdir(parents=True, exist_ok=True)
        imageio.mimsave(gif, frames, duration=1000 * 5 * 0.02, loop=0)
        metrics["gif"] = str(gif)
    if verbose:
        print(json.dumps(metrics, indent=2))
    return metrics


# --- 5. command line --------------------------------------------------------------------------


def main(argv: Sequence[str] | None = None) -> int:
    """``train --config FILE [--set key=value ...]`` or ``evaluate RUN_DIR [--episodes N] [--gif PATH]``."""
    parser = OneLineParser(prog="agents.ppo", description=__doc__.split("\n\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    p_train = sub.add_parser("train", help="train PPO from a YAML config")
    p_train.add_argument("--config", required=True, help="configs/train/*.yaml")
    p_train.add_argument("--total-timesteps", type=int, default=None)
    p_train.add_argument("--out-dir", default=None)
    p_train.add_argument("--seed", type=int, default=None, help="overrides the config's seed")
    p_eval = sub.add_parser("evaluate", help="reload a run and measure it")
    p_eval.add_argument("run_dir")
    p_eval.add_argument("--episodes", type=int, default=3)
    p_eval.add_argument("--gif", default=None)
    p_eval.add_argument("--checkpoint", default=None)
    args = parser.parse_args(argv)
    try:
        if args.command == "train":
            overrides: dict[str, Any] = {}
            if args.total_timesteps is not None:
                overrides["total_timesteps"] = args.total_timesteps
            if args.out_dir is not None:
                overrides["out_dir"] = args.out_dir
            if args.seed is not None:
                overrides["seed"] = args.seed
            print(train(args.config, overrides or None))
        else:
            evaluate(args.run_dir, episodes=args.episodes, gif=args.gif, checkpoint=args.checkpoint)
    except ValueError as exc:
        parser.exit(2, f"error: {exc}\n")
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
