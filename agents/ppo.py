"""PPO (Stable-Baselines3) for the Taga biped's higher center and the pair coordinator.

Read top to bottom, CleanRL style: the config (``agents.config.TrainConfig``), the env
builders, ``train`` (one run folder per run) and ``evaluate`` (reload, measure, GIF).

    taga-envs train --config configs/train/biped_terrain.yaml
    taga-envs evaluate runs/biped_terrain-20260101-120000 --episodes 3 --gif walk.gif

``taga-envs train`` says on stderr what it runs (the config in short, the step budget,
the run folder) and how far it is: SB3's progress bar in a terminal (with tqdm and rich),
else a line every 5 % of the steps. An empty config file is refused: a full default
training takes hours, and an empty file is more likely a mistake than a wish.

Config (YAML, rl-zoo3 style; ``base: other.yaml`` merges this file over another), read by
``agents.config.TrainConfig`` (every key's type and range declared there; errors name the
file and the dotted key):

=====================  ==========================================================================
key                    meaning
=====================  ==========================================================================
name                   run name; the folder is ``<out_dir>/<name>-<timestamp>/``
kind                   ``biped`` (``TagaBiped-v0`` higher center) or ``pair`` (both higher centers
                       of ``taga_pair_v0``, one parameter-shared policy)
seed                   int: PPO, torch and the envs (env i gets ``seed + i``)
n_envs                 bipeds (biped) or pairs (pair: 2 SB3 envs per pair), one kernel call each step
total_timesteps        SB3 env steps over all envs
env                    kwargs of ``TagaBipedVectorEnv`` / ``TagaPairEnv`` (YAML-representable ones)
curriculum             a shipped curriculum's name (``randomized``) or a curriculum YAML path
                       (biped only), or null
ppo                    SB3 ``PPO`` hyperparameters (``PPOSettings``); ``policy_kwargs.activation_fn``
                       is a name (``tanh``, ``relu``, ``elu``)
eval                   ``seeds`` (held-out reset seeds, one eval env each), ``terrains`` (biped:
                       one terrain spec per seed, e.g. ``irregular:101,0.04``), ``env`` (overrides
                       of ``env`` for evaluation: ``evaluate``, ``EvalCallback``, and ``bench``,
                       which takes the action mapping's keys, e.g. ``residual_gate``, from them),
                       ``eval_freq`` (env steps), ``n_eval_episodes``
checkpoint_freq        env steps between checkpoints (``checkpoints/``)
normalize              observation (and reward) normalization, SB3 ``VecNormalize``: ``false``
                       (default), ``true`` (``norm_obs`` and ``norm_reward``, ``clip_obs`` 10) or a
                       mapping of ``NormalizeSettings``; its statistics are saved beside every model
                       (``<model>.vecnormalize.pkl``) and used, frozen, by ``evaluate`` and ``bench``
progress_bar           SB3's progress bar (needs tqdm and rich), default false; ``taga-envs train``
                       shows it anyway when stderr is a terminal
out_dir                parent of run folders, default ``runs``
device                 torch device, default ``cpu``
shadow_fall            biped: extra penalty on a fall where a fixed-CPG shadow of the same episode is
                       still up (``agents.cpg_shadow``), default 0 (no shadow)
shadow_replay          biped: probability that a training episode restarts one where the learner
                       fell with its fixed-CPG shadow up (hard-example replay), default 0
stages                 follow-on trainings (SB3): a list of mappings, each merged over this config
                       (without ``stages``); stage k goes on from stage k-1's model and VecNormalize
                       statistics. ``time_limit_minutes`` is the budget of all stages together, and
                       ``kind``, ``backend``, ``normalize``, ``out_dir`` are the whole training's
=====================  ==========================================================================

A run folder holds ``config.yaml`` (the resolved config), ``tb/`` (TensorBoard),
``checkpoints/``, ``eval/`` (``EvalCallback``: ``best_model.zip``, ``evaluations.npz``) and
``model.zip``; with ``normalize``, ``model.vecnormalize.pkl``, ``eval/best_model.vecnormalize.pkl``
and ``checkpoints/ppo_vecnormalize_<steps>_steps.pkl`` beside them (``load_policy`` finds them).
"""

