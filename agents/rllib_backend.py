"""RLlib (new API stack) PPO for the same train YAML as SB3: ``backend: rllib``.

Read top to bottom: the config translation (one SB3-style key -> one RLlib setting),
the training loop (iterations until ``total_timesteps`` or ``time_limit_minutes``,
a checkpoint and a metrics line per iteration), and the policy adapter that lets
``agents.ppo.evaluate`` and the benchmark run an RLlib checkpoint like an SB3 model.

The env runners step the native vector env: ``TagaBiped-v0`` is registered with a
``vector_entry_point``, and RLlib's ``gym_env_vectorize_mode="vector_entry_point"``
makes each runner build one ``TagaBipedVectorEnv`` of ``n_envs`` bipeds, one kernel
call per runner step. Kind ``pair``: ``agents.rllib_pair.PairMultiAgentEnv``, all
``n_envs`` pairs of a runner in one batch, one policy for all higher centers
(``rllib: {policies: shared}``, the default) or one per side (``separate``).

Run folder: ``config.yaml`` (resolved), ``rllib/`` (the last checkpoint, restorable with
``Algorithm.from_checkpoint``), ``metrics.jsonl`` (one line per iteration),
``training.json`` (steps, seconds, steps/s) and ``tb/`` (TensorBoard scalars).
"""

from __future__ import annotations

import json
import os
import time
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from agents.config import RLlibSettings
from taga_envs.config import keys

ENV_ID = "taga_envs:TagaBiped-v0"
"""The env id RLlib asks Gymnasium for; the module prefix makes every worker import
taga_envs (which registers the env) before looking the id up."""
CHECKPOINT_DIR = "rllib"
MODULE_PATH = ("learner_group", "learner", "rl_module", "default_policy")
"""Where the RLModule sits inside an RLlib algorithm checkpoint."""
RLLIB_KEYS = keys(RLlibSettings)
"""The keys of a train YAML's ``rllib`` section (``agents.config.RLlibSettings``)."""


def ppo_config(cfg: Mapping[str, Any], env_config: Mapping[str, Any]) -> Any:
    """The ``PPOConfig`` equivalent of a resolved train config (see ``agents.ppo``)."""
    from ray.rllib.algorithms.ppo import PPOConfig

    ppo = cfg["ppo"]
    num_env_runners = int((cfg.get("rllib") or {}).get("num_env_runners", 0))
    policy = ppo.get("policy_kwargs") or {}
    training: dict[str, Any] = {
        "lr": ppo["learning_rate"],
        "gamma": ppo["gamma"],
        "lambda_": ppo["gae_lambda"],
        "clip_param": ppo["clip_range"],
        "entropy_coeff": ppo["ent_coef"],
        "num_epochs": ppo["n_epochs"],
        "minibatch_size": ppo["batch_size"],
        # SB3 collects n_steps per env before each update; so does this (split between
        # the env runners: RLlib's "auto" fragment length).
        "train_batch_size_per_learner": ppo["n_steps"] * cfg["n_envs"] * max(1, num_env_runners),
        "use_kl_loss": False,
    }
    if "vf_coef" in ppo:
        training["vf_loss_coeff"] = ppo["vf_coef"]
    if "max_grad_norm" in ppo:
        training["grad_clip"] = ppo["max_grad_norm"]
    model: dict[str, Any] = {"fcnet_hiddens": list(policy.get("net_arch", [64, 64]))}
    if "activation_fn" in policy:
        model["fcnet_activation"] = policy["activation_fn"]  # RLlib takes the same names
    config = PPOConfig()
    if cfg["kind"] == "pair":
        # One multi-agent env per runner holding all n_envs pairs in one batch.
        from agents.rllib_pair import PairMultiAgentEnv, policy_ids, policy_of

        mode = (cfg.get("rllib") or {}).get("policies") or "shared"
        training["train_batch_size_per_learner"] *= 2  # two agents per pair, as SB3's 2K envs
        config = (config
                  .environment(PairMultiAgentEnv, env_config={"n_pairs": cfg["n_envs"], **env_config},
                               normalize_actions=False, clip_actions=False)
                  .env_runners(num_env_runners=num_env_runners, num_envs_per_env_runner=1,
                               rollout_fragment_length="auto")
                  .multi_agent(policies=set(policy_ids(mode)),
                               policy_mapping_fn=lambda agent, *_, mode=mode, **__: policy_of(agent, mode)))
    else:
        # The env clips its actions to its own Box(-1, 1): RLlib's per-env unsquash / clip
        # connector (a Python call per env and step) would compute the identity.
        config = (config
                  .environment(ENV_ID, env_config=dict(env_config),
                               normalize_actions=False, clip_actions=False)
                  .env_runners(num_env_runners=num_env_runners,
                               num_envs_per_env_runner=cfg["n_envs"],
                               gym_env_vectorize_mode="vector_entry_point",
                               rollout_fragment_length="auto"))
    return config.training(**training).rl_module(model_config=model).debugging(seed=cfg["seed"])


def _init_ray(cfg: Mapping[str, Any]) -> None:
    from taga_envs.extras import require_ray

    ray = require_ray()

    if not ray.is_initialized():
        num_cpus = (cfg.get("rllib") or {}).get("num_cpus") or os.cpu_count()
        ray.init(num_cpus=int(num_cpus), include_dashboard=False, log_to_driver=False)


