"""Calling the kernel's entry point: one thread, or several on disjoint blocks.

``kernel.run_blocks`` releases the GIL (``nogil``), so plain Python threads run it in
parallel on disjoint ranges of blocks. This replaces numba's ``parallel=True``
variants, which were second compilations of the whole physics (minutes on a fresh
machine) for the same arithmetic: a block's result does not depend on which thread
integrates it, so the threaded and the serial call give identical bits.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor

from numba import config

from . import kernel


def n_threads() -> int:
    """Threads for large batches: ``NUMBA_NUM_THREADS`` (default: the CPU count)."""
    return max(1, int(config.NUMBA_NUM_THREADS))


class ProcessLocalPool:
    """A ``ThreadPoolExecutor`` of ``max_workers()`` threads, built on first use in each process.

    A forked child (multiprocessing, AsyncVectorEnv) inherits the pool object but not
    its threads: ``get`` builds it a pool of its own.
    """

    def __init__(self, thread_name_prefix: str, max_workers: Callable[[], int]) -> None:
        self.thread_name_prefix = thread_name_prefix
        self.max_workers = max_workers
        self._pool: ThreadPoolExecutor | None = None
        self._pid = -1

    def get(self) -> ThreadPoolExecutor:
        """This process's pool."""
        if self._pool is None or self._pid != os.getpid():
            self._pool = ThreadPoolExecutor(max_workers=self.max_workers(),
                                            thread_name_prefix=self.thread_name_prefix)
            self._pid = os.getpid()
        return self._pool


_kernel_pool = ProcessLocalPool("taga-kernel", n_threads)


def block_ranges(n_blocks: int, n_parts: int) -> list[tuple[int, int]]:
    """``n_parts`` (or fewer) contiguous ``[first, end)`` ranges covering the blocks."""
    n_parts = max(1, min(n_parts, n_blocks))
    edges = [n_blocks * k // n_parts for k in range(n_parts + 1)]
    return [(a, b) for a, b in zip(edges[:-1], edges[1:], strict=True) if b > a]


CHUNKS_PER_THREAD = 4
"""Block ranges per thread: more ranges than threads, so that when another process holds
one core the free thread takes over the ranges that would have waited for it."""


def run_blocks(op: int, n_blocks: int, args: tuple, *, threaded: bool) -> None:
    """``kernel.run_blocks(op, first, end, *args)`` over all ``n_blocks`` blocks."""
    ranges = block_ranges(n_blocks, CHUNKS_PER_THREAD * n_threads()) if threaded else [(0, n_blocks)]
    if len(ranges) == 1:  # the common small call: no thread pool
        kernel.run_blocks(op, 0, n_blocks, *args)
        return
    pool = _kernel_pool.get()
    futures = [pool.submit(kernel.run_blocks, op, first, end, *args) for first, end in ranges]
    for future in futures:
        future.result()
