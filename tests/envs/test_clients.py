"""TagaBiped-v0 under the clients people drive it with: TorchRL (``GymEnv``, ``GymWrapper``
over the native vector env), Gymnasium's async vector env and SB3's ``SubprocVecEnv``
with workers that never imported ``taga_envs``, and the properties those clients read
(numeric infos of one dtype and shape per key, ``autoreset_mode``, masked resets).

The TorchRL checks run in a fresh interpreter: importing ``torchrl`` sets the process's
multiprocessing start method to ``spawn``, which would change every later test here.
"""

from __future__ import annotations

import importlib.util
import json
import subprocess
import sys
import textwrap

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode

import taga_envs  # noqa: F401  (registers TagaBiped-v0)
from taga_envs.envs.biped import TagaBipedEnv
from taga_envs.envs.curriculum import Curriculum
from taga_envs.envs.vector import AUTORESET_MODES, TagaBipedVectorEnv
from taga_envs.model import parse_terrain

ZEROS2 = np.zeros((2, 9))


def _fresh_python(code: str, timeout: float = 240.0) -> dict:
    """Run ``code`` in a new interpreter (only what ``code`` imports is imported, as in a
    spawned worker) and return the JSON object it prints last."""
    done = subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True, text=True,
                          timeout=timeout, check=False)
    assert done.returncode == 0, done.stderr[-3000:]
    return json.loads(done.stdout.strip().splitlines()[-1])


def _curriculum(terrains: list[str]) -> Curriculum:
    return Curriculum.from_dict({"window": 1, "advance_threshold": 0.5, "fallback_threshold": 0.2,
                                 "levels": [{"name": f"l{i}", "terrain": t} for i, t in enumerate(terrains)]})


# --- infos of one dtype and shape per key ------------------------------------------------------
def _signature(value) -> tuple:
    array = np.asarray(value)
    return array.dtype.kind, array.shape


def test_single_env_infos_are_numeric_with_one_dtype_and_shape_per_key():
    env = TagaBipedEnv(max_episode_steps=3, curriculum=_curriculum(["flat", "slope:0.05@1"]))
    _, reset_info = env.reset(seed=0)
    infos = [reset_info] + [env.step(np.zeros(9))[4] for _ in range(3)]
    signatures = {k: _signature(v) for k, v in reset_info.items()}
    assert all(kind in "biuf" for kind, _ in signatures.values())  # no strings, no objects
    for info in infos:
        assert {k: _signature(v) for k, v in info.items()} == signatures
    assert signatures["touchdowns"] == ("f", (2,)) and signatures["level"][0] == "i"
    assert parse_terrain(env.terrain_spec) == env.core.batch.terrains[0]  # the string lives here


def test_vector_env_infos_are_numeric_arrays_and_terrain_specs_name_each_env():
    vec = TagaBipedVectorEnv(2, terrain=["flat", "slope:0.05@1"], max_episode_steps=2)
    _, reset_info = vec.reset(seed=0)
    infos = [reset_info] + [vec.step(ZEROS2)[4] for _ in range(3)]  # an autoreset inside
    signatures = {k: _signature(v) for k, v in reset_info.items()}
    for info in infos:
        assert {k: _signature(v) for k, v in info.items()} == signatures
    assert all(kind in "biuf" and shape[0] == 2 for kind, shape in signatures.values())
    assert vec.terrain_specs == ("flat", "slope:0.05@1.0")


# --- autoreset_mode ---------------------------------------------------------------------------------
def test_autoreset_mode_is_declared_in_the_metadata_and_as_the_attribute():
    default = gym.make_vec("TagaBiped-v0", num_envs=2, vectorization_mode="vector_entry_point")
    assert default.metadata["autoreset_mode"] is AutoresetMode.NEXT_STEP is default.autoreset_mode
    for given in (AutoresetMode.DISABLED, "Disabled"):
        vec = gym.make_vec("TagaBiped-v0", num_envs=2, vectorization_mode="vector_entry_point",
                           autoreset_mode=given)
        assert vec.autoreset_mode is AutoresetMode.DISABLED is vec.metadata["autoreset_mode"]
    assert TagaBipedVectorEnv.metadata["autoreset_mode"] is AutoresetMode.NEXT_STEP  # class one untouched
    assert AUTORESET_MODES == (AutoresetMode.NEXT_STEP, AutoresetMode.DISABLED)


