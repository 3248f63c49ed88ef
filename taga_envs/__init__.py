"""taga_envs: the Taga (1991) CPG-driven biped as fast, batched RL environments.

Importing the package registers ``TagaBiped-v0`` with Gymnasium (single env and a
native vector env for ``gym.make_vec(..., vectorization_mode="vector_entry_point")``),
with its default episode length of 1000 steps (``gym.spec("TagaBiped-v0").max_episode_steps``).

Gymnasium 1.x loads no plugins: a process that has not imported ``taga_envs`` (a spawned
or forkserver worker of TorchRL's ``GymEnv(..., num_envs=N)`` or SB3's ``SubprocVecEnv``)
knows the env as ``"taga_envs:TagaBiped-v0"``, which imports the package first.
``gym.make_vec(..., vectorization_mode="async")`` hands its workers the env spec, so the
short id works there.
"""

import gymnasium as _gym

from .model import CORRECTED_1991, NOMINAL, PAPER_1991, BipedParams, simulate, simulate_batch

__version__ = "0.1.0"
__all__ = ["CORRECTED_1991", "NOMINAL", "PAPER_1991", "BipedParams", "simulate", "simulate_batch"]

if "TagaBiped-v0" not in _gym.registry:
    _gym.register(
        id="TagaBiped-v0",
        entry_point="taga_envs.envs.biped:TagaBipedEnv",
        vector_entry_point="taga_envs.envs.vector:TagaBipedVectorEnv",
        max_episode_steps=1000,  # the env's default: env.spec says it, gym.make's TimeLimit uses it
    )
