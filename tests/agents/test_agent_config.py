"""The train, bench and sweep configs (``agents.config``): env keys from the env config
classes, errors naming the file and the dotted key."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from agents.config import BenchConfig, SweepConfig, TrainConfig
from taga_envs import data
from taga_envs.envs.config import BipedEnvConfig, PairEnvConfig, yaml_keys

ROOT = Path(__file__).resolve().parents[2]
TINY = ROOT / "configs" / "train" / "tiny_biped.yaml"


def _write(tmp_path: Path, data: dict) -> Path:
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump({"base": str(TINY), **data}))
    return path


def test_train_env_keys_come_from_the_env_config_classes(tmp_path):
    assert "render_mode" not in yaml_keys(BipedEnvConfig) and "params" in yaml_keys(PairEnvConfig)
    with pytest.raises(ValueError, match=r"bad\.yaml: env\.render_mode: unknown key \(allowed: terrain, "):
        TrainConfig.from_yaml(_write(tmp_path, {"env": {"render_mode": "human"}}))


@pytest.mark.parametrize(("override", "message"), [
    ({"ppo": {"learning_rate": -1}}, r"ppo\.learning_rate: -1 is outside the allowed range \[1e-08, 1\.0\]"),
    ({"ppo": {"policy_kwargs": {"net_arch": [64, 0]}}}, r"ppo\.policy_kwargs\.net_arch\[1\]: 0 is outside"),
    ({"ppo": {"policy_kwargs": {"net_arch": {"pi": [8], "qf": [8]}}}},
     r"ppo\.policy_kwargs\.net_arch\.qf: unknown key"),
    ({"ppo": {"policy_kwargs": {"activation_fn": "gelu"}}},
     r"ppo\.policy_kwargs\.activation_fn: must be one of"),
    ({"seed": True}, r"seed: must be an integer, got True \(bool\)"),
    ({"eval": {"seeds": [1, -2]}}, r"eval\.seeds\[1\]: -2 is outside the allowed range \[0, 4294967295\]"),
    ({"env": {"target_speed": True}}, r"env: target_speed must be a real number, got True"),
    ({"rllib": {"num_cpus": 0}}, r"rllib\.num_cpus: 0 is outside the allowed range \[1, 100000\]"),
])
def test_train_config_errors_name_file_and_dotted_key(tmp_path, override, message):
    with pytest.raises(ValueError, match=rf"bad\.yaml: {message}"):
        TrainConfig.from_yaml(_write(tmp_path, override))


def test_train_config_resolves_as_before():
    cfg = TrainConfig.from_yaml(TINY, {"ppo": {"gamma": np.float32(0.5)}})
    out = cfg.to_dict()
    assert out["ppo"]["gamma"] == float(np.float32(0.5)) and type(out["ppo"]["gamma"]) is float
    assert "vf_coef" not in out["ppo"] and "base" not in out  # left-out SB3 keys stay left out
    assert TrainConfig.from_yaml(TINY, {"normalize": False}).to_dict()["normalize"] is False
    assert TrainConfig.from_mapping(yaml.safe_load(yaml.safe_dump(out))) == cfg  # config.yaml round trip


def test_bench_and_sweep_configs(tmp_path):
    assert BenchConfig.load(None).biped.duration == 20.0
    with pytest.raises(ValueError, match=r"<dict>: biped\.pushes\.forces\[0\]: must be a real number"):
        BenchConfig.load({"biped": {"pushes": {"forces": ["x"]}}})
    assert BenchConfig.load({"pair": None}).pair is None
    bad = tmp_path / "sweep.yaml"
    bad.write_text(f"train: {TINY}\nscheduler: {{type: asha, grace_period: 0}}\n")
    with pytest.raises(ValueError,
                       match=r"sweep\.yaml: scheduler\.grace_period: 0 is outside the allowed range "
                             r"\[1, 1000000000\]"):
        SweepConfig.load(bad)


def test_duplicate_yaml_keys_are_refused_in_train_and_bench_configs(tmp_path):
    train = tmp_path / "dup.yaml"
    train.write_text(f"base: {TINY}\nseed: 1\nseed: 2\n")
    with pytest.raises(ValueError, match=r"dup\.yaml: malformed YAML: .*duplicate key 'seed'"):
        TrainConfig.from_yaml(train)
    bench = tmp_path / "bench.yaml"
    bench.write_text("biped:\n  duration: 5\n  duration: 6\n")
    with pytest.raises(ValueError, match=r"bench\.yaml: malformed YAML: .*duplicate key 'duration'"):
        BenchConfig.load(bench)


def test_a_base_chain_that_comes_back_is_refused_naming_it(tmp_path):
    (tmp_path / "cyc.yaml").write_text("base: cyc.yaml\n")
    with pytest.raises(ValueError, match=r"cyc\.yaml: base: the base chain comes back to a file: .*cyc"):
        TrainConfig.from_yaml(tmp_path / "cyc.yaml")
    (tmp_path / "a.yaml").write_text("base: b.yaml\n")
    (tmp_path / "b.yaml").write_text("base: a.yaml\n")
    with pytest.raises(ValueError, match=r"base: .*a\.yaml -> .*b\.yaml -> .*a\.yaml"):
        TrainConfig.from_yaml(tmp_path / "a.yaml")


def test_sweep_search_space_keys_must_be_train_config_keys(tmp_path):
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text(f"train: {TINY}\nsearch_space:\n  ppo.learnin_rate: {{loguniform: [1.0e-4, 1.0e-3]}}\n")
    with pytest.raises(ValueError, match=r"sweep\.yaml: search_space\.ppo\.learnin_rate: .*unknown key"):
        SweepConfig.load(sweep)
    sweep.write_text(f"train: {TINY}\nsearch_space:\n  ppo.learning_rate: {{loguniform: [1.0e-4, 1.0e-3]}}\n"
                     "  env.reward_weights.alive: {uniform: [1.0, 3.0]}\n  seed: {choice: [0, 1]}\n")
    keys = set(SweepConfig.load(sweep).search_space)
    assert keys == {"ppo.learning_rate", "env.reward_weights.alive", "seed"}


@pytest.mark.parametrize(("bench", "message"), [
    ({"biped": {"duration": 5.0, "pushes": {"start": 8.0}}}, r"biped\.pushes\.start: the push at phase"),
    ({"biped": {"pushes": {"phases": [-10]}}}, r"biped\.pushes\.phases\[0\]: -10"),
    ({"biped": {"init_noise": 5.0}}, r"biped\.init_noise: 5\.0 is outside the allowed range"),
    ({"pair": {"mismatches": [{"bogus": 1}]}}, r"pair\.mismatches\[0\]: character has unknown key"),
    ({"pair": {"mismatches": [{}, {"u0_offset": 5}]}}, r"pair\.mismatches\[1\]: character\['u0_offset'\]"),
])
def test_bench_config_checks_pushes_noise_and_mismatches_at_load(bench, message):
    with pytest.raises(ValueError, match=rf"<dict>: {message}"):
        BenchConfig.load(bench)


def test_train_config_checks_every_entry_of_a_pair_env_list(tmp_path, caplog):
    path = tmp_path / "pair.yaml"
    tiny_pair = ROOT / "tests" / "data" / "tiny_pair.yaml"
    path.write_text(yaml.safe_dump({"base": str(tiny_pair),
                                    "env": {"character": [{"u0_offset": 0.1}, {"u0_offset": 9}]}}))
    with pytest.raises(ValueError, match=r"pair\.yaml: env\.character\[1\]: character\['u0_offset'\]"):
        TrainConfig.from_yaml(path)
    path.write_text(yaml.safe_dump({"base": str(tiny_pair), "env": {"phase_offset": [0.1, 0.2, 0.3]}}))
    TrainConfig.from_yaml(path)
    assert "env.phase_offset has 3 entries for n_envs = 2 pairs" in caplog.text


@pytest.mark.parametrize("path", sorted((ROOT / "configs" / "train").glob("*.yaml")), ids=lambda p: p.name)
def test_every_committed_train_config_loads(path: Path) -> None:
    """Every config in ``configs/train`` passes the checks training runs (its stages too)."""
    cfg = TrainConfig.load(path)
    assert cfg.to_dict()["name"] == yaml.safe_load(path.read_text())["name"]


def test_a_train_config_takes_a_shipped_curriculum_by_name(tmp_path: Path) -> None:
    """``curriculum: randomized`` stays the name (a run's config.yaml reads on any install);
    a file is kept as its absolute path; neither is refused naming the key and the names."""
    assert TrainConfig.from_yaml(TINY).curriculum == "randomized"
    own = tmp_path / "own.yaml"
    own.write_text(data.resolve("curricula", "flat_only").read_text())
    assert TrainConfig.from_yaml(TINY, {"curriculum": str(own)}).curriculum == str(own.resolve())
    message = (r"tiny_biped\.yaml \(\+ overrides\): curriculum: 'slope' is neither a file nor a shipped "
               r"curriculum \(shipped: beyond, default, ")
    with pytest.raises(ValueError, match=message):
        TrainConfig.from_yaml(TINY, {"curriculum": "slope"})


def _strings(value):
    """Every string inside parsed YAML."""
    if isinstance(value, str):
        yield value
    elif isinstance(value, dict):
        for item in value.values():
            yield from _strings(item)
    elif isinstance(value, list):
        for item in value:
            yield from _strings(item)


@pytest.mark.parametrize("name", data.names("models"))
def test_every_shipped_model_config_loads_and_names_no_machine_path(name: str) -> None:
    """A shipped model's ``<name>.config.yaml`` is a train config that loads anywhere: no
    absolute path in it (``out_dir`` left to its default, the curriculum by name)."""
    path = data.resolve("models", name).with_name(f"{name}.config.yaml")
    raw = yaml.safe_load(path.read_text())
    assert not [text for text in _strings(raw) if Path(text).is_absolute()]
    assert "out_dir" not in raw and raw["curriculum"] in (None, *data.names("curricula"))
    cfg = TrainConfig.load(path, check_envs=False)
    assert cfg.name == name and cfg.out_dir == "runs"
