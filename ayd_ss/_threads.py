"""One BLAS/OpenMP thread where the toolkit runs many small matrix operations.

OpenBLAS starts one thread per core for every call, even on a 10 x 10 matrix; on the
batched kernels (thousands of small ``solve``/``eig``/``expm`` calls) and inside the
sweep's worker processes (one process per core already) those threads only contend.
Without ``OPENBLAS_NUM_THREADS=1`` in the environment, a million-point sweep on two
workers spent about four times the CPU it needs. :func:`single_threaded_blas` limits the
pools for the duration of a block, through :mod:`threadpoolctl`, so the user sets nothing.
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import ParamSpec, TypeVar

P = ParamSpec("P")
R = TypeVar("R")

__all__ = ["single_threaded_blas", "one_blas_thread", "limit_process_to_one_thread"]


@functools.lru_cache(maxsize=1)
def _controller():
    # Building a controller scans the loaded libraries (about 20 ms); a limit through an
    # existing one takes about 0.2 ms. numpy's and scipy's BLAS are loaded first so the
    # controller sees them; a forked worker inherits the same libraries.
    import numpy  # noqa: F401
    import scipy.linalg  # noqa: F401
    from threadpoolctl import ThreadpoolController

    return ThreadpoolController()


def _needs_limit(controller) -> bool:
    return any(lib.num_threads != 1 for lib in controller.lib_controllers)


@contextmanager
def single_threaded_blas() -> Iterator[None]:
    """Run the block with one BLAS and one OpenMP thread, then restore the previous limits.

    Nothing is changed when every pool already has one thread (for example with
    ``OPENBLAS_NUM_THREADS=1`` in the environment).

    Examples
    --------
    >>> import numpy as np
    >>> from ayd_ss._threads import single_threaded_blas
    >>> with single_threaded_blas():
    ...     x = np.linalg.solve(np.eye(3), np.ones(3))
    >>> x.tolist()
    [1.0, 1.0, 1.0]
    """
    controller = _controller()
    if not _needs_limit(controller):
        yield
        return
    with controller.limit(limits=1):
        yield


def one_blas_thread(func: Callable[P, R]) -> Callable[P, R]:
    """Decorator: run ``func`` inside :func:`single_threaded_blas` (same signature and
    docstring)."""

    @functools.wraps(func)
    def wrapper(*args: P.args, **kwargs: P.kwargs) -> R:
        with single_threaded_blas():
            return func(*args, **kwargs)

    return wrapper


def limit_process_to_one_thread() -> None:
    """Limit this whole process to one BLAS/OpenMP thread (a worker process's initialiser).

    Only for processes the toolkit starts itself: their parallelism is the number of
    processes, so threads inside each one only compete for the same cores.
    """
    controller = _controller()
    if _needs_limit(controller):
        controller.limit(limits=1)