@pytest.mark.parametrize("mode", [AutoresetMode.SAME_STEP, "SameStep", "next_step", 1, None])
def test_other_autoreset_modes_are_refused_naming_the_field(mode):
    with pytest.raises(ValueError, match=r"^autoreset_mode must be AutoresetMode.NEXT_STEP or "
                                         r"AutoresetMode.DISABLED \(or 'NextStep', 'Disabled'\), got"):
        TagaBipedVectorEnv(2, autoreset_mode=mode)


def test_disabled_autoreset_waits_for_a_masked_reset_that_replays_the_next_step_episode():
    """With ``DISABLED`` an ended env is restarted by ``reset(options={"reset_mask": ...})``;
    the restart draws from the env's own generator, so it is the episode that
    ``NEXT_STEP`` starts in the step after the end."""
    kwargs = dict(terrain=lambda rng: parse_terrain(f"slope:{rng.uniform(-0.05, 0.05):.3f}"),
                  init_noise=0.05, max_episode_steps=3)
    auto = TagaBipedVectorEnv(2, **kwargs)
    manual = TagaBipedVectorEnv(2, autoreset_mode="Disabled", **kwargs)
    for env in (auto, manual):
        env.reset(seed=4)
        for _ in range(3):
            *_, truncated, _ = env.step(ZEROS2)
        assert truncated.all()
    with pytest.raises(RuntimeError, match=r"envs \[0, 1\] ended .*reset_mask"):
        manual.step(ZEROS2)
    restarted, _, _, _, _ = auto.step(ZEROS2)
    obs, info = manual.reset(options={"reset_mask": np.array([True, True])})
    np.testing.assert_array_equal(obs, restarted)
    assert manual.terrain_specs == auto.terrain_specs
    assert info["_distance"].all() and not manual.step(ZEROS2)[3].any()


def test_a_masked_reset_restarts_only_the_masked_envs():
    vec = TagaBipedVectorEnv(3, init_noise=0.05, autoreset_mode=AutoresetMode.DISABLED)
    twin = TagaBipedVectorEnv(3, init_noise=0.05)
    for env in (vec, twin):
        env.reset(seed=1)
        for _ in range(4):
            before, *_ = env.step(np.zeros((3, 9)))
    mask = np.array([False, True, False])
    obs, info = vec.reset(seed=[None, 7, None], options={"reset_mask": mask})
    np.testing.assert_array_equal(obs[~mask], before[~mask])  # rows of the others unchanged
    np.testing.assert_array_equal(info["_time"], mask)
    assert info["time"][1] == 0.0 and vec.core.steps.tolist() == [4, 0, 4]
    ahead = vec.step(np.zeros((3, 9)))[0]
    np.testing.assert_array_equal(ahead[~mask], twin.step(np.zeros((3, 9)))[0][~mask])
    fresh = TagaBipedVectorEnv(1, init_noise=0.05)
    np.testing.assert_array_equal(vec.reset(seed=[None, 7, None], options={"reset_mask": mask})[0][1],
                                  fresh.reset(seed=7)[0][0])  # env 1 seeded 7 alone


def test_a_masked_reset_records_only_the_cut_episodes_of_the_masked_envs():
    vec = TagaBipedVectorEnv(2, curriculum=_curriculum(["flat", "flat"]))
    vec.reset(seed=0)
    for _ in range(40):
        vec.step(ZEROS2)
    vec.reset(options={"reset_mask": np.array([True, False])})
    assert [c.episodes for c in vec.curricula] == [1, 0]


@pytest.mark.parametrize("options, error, match", [
    ({"reset_mask": [True, False]}, TypeError,
     r"options\['reset_mask'\] must be a bool numpy array of shape \(2,\)"),
    ({"reset_mask": np.array([1, 0])}, TypeError, r"options\['reset_mask'\] must be a bool"),
    ({"reset_mask": np.array([True])}, TypeError, r"shape \(2,\)"),
    ({"reset_mask": np.array([False, False])}, ValueError, "at least one True"),
    ({"reset_mask": np.array([True, True]), "seed": 1}, ValueError,
     r"only 'reset_mask'.*\['reset_mask', 'seed'\]"),
])
def test_bad_reset_masks_are_refused_naming_the_option(options, error, match):
    vec = TagaBipedVectorEnv(2)
    vec.reset(seed=0)
    steps = vec.core.steps.copy()
    vec.step(ZEROS2)
    with pytest.raises(error, match=match):
        vec.reset(options=options)
    assert (vec.core.steps == steps + 1).all()  # nothing was reset


