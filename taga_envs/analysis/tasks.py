"""Independent runs of an analysis spread over Ray tasks, or run here in one batch.

An analysis whose runs are independent (the phases of a PTC, say) hands the list of runs
to ``TaskRunner.map`` together with a function that simulates a sub-list as one batched
kernel call. Locally that is one call on the whole list, as always; with Ray the list is
cut into contiguous chunks, one Ray task each, and the results are joined in order. A
biped's numbers do not depend on the batch it runs in, so both give the same bits.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from typing import Any, TypeVar

T = TypeVar("T")
R = TypeVar("R")


class TaskRunner:
    """Runs ``fn(chunk) -> list`` over the chunks of a list, here or on Ray.

    Args:
        address: ``None`` (here, one chunk), ``"local"`` (a Ray instance on this machine),
            ``"auto"`` (the running cluster) or a Ray address (``ray://host:10001``,
            ``host:6379``).
        chunks: how many tasks to cut a list into (default: the cluster's CPUs).
    """

    def __init__(self, address: str | None = None, chunks: int | None = None) -> None:
        if address is not None and not isinstance(address, str):
            raise ValueError(f"ray address must be local, auto or an address string, got {address!r}")
        if chunks is not None and (isinstance(chunks, bool) or not isinstance(chunks, int) or chunks < 1):
            raise ValueError(f"chunks must be an integer >= 1, got {chunks!r}")
        self.address = address
        self.chunks = chunks

    @property
    def distributed(self) -> bool:
        return self.address is not None

    def _ray(self) -> Any:
        from ..extras import require_ray

        ray = require_ray()

        if not ray.is_initialized():
            if self.address == "local":
                ray.init(num_cpus=os.cpu_count(), include_dashboard=False, log_to_driver=False)
            else:
                ray.init(address=self.address, log_to_driver=False)
        return ray

    def map(self, fn: Callable[[Sequence[T]], list[R]], items: Sequence[T]) -> list[R]:
        """``fn`` over contiguous chunks of ``items``; the joined results, in order."""
        items = list(items)
        if not self.distributed or len(items) <= 1:
            return list(fn(items))
        ray = self._ray()
        n = self.chunks or max(1, int(ray.cluster_resources().get("CPU", 1)))
        n = min(n, len(items))
        edges = [len(items) * k // n for k in range(n + 1)]
        remote = ray.remote(_apply)  # fn travels as an argument: a partial or a closure works too
        futures = [remote.remote(fn, items[a:b]) for a, b in zip(edges[:-1], edges[1:], strict=True)]
        out: list[R] = []
        for part in ray.get(futures):
            out.extend(part)
        return out


def _apply(fn: Callable[[Sequence[T]], list[R]], chunk: Sequence[T]) -> list[R]:
    """One Ray task: ``fn`` on one chunk."""
    return list(fn(chunk))


LOCAL = TaskRunner()
"""Everything here, in one batch."""
