"""The observation spec is the one layout of the observations and their docstring tables
(the named batch views it reads: ``tests/model/test_named_state.py``)."""

from __future__ import annotations

import re

import numpy as np
import pytest

from taga_envs.envs.biped import TagaBipedEnv
from taga_envs.envs.core import OBS_SIZE, BipedEnvCore
from taga_envs.envs.observation import (
    BIPED_OBSERVATION,
    FASTPATH_BLOCKS,
    PAIR_EXTRA,
    PAIR_OBS_SIZE,
)
from taga_envs.envs.pair import TagaPairEnv
from taga_envs.model import NOMINAL, BipedBatch, Flat


def _table_rows(doc: str) -> list[tuple[str, str, str]]:
    section = doc[doc.index("## Observation Space"):doc.index("## Rewards")]
    rows = re.findall(r"^\s*\| ([0-9-]+) \| (.+?) \| (.+?) \|$", section, re.M)
    return rows


def _indices(text: str) -> list[int]:
    first, _, last = text.partition("-")
    return list(range(int(first), int(last or first) + 1))


@pytest.mark.parametrize(("env", "spec", "size"), [(TagaBipedEnv, BIPED_OBSERVATION, OBS_SIZE),
                                                   (TagaPairEnv, PAIR_EXTRA, PAIR_OBS_SIZE)])
def test_docstring_table_lists_every_index_once_as_the_spec_says(env, spec, size):
    rows = _table_rows(env.__doc__)
    covered = [i for index, _, _ in rows for i in _indices(index)]
    assert sorted(covered) == list(range(size)), "every observation column exactly once"
    assert spec.size == size
    by_index = {index: (meaning, unit) for index, meaning, unit in rows}
    for entry in spec:
        assert by_index[entry.index_text] == (entry.meaning, entry.unit)


def test_spec_matches_the_observations_the_envs_return():
    env = TagaBipedEnv(terrain="sine:3,0.04@1")
    obs, _ = env.reset(seed=1)
    spec = BIPED_OBSERVATION
    assert obs.shape == (spec.size,) and set(FASTPATH_BLOCKS) == {e.name for e in spec}
    batch = env.core.batch
    np.testing.assert_allclose(obs[spec["hip_velocity"].columns], batch.hip_velocity[0], atol=1e-6)
    np.testing.assert_allclose(obs[spec["link_angles"].columns], batch.link_angles[0] - np.pi / 2, atol=1e-6)
    assert obs[spec.start("u0")] == np.float32(NOMINAL.u0)
    pair = TagaPairEnv(character={}, interaction_start=0.0)
    pobs, _ = pair.reset(seed=2)
    for _ in range(5):
        pobs, *_ = pair.step({a: np.zeros(1, np.float32) for a in pair.agents})
    x = pair.sim.batch.hip_x
    assert pobs["biped_0"].shape == (PAIR_OBS_SIZE,)
    assert pobs["biped_0"][PAIR_EXTRA.start("hip_distance")] == np.float32(x[1] - x[0])
    assert pobs["biped_1"][PAIR_EXTRA.start("interaction_on")] == 1.0


def test_core_over_an_existing_batch_observes_that_batch():
    batch = BipedBatch([NOMINAL, NOMINAL.with_(u0=5.2)], Flat(), dt=2e-4)
    batch.step(1000)
    core = BipedEnvCore.over_batch(batch, params=NOMINAL, u0=[NOMINAL.u0, 5.2])
    obs = core.observe()["obs"]
    assert core.batch is batch and obs.shape == (2, OBS_SIZE)
    np.testing.assert_array_equal(obs[:, BIPED_OBSERVATION.start("u0")], np.float32([NOMINAL.u0, 5.2]))
    np.testing.assert_allclose(obs[:, BIPED_OBSERVATION.start("hip_velocity")], batch.hip_vx, atol=1e-6)
