"""Cold start: the numba cache fills once, later processes load every kernel from it.

These tests run fresh Python processes with empty cache folders (a compile each, tens
of seconds) and read numba's own cache hit / miss counters, never timings.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import taga_envs
from taga_envs.envs import fastpath
from taga_envs.envs.biped import TagaBipedEnv
from taga_envs.model import NOMINAL, BipedBatch, kernel

PROBE = Path(__file__).resolve().parents[1] / "helpers" / "first_step.py"
PACKAGE = Path(taga_envs.__file__).parent
NOTICE = "compiling the numba kernel for this machine"


def _env(**extra: str) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if not k.startswith("NUMBA_")}
    env.update(extra)
    return env


def _start(env: dict[str, str], cwd: Path, prefix: list[str] | None = None) -> subprocess.Popen:
    return subprocess.Popen([*(prefix or []), sys.executable, str(PROBE)], cwd=cwd, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _finish(proc: subprocess.Popen) -> tuple[dict, str]:
    out, err = proc.communicate(timeout=600)
    assert proc.returncode == 0, err
    return json.loads(out.strip().splitlines()[-1]), err


@pytest.mark.slow
def test_two_cold_processes_fill_one_cache_that_a_third_loads_completely(tmp_path):
    cache = tmp_path / "numba-cache"
    env = _env(NUMBA_CACHE_DIR=str(cache))
    # Two processes compile side by side into the same empty cache (as two workers on
    # a fresh node would): both must give the same numbers and leave a usable cache.
    cold = [_start(env, tmp_path) for _ in range(2)]
    (first, first_err), (second, _) = (_finish(p) for p in cold)
    assert sum(first["misses"].values()) > 0, "an empty cache must compile"
    assert NOTICE in first_err and str(cache) in first_err
    assert first_err.count(NOTICE) == 1, "the notice is one line per process"
    warm, warm_err = _finish(_start(env, tmp_path))
    assert first["digest"] == second["digest"] == warm["digest"]
    assert sum(warm["misses"].values()) == 0, {k: v for k, v in warm["misses"].items() if v}
    used = [name for name, hits in warm["hits"].items() if hits]
    assert "taga_envs.model.kernel.run_blocks" in used
    assert {"taga_envs.envs.fastpath.apply_actions", "taga_envs.envs.fastpath.step_outcome",
            "taga_envs.envs.fastpath.assemble_observation"} <= set(used)
    assert NOTICE not in warm_err
    assert any(cache.rglob("*.nbi")), "NUMBA_CACHE_DIR holds the index files"


def _read_only(path: Path) -> list[str]:
    """A command prefix under which ``path`` is read-only, also for root (a read-only
    bind mount in a private mount namespace); for other users a chmod does it."""
    if os.geteuid() != 0:
        for p in [path, *path.rglob("*")]:
            p.chmod(p.stat().st_mode & ~0o222)
        return []
    if shutil.which("unshare") is None:
        pytest.fail("root needs util-linux's unshare to make a read-only mount for this test")
    script = f'mount --bind "{path}" "{path}" && mount -o remount,bind,ro "{path}" && exec "$0" "$@"'
    return ["unshare", "-m", "sh", "-c", script]


@pytest.mark.slow
def test_installed_copy_caches_beside_itself_and_read_only_in_the_user_folder(tmp_path):
    # A regular (non-editable) install is a copy of the package in another folder.
    site = tmp_path / "site"
    shutil.copytree(PACKAGE, site / "taga_envs",
                    ignore=shutil.ignore_patterns("__pycache__", "*.nbi", "*.nbc"))
    home = tmp_path / "home"
    home.mkdir()
    env = _env(PYTHONPATH=str(site), HOME=str(home))
    env.pop("XDG_CACHE_HOME", None)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    writable, _ = _finish(_start(env, elsewhere))
    assert writable["kernel_file"].startswith(str(site)), "the copy, not the checkout, must run"
    assert sum(writable["misses"].values()) > 0
    assert list(site.rglob("*.nbi")), "a writable install caches in its own __pycache__"
    for path in [*site.rglob("*.nbi"), *site.rglob("*.nbc")]:
        path.unlink()

    prefix = _read_only(site)
    cold, _ = _finish(_start(env, elsewhere, prefix))
    assert sum(cold["misses"].values()) > 0
    assert not list(site.rglob("*.nbi")), "nothing may be written into the read-only package"
    assert list((home / ".cache").rglob("*.nbi")), "numba falls back to the per-user cache"
    warm, _ = _finish(_start(env, elsewhere, prefix))
    assert sum(warm["misses"].values()) == 0
    assert warm["digest"] == cold["digest"] == writable["digest"]


def test_numpy_scalars_ints_and_floats_compile_no_new_specialization():
    actions = np.zeros(9, np.float32)
    for value in (1, 1.0, np.float32(1.0), np.float64(1.0), np.int64(1)):
        env = TagaBipedEnv(target_speed=value, params=NOMINAL.with_(u0=5))
        env.reset(seed=0)
        env.step(actions)
    for n, dt, steps in ((1, 2e-4, 3), (3, np.float64(1e-4), np.int64(2)), (40, 1e-4, 2)):
        batch = BipedBatch(NOMINAL, n=n, dt=dt)
        batch.step(steps)
        batch.probe()
        batch.record(steps, 2)
    for dispatcher in (kernel.run_blocks, kernel.terrain_blocks, fastpath.apply_actions,
                       fastpath.step_outcome, fastpath.assemble_observation, fastpath.profile_points):
        assert len(dispatcher.signatures) == 1, (dispatcher.py_func.__name__, dispatcher.signatures)


def test_rendering_without_pygame_names_the_extra(monkeypatch):
    monkeypatch.setitem(sys.modules, "pygame", None)  # `import pygame` now fails
    for make in (lambda: TagaBipedEnv(render_mode="rgb_array"),
                 lambda: __import__("taga_envs.pair_v0").pair_v0.parallel_env(render_mode="rgb_array")):
        with pytest.raises(ModuleNotFoundError, match=r'pip install "taga_envs\[render\]"'):
            make()


def test_compile_command_reports_every_stage():
    proc = subprocess.run([sys.executable, "-m", "taga_envs.cli", "compile", "--quiet"],
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    for stage in ("physics kernel", "TagaBiped-v0", "vector env", "pair env", "total", "cache"):
        assert stage in proc.stdout