def _iteration_metrics(result: Mapping[str, Any], started: float) -> dict[str, Any]:
    runners = result.get("env_runners", {})
    steps = result.get("num_env_steps_sampled_lifetime", runners.get("num_env_steps_sampled_lifetime", 0))
    def number(value: Any) -> float | None:  # RLlib gives numpy scalars (int64) too
        return None if value is None else float(value)

    return {
        "iteration": int(result.get("training_iteration", 0)),
        "env_steps": int(steps or 0),
        "episode_return_mean": number(runners.get("episode_return_mean")),
        "episode_len_mean": number(runners.get("episode_len_mean")),
        "num_episodes": number(runners.get("num_episodes")),
        "wall_clock_s": round(time.perf_counter() - started, 2),
    }


def train(cfg: Mapping[str, Any], env_config: Mapping[str, Any], run_dir: Path,
          report: Callable[[Mapping[str, Any]], None] | None = None) -> Path:
    """Train PPO with RLlib into ``run_dir`` (already holding ``config.yaml``); ``report``
    receives each iteration's metrics (a Tune trial's ``tune.report``)."""
    from torch.utils.tensorboard import SummaryWriter

    from taga_envs.precompile import compile_all

    _init_ray(cfg)  # first: without the extra this says which one is missing
    compile_all(progress=False)  # env runners load the cache instead of compiling
    algo = ppo_config(cfg, env_config).build_algo()
    limit_s = 60.0 * cfg["time_limit_minutes"] if cfg["time_limit_minutes"] is not None else float("inf")
    writer = SummaryWriter(str(run_dir / "tb"))
    started = time.perf_counter()
    metrics: dict[str, Any] = {"env_steps": 0}
    try:
        with (run_dir / "metrics.jsonl").open("w") as log:
            while metrics["env_steps"] < cfg["total_timesteps"] and time.perf_counter() - started < limit_s:
                metrics = _iteration_metrics(algo.train(), started)
                log.write(json.dumps(metrics) + "\n")
                log.flush()
                if report is not None:
                    report(metrics)
                for key in ("episode_return_mean", "episode_len_mean"):
                    if metrics[key] is not None:
                        writer.add_scalar(f"rollout/{key}", metrics[key], metrics["env_steps"])
    except KeyboardInterrupt:  # an interrupted run keeps what it learned so far
        print(f"interrupted at {metrics['env_steps']} steps; saving {run_dir / CHECKPOINT_DIR}")
    finally:
        writer.close()
    algo.save_to_path(str((run_dir / CHECKPOINT_DIR).resolve()))
    wall = time.perf_counter() - started
    (run_dir / "training.json").write_text(json.dumps(
        {"backend": "rllib", "steps": metrics["env_steps"], "wall_clock_s": round(wall, 1),
         "steps_per_s": round(metrics["env_steps"] / max(wall, 1e-9), 1)}, indent=2))
    algo.stop()
    return run_dir


class RLlibPolicy:
    """An RLlib checkpoint's policy with SB3's ``predict`` signature (deterministic: the
    Gaussian's mean), so evaluation and the benchmark run it like an SB3 model.

    A pair checkpoint with one policy per side (``policies: separate``) acts on rows in
    the order of SB3's pair envs and of the benchmark: row ``2k + j`` is ``biped_j``."""

    def __init__(self, checkpoint: str | Path) -> None:
        from ray.rllib.core.rl_module.rl_module import RLModule

        path = Path(checkpoint).resolve()
        modules = path.joinpath(*MODULE_PATH[:-1])
        names = sorted(p.name for p in modules.iterdir() if p.is_dir()) if modules.is_dir() else []
        if not names:
            raise ValueError(f"{path}: not an RLlib checkpoint (no {'/'.join(MODULE_PATH[:-1])}/<policy>)")
        self.modules = [RLModule.from_checkpoint(str(modules / name)) for name in names]
        self.module = self.modules[0]
        self.action_space = self.module.action_space

    def _mean_and_log_std(self, module: Any, obs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        import torch

        with torch.no_grad():
            out = module.forward_inference({"obs": torch.as_tensor(np.asarray(obs, np.float32))})
        mean, log_std = np.split(out["action_dist_inputs"].numpy(), 2, axis=-1)
        return mean, log_std

    def predict(self, obs: np.ndarray, deterministic: bool = True) -> tuple[np.ndarray, None]:
        """Actions ``(N, k)`` for observations ``(N, d)``."""
        obs = np.asarray(obs, np.float32)
        if len(self.modules) == 1:
            mean, log_std = self._mean_and_log_std(self.module, obs)
        else:  # one module per side: biped_0 on the even rows, biped_1 on the odd ones
            mean = np.empty((len(obs), self.action_space.shape[0]), np.float32)
            log_std = np.empty_like(mean)
            for side, module in enumerate(self.modules):
                mean[side::2], log_std[side::2] = self._mean_and_log_std(module, obs[side::2])
        if deterministic:
            return np.clip(mean, -1.0, 1.0), None
        rng = np.random.default_rng()
        return np.clip(mean + np.exp(log_std) * rng.standard_normal(mean.shape), -1.0, 1.0), None


def is_rllib_run(run_dir: Path) -> bool:
    """Whether a run folder holds an RLlib checkpoint (else an SB3 model)."""
    return (Path(run_dir) / CHECKPOINT_DIR).is_dir()
