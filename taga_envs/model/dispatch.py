"""Calling the kernel's entry point: one thread, or several on disjoint blocks.

``kernel.run_blocks`` releases the GIL (``nogil``), so plain Python threads run it in
parallel on disjoint ranges of blocks. This replaces numba's ``parallel=True``
variants, which were second compilations of the whole physics (minutes on a fresh
machine) for the same arithmetic: a block's result does not depend on which thread
integrates it, so the threaded and the serial call give identical bits.
"""

from __future__ import annotations

import itertools
import os
from collections.abc import Callable, Iterator
from concurrent.futures import ThreadPoolExecutor, wait
from contextlib import contextmanager

import numpy as np
from numba import config

from . import kernel

_thread_limit: int | None = None


def max_threads() -> int:
    """``NUMBA_NUM_THREADS`` (default: the CPU count): the size of the kernel's pool."""
    return max(1, int(config.NUMBA_NUM_THREADS))


def n_threads() -> int:
    """Threads for large batches now: ``max_threads()``, at most the limit of an enclosing
    ``thread_limit``."""
    n = max_threads()
    return n if _thread_limit is None else min(n, _thread_limit)


@contextmanager
def thread_limit(n: int) -> Iterator[None]:
    """Run the kernel on at most ``n`` threads inside the block, for every thread of the
    process (1: every call on the calling thread, e.g. beside another busy process on a
    small machine); the bits are the same either way."""
    global _thread_limit
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise ValueError(f"thread_limit n must be an integer >= 1, got {n!r}")
    before, _thread_limit = _thread_limit, n
    try:
        yield
    finally:
        _thread_limit = before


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


_kernel_pool = ProcessLocalPool("taga-kernel", max_threads)


def block_ranges(n_blocks: int, n_parts: int) -> list[tuple[int, int]]:
    """``n_parts`` (or fewer) contiguous ``[first, end)`` ranges covering the blocks."""
    n_parts = max(1, min(n_parts, n_blocks))
    edges = [n_blocks * k // n_parts for k in range(n_parts + 1)]
    return [(a, b) for a, b in zip(edges[:-1], edges[1:], strict=True) if b > a]


CHUNKS_PER_THREAD = 4
"""Block ranges per thread: more ranges than threads, so that when another process holds
one core the free thread takes over the ranges that would have waited for it."""


def run_blocks(op: int, n_blocks: int, args: tuple, *, threaded: bool) -> None:
    """``kernel.run_blocks(op, first, end, *args)`` over all ``n_blocks`` blocks.

    The last of ``args`` is a list of workspaces (``kernel.WORKSPACE_SIZE`` floats each,
    kept by the caller so that a call allocates nothing): each thread passes the kernel
    its own, and the list grows here when more threads take part than it holds.

    Threaded, the calling thread and ``n_threads() - 1`` pool threads take block ranges
    from one shared counter until none is left: a call costs one hand-off per helper
    thread (not one per range), and a thread that another process keeps off its core
    holds up only the range it is in."""
    *kernel_args, workspaces = args
    threads = n_threads()
    threaded = threaded and threads > 1
    ranges = block_ranges(n_blocks, CHUNKS_PER_THREAD * threads) if threaded else [(0, n_blocks)]
    if len(ranges) == 1:  # the common small call: no thread pool
        kernel.run_blocks(op, 0, n_blocks, *kernel_args, workspaces[0])
        return
    n_workers = min(threads, len(ranges))
    while len(workspaces) < n_workers:
        workspaces.append(np.zeros(kernel.WORKSPACE_SIZE))
    taken = itertools.count()  # next() on a count is atomic under the GIL

    def work(worker: int) -> None:
        workspace = workspaces[worker]
        while (i := next(taken)) < len(ranges):
            first, end = ranges[i]
            kernel.run_blocks(op, first, end, *kernel_args, workspace)

    pool = _kernel_pool.get()
    helpers = [pool.submit(work, worker) for worker in range(1, n_workers)]
    try:
        work(0)
    finally:  # never return while a helper may still write into the arrays
        wait(helpers)
    for helper in helpers:
        helper.result()
