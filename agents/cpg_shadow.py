"""A fixed-CPG shadow of every training biped: falls the CPG would not have taken cost more.

The target of the biped's higher center is to never fall where the fixed CPG walks. The
training reward cannot see that condition on its own: a fall costs the same whether the
CPG alone would have fallen there as well (a +24 % slope, a 450 N push) or would have
walked on (the policy acted where it had nothing to add). ``CPGShadowVecEnv`` steps, beside
the N learners, N *shadow* bipeds with action 0 (the nominal CPG, bit for bit the fixed
CPG of the benchmark): each shadow starts every episode from its learner's reset state
(terrain, pending pushes, initial noise, copied with ``get_state``/``set_state``) and is
stepped in lockstep with it (one batch of N shadows). A learner that falls while its shadow is still up
pays ``penalty`` on top of the env's own fall weight: an *avoidable* fall. The rest of
the reward is the env's own, on every step.

``replay`` > 0 brings those episodes back: the start of every episode with an avoidable
fall (its reset state: terrain, pending pushes, initial noise) goes into a buffer of the
last ``REPLAY_BUFFER``, and each new episode restarts one of them, drawn uniformly, with
probability ``replay`` (the row keeps its own generator and curriculum, so its later
fresh episodes are the draws they would have been). The learner meets again the terrains
and pushes where it fell and the CPG walked, which the mixture draws rarely.

The shadow is privileged training information (the policy never observes it) and costs
one more kernel call of N bipeds per step. That call runs on a second thread while the
learners step (the kernel releases the GIL; the two batches share nothing), so on a machine
with a free core the shadow costs little more than its Python side; the results are those
of the two calls one after the other, bit for bit. Evaluation and ``bench`` never use it.
"""

from __future__ import annotations

import logging
from collections import deque
from typing import Any

import numpy as np
from stable_baselines3.common.vec_env.base_vec_env import VecEnvObs, VecEnvStepReturn

from agents.config import MAX_SHADOW_FALL
from agents.sb3_vec import TagaSB3VecEnv
from taga_envs.envs.vector import TagaBipedVectorEnv
from taga_envs.model.dispatch import ProcessLocalPool
from taga_envs.validation import real

__all__ = ["REPLAY_BUFFER", "REPLAY_SEED", "CPGShadowVecEnv"]

REPLAY_BUFFER = 256
"""Episode starts the replay keeps (the latest avoidable falls)."""
REPLAY_SEED = 12345
"""The replay's draws come from ``np.random.default_rng(REPLAY_SEED + seed)`` (``seed()``)."""
REPLAY_LOG_EVERY = 100
"""The buffer's figures are logged (``logging``, INFO) on every ``REPLAY_LOG_EVERY``-th step
with an episode end: a count, not a draw, so logging never touches the replay's generator
and a training's results do not depend on it."""
_log = logging.getLogger(__name__)

_shadow_pool = ProcessLocalPool("taga-shadow", lambda: 1)
"""The shadows' worker thread; not the kernel's pool, whose threads may all be busy with
the learners' call that the shadows' step runs beside (with ``NUMBA_NUM_THREADS=1`` the
kernel pool has one thread, and a shadow step queued behind that call would wait for it)."""