from __future__ import annotations

import copy
import datetime as _dt
import json
import sys
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from agents.config import TrainConfig, eval_env_kwargs
from taga_envs.config import show
from taga_envs.console import OneLineParser, one_line
from taga_envs.envs.config import BipedEnvConfig, PairEnvConfig, env_kwargs

# --- 1. the config: agents.config.TrainConfig (typed, one validator) -------------------------


def resolved_config(config: str | Path | Mapping[str, Any], overrides: Mapping[str, Any] | None = None
                    ) -> dict[str, Any]:
    """``TrainConfig.load(config, overrides)`` as the plain resolved mapping this module reads
    (and a run folder's ``config.yaml`` holds)."""
    return TrainConfig.load(config, overrides).to_dict()


# --- 2. envs ----------------------------------------------------------------------------------


def _env_kwargs(cfg: Mapping[str, Any], kwargs: Mapping[str, Any]) -> dict[str, Any]:
    """Constructor kwargs from an ``env`` mapping (keys of the kind's env config class)."""
    kwargs = env_kwargs(BipedEnvConfig if cfg["kind"] == "biped" else PairEnvConfig, kwargs)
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
    if not isinstance(name, str) or name not in presets:  # a list or a mapping is no name either
        raise ValueError(f"params must be one of {sorted(presets)}, got {show(name)}")
    return presets[name]


def make_vec_env(
    cfg: Mapping[str, Any],
    n: int | None = None,
    *,
    env_kwargs: Mapping[str, Any] | None = None,
    seeds: Sequence[int] | None = None,
    curriculum: bool = True,
    shadow: bool = True,
    **extra: Any,
) -> Any:
    """The training ``VecEnv`` (not monitored): ``TagaSB3VecEnv`` (``CPGShadowVecEnv`` with
    ``shadow_fall`` and ``shadow``; evaluation passes ``shadow=False``) or, for pairs,
    ``PairBatchSB3VecEnv`` (all pairs in one batch; ``PairSB3VecEnv``, the same numbers
    from separate envs, where frames are asked for with ``render_mode``)."""
    from agents.cpg_shadow import CPGShadowVecEnv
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
    if shadow and (cfg.get("shadow_fall") or cfg.get("shadow_replay")):
        return CPGShadowVecEnv(n, penalty=cfg["shadow_fall"], replay=cfg["shadow_replay"],
                               seeds=seeds, **kwargs)
    return TagaSB3VecEnv(n, seeds=seeds, **kwargs)


