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
