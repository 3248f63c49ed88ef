"""Telling the user when numba compiles, and where its cache lives.

numba compiles the physics kernel and the envs' helpers on their first call and keeps
the machine code in an on-disk cache; a later process loads it in well under a second.
The first compile on a machine (and after every upgrade, since numba keys its cache on
the source files) takes tens of seconds, so it announces itself once per process, with
one line through ``logging`` (logger ``taga_envs``, level WARNING so that it reaches
stderr without any logging setup). ``taga-envs compile`` does the same work ahead of
time, for CI, container images and cluster nodes.

Where the cache is: ``NUMBA_CACHE_DIR`` if set (a node-local or shared disk on a
cluster, a volume in a container); else ``__pycache__`` beside the installed sources;
if that folder is read-only, numba falls back to a per-user folder (``~/.cache``).
"""

from __future__ import annotations

import logging
import os
import threading
import time

from numba.core import event

LOGGER = logging.getLogger("taga_envs")

COLD_COMPILE_SECONDS = 30
"""About how long a cold compile of every entry point takes on 2 cores (s)."""

_lock = threading.Lock()
_announced = False
_started: dict[int, float] = {}


def cache_dir(dispatcher: object) -> str:
    """The folder numba caches ``dispatcher``'s machine code in."""
    path = getattr(getattr(dispatcher, "_cache", None), "_cache_path", None)
    if path:
        return str(path)
    return os.environ.get("NUMBA_CACHE_DIR") or "numba's default cache folder"


def kernel_cache_dir() -> str:
    """The folder numba caches the physics kernel's machine code in."""
    from .kernel import run_blocks

    return cache_dir(run_blocks)


def _is_ours(dispatcher: object) -> bool:
    module = getattr(getattr(dispatcher, "py_func", None), "__module__", "") or ""
    return module.startswith("taga_envs.")


class _CompileNotice(event.Listener):
    """Announces the first compile of a ``taga_envs`` function in this process."""

    def on_start(self, ev: event.Event) -> None:
        dispatcher = (ev.data or {}).get("dispatcher")
        if not _is_ours(dispatcher):
            return
        global _announced
        with _lock:
            _started[id(dispatcher)] = time.perf_counter()
            if _announced:
                return
            _announced = True
        name = dispatcher.py_func.__qualname__
        LOGGER.warning(
            "taga_envs: compiling the numba kernel for this machine (first use: %s). This happens "
            "once per machine and taga_envs version and takes about %d s on 2 cores; the result is "
            "cached in %s (set NUMBA_CACHE_DIR to move it; `taga-envs compile` does it ahead of time).",
            name, COLD_COMPILE_SECONDS, cache_dir(dispatcher))

    def on_end(self, ev: event.Event) -> None:
        dispatcher = (ev.data or {}).get("dispatcher")
        if not _is_ours(dispatcher):
            return
        with _lock:
            start = _started.pop(id(dispatcher), None)
        if start is not None:
            LOGGER.debug("compiled %s in %.1f s", dispatcher.py_func.__qualname__,
                         time.perf_counter() - start)


_listener = _CompileNotice()
_installed = False


def install_compile_notice() -> None:
    """Register the notice with numba's event system (idempotent)."""
    global _installed
    with _lock:
        if not _installed:
            event.register("numba:compile", _listener)
            _installed = True
