"""Worker processes of the sweeps: they die with their parent and stop promptly on Ctrl-C.

A :class:`concurrent.futures.ProcessPoolExecutor` worker blocks on a pipe that it also
holds open itself (it inherited both ends), so a parent killed with SIGKILL leaves its
workers running forever. :func:`process_pool` starts workers that

- ask Linux to send them SIGKILL when their parent dies (``prctl(PR_SET_PDEATHSIG)``
  through :mod:`ctypes`), and, on every platform, run a daemon thread that exits the
  process once the parent's pid changes (the portable fallback);
- ignore SIGINT: Ctrl-C goes to the whole process group, and the parent, not each worker,
  decides what to keep; :func:`stop_pool` then kills them at once.
"""

from __future__ import annotations

import concurrent.futures as cf
import os
import signal
import sys
import threading
import time

from .._threads import limit_process_to_one_thread

__all__ = ["process_pool", "stop_pool", "as_executor", "worker_init"]

_PR_SET_PDEATHSIG = 1  # from <linux/prctl.h>
WATCH_INTERVAL_S = 0.5
"""How often a worker checks that its parent is alive (the portable fallback)."""


def _set_pdeathsig() -> bool:
    if not sys.platform.startswith("linux"):
        return False
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        return libc.prctl(_PR_SET_PDEATHSIG, int(signal.SIGKILL), 0, 0, 0) == 0
    except (OSError, AttributeError):  # no libc symbol: the watch thread still works
        return False


def _watch_parent(parent_pid: int) -> None:
    while True:
        if os.getppid() != parent_pid:  # re-parented: the parent is gone
            os._exit(1)
        time.sleep(WATCH_INTERVAL_S)


def worker_init(parent_pid: int) -> None:
    """Initializer of a sweep worker (see the module docstring); one BLAS thread, since
    the pool already runs one process per core."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    limit_process_to_one_thread()
    _set_pdeathsig()
    if os.getppid() != parent_pid:  # the parent died before prctl took effect
        os._exit(1)
    threading.Thread(target=_watch_parent, args=(parent_pid,), daemon=True,
                     name="ayd_ss-parent-watch").start()


def process_pool(max_workers: int) -> cf.ProcessPoolExecutor:
    """A process pool whose workers exit with their parent and ignore SIGINT."""
    return cf.ProcessPoolExecutor(max_workers=max_workers, initializer=worker_init,
                                  initargs=(os.getpid(),))


def stop_pool(pool: cf.ProcessPoolExecutor) -> None:
    """Cancel the queued tasks and kill the workers now (an interrupt).

    Running tasks are abandoned (their chunks are recomputed on resume), so the workers
    get SIGKILL rather than SIGTERM. The pool's task queue is told not to wait for its
    feeder thread at exit: with the workers gone that thread can block forever on a full
    pipe, and the interpreter's exit handlers would wait on it.
    """
    procs = list((getattr(pool, "_processes", None) or {}).values())
    call_queue = getattr(pool, "_call_queue", None)
    if call_queue is not None:
        try:
            call_queue.cancel_join_thread()
        except (AttributeError, OSError, ValueError):
            pass
    for p in procs:  # first: no worker picks up another task meanwhile
        try:
            p.kill()
        except (OSError, ValueError, AttributeError):
            pass
    pool.shutdown(wait=False, cancel_futures=True)
    deadline = time.monotonic() + 1.0
    for p in procs:
        try:
            p.join(timeout=max(0.0, deadline - time.monotonic()))
        except (OSError, ValueError, AttributeError, AssertionError):
            pass


def as_executor(executor):
    """A :class:`concurrent.futures.Executor` for ``executor``.

    A ``dask.distributed.Client`` (it has ``get_executor`` but its futures are dask
    futures) becomes ``client.get_executor(pure=False)``; a dask ``ClientExecutor`` is
    remade with ``pure=False`` too; any other Executor is returned unchanged.

    ``pure=False`` gives every submission its own key: with dask's default (pure), a
    task submitted again after an interrupted run gets the key of the cancelled one and
    fails with ``CancelledError`` while the scheduler still holds it.
    """
    if executor is None:
        return executor
    client = getattr(executor, "_client", None)
    if type(executor).__name__ == "ClientExecutor" and client is not None:
        kwargs = dict(getattr(executor, "_kwargs", {}) or {})
        return type(executor)(client, **{**kwargs, "pure": False})
    if isinstance(executor, cf.Executor):
        return executor
    get = getattr(executor, "get_executor", None)
    if callable(get):
        return get(pure=False)
    raise ValueError(f"executor={executor!r} is not allowed: expected a "
                     "concurrent.futures.Executor or a dask.distributed.Client")