def make_eval_env(cfg: Mapping[str, Any], n: int | None = None, **extra: Any) -> Any:
    """The held-out ``VecEnv``: one env per ``eval.seeds`` entry (cycled to ``n``), biped
    terrains from ``eval.terrains`` (no curriculum), env kwargs overridden by ``eval.env``."""
    ev = cfg["eval"]
    seeds = list(ev["seeds"])
    terrains = ev.get("terrains")
    n = len(seeds) if n is None else n
    seeds_n = [seeds[i % len(seeds)] + (i // len(seeds)) * 7919 for i in range(n)]
    kwargs = eval_env_kwargs(cfg)
    if terrains is not None:
        kwargs["terrain"] = [terrains[i % len(terrains)] for i in range(n)]
    return make_vec_env(
        cfg,
        n,
        env_kwargs=kwargs,
        seeds=seeds_n,
        curriculum=terrains is None and "terrain" not in (ev.get("env") or {}),
        shadow=False,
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


def _wall_clock_limit(deadline: float) -> Any:
    """An SB3 callback that stops ``learn`` at ``deadline`` (``time.monotonic()`` seconds):
    the training budget is time on this machine, not steps."""
    import time

    from stable_baselines3.common.callbacks import BaseCallback

    class WallClockLimit(BaseCallback):
        def _on_step(self) -> bool:
            return time.monotonic() < deadline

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
        self.action_space = model.action_space
        self.observation_space = model.observation_space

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


# --- 3a. what a training says on stderr (``taga-envs train``) -------------------------------
PROGRESS_EVERY = 0.05
"""Share of the step budget between two progress lines (without a progress bar)."""
FIRST_PROGRESS_S = 30.0
"""Seconds after which the first progress line comes even before ``PROGRESS_EVERY`` of the
steps (the rate and the time left, early in a training of hours)."""


def _same(value: Any, default: Any) -> bool:
    """Whether an env option's YAML value is its default (a list equals a tuple)."""
    if isinstance(value, (list, tuple)) and isinstance(default, (list, tuple)):
        return list(value) == list(default)
    try:
        return bool(value == default)
    except Exception:  # noqa: BLE001 - arrays and other values without a plain ==
        return False


def _changed_env_options(cfg: Mapping[str, Any]) -> list[str]:
    """``key=value`` of every ``env`` option of ``cfg`` that is not the env's default."""
    import dataclasses

    defaults = {f.name: f.default for f in dataclasses.fields(BipedEnvConfig if cfg["kind"] == "biped"
                                                                else PairEnvConfig)}
    return [f"{key}={json.dumps(value, default=str)}" for key, value in cfg["env"].items()
            if key not in defaults or not _same(value, defaults[key])]


def describe_training(loaded: TrainConfig, source: str, run_dir: Path) -> list[str]:
    """The lines ``taga-envs train`` starts with: the resolved config in short (kind,
    backend, envs, the step budget, curriculum, env options off their defaults, time
    limit) and where the results go."""
    cfg = loaded.to_dict()
    stages = loaded.stage_configs() if cfg["stages"] else [loaded]
    steps = [stage.total_timesteps for stage in stages]
    budget = f"{sum(steps):,} env steps"
    if len(steps) > 1:
        budget += f" in {len(steps)} stages ({' + '.join(f'{n:,}' for n in steps)})"
    parts = [f"kind {cfg['kind']}", f"backend {cfg['backend']}", f"{cfg['n_envs']} envs", budget]
    if cfg["curriculum"] is not None:
        parts.append(f"curriculum {cfg['curriculum']}")
    changed = _changed_env_options(cfg)
    parts.append(f"env {', '.join(changed)}" if changed else "env defaults")
    if cfg["time_limit_minutes"] is not None:
        parts.append(f"at most {cfg['time_limit_minutes']:g} min")
    return [f"taga-envs train: {cfg['name']} from {source}: {'; '.join(parts)}",
            f"taga-envs train: results in {run_dir}/ (config.yaml now; model.zip and training.json "
            "at the end)"]


def _progress_bar_wanted(cfg: Mapping[str, Any], verbose: bool) -> bool:
    """SB3's progress bar: asked for by the config, or a talking training in a terminal
    with tqdm and rich installed (SB3's bar needs both)."""
    import importlib.util

    if cfg["progress_bar"]:
        return True
    return (verbose and sys.stderr.isatty() and importlib.util.find_spec("tqdm") is not None
            and importlib.util.find_spec("rich") is not None)


def _progress_lines(total: int, label: str = "") -> Any:
    """An SB3 callback that prints a line on stderr every ``PROGRESS_EVERY`` of ``total``
    env steps (and once after ``FIRST_PROGRESS_S`` if that comes first): share done,
    steps, seconds, steps per second, the time left, mean episode return."""
    import time

    from stable_baselines3.common.callbacks import BaseCallback

    parts = round(1.0 / PROGRESS_EVERY)

    class ProgressLines(BaseCallback):
        def _on_training_start(self) -> None:
            self._start = time.monotonic()
            self._first = self.model.num_timesteps
            self._next = 1
            self._early = True  # the line after FIRST_PROGRESS_S is still to come

        def _on_step(self) -> bool:
            done = self.model.num_timesteps - self._first
            seconds = time.monotonic() - self._start
            early = self._early and seconds >= FIRST_PROGRESS_S
            if self._next > parts or (done * parts < self._next * total and not early):
                return True  # SB3 ends on whole rollouts: past 100 % only the end line follows
            self._early = False
            self._next = max(self._next, done * parts // total + 1)
            rate = done / max(seconds, 1e-9)
            left = f", about {max(total - done, 0) / rate / 60:.0f} min left" if 0 < done < total else ""
            episodes = [e["r"] for e in self.model.ep_info_buffer]
            mean = f", mean episode return {np.mean(episodes):.1f}" if episodes else ""
            share = min(100 * done // total, 100)
            print(f"taga-envs train: {label}{share:3d} % ({done:,} of {total:,} steps), {seconds:.0f} s, "
                  f"{rate:,.0f} steps/s{left}{mean}", file=sys.stderr, flush=True)
            return True

        def _on_training_end(self) -> None:
            done = self.model.num_timesteps - self._first
            print(f"taga-envs train: {label}done, {done:,} steps (whole rollouts) in "
                  f"{time.monotonic() - self._start:.0f} s", file=sys.stderr, flush=True)

    return ProgressLines()


def _refuse_empty(config: str | Path | Mapping[str, Any]) -> None:
    """Refuse a config file that holds no keys (empty, or comments only): ``ValueError``
    naming the file. A default training runs for hours; an empty file is a mistake far
    more often than a wish for every default (write ``name: ppo`` for that)."""
    if not isinstance(config, (str, Path)) or not Path(config).is_file():
        return  # a mapping, or a missing file TrainConfig.load reports
    try:
        data = yaml.safe_load(Path(config).read_text())
    except (yaml.YAMLError, OSError, UnicodeDecodeError):
        return  # TrainConfig.load names the file and the problem
    if data is None or data == {}:
        raise ValueError(f"config {config}: the file holds no keys (a training of every default runs for "
                         "hours; name at least one key, e.g. `name: ppo`, or start from configs/train/)")


def train(config: str | Path | Mapping[str, Any], overrides: Mapping[str, Any] | None = None,
          report: Callable[[Mapping[str, Any]], None] | None = None,
          init_from: str | Path | None = None, verbose: bool = False) -> Path:
    """Train PPO from a config (YAML path or dict, ``overrides`` merged on top); returns the
    run folder with ``config.yaml``, ``tb/``, ``checkpoints/``, ``eval/`` and ``model.zip``.
    ``report`` receives the episode figures after every rollout (SB3) or iteration (RLlib).
    ``init_from``: an SB3 model (``.zip``) to go on training instead of a fresh policy:
    its network and, with ``normalize``, its VecNormalize statistics (``load_policy``'s
    file beside it, which must exist); the config's PPO settings apply to the new steps.
    ``verbose``: say on stderr what runs and how far it is (``describe_training``, SB3's
    progress bar in a terminal, else a line every ``PROGRESS_EVERY`` of the steps)."""
    return train_run(config, overrides, report, init_from, verbose)[0]


def _continued(init_from: str | Path, cfg: Mapping[str, Any], env: Any, tensorboard_log: str) -> Any:
    """The PPO model of ``init_from`` on ``env``, with ``cfg``'s PPO settings for what follows
    (the network is the model's own: ``policy_kwargs`` are not applied)."""
    from stable_baselines3 import PPO

    # The settings replace the saved ones before PPO.load runs _setup_model, which builds
    # the learning-rate and clip-range schedules from them, as for a new model.
    settings = {k: v for k, v in _ppo_kwargs(cfg).items() if k != "policy_kwargs"}
    return PPO.load(Path(init_from), env=env, device=cfg["device"], custom_objects=settings,
                    seed=cfg["seed"], tensorboard_log=tensorboard_log)


def _initial_normalizer(init_from: str | Path, env: Any) -> Any:
    """``env`` behind the VecNormalize statistics saved with the model ``init_from``, training."""
    from stable_baselines3.common.vec_env import VecNormalize

    stats = normalizer_path(init_from)
    if stats is None:
        raise ValueError(f"init_from: {str(init_from)!r} has no VecNormalize statistics beside it "
                         f"(<stem>.vecnormalize.pkl), and the config normalizes")
    normalized = VecNormalize.load(str(stats), env)
    normalized.training = True
    return normalized


def train_run(config: str | Path | Mapping[str, Any], overrides: Mapping[str, Any] | None = None,
              report: Callable[[Mapping[str, Any]], None] | None = None,
              init_from: str | Path | None = None, verbose: bool = False) -> tuple[Path, Any, Any]:
    """``train``, returning ``(run folder, the trained PPO model, its training VecEnv)`` (the
    env closed; with ``normalize`` a ``VecNormalize`` whose statistics were saved; an RLlib
    run returns ``(run folder, None, None)``). With ``stages`` the model and env are the last
    stage's."""
    import time

    _refuse_empty(config)
    loaded = TrainConfig.load(config, overrides)
    cfg = loaded.to_dict()
    if init_from is not None:  # refused before anything is built or written
        if cfg["backend"] == "rllib":
            raise ValueError("init_from: continuing a model is for the SB3 backend")
        if not Path(init_from).is_file():
            raise ValueError(f"init_from: no model file {str(init_from)!r}")
    run_dir = _run_dir(cfg)
    (run_dir / "config.yaml").write_text(yaml.safe_dump(cfg, sort_keys=False))
    if verbose:
        source = str(config) if isinstance(config, (str, Path)) else "a mapping"
        for line in describe_training(loaded, source, run_dir):
            print(line, file=sys.stderr, flush=True)
    if cfg["backend"] == "rllib":
        from agents import rllib_backend

        env_config = _env_kwargs(cfg, cfg["env"])
        if cfg["curriculum"]:
            env_config["curriculum"] = cfg["curriculum"]
        return rllib_backend.train(cfg, env_config, run_dir, report=report), None, None
    limit = cfg["time_limit_minutes"]
    deadline = None if limit is None else time.monotonic() + 60.0 * float(limit)
    if not cfg["stages"]:
        model, env = _train_sb3(cfg, run_dir, report, init_from, deadline, verbose)
        return run_dir, model, env
    return _train_stages(loaded.stage_configs(), run_dir, report, init_from, deadline, verbose)


def _train_stages(stage_configs: Sequence[TrainConfig], run_dir: Path,
                  report: Callable[[Mapping[str, Any]], None] | None,
                  init_from: str | Path | None, deadline: float | None,
                  verbose: bool = False) -> tuple[Path, Any, Any]:
    """The trainings ``stage_configs`` one after another, each a run folder
    ``<run_dir>/stage<k>-<name>/`` going on from the previous stage's model (its
    VecNormalize statistics with it), all within one wall-clock budget; the last model
    (and statistics) is copied to ``<run_dir>/model.zip`` and ``training.json`` sums the
    stages. A stage the budget leaves no time for, or one after an interrupted stage
    (Ctrl-C), is not run (``training.json`` says so)."""
    import shutil
    import time

    started = _dt.datetime.now()
    stages: list[dict[str, Any]] = []
    model = env = None
    stop = None
    for k, stage in enumerate(stage_configs, start=1):
        if stop is None and deadline is not None and time.monotonic() >= deadline:
            stop = "the wall-clock budget was spent"
        if stop is not None:
            stages.append({"name": stage.name, "steps": 0, "skipped": stop})
            continue
        stage_cfg = stage.to_dict()
        stage_dir = run_dir / f"stage{k}-{stage.name}"
        stage_dir.mkdir()
        (stage_dir / "config.yaml").write_text(yaml.safe_dump(stage_cfg, sort_keys=False))
        model, env = _train_sb3(stage_cfg, stage_dir, report, init_from, deadline, verbose,
                                label=f"stage {k} of {len(stage_configs)}: ")
        stages.append({"name": stage.name, **json.loads((stage_dir / "training.json").read_text())})
        init_from = stage_dir / "model.zip"
        if stages[-1].get("interrupted"):
            stop = f"stage {k} was interrupted"
    if init_from is not None:  # the last trained stage's model (or the given one)
        shutil.copyfile(init_from, run_dir / "model.zip")
        stats = normalizer_path(init_from)
        if stats is not None:
            shutil.copyfile(stats, run_dir / "model.vecnormalize.pkl")
    wall = (_dt.datetime.now() - started).total_seconds()
    steps = sum(stage["steps"] for stage in stages)
    (run_dir / "training.json").write_text(json.dumps(
        {"steps": steps, "wall_clock_s": round(wall, 1), "steps_per_s": round(steps / max(wall, 1e-9), 1),
         "stages": stages}, indent=2))
    return run_dir, model, env


def _train_sb3(cfg: Mapping[str, Any], run_dir: Path, report: Callable[[Mapping[str, Any]], None] | None,
               init_from: str | Path | None, deadline: float | None, verbose: bool = False,
               label: str = "") -> tuple[Any, Any]:
    """One SB3 training of ``cfg`` (no ``stages``) into ``run_dir``, stopped at ``deadline``
    (``time.monotonic()`` seconds) if given: ``(model, its closed training VecEnv)``.
    ``verbose``: progress on stderr, each line starting with ``label``."""
    from stable_baselines3 import PPO
    from stable_baselines3.common.callbacks import CallbackList, CheckpointCallback, EvalCallback
    from stable_baselines3.common.vec_env import VecMonitor

    # Envs: one kernel call steps all training envs; the eval envs replay held-out seeds.
    # With ``normalize`` both are VecNormalize-wrapped; EvalCallback copies the training
    # statistics into the eval env before every evaluation.
    if init_from is not None and cfg["normalize"]:
        env = _initial_normalizer(init_from, VecMonitor(make_vec_env(cfg)))
    else:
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

    if init_from is not None:
        model = _continued(init_from, cfg, env, str(run_dir / "tb"))
    else:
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
    if deadline is not None:
        callbacks.append(_wall_clock_limit(deadline))
    if report is not None:
        callbacks.append(_rollout_reporter(report))
    bar = _progress_bar_wanted(cfg, verbose)
    if verbose and not bar:
        callbacks.append(_progress_lines(cfg["total_timesteps"], label))
    started = _dt.datetime.now()
    try:
        model.learn(
            total_timesteps=cfg["total_timesteps"],
            callback=CallbackList(callbacks),
            progress_bar=bar,
            tb_log_name="ppo",
        )
        interrupted = False
    except KeyboardInterrupt:  # an interrupted run keeps what it learned so far
        print(f"taga-envs train: interrupted at {model.num_timesteps:,} steps; "
              f"saving {run_dir / 'model.zip'}", file=sys.stderr, flush=True)
        interrupted = True
    model.save(run_dir / "model.zip")
    if cfg["normalize"]:
        env.save(str(run_dir / "model.vecnormalize.pkl"))
    wall = (_dt.datetime.now() - started).total_seconds()
    report_json: dict[str, Any] = {"steps": int(model.num_timesteps), "wall_clock_s": round(wall, 1),
                                   "steps_per_s": round(model.num_timesteps / max(wall, 1e-9), 1)}
    if interrupted:
        report_json["interrupted"] = True
    (run_dir / "training.json").write_text(json.dumps(report_json, indent=2))
    env.close()
    eval_env.close()
    return model, env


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
    cfg = resolved_config(run_dir / "config.yaml")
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
    parser = OneLineParser(prog="taga-envs", description=__doc__.split("\n\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    p_train = sub.add_parser("train", help="train PPO from a YAML config")
    p_train.add_argument("--config", required=True, help="configs/train/*.yaml")
    p_train.add_argument("--total-timesteps", type=int, default=None,
                         help="overrides the config's (with stages: of every stage that sets none)")
    p_train.add_argument("--out-dir", default=None)
    p_train.add_argument("--seed", type=int, default=None, help="overrides the config's seed")
    p_train.add_argument("--init-from", default=None, metavar="MODEL.zip",
                         help="go on training this model (and its VecNormalize statistics)")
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
            print(train(args.config, overrides or None, init_from=args.init_from, verbose=True))
        else:
            evaluate(args.run_dir, episodes=args.episodes, gif=args.gif, checkpoint=args.checkpoint)
    except ValueError as exc:
        parser.exit(2, f"taga-envs {args.command}: error: {one_line(exc)}\n")
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
