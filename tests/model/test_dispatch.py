"""The kernel's thread pools: one per process, built again in a forked child."""

from __future__ import annotations

import multiprocessing
import os
import threading

import pytest

from taga_envs.model.dispatch import ProcessLocalPool, block_ranges


def _thread_name() -> str:
    return threading.current_thread().name


def _child(pool: ProcessLocalPool, queue: multiprocessing.Queue) -> None:
    queue.put((os.getpid(), pool.get().submit(_thread_name).result(timeout=10)))


def test_a_pool_is_built_once_per_process_and_again_in_a_forked_child() -> None:
    pool = ProcessLocalPool("taga-test", lambda: 2)
    first = pool.get()
    assert pool.get() is first
    assert first.submit(_thread_name).result().startswith("taga-test")
    if "fork" not in multiprocessing.get_all_start_methods():
        pytest.skip("no fork start method on this platform")
    ctx = multiprocessing.get_context("fork")
    queue = ctx.Queue()
    child = ctx.Process(target=_child, args=(pool, queue))
    child.start()
    pid, name = queue.get(timeout=30)
    child.join(timeout=30)
    # The inherited pool has no threads in the child: had it been reused, submit would hang.
    assert child.exitcode == 0 and pid != os.getpid() and name.startswith("taga-test")
    assert pool.get() is first


@pytest.mark.parametrize(("n_blocks", "n_parts"), [(1, 4), (5, 2), (8, 8), (9, 4), (3, 16)])
def test_block_ranges_cover_every_block_once(n_blocks: int, n_parts: int) -> None:
    ranges = block_ranges(n_blocks, n_parts)
    assert len(ranges) == min(n_parts, n_blocks)
    covered = [block for first, end in ranges for block in range(first, end)]
    assert covered == list(range(n_blocks))


def test_thread_limit_keeps_calls_on_the_calling_thread_with_the_same_bits(monkeypatch) -> None:
    """Inside ``thread_limit(1)`` a call that would go to the pool runs on the caller alone;
    the threaded call (the caller and the pool taking ranges from one counter) gives the
    same bits."""
    import numpy as np

    from taga_envs.model import NOMINAL, BipedBatch, Flat, dispatch

    monkeypatch.setattr(dispatch.config, "NUMBA_NUM_THREADS", 2)
    calls = []
    real = dispatch.kernel.run_blocks

    def recording(op, first, end, *args):
        calls.append((threading.current_thread().name, first, end))
        real(op, first, end, *args)

    monkeypatch.setattr(dispatch.kernel, "run_blocks", recording)
    n = 8 * dispatch.kernel.L  # 8 blocks, threaded for a call of 50 steps
    pooled, alone = BipedBatch(NOMINAL, Flat(), n=n), BipedBatch(NOMINAL, Flat(), n=n)
    pooled.step(50)
    assert sorted((first, end) for _, first, end in calls) == block_ranges(8, 2 * dispatch.CHUNKS_PER_THREAD)
    calls.clear()
    with dispatch.thread_limit(1):
        assert dispatch.n_threads() == 1
        alone.step(50)
    assert calls == [(threading.current_thread().name, 0, 8)]
    assert dispatch.n_threads() == 2
    assert np.array_equal(pooled.state, alone.state) and np.array_equal(pooled.aux, alone.aux)
    with pytest.raises(ValueError, match="thread_limit n"), dispatch.thread_limit(0):
        pass
