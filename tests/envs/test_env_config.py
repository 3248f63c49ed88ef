"""The env config classes (``taga_envs.envs.config``) are the env constructors' keywords."""

from __future__ import annotations

import dataclasses
import inspect

import pytest

from taga_envs.envs.biped import TagaBipedEnv
from taga_envs.envs.config import BipedEnvConfig, PairEnvConfig
from taga_envs.envs.pair import TagaPairEnv
from taga_envs.envs.vector import TagaBipedVectorEnv


def _keyword_parameters(cls: type, skip: tuple[str, ...] = ()) -> dict[str, object]:
    return {name: p.default for name, p in inspect.signature(cls.__init__).parameters.items()
            if name not in ("self", *skip)}


@pytest.mark.parametrize("env_cls, config_cls, skip", [
    (TagaBipedEnv, BipedEnvConfig, ()),
    (TagaBipedVectorEnv, BipedEnvConfig, ("num_envs",)),
    (TagaPairEnv, PairEnvConfig, ()),
])
def test_env_config_fields_are_the_constructor_keywords(env_cls, config_cls, skip):
    params = _keyword_parameters(env_cls, skip)
    defaults = {f.name: f.default for f in dataclasses.fields(config_cls)}
    assert list(defaults) == list(params)
    for name, default in params.items():
        assert defaults[name] == default, name
