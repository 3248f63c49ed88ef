"""The env config classes (``taga_envs.envs.config``) are the env constructors' keywords."""

from __future__ import annotations

import dataclasses
import inspect

import pytest

from taga_envs.envs.biped import TagaBipedEnv
from taga_envs.envs.config import BipedEnvConfig, PairEnvConfig, VectorEnvConfig
from taga_envs.envs.pair import TagaPairEnv
from taga_envs.envs.vector import TagaBipedVectorEnv


def _keyword_parameters(cls: type, skip: tuple[str, ...] = ()) -> dict[str, object]:
    return {name: p.default for name, p in inspect.signature(cls.__init__).parameters.items()
            if name not in ("self", *skip)}


@pytest.mark.parametrize("env_cls, config_cls, skip", [
    (TagaBipedEnv, BipedEnvConfig, ()),
    (TagaBipedVectorEnv, BipedEnvConfig, ("num_envs", "autoreset_mode")),
    (TagaPairEnv, PairEnvConfig, ()),
])
def test_env_config_fields_are_the_constructor_keywords(env_cls, config_cls, skip):
    params = _keyword_parameters(env_cls, skip)
    defaults = {f.name: f.default for f in dataclasses.fields(config_cls)}
    assert list(defaults) == list(params)
    for name, default in params.items():
        assert defaults[name] == default, name


def test_vector_env_config_holds_the_vector_envs_own_keywords():
    params = _keyword_parameters(TagaBipedVectorEnv)
    own = {f.name: f.default for f in dataclasses.fields(VectorEnvConfig)}
    assert set(own) == set(params) - {f.name for f in dataclasses.fields(BipedEnvConfig)}
    for name, default in own.items():
        assert params[name] == default, name