# --- workers that never imported taga_envs -----------------------------------------------------------
def test_the_module_qualified_id_makes_the_env_in_a_process_that_imported_only_gymnasium():
    """Gymnasium 1.x loads no plugins: a process that did not import ``taga_envs`` (a
    spawned or forkserver worker) knows ``TagaBiped-v0`` only as ``taga_envs:TagaBiped-v0``,
    which imports the package first."""
    result = _fresh_python("""
        import json
        import gymnasium as gym
        from gymnasium.error import NameNotFound
        try:
            gym.make("TagaBiped-v0")
            bare = "made"
        except NameNotFound:
            bare = "NameNotFound"
        env = gym.make("taga_envs:TagaBiped-v0")
        obs, _ = env.reset(seed=0)
        print(json.dumps({"bare": bare, "obs": obs.shape[0], "steps": env.spec.max_episode_steps}))
    """)
    assert result == {"bare": "NameNotFound", "obs": 62, "steps": 1000}


@pytest.mark.slow
def test_async_and_subprocess_workers_make_the_env_from_a_fresh_process():
    """``gym.make_vec(..., "async")`` with spawned workers (they get the env spec, not the
    id) and SB3's ``SubprocVecEnv`` (forkserver workers, which look the id up)."""
    result = _fresh_python("""
        import json
        import numpy as np
        import gymnasium as gym
        import taga_envs
        from stable_baselines3.common.env_util import make_vec_env
        from stable_baselines3.common.vec_env import SubprocVecEnv

        out = {}
        envs = gym.make_vec("TagaBiped-v0", num_envs=2, vectorization_mode="async",
                            vector_kwargs={"context": "spawn"})
        obs, _ = envs.reset(seed=0)
        obs, reward, *_ = envs.step(np.zeros((2, 9), np.float32))
        out["async"] = [list(obs.shape), float(reward[0])]
        envs.close()
        venv = make_vec_env("taga_envs:TagaBiped-v0", n_envs=2, seed=0, vec_env_cls=SubprocVecEnv)
        venv.reset()
        obs, reward, *_ = venv.step(np.zeros((2, 9), np.float32))
        out["sb3"] = [list(obs.shape), float(reward[0])]
        venv.close()
        print(json.dumps(out))
    """)
    assert result["async"][0] == result["sb3"][0] == [2, 62]
    assert result["async"][1] > 0 and result["sb3"][1] > 0  # walked forward, alive bonus


@pytest.mark.slow
def test_torchrl_checks_the_specs_of_gymenv_and_of_the_wrapped_native_vector_env():
    if importlib.util.find_spec("torchrl") is None:
        pytest.skip("needs torchrl (the dev extra); the [ray] virtualenv has none")
    result = _fresh_python("""
        import json
        import gymnasium as gym
        from gymnasium.vector import AutoresetMode
        from torchrl.envs import GymEnv, GymWrapper
        from torchrl.envs.utils import check_env_specs

        out = {}
        # torchrl spawns the async workers: the module-qualified id imports the package there
        env = GymEnv("taga_envs:TagaBiped-v0", num_envs=2)
        check_env_specs(env)
        rollout = env.rollout(5)
        out["gymenv"] = [list(rollout.batch_size), sorted(k for k in rollout.keys() if k != "next")]
        env.close()
        vec = gym.make_vec("taga_envs:TagaBiped-v0", num_envs=3, vectorization_mode="vector_entry_point",
                           autoreset_mode=AutoresetMode.DISABLED, max_episode_steps=4)
        env = GymWrapper(vec)
        check_env_specs(env)
        rollout = env.rollout(10, break_when_any_done=False)  # through two masked resets
        out["wrapper"] = [list(rollout.batch_size), int(rollout["next", "truncated"].sum())]
        print(json.dumps(out))
    """)
    assert result["gymenv"][0] == [2, 5]
    assert {"observation", "distance", "touchdowns", "fell"} <= set(result["gymenv"][1])
    assert result["wrapper"] == [[3, 10], 6]  # each env truncated at steps 4 and 8