class CPGShadowVecEnv(TagaSB3VecEnv):
    """``TagaSB3VecEnv`` whose falls cost ``penalty`` more where the fixed CPG is still up.

    Args:
        num_envs: number of learner bipeds (and of shadows).
        penalty: extra reward taken on a learner's fall while its shadow (action 0 from the
            same reset) has not fallen, in reward units, >= 0.
        replay: probability in [0, 1] that an episode restarts one with an avoidable fall
            (0: none).
        seeds, **env_kwargs: as ``TagaSB3VecEnv``.

    ``concurrent`` (class or instance attribute, default True) steps the shadows on a second
    thread while the learners step; False steps them first on the calling thread (the same
    numbers; ``benchmarks/bench_training.py --shadow`` times both).
    ``infos[i]["shadow_up"]`` tells, every step, whether learner i's shadow was up after
    it; ``infos[i]["avoidable_fall"]`` is set on every episode end: True where the learner
    fell with its shadow up. ``replay_figures`` counts the buffer, the starts added and
    the episodes replayed.
    """

    concurrent: bool = True

    def __init__(self, num_envs: int = 1, *, penalty: float, replay: float = 0.0, seeds: Any = None,
                 **env_kwargs: Any) -> None:
        self.penalty = real("shadow_fall", penalty, 0.0, MAX_SHADOW_FALL)
        self.replay = real("shadow_replay", replay, 0.0, 1.0)
        self._ending_steps = 0  # steps with an episode end, for REPLAY_LOG_EVERY
        self._replay_rng = np.random.default_rng(REPLAY_SEED)
        self._replay_buffer: deque[dict[str, Any]] = deque(maxlen=REPLAY_BUFFER)
        self._replay_counts = {"added": 0, "replayed": 0}
        super().__init__(num_envs, seeds=seeds, **env_kwargs)
        self._starts: list[dict[str, Any] | None] = [None] * num_envs
        self.shadow = TagaBipedVectorEnv(num_envs, **env_kwargs)
        self.shadow.reset(seed=0)  # any start: every shadow episode is copied from its learner
        self._shadow_actions = np.zeros((num_envs, self.venv.core.n_actions), np.float32)
        self.shadow_up = np.ones(num_envs, dtype=bool)

    @property
    def replay_figures(self) -> dict[str, int]:
        """``buffer`` (starts held), ``added`` and ``replayed`` (episodes) so far."""
        return {"buffer": len(self._replay_buffer), **self._replay_counts}

    def seed(self, seed: int | None = None) -> Any:
        """As ``TagaSB3VecEnv.seed``; also reseeds the replay's draws (``REPLAY_SEED``)."""
        if seed is not None:
            self._replay_rng = np.random.default_rng(REPLAY_SEED + int(seed))
        return super().seed(seed)

    def _sync(self, envs: np.ndarray) -> None:
        """Start the learners' fresh episodes ``envs`` (maybe replayed) and copy them into
        their shadows."""
        for i in envs:
            i = int(i)
            if self._replay_buffer and self._replay_rng.random() < self.replay:
                pick = int(self._replay_rng.integers(len(self._replay_buffer)))
                self._restart(i, self._replay_buffer[pick])
            if self.replay > 0.0:  # kept (its own copy) for the buffer, should it end in a fall
                self._starts[i] = self.venv.get_state(index=i)
            self.shadow.set_state(self.venv.get_state(index=i))
        self.shadow_up[envs] = True

    def _restart(self, i: int, start: dict[str, Any]) -> None:
        """Learner ``i`` from the episode start ``start``, with its own generator and curriculum."""
        self.venv.restore_episode(start, i)
        self._replay_counts["replayed"] += 1

    def reset(self) -> VecEnvObs:
        """Reset every learner and start every shadow from its learner's state."""
        super().reset()
        self._sync(np.arange(self.num_envs))
        return self.venv.core.observe()["obs"].copy()

    def step_wait(self) -> VecEnvStepReturn:
        """Step learners and shadows; a learner's fall with its shadow up costs ``penalty``."""
        if self.concurrent:
            shadow_step = _shadow_pool.get().submit(self.shadow.step, self._shadow_actions)
            try:
                obs, reward, dones, infos = super().step_wait()
            finally:  # never leave the shadows stepping into the next call
                shadow_terminated = shadow_step.result()[2]
        else:
            shadow_terminated = self.shadow.step(self._shadow_actions)[2]
            obs, reward, dones, infos = super().step_wait()
        self.shadow_up &= ~shadow_terminated
        for i, item in enumerate(infos):
            item["shadow_up"] = bool(self.shadow_up[i])
        ended = np.nonzero(dones)[0]
        falls = []
        for i in ended:
            avoidable = not infos[i]["TimeLimit.truncated"] and bool(self.shadow_up[i])
            infos[i]["avoidable_fall"] = avoidable
            if avoidable:
                reward[i] -= np.float32(self.penalty)
                if self.replay > 0.0:
                    falls.append(self._starts[i])
        if ended.size:
            self._sync(ended)
            if self.replay > 0.0:  # a replayed start changes the state the reset left
                obs[ended] = self.venv.core.observe()["obs"][ended]
        if self.replay > 0.0:
            # This step's avoidable falls join the buffer after this step's draws.
            self._replay_buffer.extend(falls)
            self._replay_counts["added"] += len(falls)
            if ended.size:
                self._ending_steps += 1
                if self._ending_steps % REPLAY_LOG_EVERY == 0:
                    _log.info("shadow replay: %s", self.replay_figures)
        return obs, reward, dones, infos
